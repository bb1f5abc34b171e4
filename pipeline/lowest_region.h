// The pepper paper's 3D step (sec. 3.3): the lowest petiole's pruning point
// from the pruning-region points of the scan.
//
// Each frame's 2D pruning regions (pruning_regions_2d.h) are back-projected
// and placed at the frame's registered pose; the placed points are fused at
// resolution r (voxel_size; the paper shows its clouds at 1 mm). They are
// grouped by repeated radius search with t = group_factor * r (the paper:
// 1.5 r): a point within t of a group's member joins the group, which is
// the connected components of the t-neighbour graph, so EuclideanComponents
// (clustering.h) computes it. Groups with fewer than min_group_points
// points are noise. The lowest group is the lowest petiole's region and its
// centre the pruning point.
#pragma once

#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "core/semantic_cloud.h"
#include "pipeline/pruning_regions_2d.h"
#include "plants/agronomy/plant_graph.h"

namespace pb::pipeline {

struct LowestRegionParams {
  PruningRegions2dParams regions_2d;
  double voxel_size = 0.001;  // m; r, the resolution the region points are fused at
  double group_factor = 1.5;  // t = group_factor * r (the paper's choice)
  // Groups with fewer points are noise. The paper gives no number. 10: at
  // 1 mm a root region (about 5 mm of a 3 mm petiole, seen from one side)
  // fills 15-40 voxels, while a pixel or two of a region that one frame
  // placed off the petiole makes a group of a few points.
  int min_group_points = 10;

  template <class A>
  void Visit(A& a) {
    a("regions_2d", regions_2d, "2D pruning regions per frame (pepper paper sec. 3.1)");
    a("voxel_size", voxel_size, "resolution r the pruning-region points are fused at (m)", Range{0.0002, 0.05});
    a("group_factor", group_factor, "grouping radius t = group_factor * r", Range{1.0, 10.0});
    a("min_group_points", min_group_points, "fewest points of a pruning-region group", Range{1, 1000000});
  }
};

// One group of fused pruning-region points: one petiole's region.
struct RegionGroup {
  std::vector<Vec3f> points;
  Vec3 centre = Vec3::Zero();  // centroid
  Vec3 axis = Vec3::UnitZ();   // principal direction of the points (along the petiole)
};

struct LowestRegion {
  std::vector<RegionGroup> groups;  // the kept groups, in the order of their first point
  int lowest = -1;                  // index of the lowest group, -1 when none is kept
};

// Groups the fused region points; the lowest group is the one whose centre
// is lowest (world z: the paper compares the groups' heights, y in its
// camera-fixed frame). Ties go to the first group.
LowestRegion FindLowestRegion(const SemanticCloud& region_cloud, const LowestRegionParams& params);

// The cut at a group's centre: a petiole cut flagged lowest, rank 1, on no
// organ of an estimated graph (this stack builds none), with the group's
// principal direction as the branch axis and no diameter (the paper
// measures none).
agronomy::Cut LowestRegionCut(const RegionGroup& group);

}  // namespace pb::pipeline
