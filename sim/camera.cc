#include "sim/camera.h"

#include <numbers>
#include <sstream>

#include "core/error.h"

namespace pb::sim {

const std::vector<std::string>& CameraPresetNames() {
  static const std::vector<std::string> names = {"ideal", "realsense_d405", "realsense_d435",
                                                 "realsense_l515", "kinect_v1"};
  return names;
}

// Numbers from REFERENCE.md section 2 (Intel datasheets and tuning guide;
// Nguyen et al. 2012 for the Kinect); where a number is our estimate the
// comment says so.
CameraParams CameraParams::FromPreset(const std::string& name) {
  CameraParams p;
  p.preset = name;
  DepthNoiseParams& d = p.depth;
  if (name == "ideal") return p;
  if (name == "realsense_d405" || name == "realsense_d435") {
    const bool d405 = name == "realsense_d405";
    p.width = 848;  // the D4xx depth sweet spot
    p.height = 480;
    p.hfov_deg = 87.0;
    p.min_depth = d405 ? 0.07 : 0.28;  // min-Z at 848x480
    p.max_depth = d405 ? 1.0 : 4.0;    // D405: RMS 10 mm at 1 m, useless beyond
    d.model = "stereo";
    d.baseline_m = d405 ? 0.018 : 0.050;
    d.subpixel_px = 0.08;  // "typical" in the tuning guide
    d.disparity_step_px = 1.0 / 32.0;
    d.correlation_px = 1;  // our estimate: the census window couples neighbours
    // 100 um depth units, as close-range rigs configure them (D405's
    // default; the D435's 1 mm default would hide its 0.3 mm noise at 0.3 m).
    d.depth_unit_m = 1e-4;
    // Thin-structure dropout, edge speckle: our estimates (1-4 px, 20 %).
    d.thin_full_px = 1.0;
    d.thin_none_px = 4.0;
    return p;
  }
  if (name == "realsense_l515") {
    p.width = 640;
    p.height = 480;
    p.hfov_deg = 70.0;
    p.min_depth = 0.25;
    p.max_depth = 9.0;
    d.model = "tof";
    d.occlusion_holes = false;  // coaxial emitter and receiver
    d.tof_sigma_m = 0.0039;     // 5 mm at 1 m ...
    d.tof_sigma_per_m = 0.001125;  // ... 14 mm at 9 m
    d.flying_pixel_prob = 0.5;
    // Sub-pixel organs give mixed, low-confidence returns that the sensor
    // filters: our estimate.
    d.thin_full_px = 0.5;
    d.thin_none_px = 2.0;
    d.depth_unit_m = 0.00025;
    return p;
  }
  if (name == "kinect_v1") {
    p.width = 640;
    p.height = 480;
    p.hfov_deg = 57.0;
    p.min_depth = 0.5;
    p.max_depth = 4.0;
    d.model = "kinect_nguyen";
    d.baseline_m = 0.075;  // IR projector to IR camera
    d.disparity_step_px = 1.0 / 8.0;
    // The 9x9 correlation window on a sparse dot pattern loses parts a few
    // pixels wide: our estimate.
    d.thin_full_px = 2.0;
    d.thin_none_px = 6.0;
    d.edge_hole_prob = 0.3;
    d.depth_unit_m = 0.001;
    return p;
  }
  std::string list;
  for (const auto& n : CameraPresetNames()) list += (list.empty() ? "" : ", ") + n;
  throw InputError("camera preset '" + name + "' is unknown; valid presets: " + list);
}

void CameraParams::Validate() const {
  // Per-field ranges are checked by the config reader; this is the
  // cross-field constraint, also for params built in code.
  if (!(min_depth < max_depth)) {
    std::ostringstream os;
    os << "min_depth (" << min_depth << ") must be less than max_depth (" << max_depth << ")";
    throw InputError(os.str());
  }
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) {
    std::ostringstream os;
    os << "hfov_deg (" << hfov_deg << ") must be in (0, 180)";
    throw InputError(os.str());
  }
  if (width <= 0 || height <= 0) {
    std::ostringstream os;
    os << "width x height (" << width << " x " << height << ") must be positive";
    throw InputError(os.str());
  }
  try {
    depth.Validate();
  } catch (const InputError& e) {
    throw InputError(std::string("depth: ") + e.what());
  }
}

CameraIntrinsics CameraParams::Intrinsics() const {
  Validate();
  return CameraIntrinsics::FromHfov(width, height, hfov_deg * std::numbers::pi / 180.0,
                                    min_depth, max_depth);
}

}  // namespace pb::sim
