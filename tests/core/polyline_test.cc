#include "core/polyline.h"

#include <gtest/gtest.h>

#include "core/geometry.h"

namespace pb {
namespace {

TEST(Polyline, ArcLengthPointAndProjection) {
  const Polyline l({{0, 0, 0}, {0, 0, 1}, {1, 0, 1}});
  EXPECT_DOUBLE_EQ(l.length(), 2.0);
  EXPECT_TRUE(l.PointAt(1.5).isApprox(Vec3(0.5, 0, 1)));
  EXPECT_TRUE(l.TangentAt(1.5).isApprox(Vec3(1, 0, 0)));
  double d = 0;
  EXPECT_NEAR(l.Project({0.25, 0.3, 1.0}, &d), 1.25, 1e-12);
  EXPECT_NEAR(d, 0.3, 1e-12);
  EXPECT_NEAR(l.Interpolate({0, 1, 3}, 1.5), 2.0, 1e-12);
  EXPECT_TRUE(l.PointAt(-1).isApprox(Vec3(0, 0, 0)));
  EXPECT_TRUE(l.PointAt(5).isApprox(Vec3(1, 0, 1)));
}

TEST(Geometry, LookAtPointsOpticalAxisAtTarget) {
  const Vec3 eye(0.3, 0.5, 1.0), target(0, 0, 0.9);
  const Pose X_WC = LookAt(eye, target);
  const Vec3 z = X_WC.linear().col(2);
  EXPECT_TRUE(z.isApprox((target - eye).normalized()));
  // Image "down" (+y) points down in the world.
  EXPECT_LT(X_WC.linear().col(1).z(), 0.0);
  EXPECT_NEAR(X_WC.linear().determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace pb
