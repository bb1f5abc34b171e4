// The pepper paper's 3D step (sec. 3.3) on synthetic groups of fused
// pruning-region points: grouping at t = 1.5 r, small groups dropped, the
// lowest group's centre as the cut.
#include <gtest/gtest.h>

#include "pipeline/lowest_region.h"

namespace pb::pipeline {
namespace {

// An nx x ny patch of points 1 mm apart in x and y at height z, from x0.
void Patch(SemanticCloud* cloud, double x0, double y0, double z, int nx, int ny) {
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      SemanticPoint p;
      p.p = Vec3f(float(x0 + 0.001 * i), float(y0 + 0.001 * j), float(z));
      p.cls = ToId(SemanticClass::kPetiole);
      cloud->push_back(p);
    }
}

TEST(LowestRegion, GroupsAtOneAndAHalfResolutionsDropsNoiseAndPicksTheLowest) {
  SemanticCloud cloud;
  Patch(&cloud, 0.0, 0.0, 0.20, 4, 4);      // B: two patches 1.4 mm apart (< t = 1.5 mm) ...
  Patch(&cloud, 0.0044, 0.0, 0.20, 4, 4);   //    ... make one group of 32
  Patch(&cloud, 0.05, 0.0, 0.10, 5, 5);     // A: the lowest real region, 25 points
  Patch(&cloud, 0.10, 0.0, 0.30, 4, 4);     // C: two patches 1.6 mm apart (> t) ...
  Patch(&cloud, 0.1046, 0.0, 0.30, 4, 4);   //    ... stay two groups of 16
  Patch(&cloud, 0.15, 0.0, 0.05, 3, 1);     // noise: 3 points, lower than all
  const LowestRegion found = FindLowestRegion(cloud, LowestRegionParams{});
  ASSERT_EQ(found.groups.size(), 4u);
  std::vector<size_t> sizes;
  for (const RegionGroup& g : found.groups) sizes.push_back(g.points.size());
  EXPECT_EQ(sizes, (std::vector<size_t>{32, 25, 16, 16}));
  ASSERT_EQ(found.lowest, 1);
  const Vec3 centre = found.groups[1].centre;
  EXPECT_NEAR(centre.x(), 0.052, 1e-6);
  EXPECT_NEAR(centre.y(), 0.002, 1e-6);
  EXPECT_NEAR(centre.z(), 0.10, 1e-6);

  const agronomy::Cut cut = LowestRegionCut(found.groups[found.lowest]);
  EXPECT_EQ(cut.type, agronomy::CutType::kPetiole);
  EXPECT_TRUE(cut.lowest);
  EXPECT_EQ(cut.rank, 1);
  EXPECT_NEAR((cut.position - centre).norm(), 0.0, 1e-12);
}

TEST(LowestRegion, AnElongatedGroupsAxisRunsAlongIt) {
  SemanticCloud cloud;
  Patch(&cloud, 0.0, 0.0, 0.1, 12, 2);
  const LowestRegion found = FindLowestRegion(cloud, LowestRegionParams{});
  ASSERT_EQ(found.lowest, 0);
  EXPECT_NEAR(std::abs(found.groups[0].axis.x()), 1.0, 1e-6);
}

TEST(LowestRegion, NoRegionPointsNoGroup) {
  EXPECT_EQ(FindLowestRegion({}, LowestRegionParams{}).lowest, -1);
}

}  // namespace
}  // namespace pb::pipeline
