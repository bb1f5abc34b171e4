// The picture writers' shared layout: bounds, and world axes onto pixels
// with rows growing downward.
#include "core/plot_layout.h"

#include <gtest/gtest.h>

namespace pb {
namespace {

TEST(PlotBounds, EmptyUntilExtendedThenHoldsTheBalls) {
  PlotBounds b;
  EXPECT_TRUE(b.Empty());
  b.Extend(Vec3(1, 2, 3), 0.5);
  b.Extend(Vec3(-1, 0, 0));
  EXPECT_FALSE(b.Empty());
  EXPECT_EQ(b.lo, Vec3(-1, 0, 0));
  EXPECT_EQ(b.hi, Vec3(1.5, 2.5, 3.5));
  b.Pad(0.25);
  EXPECT_EQ(b.Size(), Vec3(3.0, 3.0, 4.0));
}

TEST(PlotPanel, MapsTheOriginToItsPixelAndUpToFewerRows) {
  const PlotPanel side{.h_axis = 1, .v_axis = 2, .scale = 100.0, .h0 = -0.5, .v0 = 0.0, .left = 20.0,
                       .row0 = 300.0};
  EXPECT_EQ(side.Project(Vec3(7.0, -0.5, 0.0)), Eigen::Vector2d(20.0, 300.0));  // x is depth here
  EXPECT_EQ(side.Project(Vec3(0.0, 0.5, 1.0)), Eigen::Vector2d(120.0, 200.0));
}

}  // namespace
}  // namespace pb
