// Organ instances from the fused cloud by Euclidean clustering per class.
#pragma once

#include <vector>

#include "core/config.h"
#include "core/semantic_cloud.h"

namespace pb::pipeline {

struct ClusterParams {
  double tolerance = 0.003;  // m; points closer than this join one cluster
  int min_points = 30;       // smaller clusters are dropped as noise

  template <class A>
  void Visit(A& a) {
    a("tolerance", tolerance, "cluster distance tolerance (m)", Range{0.0002, 0.1});
    a("min_points", min_points, "fewest points of an organ instance", Range{1, 1000000});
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
// index. Cane instances need min_points cane points; node instances are
// parts of cane regions and are kept at any size (the organ graph applies
// its own node_min_points).
std::vector<Instance> ClusterInstances(const SemanticCloud& cloud, const ClusterParams& params);

// Connected components of `points` under `tolerance`: a label per point,
// components numbered in the order of their first point.
std::vector<int> EuclideanComponents(const std::vector<Vec3f>& points, double tolerance,
                                     int* num_components);

}  // namespace pb::pipeline
