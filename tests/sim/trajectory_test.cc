#include "sim/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"

namespace pb::sim {
namespace {

double Deg(double rad) { return rad * 180.0 / std::numbers::pi; }

const std::vector<Vec3> kTargets = {{0.0, 0.0, 0.95}, {0.25, 0.02, 0.97}, {-0.3, -0.01, 0.93}};

TEST(MakeTrajectory, EveryCameraLooksAtItsTargetFromTheGivenDistance) {
  TrajectoryParams p;
  const auto poses = MakeTrajectory(p, kTargets);
  ASSERT_EQ(poses.size(), kTargets.size() * size_t(p.views_per_region));
  for (size_t i = 0; i < poses.size(); ++i) {
    const Vec3 q = kTargets[i / p.views_per_region] + Vec3(0, 0, p.target_height);
    const Vec3 eye = poses[i].X_WC.translation();
    const Vec3 axis = poses[i].X_WC.linear().col(2);
    const Vec3 to_q = q - eye;
    // The optical axis passes through q, in front of the camera.
    EXPECT_LT((to_q - to_q.dot(axis) * axis).norm(), 1e-3) << i;
    EXPECT_GT(to_q.dot(axis), 0.0);
    EXPECT_NEAR(to_q.norm(), p.distance, 1e-9);
    // From the robot side, upright (image down is world down).
    EXPECT_GT(eye.y(), q.y());
    EXPECT_LT(poses[i].X_WC.linear().col(1).z(), 0.0);
    EXPECT_NEAR(poses[i].X_WC.linear().determinant(), 1.0, 1e-12);
  }
}

TEST(MakeTrajectory, ArcSpansTheAzimuthAndElevationSweep) {
  TrajectoryParams p;
  p.views_per_region = 5;
  p.arc_deg = 60.0;
  p.elevation_deg = 15.0;
  p.elevation_sweep_deg = 20.0;
  const auto poses = MakeTrajectory(p, {kTargets[0]});
  const Vec3 q = kTargets[0] + Vec3(0, 0, p.target_height);
  std::vector<double> azimuth, elevation;
  for (const auto& pose : poses) {
    const Vec3 d = (pose.X_WC.translation() - q) / p.distance;
    azimuth.push_back(Deg(std::atan2(d.x(), d.y())));  // 0 on +y
    elevation.push_back(Deg(std::asin(d.z())));
  }
  EXPECT_NEAR(azimuth.front(), -30.0, 1e-9);
  EXPECT_NEAR(azimuth.back(), 30.0, 1e-9);
  EXPECT_NEAR(azimuth[2], 0.0, 1e-9);
  EXPECT_NEAR(elevation.front(), 5.0, 1e-9);
  EXPECT_NEAR(elevation.back(), 25.0, 1e-9);
  for (size_t i = 1; i < poses.size(); ++i) {
    EXPECT_NEAR(azimuth[i] - azimuth[i - 1], 15.0, 1e-9);
    EXPECT_NEAR(elevation[i] - elevation[i - 1], 5.0, 1e-9);
  }
}

TEST(MakeTrajectory, SingleViewFacesTheTargetFromPlusY) {
  TrajectoryParams p;
  p.views_per_region = 1;
  const auto poses = MakeTrajectory(p, {kTargets[1]});
  ASSERT_EQ(poses.size(), 1u);
  const Vec3 d = (poses[0].X_WC.translation() - kTargets[1] - Vec3(0, 0, p.target_height)) /
                 p.distance;
  EXPECT_NEAR(d.x(), 0.0, 1e-12);
  EXPECT_NEAR(Deg(std::asin(d.z())), p.elevation_deg, 1e-9);
}

TEST(MakeTrajectory, TimestampsRunContinuouslyAtTheFrameRate) {
  TrajectoryParams p;
  p.frame_rate = 30.0;
  const auto poses = MakeTrajectory(p, kTargets);
  ASSERT_FALSE(poses.empty());
  EXPECT_DOUBLE_EQ(poses[0].t, 0.0);
  for (size_t i = 1; i < poses.size(); ++i) {
    EXPECT_GT(poses[i].t, poses[i - 1].t);
    EXPECT_NEAR(poses[i].t - poses[i - 1].t, 1.0 / 30.0, 1e-12);
  }
}

TEST(MakeTrajectory, IsDeterministicAndEmptyWithoutTargets) {
  const TrajectoryParams p;
  const auto a = MakeTrajectory(p, kTargets), b = MakeTrajectory(p, kTargets);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t, b[i].t);
    EXPECT_TRUE(a[i].X_WC.matrix() == b[i].X_WC.matrix());
  }
  EXPECT_TRUE(MakeTrajectory(p, {}).empty());
}

TEST(MakeTrajectory, RejectsAnArcOverTheTopNamingTheFields) {
  TrajectoryParams p;
  p.elevation_deg = 80.0;
  p.elevation_sweep_deg = 30.0;
  try {
    MakeTrajectory(p, kTargets);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("elevation_deg"), std::string::npos) << m;
    EXPECT_NE(m.find("elevation_sweep_deg"), std::string::npos) << m;
  }
  p = TrajectoryParams{};
  p.type = "orbit";
  EXPECT_THROW(MakeTrajectory(p, kTargets), InputError);
}

}  // namespace
}  // namespace pb::sim
