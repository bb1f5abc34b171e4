// Reported camera poses: what the pipeline is told about where the camera
// was, made from the true poses.
//
// Three effects, combined by the presets:
//  - drift: the reported pose integrates the true frame-to-frame motion with
//    a random walk whose variance grows with the distance travelled and the
//    angle turned (odometry, visual SLAM). Rotation errors also swing later
//    translations, as in a real odometry chain. The first pose is exact.
//  - jitter: independent small rotation and translation per pose (arm joint
//    encoders, SLAM tracking noise); it does not accumulate.
//  - hand-eye offset: one fixed camera-frame transform for the whole episode
//    (a calibration error of the camera mount on the arm).
// reported = drifted * Exp(jitter) * X_hand_eye, all in the camera frame.
#pragma once

#include <string>
#include <type_traits>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "core/rng.h"

namespace pb::sim {

const std::vector<std::string>& PosePresetNames();

struct PoseNoiseParams {
  std::string preset = "true";    // fills every field below
  double trans_drift_m = 0.0;     // translation random-walk std per axis after 1 m travelled (grows as sqrt)
  double rot_drift_per_m = 0.0;   // rotation random-walk std per axis after 1 m travelled (rad)
  double rot_drift_per_rad = 0.0; // rotation random-walk std per axis after 1 rad turned (rad)
  double jitter_trans_m = 0.0;    // per-pose translation noise std per axis (m)
  double jitter_rot_rad = 0.0;    // per-pose rotation noise std per axis (rad)
  double hand_eye_trans_m = 0.0;  // std per axis of the fixed mount offset (m), drawn once
  double hand_eye_rot_rad = 0.0;  // std per axis of the fixed mount rotation (rad), drawn once

  // The parameters of a preset; InputError naming it and the valid ones.
  static PoseNoiseParams FromPreset(const std::string& name);
  // Config loading calls this before reading the block's other keys.
  void ApplyPreset(const std::string& name) { *this = FromPreset(name); }

  template <class A>
  void Visit(A& a) {
    Choices presets{};
    presets.values = PosePresetNames();
    a("preset", preset, "pose model preset; fills every other pose field", presets);
    a("trans_drift_m", trans_drift_m, "translation drift std per axis after 1 m (m)", Range{0.0, 1.0});
    a("rot_drift_per_m", rot_drift_per_m, "rotation drift std after 1 m (rad)", Range{0.0, 1.0});
    a("rot_drift_per_rad", rot_drift_per_rad, "rotation drift std after 1 rad turned (rad)", Range{0.0, 1.0});
    a("jitter_trans_m", jitter_trans_m, "per-pose translation noise std (m)", Range{0.0, 1.0});
    a("jitter_rot_rad", jitter_rot_rad, "per-pose rotation noise std (rad)", Range{0.0, 1.0});
    a("hand_eye_trans_m", hand_eye_trans_m, "fixed mount offset std per axis (m)", Range{0.0, 1.0});
    a("hand_eye_rot_rad", hand_eye_rot_rad, "fixed mount rotation std per axis (rad)", Range{0.0, 1.0});
  }
};

// The reported poses for `X_WC_true` (same length and order).
std::vector<Pose> ApplyPoseNoise(const PoseNoiseParams& params, const std::vector<Pose>& X_WC_true,
                                 Rng& rng);

}  // namespace pb::sim
