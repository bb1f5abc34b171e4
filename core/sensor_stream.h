// What a robot's sensors give the pipeline: per frame an RGB image, a depth
// image, the segmentation network's output and the reported (possibly noisy)
// pose. Nothing here is ground truth.
#pragma once

#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/image.h"

namespace pb {

struct SensorFrame {
  double timestamp = 0;      // s
  Pose X_WC = Pose::Identity();  // reported camera pose
  RgbImage rgb;
  DepthImage depth;
  LabelImage segmentation;   // predicted class ids
  ConfidenceImage confidence;  // predicted class probability * 255
  // Predicted secondary labels (SecondaryFlag bits, core/classes.h: wound,
  // dry, bud), 0 = none; empty when the source has no secondary output.
  LabelImage secondary;
};

struct SensorStream {
  CameraIntrinsics camera;
  std::vector<SensorFrame> frames;
};

}  // namespace pb
