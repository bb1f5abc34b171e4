#include "pipeline/dataset_reader.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/classes.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/tum.h"
#include "core/json_fields.h"

namespace pb::pipeline {
namespace {

namespace fs = std::filesystem;

// Index of the entry whose timestamp is nearest `t` (entries sorted by t),
// or -1 when none lies within the tolerance.
template <class T>
int Nearest(const std::vector<T>& entries, double t) {
  const auto it = std::lower_bound(entries.begin(), entries.end(), t,
                                   [](const T& e, double x) { return e.t < x; });
  int best = -1;
  double best_dt = kAssociationTolerance_s;
  for (auto c : {it, it == entries.begin() ? it : it - 1}) {
    if (c == entries.end()) continue;
    const double dt = std::abs(c->t - t);
    if (dt <= best_dt) best = int(c - entries.begin()), best_dt = dt;
  }
  return best;
}

std::string Unmatched(const fs::path& list, double t, const fs::path& depth_list) {
  std::ostringstream os;
  os.precision(17);
  os << list.string() << ": no entry within " << kAssociationTolerance_s << " s of the depth frame at t = "
     << t << " (" << depth_list.string() << ")";
  return os.str();
}

template <class T>
void CheckSize(const Image<T>& image, const CameraIntrinsics& camera, const fs::path& file,
               const fs::path& camera_file) {
  if (image.width == camera.width && image.height == camera.height) return;
  throw InputError(file.string() + ": image is " + std::to_string(image.width) + "x" +
                   std::to_string(image.height) + " but " + camera_file.string() + " says " +
                   std::to_string(camera.width) + "x" + std::to_string(camera.height));
}

// Only the SecondaryFlag bits may be set.
void CheckSecondaryBits(const LabelImage& image, const fs::path& file) {
  constexpr uint8_t kKnown = kSecondaryWound | kSecondaryDry | kSecondaryBud;
  for (size_t i = 0; i < image.data.size(); ++i) {
    if (!(image.data[i] & ~kKnown)) continue;
    const size_t u = i % size_t(image.width), v = i / size_t(image.width);
    throw InputError(file.string() + ": pixel (" + std::to_string(u) + ", " + std::to_string(v) +
                     ") has secondary value " + std::to_string(image.data[i]) +
                     "; only the bits 1 (wound), 2 (dry) and 4 (bud) are defined");
  }
}

}  // namespace

CameraIntrinsics ReadCameraJson(const fs::path& file, double* depth_scale) {
  const Json j = ReadJsonFile(file);
  const std::string where = file.string();
  if (!j.is_object()) throw InputError(where + ": expected a JSON object with the camera fields");
  CameraIntrinsics k;
  const int64_t width = JsonInt(j, "width", where);
  const int64_t height = JsonInt(j, "height", where);
  // Clamped only so that the int holds it; Validate reports the range.
  k.width = int(std::clamp<int64_t>(width, -1, 1 << 20));
  k.height = int(std::clamp<int64_t>(height, -1, 1 << 20));
  k.fx = JsonNumber(j, "fx", where);
  k.fy = JsonNumber(j, "fy", where);
  k.cx = JsonNumber(j, "cx", where);
  k.cy = JsonNumber(j, "cy", where);
  const double scale = JsonNumber(j, "depth_scale", where);
  k.min_depth = JsonNumber(j, "min_depth", where);
  k.max_depth = JsonNumber(j, "max_depth", where);
  k.Validate(where);
  if (!(scale > 0.0)) {
    std::ostringstream os;
    os << where << ": depth_scale = " << scale << ": must be positive (units per metre, 5000 for TUM)";
    throw InputError(os.str());
  }
  if (depth_scale) *depth_scale = scale;
  return k;
}

SensorStream ReadSensorStream(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string() + ": dataset folder not found");
  SensorStream stream;
  double scale = 0.0;
  const fs::path camera_file = dir / "camera.json";
  stream.camera = ReadCameraJson(camera_file, &scale);

  const fs::path depth_list = dir / "depth.txt", rgb_list = dir / "rgb.txt",
                 odometry = dir / "odometry.txt";
  const std::vector<StampedPath> depth = ReadTumList(depth_list);
  if (depth.empty()) throw InputError(depth_list.string() + ": no frames");
  const std::vector<StampedPath> rgb = ReadTumList(rgb_list);
  const std::vector<StampedPose> poses = ReadTumPoses(odometry);
  const bool has_confidence = fs::is_directory(dir / "confidence", ec);
  const bool has_secondary = fs::is_directory(dir / "secondary", ec);

  stream.frames.reserve(depth.size());
  for (const StampedPath& d : depth) {
    SensorFrame frame;
    frame.timestamp = d.t;
    const int pose = Nearest(poses, d.t);
    if (pose < 0) throw InputError(Unmatched(odometry, d.t, depth_list));
    frame.X_WC = poses[size_t(pose)].X_WC;
    const int colour = Nearest(rgb, d.t);
    if (colour < 0) throw InputError(Unmatched(rgb_list, d.t, depth_list));

    const fs::path depth_file = dir / d.path;
    frame.depth = DecodeDepth(ReadPngGray16(depth_file), scale);
    CheckSize(frame.depth, stream.camera, depth_file, camera_file);
    const fs::path rgb_file = dir / rgb[size_t(colour)].path;
    frame.rgb = ReadPngRgb8(rgb_file);
    CheckSize(frame.rgb, stream.camera, rgb_file, camera_file);
    const fs::path name = fs::path(d.path).filename();
    const fs::path seg_file = dir / "segmentation" / name;
    frame.segmentation = ReadPngGray8(seg_file);
    CheckSize(frame.segmentation, stream.camera, seg_file, camera_file);
    if (has_confidence) {
      const fs::path conf_file = dir / "confidence" / name;
      frame.confidence = ReadPngGray8(conf_file);
      CheckSize(frame.confidence, stream.camera, conf_file, camera_file);
    }
    if (has_secondary) {
      const fs::path secondary_file = dir / "secondary" / name;
      frame.secondary = ReadPngGray8(secondary_file);
      CheckSize(frame.secondary, stream.camera, secondary_file, camera_file);
      CheckSecondaryBits(frame.secondary, secondary_file);
    }
    stream.frames.push_back(std::move(frame));
  }
  return stream;
}

}  // namespace pb::pipeline
