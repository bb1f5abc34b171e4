// A rendered scan held in memory: what the sensors report (the pipeline's
// input) plus the ground truth kept for evaluation.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "core/sensor_stream.h"
#include "sim/renderer.h"
#include "sim/trajectory.h"

namespace pb::sim {

struct Dataset {
  SensorStream sensors;            // rgb, depth, segmentation, confidence, reported poses
  std::vector<Pose> X_WC_true;     // true poses
  std::vector<LabelImage> semantic;     // true classes
  std::vector<InstanceImage> instance;  // true organ id + 1
};

// One frame of a scan as it is rendered: what the sensors report and its
// truth.
struct DatasetFrame {
  SensorFrame sensors;
  Pose X_WC_true = Pose::Identity();
  LabelImage semantic;
  InstanceImage instance;
};

// Receives frame k of a scan, in order, to keep or write it.
using FrameSink = std::function<void(size_t k, DatasetFrame&& frame)>;

// Renders every pose with ideal sensors: exact depth, the true labels as the
// segmentation with confidence 1, the true poses as reported poses.
Dataset RenderIdealDataset(const EmbreeRenderer& renderer, const CameraIntrinsics& camera,
                           const std::vector<TimedPose>& trajectory);

}  // namespace pb::sim
