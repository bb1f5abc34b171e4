// Camera presets and parameters (what `camera.*` keys set).
#pragma once

#include <string>

#include "core/camera.h"
#include "core/config.h"

namespace pb::sim {

struct CameraParams {
  std::string preset = "ideal";  // the ideal pinhole; sensor presets come with the sensor issue
  int width = 640;
  int height = 480;
  double hfov_deg = 69.0;   // horizontal field of view (deg)
  double min_depth = 0.07;  // m
  double max_depth = 3.0;   // m

  template <class A>
  void Visit(A& a) {
    a("preset", preset, "camera preset", Choices{"ideal"});
    a("width", width, "image width (px)", Range{16, 4096});
    a("height", height, "image height (px)", Range{16, 4096});
    a("hfov_deg", hfov_deg, "horizontal field of view (deg)", Range{10.0, 150.0});
    a("min_depth", min_depth, "nearest valid depth (m)", Range{0.0, 10.0});
    a("max_depth", max_depth, "farthest valid depth (m)", Range{0.1, 50.0});
  }
  void Validate() const;
  CameraIntrinsics Intrinsics() const;
};

}  // namespace pb::sim
