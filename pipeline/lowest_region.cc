#include "pipeline/lowest_region.h"

#include "pipeline/axis_frames.h"
#include "pipeline/clustering.h"

namespace pb::pipeline {
namespace {

RegionGroup MakeGroup(std::vector<Vec3f> points) {
  RegionGroup g;
  g.points = std::move(points);
  const PointSpread spread = SpreadOf(g.points);
  g.centre = spread.mean;
  if (g.points.size() >= 2) g.axis = spread.axes.col(2).normalized();
  return g;
}

}  // namespace

LowestRegion FindLowestRegion(const SemanticCloud& region_cloud, const LowestRegionParams& params) {
  std::vector<Vec3f> points;
  points.reserve(region_cloud.size());
  for (const SemanticPoint& p : region_cloud) points.push_back(p.p);
  int n = 0;
  const std::vector<int> label =
      EuclideanComponents(points, params.group_factor * params.voxel_size, &n);
  std::vector<std::vector<Vec3f>> members(n);
  for (size_t i = 0; i < points.size(); ++i)
    if (label[i] >= 0) members[label[i]].push_back(points[i]);

  LowestRegion out;
  for (std::vector<Vec3f>& m : members) {
    if (int(m.size()) < params.min_group_points) continue;
    out.groups.push_back(MakeGroup(std::move(m)));
    const int g = int(out.groups.size()) - 1;
    if (out.lowest < 0 || out.groups[g].centre.z() < out.groups[out.lowest].centre.z()) out.lowest = g;
  }
  return out;
}

agronomy::Cut LowestRegionCut(const RegionGroup& group) {
  agronomy::Cut cut;
  cut.id = 0;
  cut.type = agronomy::CutType::kPetiole;
  cut.position = group.centre;
  cut.axis = group.axis;
  cut.rank = 1;
  cut.lowest = true;
  cut.rule = "lowest pruning region: centre of the lowest group (pepper paper sec. 3.3)";
  return cut;
}

}  // namespace pb::pipeline
