// Trajectory error on constructed trajectories with known answers.
#include "eval/trajectory_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "eval/metric_table.h"

namespace pb::eval {
namespace {

using pipeline::FrameUse;

std::vector<Pose> Arc(int n) {
  std::vector<Pose> poses;
  for (int k = 0; k < n; ++k) {
    const double a = 0.2 * k;
    Pose X = Pose::Identity();
    X.linear() = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
    X.translation() = Vec3(0.4 * std::cos(a), 0.4 * std::sin(a), 0.1 * k);
    poses.push_back(X);
  }
  return poses;
}

Metrics MetricsOf(const Tally& t) { return ComputeMetrics(t, EvalParams{}); }

TEST(TrajectoryMetrics, AConstantOffsetIsAteButNotAlignedAteOrRpe) {
  const std::vector<Pose> truth = Arc(10);
  std::vector<Pose> used = truth;
  for (Pose& X : used) X.pretranslate(Vec3(0.003, -0.004, 0));  // 5 mm
  const Metrics m = MetricsOf(ScorePoses(truth, used, std::vector<FrameUse>(10, FrameUse::kUsed)));
  EXPECT_NEAR(m.at("pose_ate_mm"), 5.0, 1e-9);
  EXPECT_NEAR(m.at("pose_ate_aligned_mm"), 0.0, 1e-6);
  EXPECT_NEAR(m.at("pose_rpe_mm"), 0.0, 1e-9);
  EXPECT_NEAR(m.at("pose_rpe_deg"), 0.0, 1e-9);
  EXPECT_EQ(m.at("frames_captured_mean"), 10);
}

TEST(TrajectoryMetrics, OneFrameOffIsSeenInRpeAndDiscardedFramesDoNotCount) {
  const std::vector<Pose> truth = Arc(5);
  std::vector<Pose> used = truth;
  used[2].translate(Vec3(0, 0, 0.002));  // 2 mm along its optical axis
  std::vector<FrameUse> use(5, FrameUse::kUsed);
  Metrics m = MetricsOf(ScorePoses(truth, used, use));
  EXPECT_NEAR(m.at("pose_ate_mm"), std::sqrt(4.0 / 5), 1e-9);
  EXPECT_NEAR(m.at("pose_rpe_mm"), std::sqrt(2 * 4.0 / 4), 1e-9);  // into and out of frame 2
  use[2] = FrameUse::kDiscarded;
  use[4] = FrameUse::kNotMatched;
  const Tally t = ScorePoses(truth, used, use);
  m = MetricsOf(t);
  EXPECT_NEAR(m.at("pose_ate_mm"), 0.0, 1e-9) << "a discarded frame placed nothing";
  EXPECT_EQ(t.Samples("pose_rpe_mm").size(), 2u) << "pairs of consecutive fused frames: (0,1) and (1,3)";
  EXPECT_EQ(m.at("frames_discarded_mean"), 1);
  EXPECT_EQ(m.at("frames_not_matched_mean"), 1);
}

TEST(TrajectoryMetrics, AlignmentRecoversARigidMotion) {
  std::vector<Vec3> from = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}, {1, 1, 1}};
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Vec3(0.5, -0.2, 1.0);
  std::vector<Vec3> to;
  for (const Vec3& p : from) to.push_back(T * p);
  const Pose A = RigidAlignment(from, to);
  EXPECT_LT((A.matrix() - T.matrix()).norm(), 1e-9);
  EXPECT_TRUE(RigidAlignment({{0, 0, 0}}, {{1, 1, 1}}).isApprox(Pose::Identity()));
}

TEST(TrajectoryMetrics, UnknownTruePosesGiveNoPoseMetrics) {
  const Metrics m = MetricsOf(ScorePoses({}, Arc(3), std::vector<FrameUse>(3, FrameUse::kUsed)));
  EXPECT_FALSE(m.count("pose_ate_mm"));
  EXPECT_EQ(m.at("frames_captured_mean"), 3);
  EXPECT_EQ(FindMetric("pose_rpe_deg")->better, Better::kLower) << "no _mm in its name, lower is better";
}

}  // namespace
}  // namespace pb::eval
