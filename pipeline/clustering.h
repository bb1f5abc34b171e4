// Organ instances from the fused cloud, clustered per class: Euclidean
// clustering (our stack) or HDBSCAN (VINUM's choice, sec. 2.3).
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "core/semantic_cloud.h"
#include "pipeline/hdbscan.h"

namespace pb::pipeline {

struct ClusterParams {
  // euclidean: connected components under `tolerance`; hdbscan: HDBSCAN
  // with `hdbscan.min_points` as its one parameter, its noise dropped.
  std::string method = "euclidean";
  double tolerance = 0.003;  // m; euclidean: points closer than this join one cluster
  int min_points = 30;       // euclidean: smaller clusters are dropped as noise
  HdbscanParams hdbscan;

  template <class A>
  void Visit(A& a) {
    a("method", method, "clustering: euclidean (distance tolerance) or hdbscan (VINUM)",
      Choices{"euclidean", "hdbscan"});
    a("tolerance", tolerance, "euclidean: cluster distance tolerance (m)", Range{0.0002, 0.1});
    a("min_points", min_points, "euclidean: fewest points of an organ instance", Range{1, 1000000});
    a("hdbscan", hdbscan, "hdbscan: its parameters");
  }
};

struct Instance {
  int id = -1;
  SemanticClass cls = SemanticClass::kInvalid;
  std::vector<Vec3f> points;
  // For canes: the node points inside the cane's connected region (canes and
  // nodes are clustered together because node bands split a cane's surface).
  std::vector<Vec3f> node_points;
  // For nodes: id of the cane instance whose node_points hold this node's
  // points, -1 when the node touched no cane instance.
  int cane_id = -1;
};

// Instances ordered by class id, then by the cloud index of their first point
// (the fused cloud is sorted by voxel key, so ids are deterministic); id =
// index. Canes are clustered with their nodes (cane+node regions), nodes
// alone: euclidean over the whole cloud, each then given to the region
// holding it; hdbscan within each region, nodes as their own clusters on each
// cane (VINUM). Euclidean cane instances need min_points cane points; node
// instances are parts of cane regions and are kept at any size (the organ
// graph applies its own node_min_points).
std::vector<Instance> ClusterInstances(const SemanticCloud& cloud, const ClusterParams& params);

// Connected components of `points` under `tolerance`: a label per point,
// components numbered in the order of their first point.
std::vector<int> EuclideanComponents(const std::vector<Vec3f>& points, double tolerance,
                                     int* num_components);

}  // namespace pb::pipeline
