#include "pipeline/lateral_thickness.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pb::pipeline {
namespace {

// Surface points of a cane along `dir` from `base`: `length` m long, its
// diameter going linearly from d0 to d1 (m), sampled every 0.5 mm along and
// at 72 angles; with `half` only the half facing a camera on +y.
std::vector<Vec3f> Cane(double d0, double d1, double length, bool half = false) {
  const Vec3 dir = Vec3(0.15, -0.05, 1.0).normalized();  // leaning, not along an axis
  const Vec3 base(0.1, 0.2, 0.3);
  const Vec3 u = dir.cross(Vec3::UnitY()).normalized(), v = dir.cross(u);
  std::vector<Vec3f> pts;
  for (double s = 0; s <= length; s += 0.0005) {
    const double r = 0.5 * (d0 + (d1 - d0) * s / length);
    for (int k = 0; k < 72; ++k) {
      const double a = 2 * M_PI * k / 72;
      const Vec3 normal = std::cos(a) * u + std::sin(a) * v;
      if (half && normal.y() < -1e-9) continue;
      pts.push_back((base + s * dir + r * normal).cast<float>());
    }
  }
  return pts;
}

TEST(LateralThickness, FullCylinderGivesItsDiameter) {
  const LateralThickness t = MeasureLateralThickness(Cane(0.008, 0.008, 0.4), {});
  EXPECT_NEAR(t.diameter_m, 0.008, 0.0003);
  ASSERT_EQ(t.segments.size(), 20u);
  for (const LateralSegment& s : t.segments) {
    EXPECT_TRUE(s.kept);
    // The width is the edges' distance across the cane; along it they may
    // lie up to a segment's 2 cm apart, which is no thickness.
    const Vec3 d = s.edge_b - s.edge_a;
    EXPECT_NEAR((d - d.dot(t.axis) * t.axis).norm(), s.width_m, 1e-9);
    EXPECT_LT(std::abs(d.dot(t.axis)), 0.0201);
  }
  EXPECT_GT(std::abs(t.axis.dot(Vec3(0.15, -0.05, 1.0).normalized())), 0.9999);
}

TEST(LateralThickness, CameraFacingHalfStillShowsBothSilhouetteEdges) {
  // What one scan of a cane sees: the half towards the camera. Its two
  // silhouette edges are still the widest points across, so the width holds.
  const double d = LateralEdgeThickness(Cane(0.008, 0.008, 0.4, /*half=*/true), {});
  EXPECT_NEAR(d, 0.008, 0.0003);
}

TEST(LateralThickness, TaperedCaneGivesTheMeanOfItsSegmentsWidestEnds) {
  // 10 mm at the base to 6 mm at the tip: each 2 cm segment spans 0.2 mm of
  // taper and measures its wider end, so the mean is 8 + 0.1 mm.
  const LateralThickness t = MeasureLateralThickness(Cane(0.010, 0.006, 0.4), {});
  EXPECT_NEAR(t.diameter_m, 0.0081, 0.0003);
  const double first = t.segments.front().width_m, last = t.segments.back().width_m;
  EXPECT_NEAR(std::max(first, last), 0.010, 0.0003);
  EXPECT_NEAR(std::min(first, last), 0.0062, 0.0003);
}

TEST(LateralThickness, StrayPointsMakeOutlierSegmentsThatAreDropped) {
  std::vector<Vec3f> pts = Cane(0.008, 0.008, 0.4);
  const Vec3 dir = Vec3(0.15, -0.05, 1.0).normalized();
  const Vec3 base(0.1, 0.2, 0.3);
  // Three points 2 cm beside the cane, at 0.05 m and 0.31 m along it.
  for (double s : {0.05, 0.051, 0.31})
    pts.push_back((base + s * dir + 0.02 * dir.cross(Vec3::UnitY()).normalized()).cast<float>());
  const LateralThickness t = MeasureLateralThickness(pts, {});
  EXPECT_NEAR(t.diameter_m, 0.008, 0.0003);
  // The two segments holding them measure about 2.4 cm, would have pulled
  // the mean to about 9.6 mm, and are dropped.
  int dropped = 0;
  for (const LateralSegment& s : t.segments) {
    if (!s.measured || s.kept) continue;
    ++dropped;
    EXPECT_NEAR(s.width_m, 0.024, 0.001);
  }
  EXPECT_EQ(dropped, 2);
}

TEST(LateralThickness, TooFewPointsGiveZero) {
  std::vector<Vec3f> pts = Cane(0.008, 0.008, 0.4);
  pts.resize(9);
  EXPECT_EQ(LateralEdgeThickness(pts, {}), 0.0);
  EXPECT_TRUE(MeasureLateralThickness(pts, {}).segments.empty());
  EXPECT_EQ(LateralEdgeThickness({}, {}), 0.0);
}

}  // namespace
}  // namespace pb::pipeline
