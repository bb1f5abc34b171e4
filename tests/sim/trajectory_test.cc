#include "sim/trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/camera.h"
#include "core/error.h"
#include "core/tum.h"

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
  p.type = "spiral";
  EXPECT_THROW(MakeTrajectory(p, kTargets), InputError);
  p.type = "file";
  EXPECT_THROW(MakeTrajectory(p, kTargets), InputError);  // no file given
}


// --- The papers' scans and the other types -------------------------------

const CameraIntrinsics kCamera =
    CameraIntrinsics::FromHfov(640, 480, 69.0 * std::numbers::pi / 180.0, 0.07, 3.0);

// True when `p_W` projects inside the image, in front of the camera.
bool InView(const Pose& X_WC, const Vec3& p_W, const CameraIntrinsics& k = kCamera) {
  const Vec3 p_C = X_WC.inverse() * p_W;
  if (!(p_C.z() > 0.0)) return false;
  const Eigen::Vector2d uv = k.Project(p_C);
  return uv.x() >= 0 && uv.y() >= 0 && uv.x() <= k.width - 1 && uv.y() <= k.height - 1;
}

// Distance from `q` to the optical axis of X_WC.
double OffAxis(const Pose& X_WC, const Vec3& q) {
  const Vec3 d = q - X_WC.translation(), axis = X_WC.linear().col(2);
  return (d - d.dot(axis) * axis).norm();
}

void ExpectFramesAtTheRate(const std::vector<TimedPose>& poses, double frame_rate) {
  ASSERT_FALSE(poses.empty());
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_NEAR(poses[k].t, double(k) / frame_rate, 1e-9) << k;
    if (k > 0) {
      EXPECT_GT(poses[k].t, poses[k - 1].t);
    }
  }
}

void ExpectUpright(const std::vector<TimedPose>& poses) {
  for (const auto& pose : poses) {
    EXPECT_NEAR(pose.X_WC.linear().determinant(), 1.0, 1e-9);
    EXPECT_LT(pose.X_WC.linear().col(1).z(), 0.0);  // image down is world down
  }
}

TrajectoryParams Params(const std::string& type) {
  TrajectoryParams p;
  p.type = type;
  p.frame_rate = 5.0;
  p.speed = 0.05;
  return p;
}

const std::vector<std::string> kPerTargetTypes = {"region_arc", "pepper_up", "pepper_left",
                                                  "pepper_right", "pepper_mix", "vinum_scan15",
                                                  "orbit"};

TEST(MakeTrajectory, EveryPerTargetTypeKeepsItsTargetInViewAtTheFrameRate) {
  for (const std::string& type : kPerTargetTypes) {
    SCOPED_TRACE(type);
    const TrajectoryParams p = Params(type);
    const auto poses = MakeTrajectory(p, {kTargets[0]});
    ExpectFramesAtTheRate(poses, p.frame_rate);
    ExpectUpright(poses);
    const Vec3 q = kTargets[0] + Vec3(0, 0, p.target_height);
    for (const auto& pose : poses) {
      EXPECT_TRUE(InView(pose.X_WC, q));
      // Aimed at the target, not merely catching it at the image border.
      EXPECT_LT(OffAxis(pose.X_WC, q), 1e-9);
      // From the robot side, except the orbit, which goes all the way round.
      if (type != "orbit") {
        EXPECT_GT(pose.X_WC.translation().y(), q.y());
      }
    }
  }
}

TEST(MakeTrajectory, PerTargetTypesScanEachTargetInTurn) {
  for (const std::string& type : kPerTargetTypes) {
    SCOPED_TRACE(type);
    const TrajectoryParams p = Params(type);
    const size_t per_target = MakeTrajectory(p, {kTargets[0]}).size();
    const auto poses = MakeTrajectory(p, kTargets);
    ASSERT_EQ(poses.size(), per_target * kTargets.size());
    ExpectFramesAtTheRate(poses, p.frame_rate);
    for (size_t k = 0; k < poses.size(); ++k)
      EXPECT_LT(OffAxis(poses[k].X_WC, kTargets[k / per_target] + Vec3(0, 0, p.target_height)), 1e-9);
  }
}

TEST(MakeTrajectory, SphereScansKeepTheSetDistance) {
  for (const std::string type : {"region_arc", "vinum_scan15", "orbit"}) {
    SCOPED_TRACE(type);
    TrajectoryParams p = Params(type);
    p.distance = 0.33;
    const Vec3 q = kTargets[1] + Vec3(0, 0, p.target_height);
    for (const auto& pose : MakeTrajectory(p, {kTargets[1]}))
      EXPECT_NEAR((pose.X_WC.translation() - q).norm(), 0.33, 1e-9);
  }
}

TEST(MakeTrajectory, PepperPathsLeaveTheStartAndReturnToIt) {
  const Vec3 q = kTargets[0] + Vec3(0, 0, 0.10);
  for (const std::string type : {"pepper_up", "pepper_left", "pepper_right", "pepper_mix"}) {
    for (int start = 1; start <= 3; ++start) {
      SCOPED_TRACE(type + " from start position " + std::to_string(start));
      TrajectoryParams p = Params(type);
      p.start_position = start;
      const auto poses = MakeTrajectory(p, {kTargets[0]});
      ASSERT_GE(poses.size(), 3u);
      const Pose& first = poses.front().X_WC;
      EXPECT_TRUE(poses.back().X_WC.isApprox(first, 1e-12));
      EXPECT_NEAR((first.translation() - q).norm(), p.distance, 1e-9);
      // The three start positions sit start_spread_deg apart, 2 in front (+y).
      const Vec3 d = first.translation() - q;
      EXPECT_NEAR(Deg(std::atan2(d.x(), d.y())), p.start_spread_deg * (start - 2), 1e-9);
      // The camera moves the leg's length away (the legs are straight, so
      // the farthest frame is at most one frame step short of it) and stays
      // within the pepper paper's ~0.4 m range of the target.
      double farthest = 0;
      for (const auto& pose : poses) {
        farthest = std::max(farthest, (pose.X_WC.translation() - first.translation()).norm());
        const double range = (pose.X_WC.translation() - q).norm();
        EXPECT_GE(range, p.distance - 1e-9);
        EXPECT_LE(range, std::hypot(p.distance, p.travel) + 1e-9);
      }
      EXPECT_NEAR(farthest, p.travel, p.speed / p.frame_rate);
      // Constant speed: frames are evenly spaced, at most speed / frame_rate.
      for (size_t k = 1; k < poses.size(); ++k)
        EXPECT_LE((poses[k].X_WC.translation() - poses[k - 1].X_WC.translation()).norm(),
                  p.speed / p.frame_rate + 1e-12);
    }
  }
}

TEST(MakeTrajectory, PepperLegsGoWhereTheirNamesSay) {
  // Direction of the farthest point of each path in the start view's frame.
  auto leg = [](const std::string& type) {
    TrajectoryParams p = Params(type);
    const auto poses = MakeTrajectory(p, {kTargets[0]});
    const Pose X0 = poses.front().X_WC;
    Vec3 far = Vec3::Zero();
    for (const auto& pose : poses) {
      const Vec3 d_C = X0.linear().transpose() * (pose.X_WC.translation() - X0.translation());
      if (d_C.norm() > far.norm()) far = d_C;
    }
    return far.normalized();
  };
  EXPECT_LT(leg("pepper_up").y(), -0.999);    // image up is camera -y
  EXPECT_LT(leg("pepper_left").x(), -0.999);
  EXPECT_GT(leg("pepper_right").x(), 0.999);
  // The mix has all three legs: it passes the start twice on the way.
  TrajectoryParams p = Params("pepper_mix");
  const auto mix = MakeTrajectory(p, {kTargets[0]});
  int at_start = 0;
  for (const auto& pose : mix)
    at_start += (pose.X_WC.translation() - mix.front().X_WC.translation()).norm() < 1e-9;
  EXPECT_EQ(at_start, 4);
  EXPECT_GT(mix.size(), 2 * MakeTrajectory(Params("pepper_up"), {kTargets[0]}).size());
}

TEST(MakeTrajectory, VinumScanFollowsFigureNine) {
  TrajectoryParams p;
  p.type = "vinum_scan15";
  p.frame_rate = 1.0;  // the paper's rate
  p.arc_deg = 50.0;
  p.elevation_deg = 5.0;
  p.elevation_sweep_deg = 30.0;
  const auto poses = MakeTrajectory(p, {kTargets[0]});
  ASSERT_EQ(poses.size(), 15u);
  ExpectFramesAtTheRate(poses, 1.0);
  const Vec3 q = kTargets[0] + Vec3(0, 0, p.target_height);
  std::vector<double> az, el;
  for (const auto& pose : poses) {
    const Vec3 d = (pose.X_WC.translation() - q) / p.distance;
    az.push_back(Deg(std::atan2(d.x(), d.y())));
    el.push_back(Deg(std::asin(d.z())));
    EXPECT_NEAR((pose.X_WC.translation() - q).norm(), p.distance, 1e-9);
    EXPECT_LT(OffAxis(pose.X_WC, q), 1e-9);  // the region stays centred
  }
  // Poses are numbered 1..15 in the paper; index = number - 1.
  EXPECT_NEAR(az[0], 0.0, 1e-9);
  EXPECT_NEAR(el[0], 5.0, 1e-9);
  // 1 -> 2 is diagonal right-up, seen from the camera.
  const Vec3 step_C = poses[0].X_WC.linear().transpose() *
                      (poses[1].X_WC.translation() - poses[0].X_WC.translation());
  EXPECT_GT(step_C.x(), 0.01);   // right
  EXPECT_LT(step_C.y(), -0.01);  // up
  // 2..7 a yaw sweep on the top row, 8..13 back on the bottom row.
  for (int i = 1; i <= 6; ++i) EXPECT_NEAR(el[i], 20.0, 1e-9);
  for (int i = 7; i <= 12; ++i) EXPECT_NEAR(el[i], -10.0, 1e-9);
  for (int i = 2; i <= 6; ++i) EXPECT_GT(az[i], az[i - 1]);
  for (int i = 8; i <= 12; ++i) EXPECT_LT(az[i], az[i - 1]);
  EXPECT_NEAR(az[6] - az[1], 50.0, 1e-9);
  // 7 -> 8 is a pure pitch down, 13 -> 14 a pure pitch up.
  EXPECT_NEAR(az[7], az[6], 1e-9);
  EXPECT_NEAR(az[13], az[12], 1e-9);
  // 14 is 2 again and 15 is 1, between 10 and 11.
  EXPECT_TRUE(poses[13].X_WC.isApprox(poses[1].X_WC, 1e-12));
  EXPECT_TRUE(poses[14].X_WC.isApprox(poses[0].X_WC, 1e-12));
  EXPECT_NEAR(az[14], 0.5 * (az[9] + az[10]), 1e-9);

  // Views taken while moving between the poses stay on the sphere.
  p.views_between = 3;
  const auto dense = MakeTrajectory(p, {kTargets[0]});
  ASSERT_EQ(dense.size(), 15u + 14u * 3u);
  for (size_t k = 0; k < 15; ++k) EXPECT_TRUE(dense[4 * k].X_WC.isApprox(poses[k].X_WC, 1e-12));
  for (const auto& pose : dense) {
    EXPECT_NEAR((pose.X_WC.translation() - q).norm(), p.distance, 1e-9);
    EXPECT_LT(OffAxis(pose.X_WC, q), 1e-9);
  }
}

TEST(MakeTrajectory, OrbitCirclesTheTargetOnce) {
  TrajectoryParams p = Params("orbit");
  const auto poses = MakeTrajectory(p, {kTargets[0]});
  const Vec3 q = kTargets[0] + Vec3(0, 0, p.target_height);
  const double circumference =
      2 * std::numbers::pi * p.distance * std::cos(p.elevation_deg * std::numbers::pi / 180);
  EXPECT_EQ(poses.size(), size_t(std::ceil(circumference / (p.speed / p.frame_rate))));
  double turned = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    const Vec3 a = poses[k].X_WC.translation() - q;
    const Vec3 b = poses[(k + 1) % poses.size()].X_WC.translation() - q;
    EXPECT_NEAR(a.z(), p.distance * std::sin(p.elevation_deg * std::numbers::pi / 180), 1e-9);
    turned += std::atan2(a.x() * b.y() - a.y() * b.x(), a.x() * b.x() + a.y() * b.y());
  }
  EXPECT_NEAR(std::abs(turned), 2 * std::numbers::pi, 1e-9);
  EXPECT_GT(poses.front().X_WC.translation().y(), q.y());  // starts on the robot side
}

TEST(MakeTrajectory, RowSweepDrivesPastEveryTargetAtConstantDistanceAndSpeed) {
  TrajectoryParams p = Params("row_sweep");
  p.elevation_deg = 0.0;
  const auto poses = MakeTrajectory(p, kTargets);
  ExpectFramesAtTheRate(poses, p.frame_rate);
  ExpectUpright(poses);
  const double step = p.speed / p.frame_rate;
  // The platform does not turn; it only moves along +x.
  for (size_t k = 1; k < poses.size(); ++k) {
    EXPECT_TRUE(poses[k].X_WC.linear().isApprox(poses[0].X_WC.linear(), 1e-12));
    const Vec3 d = poses[k].X_WC.translation() - poses[k - 1].X_WC.translation();
    EXPECT_GT(d.x(), 0.0);
    EXPECT_NEAR(d.y(), 0.0, 1e-12);
    EXPECT_NEAR(d.z(), 0.0, 1e-12);
    EXPECT_LE(d.norm(), step + 1e-12);
    EXPECT_GT(d.norm(), 0.9 * step);
  }
  EXPECT_NEAR(poses.front().X_WC.translation().x(), -0.3 - p.sweep_margin, 1e-9);
  EXPECT_NEAR(poses.back().X_WC.translation().x(), 0.25 + p.sweep_margin, 1e-9);
  // Each target passes through the image centre at the set distance.
  for (const Vec3& target : kTargets) {
    const Vec3 q = target + Vec3(0, 0, p.target_height);
    size_t nearest = 0;
    for (size_t k = 0; k < poses.size(); ++k)
      if (std::abs(poses[k].X_WC.translation().x() - q.x()) <
          std::abs(poses[nearest].X_WC.translation().x() - q.x()))
        nearest = k;
    const Pose& X = poses[nearest].X_WC;
    EXPECT_TRUE(InView(X, q));
    const Vec3 q_C = X.inverse() * q;
    EXPECT_NEAR(q_C.z(), p.distance, 0.03);  // targets differ in y by up to 2 cm
    EXPECT_LT(std::abs(q_C.x()), step);
  }
}

TEST(MakeTrajectory, ZigzagAlternatesPassesInFrontOfThePlant) {
  TrajectoryParams p = Params("zigzag");
  p.zigzag_rows = 4;
  const auto poses = MakeTrajectory(p, kTargets);
  ExpectFramesAtTheRate(poses, p.frame_rate);
  ExpectUpright(poses);
  double y_plant = 0, z_lo = 1e9, z_hi = -1e9;
  for (const Vec3& t : kTargets) {
    y_plant += t.y() / kTargets.size();
    z_lo = std::min(z_lo, t.z() + p.target_height);
    z_hi = std::max(z_hi, t.z() + p.target_height);
  }
  // Constant distance to the plant's plane, descending, turning at each side.
  int turns = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    const Vec3 e = poses[k].X_WC.translation();
    EXPECT_NEAR(e.y() - y_plant, p.distance, 1e-9);
    if (k == 0) continue;
    const Vec3 prev = poses[k - 1].X_WC.translation();
    EXPECT_LE(e.z(), prev.z() + 1e-12);
    EXPECT_LE((e - prev).norm(), p.speed / p.frame_rate + 1e-12);
    if (k + 1 < poses.size()) {
      const double dx0 = e.x() - prev.x(), dx1 = poses[k + 1].X_WC.translation().x() - e.x();
      turns += dx0 * dx1 < 0;
    }
  }
  EXPECT_EQ(turns, p.zigzag_rows - 1);
  EXPECT_NEAR(poses.front().X_WC.translation().z(), z_hi + p.sweep_margin, 1e-9);
  EXPECT_NEAR(poses.back().X_WC.translation().z(), z_lo - p.sweep_margin, 1e-9);
  // Every frame looks at the plant's span; every target is seen head-on.
  for (const Vec3& target : kTargets) {
    const Vec3 q = target + Vec3(0, 0, p.target_height);
    int seen = 0;
    for (const auto& pose : poses) seen += InView(pose.X_WC, q);
    EXPECT_GT(seen, 3);
  }
}

TEST(MakeTrajectory, HandShakeIsSeededSmallAndKeepsTheTargetInView) {
  TrajectoryParams p = Params("pepper_mix");
  p.frame_rate = 30.0;
  p.shake_m = 0.004;
  p.shake_deg = 1.0;
  TrajectoryParams calm = p;
  calm.shake_m = calm.shake_deg = 0.0;
  const auto base = MakeTrajectory(calm, {kTargets[0]});
  const auto a = MakeTrajectory(p, {kTargets[0]}, Rng(7));
  const auto b = MakeTrajectory(p, {kTargets[0]}, Rng(7));
  const auto c = MakeTrajectory(p, {kTargets[0]}, Rng(8));
  ASSERT_EQ(a.size(), base.size());
  double sum_sq = 0, max_angle = 0, step_sq = 0;
  const Vec3 q = kTargets[0] + Vec3(0, 0, p.target_height);
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_TRUE(a[k].X_WC.matrix() == b[k].X_WC.matrix());
    EXPECT_EQ(a[k].t, base[k].t);
    const Vec3 d = a[k].X_WC.translation() - base[k].X_WC.translation();
    sum_sq += d.squaredNorm();
    max_angle = std::max(max_angle, RotationAngle(a[k].X_WC.linear(), base[k].X_WC.linear()));
    if (k > 0) {
      const Vec3 d0 = a[k - 1].X_WC.translation() - base[k - 1].X_WC.translation();
      step_sq += (d - d0).squaredNorm();
    }
    EXPECT_TRUE(InView(a[k].X_WC, q));
    EXPECT_NEAR(a[k].X_WC.linear().determinant(), 1.0, 1e-9);
  }
  EXPECT_FALSE(a[5].X_WC.isApprox(c[5].X_WC, 1e-9));
  // Std per axis near shake_m (loose: a few hundred correlated samples).
  const double std_per_axis = std::sqrt(sum_sq / (3.0 * a.size()));
  EXPECT_GT(std_per_axis, 0.4 * p.shake_m);
  EXPECT_LT(std_per_axis, 2.0 * p.shake_m);
  EXPECT_LT(Deg(max_angle), 6.0 * p.shake_deg);
  // Smooth at 30 Hz: the frame-to-frame change is well below the wobble
  // itself (about 0.46 of it for a 0.3 s correlation time; independent
  // draws would give 1.41).
  const double step_per_axis = std::sqrt(step_sq / (3.0 * (a.size() - 1)));
  EXPECT_LT(step_per_axis, 0.7 * std_per_axis);
  // Without a random stream there is no shake to draw.
  EXPECT_THROW(MakeTrajectory(p, {kTargets[0]}), InputError);
}

TEST(MakeTrajectory, FileTypeReplaysATumPoseList) {
  TrajectoryParams p = Params("vinum_scan15");
  const auto scan = MakeTrajectory(p, {kTargets[2]});
  std::vector<StampedPose> stamped;
  for (const auto& pose : scan) stamped.push_back({pose.t + 100.25, pose.X_WC});
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "pb_trajectory_test_poses.txt";
  WriteTumPoses(file, stamped, "trajectory test");
  TrajectoryParams f;
  f.type = "file";
  f.file = file.string();
  const auto replay = MakeTrajectory(f, std::vector<Vec3>{});
  ASSERT_EQ(replay.size(), scan.size());
  for (size_t k = 0; k < scan.size(); ++k) {
    EXPECT_NEAR(replay[k].t, scan[k].t + 100.25, 1e-6);
    EXPECT_LT((replay[k].X_WC.translation() - scan[k].X_WC.translation()).norm(), 1e-8);
    EXPECT_LT(RotationAngle(replay[k].X_WC.linear(), scan[k].X_WC.linear()), 1e-8);
  }
  std::filesystem::remove(file);
  f.file = (std::filesystem::temp_directory_path() / "pb_no_such_poses.txt").string();
  try {
    MakeTrajectory(f, std::vector<Vec3>{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pb_no_such_poses.txt"), std::string::npos) << e.what();
  }
}

plants::PlantModel SmallPlant() {
  plants::PlantModel plant;
  plants::Organ cordon;
  cordon.id = 0;
  cordon.cls = SemanticClass::kCordon;
  cordon.skeleton = {{-0.4, 0, 1.0, 0.01}, {0.0, 0, 1.0, 0.01}, {0.2, 0, 1.0, 0.01}};
  plants::Organ node;
  node.id = 1;
  node.cls = SemanticClass::kNode;
  node.position = Vec3(0.1, 0.02, 1.3);
  plant.organs = {cordon, node};
  agronomy::GraphRegion r0, r1;
  r0.id = 0;
  r0.anchor = Vec3(-0.2, 0, 1.0);
  r1.id = 1;
  r1.anchor = Vec3(0.1, 0, 1.0);
  plant.regions = {r0, r1};
  return plant;
}

TEST(TrajectoryTargets, ResolvesRegionsOrgansThePlantAndPoints) {
  const plants::PlantModel plant = SmallPlant();
  TrajectoryParams p;
  auto targets = TrajectoryTargets(p, plant);
  ASSERT_EQ(targets.size(), 2u);
  EXPECT_TRUE(targets[1].isApprox(Vec3(0.1, 0, 1.0)));
  p.target = "region";
  p.target_id = 1;
  EXPECT_TRUE(TrajectoryTargets(p, plant).at(0).isApprox(Vec3(0.1, 0, 1.0)));
  p.target = "organ";
  p.target_id = 0;  // the middle of the cordon by arc length
  EXPECT_TRUE(TrajectoryTargets(p, plant).at(0).isApprox(Vec3(-0.1, 0, 1.0)));
  p.target_id = 1;
  EXPECT_TRUE(TrajectoryTargets(p, plant).at(0).isApprox(Vec3(0.1, 0.02, 1.3)));
  p.target = "plant";
  EXPECT_TRUE(TrajectoryTargets(p, plant).at(0).isApprox(Vec3(-0.1, 0.01, 1.15)));
  p.target = "point";
  p.target_point = {0.5, -0.1, 0.7};
  EXPECT_TRUE(TrajectoryTargets(p, plant).at(0).isApprox(Vec3(0.5, -0.1, 0.7)));
  p.target = "region";
  p.target_id = 5;
  try {
    TrajectoryTargets(p, plant);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.target_id = 5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 pruning regions"), std::string::npos) << e.what();
  }
  p.type = "file";  // the poses are given: no targets, whatever target names
  EXPECT_TRUE(TrajectoryTargets(p, plant).empty());
}

TEST(TrajectoryParams, ConfigListsEveryTypeAndRejectsUnknownOnes) {
  for (const std::string& type : TrajectoryTypeNames()) {
    ConfigDocument doc;
    doc.root = YAML::Load("type: " + type + "\nfile: some_poses.txt\n");
    EXPECT_EQ(ReadConfig<TrajectoryParams>(doc).type, type);
  }
  ConfigDocument doc;
  doc.root = YAML::Load("type: spiral\n");
  try {
    ReadConfig<TrajectoryParams>(doc);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("spiral"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vinum_scan15"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pb::sim
