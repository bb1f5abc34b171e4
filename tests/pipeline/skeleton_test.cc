#include "pipeline/branch_tracing.h"
#include "pipeline/tube_fit.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/rng.h"
#include "pipeline/circle_fit.h"
#include "tests/pipeline/synthetic.h"

namespace pb::pipeline {
namespace {

using testing::Scene;
using testing::Tube;

double DistanceToPolyline(const std::vector<Vec3>& axis, const Vec3& p) {
  double best = 1e9;
  for (size_t i = 0; i + 1 < axis.size(); ++i) {
    const Vec3 d = axis[i + 1] - axis[i];
    const double t = std::clamp((p - axis[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (axis[i] + t * d - p).norm());
  }
  return best;
}

TEST(CircleFit, ExactOnAHalfArcAndRobustToABud) {
  std::vector<Vec2> pts;
  const Vec2 c(0.0012, -0.0007);
  const double r = 0.0035;
  for (int k = 0; k <= 40; ++k) {
    const double a = M_PI * k / 40 - 0.3;
    pts.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  CircleFit fit = FitCircle(pts);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.radius, r, 1e-9);
  EXPECT_LT((fit.centre - c).norm(), 1e-9);
  // A bud: a cluster of points well off the circle.
  for (int k = 0; k < 6; ++k) pts.push_back(c + Vec2(0.0, r + 0.002 + 0.0002 * k));
  fit = FitCircle(pts);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.radius, r, 1e-6);
  // A short arc cannot fix the radius.
  std::vector<Vec2> short_arc(pts.begin(), pts.begin() + 6);
  EXPECT_FALSE(FitCircle(short_arc).ok);
}

// A slightly curved 7.0 mm cane (bending radius 0.6 m), 0.25 m long.
std::vector<Vec3> CurvedAxis() {
  std::vector<Vec3> axis;
  for (int k = 0; k <= 50; ++k) {
    const double a = 0.25 / 0.6 * k / 50;
    axis.push_back(Vec3(0.6 * (1 - std::cos(a)), 0.0, 1.0 + 0.6 * std::sin(a)));
  }
  return axis;
}

struct Estimate {
  TubeFit fit;
  double diameter = 0;
  size_t branches = 0;
};

Estimate EstimateCane(const std::vector<Vec3f>& pts) {
  Estimate e;
  const std::vector<WoodBranch> branches = TraceBranches(pts, {}, 0.004, 0.03);
  e.branches = branches.size();
  if (branches.empty()) return e;
  std::vector<Vec3f> bp;
  for (uint32_t i : branches[0].points) bp.push_back(pts[i]);
  e.fit = FitTube(bp, branches[0].rough_axis, branches[0].hints, {});
  e.diameter = EstimateThickness(e.fit.coords, 0.0, 0.15, 20).diameter;
  return e;
}

std::vector<Vec3f> FacingPoints(const Scene& scene, const Vec3& eye) {
  std::vector<Vec3f> pts;
  for (const SemanticPoint& p : testing::SampleFacing(scene, eye, 0.0007)) pts.push_back(p.p);
  return pts;
}

TEST(Skeleton, HalfVisibleCurvedCaneGivesDiameterAndAxis) {
  Scene scene;
  scene.tubes.push_back({CurvedAxis(), 0.0035, SemanticClass::kCane});
  const std::vector<Vec3f> pts = FacingPoints(scene, Vec3(0.0, 0.4, 1.12));
  const Estimate e = EstimateCane(pts);
  ASSERT_EQ(e.branches, 1u);
  EXPECT_NEAR(e.diameter, 0.0070, 0.0002);
  // Fitted axis on the true axis, and covering it from end to end.
  const std::vector<Vec3>& truth = scene.tubes[0].axis;
  for (const Vec3& p : e.fit.axis.points()) EXPECT_LT(DistanceToPolyline(truth, p), 0.001);
  for (const Vec3& p : truth) EXPECT_LT(DistanceToPolyline(e.fit.axis.points(), p), 0.001);
  // Base at the bottom (the lowest point is the root).
  EXPECT_LT((e.fit.axis.points().front() - truth.front()).norm(), 0.004);
  for (double r : e.fit.radius) EXPECT_NEAR(r, 0.0035, 0.0003);
}

TEST(Skeleton, NoisyHalfVisibleCaneStaysWithinThreeTenths) {
  Scene scene;
  scene.tubes.push_back({CurvedAxis(), 0.0035, SemanticClass::kCane});
  std::vector<Vec3f> pts = FacingPoints(scene, Vec3(0.0, 0.4, 1.12));
  Rng rng(7);
  // 0.1 mm isotropic noise, about what a D405 gives at 0.2 m.
  for (Vec3f& p : pts)
    p += Vec3f(float(rng.Normal(0, 1e-4)), float(rng.Normal(0, 1e-4)), float(rng.Normal(0, 1e-4)));
  EXPECT_NEAR(EstimateCane(pts).diameter, 0.0070, 0.0003);
}

TEST(Skeleton, TaperedCaneGivesTheMeanOverTheBasalSpan) {
  // Diameter 8 mm at the base, losing 1 mm per 0.1 m: mean over 0.15 m is 7.25 mm.
  Scene scene;
  const std::vector<Vec3> axis = CurvedAxis();
  for (size_t i = 0; i + 1 < axis.size(); ++i) {
    const double s = 0.005 * (i + 0.5);
    scene.tubes.push_back({{axis[i], axis[i + 1]}, 0.5 * (0.008 - 0.01 * s), SemanticClass::kCane});
  }
  const std::vector<Vec3f> pts = FacingPoints(scene, Vec3(0.0, 0.4, 1.12));
  EXPECT_NEAR(EstimateCane(pts).diameter, 0.00725, 0.0002);
}

TEST(Skeleton, TShapeSplitsIntoTwoBranches) {
  // A cordon head: two arms leaving a short stem sideways.
  Scene scene;
  scene.tubes.push_back({{Vec3(0, 0, 0.90), Vec3(0, 0, 0.95), Vec3(0.25, 0, 0.95)}, 0.015,
                         SemanticClass::kCordon});
  scene.tubes.push_back({{Vec3(0, 0, 0.95), Vec3(-0.2, 0, 0.95)}, 0.015, SemanticClass::kCordon});
  const std::vector<Vec3f> pts = FacingPoints(scene, Vec3(0.0, 0.5, 1.0));
  const std::vector<WoodBranch> branches = TraceBranches(pts, {}, 0.004, 0.03);
  ASSERT_EQ(branches.size(), 2u);
  // The longer arm first; the tip of each branch at its arm's end.
  EXPECT_GT(branches[0].rough_axis.points().back().x(), 0.2);
  EXPECT_LT(branches[1].rough_axis.points().back().x(), -0.15);
  EXPECT_EQ(branches[1].parent_branch, 0);
}

}  // namespace
}  // namespace pb::pipeline
