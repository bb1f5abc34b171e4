#include "pipeline/multiview_labels.h"

#include <array>
#include <cmath>
#include <iterator>
#include <string>
#include <tuple>

#include "core/error.h"

namespace pb::pipeline {
namespace {

void CheckKeyframe(const SensorStream& stream, int k) {
  if (k < 0 || size_t(k) >= stream.frames.size())
    throw InputError("multi-view labels: keyframe " + std::to_string(k) + " is not a frame of the " +
                     std::to_string(stream.frames.size()) + "-frame stream");
  const SensorFrame& f = stream.frames[size_t(k)];
  const CameraIntrinsics& cam = stream.camera;
  // A frame may have no secondary image at all: then it is the camera's size.
  const int sw = f.secondary.empty() ? cam.width : f.secondary.width;
  const int sh = f.secondary.empty() ? cam.height : f.secondary.height;
  for (const auto& [name, w, h] : {std::tuple{"depth", f.depth.width, f.depth.height},
                                   std::tuple{"segmentation", f.segmentation.width, f.segmentation.height},
                                   std::tuple{"secondary", sw, sh}}) {
    if (w != cam.width || h != cam.height)
      throw InputError("multi-view labels: keyframe " + std::to_string(k) + " has a " +
                       std::to_string(w) + "x" + std::to_string(h) + " " + name + " image but the camera is " +
                       std::to_string(cam.width) + "x" + std::to_string(cam.height));
  }
}

}  // namespace

MultiviewLabels VoteMultiviewLabels(const SemanticCloud& cloud, const SensorStream& stream,
                                    const std::vector<int>& keyframes, const std::vector<Pose>& X_WC,
                                    const MultiviewLabelParams& params) {
  PB_CHECK(X_WC.size() == stream.frames.size(), "one pose per frame of the stream");
  PB_CHECK(keyframes.size() <= 65535, "vote counts are 16-bit");
  for (int k : keyframes) CheckKeyframe(stream, k);
  const CameraIntrinsics& cam = stream.camera;
  std::vector<Pose> X_CW;
  for (int k : keyframes) X_CW.push_back(X_WC[size_t(k)].inverse());

  MultiviewLabels out;
  out.cloud = cloud;
  out.votes.assign(cloud.size(), 0);
  out.winner.assign(cloud.size(), 0);
  std::array<uint16_t, 256> count{};
  std::vector<uint8_t> voted;  // the classes with votes for the current point
  constexpr uint8_t kFlags[] = {kSecondaryWound, kSecondaryDry, kSecondaryBud};
  for (size_t i = 0; i < cloud.size(); ++i) {
    SemanticPoint& pt = out.cloud[i];
    // One vote per keyframe in which the point is visible.
    voted.clear();
    std::array<uint16_t, std::size(kFlags)> flagged{};
    for (size_t j = 0; j < keyframes.size(); ++j) {
      const SensorFrame& f = stream.frames[size_t(keyframes[j])];
      const Vec3 p_C = X_CW[j] * pt.p.cast<double>();
      if (!(p_C.z() > 0)) continue;
      const Eigen::Vector2d px = cam.Project(p_C);
      const long u = std::lround(px.x()), v = std::lround(px.y());
      if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) continue;
      const float z = f.depth.at(int(u), int(v));
      const uint8_t c = f.segmentation.at(int(u), int(v));
      if (!(z > 0.0f) || c == ToId(SemanticClass::kInvalid)) continue;
      if (std::abs(double(z) - p_C.z()) > params.depth_tolerance) continue;
      if (count[c]++ == 0) voted.push_back(c);
      ++out.votes[i];
      const uint8_t bits = f.secondary.empty() ? uint8_t(0) : f.secondary.at(int(u), int(v));
      for (size_t b = 0; b < std::size(kFlags); ++b) flagged[b] += (bits & kFlags[b]) != 0;
    }
    if (voted.empty()) continue;
    // The most votes wins; ties go to the fused class, else the lowest id.
    uint8_t best = voted.front();
    for (uint8_t c : voted)
      if (count[c] > count[best] || (count[c] == count[best] && c < best)) best = c;
    if (count[pt.cls] == count[best]) best = pt.cls;
    out.winner[i] = count[best];
    for (uint8_t c : voted) count[c] = 0;
    pt.cls = best;
    pt.prob = float(out.winner[i]) / float(out.votes[i]);
    pt.node_prob = pt.cls == ToId(SemanticClass::kNode) ? pt.prob : 0.0f;
    // Each flag by at least half of the votes (ties set it).
    pt.secondary = 0;
    for (size_t b = 0; b < std::size(kFlags); ++b)
      if (2 * flagged[b] >= out.votes[i]) pt.secondary |= kFlags[b];
  }
  return out;
}

}  // namespace pb::pipeline
