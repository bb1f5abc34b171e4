#include "sim/pose_noise.h"

#include <cmath>

#include "core/error.h"

namespace pb::sim {
namespace {

Vec3 NormalVec(Rng& rng, double sigma) {
  return {rng.Normal(0, sigma), rng.Normal(0, sigma), rng.Normal(0, sigma)};
}

// Pose from a rotation vector and a translation.
Pose Exp(const Vec3& w, const Vec3& t) {
  Pose X = Pose::Identity();
  const double angle = w.norm();
  if (angle > 0) X.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  X.translation() = t;
  return X;
}

}  // namespace

const std::vector<std::string>& PosePresetNames() {
  static const std::vector<std::string> names = {"true", "odometry", "arm", "handheld_slam"};
  return names;
}

// Magnitudes are our estimates: odometry ~1 % of distance, SLAM on a small
// plant a little worse plus tracking jitter; an arm's kinematics are repeatable
// to a fraction of a millimetre, hand-eye calibration good to 1-2 mm and a
// quarter degree.
PoseNoiseParams PoseNoiseParams::FromPreset(const std::string& name) {
  PoseNoiseParams p;
  p.preset = name;
  if (name == "true") return p;
  if (name == "odometry") {
    p.trans_drift_m = 0.01;
    p.rot_drift_per_m = 0.005;
    p.rot_drift_per_rad = 0.01;
    return p;
  }
  if (name == "arm") {
    p.jitter_trans_m = 0.0003;
    p.jitter_rot_rad = 0.0005;
    p.hand_eye_trans_m = 0.0015;
    p.hand_eye_rot_rad = 0.004;
    return p;
  }
  if (name == "handheld_slam") {
    p.trans_drift_m = 0.015;
    p.rot_drift_per_m = 0.01;
    p.rot_drift_per_rad = 0.01;
    p.jitter_trans_m = 0.001;
    p.jitter_rot_rad = 0.002;
    return p;
  }
  std::string list;
  for (const auto& n : PosePresetNames()) list += (list.empty() ? "" : ", ") + n;
  throw InputError("pose preset '" + name + "' is unknown; valid presets: " + list);
}

std::vector<Pose> ApplyPoseNoise(const PoseNoiseParams& params, const std::vector<Pose>& X_WC_true,
                                 Rng& rng) {
  std::vector<Pose> out;
  out.reserve(X_WC_true.size());
  if (X_WC_true.empty()) return out;
  const Pose X_hand_eye = Exp(NormalVec(rng, params.hand_eye_rot_rad),
                              NormalVec(rng, params.hand_eye_trans_m));
  Pose drifted = X_WC_true.front();
  for (size_t k = 0; k < X_WC_true.size(); ++k) {
    if (k > 0) {
      // Random walk: variance proportional to the step's length and turn, so
      // the std after a path is independent of how it was sampled.
      const Pose step = X_WC_true[k - 1].inverse() * X_WC_true[k];
      const double d = step.translation().norm();
      const double a = Eigen::AngleAxisd(step.linear()).angle();
      const double sigma_t = params.trans_drift_m * std::sqrt(d);
      const double sigma_r = std::sqrt(params.rot_drift_per_m * params.rot_drift_per_m * d +
                                       params.rot_drift_per_rad * params.rot_drift_per_rad * a);
      const Vec3 w = NormalVec(rng, sigma_r);
      const Vec3 t = NormalVec(rng, sigma_t);
      drifted = drifted * step * Exp(w, t);
    }
    const Vec3 jw = NormalVec(rng, params.jitter_rot_rad);
    const Vec3 jt = NormalVec(rng, params.jitter_trans_m);
    out.push_back(drifted * Exp(jw, jt) * X_hand_eye);
  }
  return out;
}

}  // namespace pb::sim
