#include "pipeline/backproject.h"

#include <string>

#include "core/error.h"

namespace pb::pipeline {

SemanticCloud BackprojectFrame(const SensorFrame& frame, const CameraIntrinsics& camera,
                               const BackprojectParams& params) {
  const DepthImage& depth = frame.depth;
  const LabelImage& labels = frame.segmentation;
  const ConfidenceImage& confidence = frame.confidence;
  if (labels.width != depth.width || labels.height != depth.height)
    throw InputError("segmentation image is " + std::to_string(labels.width) + "x" +
                     std::to_string(labels.height) + " but the depth image is " +
                     std::to_string(depth.width) + "x" + std::to_string(depth.height));
  // Without a confidence image every label counts as certain.
  const bool has_confidence = !confidence.empty();
  if (has_confidence && (confidence.width != depth.width || confidence.height != depth.height))
    throw InputError("confidence image size differs from the depth image");
  PB_CHECK(camera.fx > 0 && camera.fy > 0, "camera focal lengths must be positive");

  // Which class ids are plant organs, looked up once instead of per pixel.
  bool plant[256];
  for (int id = 0; id < 256; ++id) plant[id] = IsPlantClass(FromId(uint8_t(id)));

  const Eigen::Matrix3d R = frame.X_WC.linear();
  const Vec3 t = frame.X_WC.translation();
  const double inv_fx = 1.0 / camera.fx, inv_fy = 1.0 / camera.fy;
  const float max_depth = float(params.max_depth);
  const int stride = params.stride;

  SemanticCloud cloud;
  for (int v = 0; v < depth.height; v += stride) {
    const float* drow = depth.data.data() + size_t(v) * depth.width;
    const uint8_t* lrow = labels.data.data() + size_t(v) * labels.width;
    const double y_over_z = (v - camera.cy) * inv_fy;
    for (int u = 0; u < depth.width; u += stride) {
      const float z = drow[u];
      if (!(z > 0.0f && z <= max_depth) || !plant[lrow[u]]) continue;
      // Pepper paper eq. 5, then the reported pose.
      const Vec3 p_C((u - camera.cx) * inv_fx * z, y_over_z * z, z);
      SemanticPoint pt;
      pt.p = (R * p_C + t).cast<float>();
      pt.cls = lrow[u];
      pt.prob = has_confidence ? float(confidence.at(u, v)) / 255.0f : 1.0f;
      cloud.push_back(pt);
    }
  }
  return cloud;
}

}  // namespace pb::pipeline
