// Nodes found along canes, merged where one node was found as several: the
// organ graph (node instances) and the Vid2Cuts organs (node vertices and
// basal-bud points) both place nodes this way.
#pragma once

#include <cstddef>
#include <vector>

#include "core/geometry.h"
#include "plants/agronomy/plant_graph.h"

namespace pb::pipeline {

// A node on a cane: the sum and count of its points, and its arc length
// along the cane's axis.
struct CaneNode {
  int cane = -1;
  double s = 0.0;
  Vec3 sum = Vec3::Zero();
  size_t n = 0;
  bool basal = false;  // a basal bud; merged only with basal buds
};

// Sorted by cane and arc length (stable), then nodes of one cane and kind
// closer than `distance` along it are one node, whose arc length is the
// projection of its points' centroid on the cane's axis (`organs` by id).
std::vector<CaneNode> MergeCaneNodes(std::vector<CaneNode> nodes,
                                     const std::vector<agronomy::GraphOrgan>& organs, double distance);

}  // namespace pb::pipeline
