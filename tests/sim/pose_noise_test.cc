// Reported-pose models: drift that grows with the path, jitter that does
// not, a fixed hand-eye offset, determinism.
#include "sim/pose_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/error.h"

namespace pb::sim {
namespace {

// A straight path along world x, `length` m in `steps` steps.
std::vector<Pose> Straight(double length, int steps) {
  std::vector<Pose> poses;
  for (int i = 0; i <= steps; ++i) {
    Pose X = Pose::Identity();
    X.translation() = Vec3(length * i / steps, 0, 0);
    poses.push_back(X);
  }
  return poses;
}

// RMS translation error at pose `index` over many seeds.
double RmsTranslationError(const PoseNoiseParams& p, const std::vector<Pose>& truth, size_t index,
                           int seeds) {
  double s2 = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    Rng rng(1000 + seed);
    const auto reported = ApplyPoseNoise(p, truth, rng);
    s2 += (reported[index].translation() - truth[index].translation()).squaredNorm();
  }
  return std::sqrt(s2 / seeds);
}

TEST(PoseNoise, OdometryDriftGrowsAsARandomWalkWithDistance) {
  PoseNoiseParams p;
  p.trans_drift_m = 0.01;
  const auto path = Straight(4.0, 200);  // 2 cm steps
  for (double L : {0.5, 1.0, 2.0, 4.0}) {
    const size_t index = size_t(std::lround(L / 4.0 * 200));
    const double rms = RmsTranslationError(p, path, index, 400);
    const double expected = p.trans_drift_m * std::sqrt(3 * L);  // 3 axes
    std::printf("[calib] odometry %.1f m: RMS %.2f mm, random walk %.2f mm\n", L, rms * 1e3,
                expected * 1e3);
    EXPECT_NEAR(rms / expected, 1.0, 0.12);
  }
  // The std after a path does not depend on how finely it was sampled.
  const double coarse = RmsTranslationError(p, Straight(4.0, 20), 20, 400);
  EXPECT_NEAR(coarse / (p.trans_drift_m * std::sqrt(12.0)), 1.0, 0.12);
}

TEST(PoseNoise, OdometryPresetErrorGrowsWithDistanceTravelled) {
  const PoseNoiseParams p = PoseNoiseParams::FromPreset("odometry");
  const auto path = Straight(4.0, 200);
  double previous = 0;
  for (size_t index : {25, 50, 100, 200}) {
    const double rms = RmsTranslationError(p, path, index, 300);
    EXPECT_GT(rms, previous * 1.2) << "index " << index;
    previous = rms;
  }
  Rng rng(1);
  const auto reported = ApplyPoseNoise(p, path, rng);
  EXPECT_TRUE(reported.front().isApprox(path.front()));  // anchored at the start
}

TEST(PoseNoise, RotationDriftGrowsWithTheAngleTurned) {
  PoseNoiseParams p;
  p.rot_drift_per_rad = 0.01;
  std::vector<Pose> spin;
  for (int i = 0; i <= 360; ++i) {
    Pose X = Pose::Identity();
    X.linear() = Eigen::AngleAxisd(2 * std::numbers::pi * i / 360, Vec3::UnitZ()).toRotationMatrix();
    spin.push_back(X);
  }
  for (int index : {90, 360}) {
    const double angle = 2 * std::numbers::pi * index / 360;
    double s2 = 0;
    for (int seed = 0; seed < 400; ++seed) {
      Rng rng(seed);
      const auto reported = ApplyPoseNoise(p, spin, rng);
      const double e = RotationAngle(reported[index].linear(), spin[index].linear());
      s2 += e * e;
    }
    const double rms = std::sqrt(s2 / 400), expected = p.rot_drift_per_rad * std::sqrt(3 * angle);
    std::printf("[calib] odometry turn %.2f rad: RMS %.4f rad, random walk %.4f rad\n", angle, rms,
                expected);
    EXPECT_NEAR(rms / expected, 1.0, 0.12);
  }
}

TEST(PoseNoise, ArmHasAFixedHandEyeOffsetAndSmallJitterWithoutDrift) {
  const PoseNoiseParams p = PoseNoiseParams::FromPreset("arm");
  const auto path = Straight(2.0, 100);
  Rng rng(3);
  const auto reported = ApplyPoseNoise(p, path, rng);
  // The camera-frame error is the hand-eye offset plus jitter, at any distance.
  std::vector<Pose> errors;
  for (size_t i = 0; i < path.size(); ++i) errors.push_back(path[i].inverse() * reported[i]);
  Vec3 mean = Vec3::Zero();
  for (const Pose& e : errors) mean += e.translation() / double(errors.size());
  double spread = 0;
  for (const Pose& e : errors) spread += (e.translation() - mean).squaredNorm() / errors.size();
  spread = std::sqrt(spread / 3);
  EXPECT_GT(mean.norm(), 0.3 * p.hand_eye_trans_m);  // the fixed offset is there
  EXPECT_NEAR(spread, p.jitter_trans_m, 0.3 * p.jitter_trans_m);  // jitter only
  EXPECT_LT((errors.back().translation() - mean).norm(), 5 * p.jitter_trans_m);
  // A different episode seed draws a different calibration error.
  Rng rng2(4);
  const auto other = ApplyPoseNoise(p, path, rng2);
  EXPECT_GT((other[0].translation() - reported[0].translation()).norm(), p.jitter_trans_m);
}

TEST(PoseNoise, TruePresetReportsTheTruth) {
  const auto path = Straight(1.0, 10);
  Rng rng(1);
  const auto reported = ApplyPoseNoise(PoseNoiseParams{}, path, rng);
  ASSERT_EQ(reported.size(), path.size());
  for (size_t i = 0; i < path.size(); ++i) EXPECT_TRUE(reported[i].isApprox(path[i], 1e-12));
}

TEST(PoseNoise, SameSeedSamePoses) {
  const PoseNoiseParams p = PoseNoiseParams::FromPreset("handheld_slam");
  const auto path = Straight(1.0, 30);
  Rng a(8), b(8), c(9);
  const auto ra = ApplyPoseNoise(p, path, a), rb = ApplyPoseNoise(p, path, b),
             rc = ApplyPoseNoise(p, path, c);
  for (size_t i = 0; i < path.size(); ++i) EXPECT_TRUE(ra[i].matrix() == rb[i].matrix());
  EXPECT_FALSE(ra.back().matrix() == rc.back().matrix());
}

TEST(PoseNoise, UnknownPresetIsNamed) {
  try {
    PoseNoiseParams::FromPreset("vicon");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("vicon"), std::string::npos) << m;
    EXPECT_NE(m.find("handheld_slam"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace pb::sim
