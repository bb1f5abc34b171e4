#include "pipeline/backproject.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/error.h"
#include "pipeline/image_components.h"

namespace pb::pipeline {
namespace {

// Which class ids are plant organs, looked up once instead of per pixel.
struct PlantTable {
  bool plant[256];
  PlantTable() {
    for (int id = 0; id < 256; ++id) plant[id] = IsPlantClass(FromId(uint8_t(id)));
  }
};
const PlantTable& Plant() {
  static const PlantTable table;
  return table;
}

void CheckSizes(const SensorFrame& frame) {
  const DepthImage& depth = frame.depth;
  const LabelImage& labels = frame.segmentation;
  if (labels.width != depth.width || labels.height != depth.height)
    throw InputError("segmentation image is " + std::to_string(labels.width) + "x" +
                     std::to_string(labels.height) + " but the depth image is " +
                     std::to_string(depth.width) + "x" + std::to_string(depth.height));
  const ConfidenceImage& confidence = frame.confidence;
  if (!confidence.empty() && (confidence.width != depth.width || confidence.height != depth.height))
    throw InputError("confidence image size differs from the depth image");
  const LabelImage& secondary = frame.secondary;
  if (!secondary.empty() && (secondary.width != depth.width || secondary.height != depth.height))
    throw InputError("secondary image size differs from the depth image");
}

// Calls fn(du, dv, z) for each pixel with a valid depth and the label of
// (u, v) in the (2R + 1)^2 window around it, row by row.
template <class Fn>
void ForEachSameLabel(const DepthImage& depth, const LabelImage& labels, int u, int v, int R, Fn&& fn) {
  const uint8_t c = labels.at(u, v);
  for (int dv = -R; dv <= R; ++dv) {
    const int vv = v + dv;
    if (vv < 0 || vv >= depth.height) continue;
    for (int du = -R; du <= R; ++du) {
      const int uu = u + du;
      if (uu < 0 || uu >= depth.width || labels.at(uu, vv) != c) continue;
      const float zz = depth.at(uu, vv);
      if (zz > 0.0f) fn(du, dv, zz);
    }
  }
}

}  // namespace

DepthImage FilterDepth(const SensorFrame& frame, const BackprojectParams& params) {
  CheckSizes(frame);
  const DepthImage& depth = frame.depth;
  const LabelImage& labels = frame.segmentation;
  const bool* plant = Plant().plant;
  const int w = depth.width, h = depth.height, R = params.filter_radius_px;

  // Pass 1: each plant pixel's median over the valid pixels of its label in
  // its window (NaN where the support is too small), and the residuals.
  std::vector<float> median(size_t(w) * h, std::nanf(""));
  std::vector<float> abs_residuals;
  std::vector<float> window;
  window.reserve(size_t(2 * R + 1) * (2 * R + 1));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = depth.at(u, v);
      const uint8_t c = labels.at(u, v);
      if (!(z > 0.0f) || !plant[c]) continue;
      window.clear();
      ForEachSameLabel(depth, labels, u, v, R, [&](int, int, float zz) { window.push_back(zz); });
      if (int(window.size()) < params.filter_min_support) continue;
      const auto mid = window.begin() + window.size() / 2;
      std::nth_element(window.begin(), mid, window.end());
      median[size_t(v) * w + u] = *mid;
      abs_residuals.push_back(std::abs(z - *mid));
    }
  double noise_m = 0.0;  // the frame's depth noise, a robust standard deviation
  if (!abs_residuals.empty()) {
    const auto mid = abs_residuals.begin() + abs_residuals.size() / 2;
    std::nth_element(abs_residuals.begin(), mid, abs_residuals.end());
    noise_m = 1.4826 * double(*mid);
  }
  if (noise_m < params.filter_min_noise) return depth;

  // Pass 2: drop the outliers, put the rest on their window's inlier plane.
  const float gate = float(params.filter_gate_sigmas * noise_m);
  DepthImage out = depth;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = depth.at(u, v);
      const uint8_t c = labels.at(u, v);
      if (!(z > 0.0f) || !plant[c]) continue;
      const float m = median[size_t(v) * w + u];
      if (std::isnan(m) || std::abs(z - m) > gate) {
        out.at(u, v) = 0.0f;
        continue;
      }
      // Least squares z = a + b du + c dv over the inliers, in pixel
      // offsets from the centre, so a is the depth at the centre.
      Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      int n = 0;
      ForEachSameLabel(depth, labels, u, v, R, [&](int du, int dv, float zz) {
        if (std::abs(zz - m) > gate) return;
        const Eigen::Vector3d row(1.0, du, dv);
        A += row * row.transpose();
        b += row * double(zz - m);
        ++n;
      });
      // A window whose inliers lie on one line (a petiole one pixel wide)
      // fixes no plane: its median stands in.
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
      const Eigen::Vector3d x = ldlt.solve(b);
      const bool ok = n >= 3 && ldlt.info() == Eigen::Success && ldlt.isPositive() &&
                      std::abs(A.determinant()) > 1e-6 * std::pow(double(n), 3) && std::isfinite(x(0));
      out.at(u, v) = ok ? m + float(x(0)) : m;
    }
  return out;
}

size_t RemoveSmallMasks(const LabelImage& labels, int min_mask_px, DepthImage* depth) {
  PB_CHECK(depth != nullptr, "RemoveSmallMasks needs a depth image");
  if (labels.width != depth->width || labels.height != depth->height)
    throw InputError("segmentation image is " + std::to_string(labels.width) + "x" +
                     std::to_string(labels.height) + " but the depth image is " +
                     std::to_string(depth->width) + "x" + std::to_string(depth->height));
  if (min_mask_px <= 1) return 0;
  const ImageComponents masks = ConnectedComponents8(labels, Plant().plant);
  size_t removed = 0;
  for (size_t i = 0; i < labels.data.size(); ++i) {
    const int c = masks.label.data[i];
    if (c < 0 || masks.size[c] >= min_mask_px) continue;
    depth->data[i] = 0.0f;
    ++removed;
  }
  return removed;
}

DepthChanges ChangesOf(const DepthImage& original, const DepthImage& filtered) {
  PB_CHECK(original.width == filtered.width && original.height == filtered.height,
           "filtered depth differs in size from the original");
  DepthChanges out;
  for (size_t i = 0; i < original.data.size(); ++i) {
    // Bitwise, so that a NaN stays a NaN and -0 stays -0.
    if (std::memcmp(&original.data[i], &filtered.data[i], sizeof(float)) == 0) continue;
    out.pixel.push_back(uint32_t(i));
    out.z.push_back(filtered.data[i]);
  }
  return out;
}

DepthImage ApplyChanges(const DepthImage& original, const DepthChanges& changes) {
  DepthImage out = original;
  for (size_t k = 0; k < changes.pixel.size(); ++k) out.data.at(changes.pixel[k]) = changes.z[k];
  return out;
}

CameraCloud BackprojectToCamera(const SensorFrame& frame, const CameraIntrinsics& camera,
                                const BackprojectParams& params, bool filter, bool plant_only) {
  if (!filter) return BackprojectDepth(frame, frame.depth, camera, params, plant_only);
  return BackprojectDepth(frame, FilterDepth(frame, params), camera, params, plant_only);
}

CameraCloud BackprojectDepth(const SensorFrame& frame, const DepthImage& depth, const CameraIntrinsics& camera,
                             const BackprojectParams& params, bool plant_only) {
  CheckSizes(frame);
  PB_CHECK(depth.width == frame.depth.width && depth.height == frame.depth.height,
           "depth to back-project differs in size from the frame's");
  const LabelImage& labels = frame.segmentation;
  const ConfidenceImage& confidence = frame.confidence;
  // Without a confidence image every label counts as certain.
  const bool has_confidence = !confidence.empty();
  const bool has_secondary = !frame.secondary.empty();
  PB_CHECK(camera.fx > 0 && camera.fy > 0, "camera focal lengths must be positive");
  const bool* plant = Plant().plant;
  const uint8_t kNodeId = ToId(SemanticClass::kNode);

  const double inv_fx = 1.0 / camera.fx, inv_fy = 1.0 / camera.fy;
  const float max_depth = float(params.max_depth);
  const int stride = params.stride;

  CameraCloud cloud;
  for (int v = 0; v < depth.height; v += stride) {
    const float* drow = depth.data.data() + size_t(v) * depth.width;
    const uint8_t* lrow = labels.data.data() + size_t(v) * labels.width;
    const double y_over_z = (v - camera.cy) * inv_fy;
    for (int u = 0; u < depth.width; u += stride) {
      const float z = drow[u];
      if (!(z > 0.0f && z <= max_depth) || (plant_only && !plant[lrow[u]])) continue;
      // Pepper paper eq. 5.
      CameraPoint pt;
      pt.p_C = Vec3((u - camera.cx) * inv_fx * z, y_over_z * z, z);
      pt.cls = lrow[u];
      pt.prob = has_confidence ? float(confidence.at(u, v)) / 255.0f : 1.0f;
      pt.node_prob = pt.cls == kNodeId ? pt.prob : 0.0f;
      pt.secondary = has_secondary ? frame.secondary.at(u, v) : uint8_t(0);
      cloud.push_back(pt);
    }
  }
  return cloud;
}

SemanticCloud ToWorld(const CameraCloud& cloud_C, const Pose& X_WC) {
  const Eigen::Matrix3d R = X_WC.linear();
  const Vec3 t = X_WC.translation();
  SemanticCloud cloud;
  cloud.reserve(cloud_C.size());
  for (const CameraPoint& q : cloud_C) {
    SemanticPoint pt;
    pt.p = (R * q.p_C + t).cast<float>();
    pt.cls = q.cls;
    pt.prob = q.prob;
    pt.node_prob = q.node_prob;
    pt.secondary = q.secondary;
    cloud.push_back(pt);
  }
  return cloud;
}

SemanticCloud BackprojectFrame(const SensorFrame& frame, const CameraIntrinsics& camera,
                               const BackprojectParams& params, bool filter) {
  return ToWorld(BackprojectToCamera(frame, camera, params, filter), frame.X_WC);
}

}  // namespace pb::pipeline
