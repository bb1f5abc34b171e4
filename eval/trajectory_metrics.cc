#include "eval/trajectory_metrics.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace pb::eval {

double Rms(const std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (double v : values) sum += v * v;
  return std::sqrt(sum / double(values.size()));
}

Pose RigidAlignment(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  Pose T = Pose::Identity();
  if (from.size() < 3 || from.size() != to.size()) return T;
  Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
  for (size_t i = 0; i < from.size(); ++i) {
    a.col(Eigen::Index(i)) = from[i];
    b.col(Eigen::Index(i)) = to[i];
  }
  const Eigen::Matrix4d m = Eigen::umeyama(a, b, /*with_scaling=*/false);
  if (!m.allFinite()) return T;
  T.matrix() = m;
  return T;
}

Tally ScorePoses(const std::vector<Pose>& X_WC_true, const std::vector<Pose>& X_WC_used,
                 const std::vector<pipeline::FrameUse>& use) {
  using pipeline::FrameUse;
  Tally t;
  auto& n = t.counts;
  n["episodes_with_frames"] = use.empty() ? 0 : 1;
  n["frames_captured"] = double(use.size());
  n["frames_not_matched"] = 0;
  n["frames_discarded"] = 0;
  for (FrameUse u : use) {
    n["frames_not_matched"] += u == FrameUse::kNotMatched;
    n["frames_discarded"] += u == FrameUse::kDiscarded;
  }
  if (X_WC_true.size() != use.size() || X_WC_used.size() != use.size()) return t;
  std::vector<size_t> fused;
  for (size_t k = 0; k < use.size(); ++k)
    if (use[k] == FrameUse::kUsed) fused.push_back(k);
  std::vector<Vec3> p_true, p_used;
  for (size_t k : fused) {
    p_true.push_back(X_WC_true[k].translation());
    p_used.push_back(X_WC_used[k].translation());
  }
  auto& error = t.samples["pose_error_mm"];
  auto& aligned = t.samples["pose_aligned_error_mm"];
  auto& rpe_mm = t.samples["pose_rpe_mm"];
  auto& rpe_deg = t.samples["pose_rpe_deg"];
  const Pose align = RigidAlignment(p_used, p_true);
  for (size_t i = 0; i < fused.size(); ++i) {
    error.push_back((p_used[i] - p_true[i]).norm() * 1e3);
    aligned.push_back((align * p_used[i] - p_true[i]).norm() * 1e3);
  }
  for (size_t i = 1; i < fused.size(); ++i) {
    const size_t a = fused[i - 1], b = fused[i];
    const Pose rel_true = X_WC_true[a].inverse() * X_WC_true[b];
    const Pose rel_used = X_WC_used[a].inverse() * X_WC_used[b];
    const Pose e = rel_true.inverse() * rel_used;
    rpe_mm.push_back(e.translation().norm() * 1e3);
    rpe_deg.push_back(Eigen::AngleAxisd(e.linear()).angle() * 180.0 / M_PI);
  }
  return t;
}

}  // namespace pb::eval
