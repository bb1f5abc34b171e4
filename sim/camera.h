// Camera presets and parameters (what `camera.*` keys set).
//
// Presets. `preset` names a sensor; reading a config applies the preset to
// every field first and then the keys the config states, so
// `camera.preset=realsense_d405 camera.width=640` is a D405 at 640 px wide
// and config.resolved.yaml (which states every field) reads back to the same
// camera. We chose "apply the preset, then overrides" over sentinel values
// because every field then always holds a real value, in code and in files.
// In code, start from CameraParams::FromPreset(name).
//
// Pixels are square (fy = fx from the horizontal field of view, as the real
// depth streams are); the vertical field of view follows from the aspect
// ratio, so hfov_deg belongs with the chosen resolution.
#pragma once

#include <string>
#include <type_traits>
#include <vector>

#include "core/camera.h"
#include "core/config.h"
#include "sim/depth_noise.h"

namespace pb::sim {

// The camera presets, in the order the docs list them.
const std::vector<std::string>& CameraPresetNames();

struct CameraParams {
  std::string preset = "ideal";  // sensor preset; fills every field below
  int width = 640;
  int height = 480;
  double hfov_deg = 69.0;   // horizontal field of view (deg)
  double min_depth = 0.07;  // m; nearer returns are dropped (stereo min-Z, ToF min range)
  double max_depth = 3.0;   // m
  DepthNoiseParams depth;   // the sensor's depth error model

  // The parameters of a preset; InputError naming the preset and the valid
  // ones when it is unknown.
  static CameraParams FromPreset(const std::string& name);
  // Config loading calls this before reading the block's other keys.
  void ApplyPreset(const std::string& name) { *this = FromPreset(name); }

  template <class A>
  void Visit(A& a) {
    Choices presets{};
    presets.values = CameraPresetNames();
    a("preset", preset, "camera preset; fills every other camera field", presets);
    a("width", width, "image width (px)", Range{16, 4096});
    a("height", height, "image height (px)", Range{16, 4096});
    a("hfov_deg", hfov_deg, "horizontal field of view (deg)", Range{10.0, 150.0});
    a("min_depth", min_depth, "nearest valid depth (m)", Range{0.0, 10.0});
    a("max_depth", max_depth, "farthest valid depth (m)", Range{0.1, 50.0});
    a("depth", depth, "depth error model");
  }
  void Validate() const;
  CameraIntrinsics Intrinsics() const;
};

}  // namespace pb::sim
