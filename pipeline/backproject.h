// Back-projection of labelled depth into a world-frame semantic cloud (the
// pepper paper's eq. 5 with the reported pose).
#pragma once

#include "core/config.h"
#include "core/semantic_cloud.h"
#include "core/sensor_stream.h"

namespace pb::pipeline {

struct BackprojectParams {
  double max_depth = 1.5;  // m; farther points are dropped (pepper paper)
  int stride = 1;          // use every stride-th pixel in u and v

  template <class A>
  void Visit(A& a) {
    a("max_depth", max_depth, "drop points farther than this (m)", Range{0.05, 20.0});
    a("stride", stride, "pixel step in u and v", Range{1, 16});
  }
};

// Points of plant classes only, in the world frame of the frame's reported pose.
SemanticCloud BackprojectFrame(const SensorFrame& frame, const CameraIntrinsics& camera,
                               const BackprojectParams& params);

}  // namespace pb::pipeline
