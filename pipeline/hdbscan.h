// HDBSCAN (Campello, Moulavi, Sander 2013; the excess-of-mass selection of
// McInnes' hdbscan), the clustering VINUM chose for its organ instances:
// core distances, the minimum spanning tree of the mutual-reachability
// graph, the single-linkage hierarchy, the condensed tree and the most
// stable clusters. Exact: no n x n matrix and no approximation (see
// hdbscan.cc for the spanning-tree argument).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"

namespace pb::pipeline {

struct HdbscanParams {
  // Core distance of a point: distance to its min_points-th nearest point,
  // the point itself counted as the first (Campello et al., sklearn's
  // min_samples; McInnes' hdbscan package does not count the point, so its
  // min_samples = k is our min_points = k + 1). VINUM names min points as
  // its one parameter but gives no value; 10 is ours.
  int min_points = 10;
  // Fewest points of a cluster in the condensed tree; 0: min_points (VINUM
  // sets min points only).
  int min_cluster_size = 0;
  // Whether the root may be selected, i.e. the whole cloud one cluster (the
  // reference's allow_single_cluster, off by default there too).
  bool allow_single_cluster = false;

  template <class A>
  void Visit(A& a) {
    a("min_points", min_points, "neighbours (the point included) of a core distance", Range{2, 1000000});
    a("min_cluster_size", min_cluster_size, "fewest points of a cluster; 0: min_points",
      Range{0, 1000000});
    a("allow_single_cluster", allow_single_cluster, "whether the whole cloud may be one cluster");
  }
  void Validate() const;
  // min_cluster_size with 0 resolved to min_points.
  int ClusterSize() const { return min_cluster_size > 0 ? min_cluster_size : min_points; }
};

// A label per point: clusters 0, 1, ... numbered by their lowest point
// index, -1 for noise. Deterministic: the same points give the same labels.
std::vector<int> Hdbscan(const std::vector<Vec3f>& points, const HdbscanParams& params);

// The building blocks, exposed for tests.

// Distance of each point to its k-th nearest point, itself the first (k is
// clamped to the number of points).
std::vector<float> CoreDistances(const std::vector<Vec3f>& points, int k);

struct WeightedEdge {
  float weight;   // mutual reachability distance
  uint32_t a, b;  // point indices, a < b
};

// The spanning tree's edge order, (weight, a, b): a total order, so the
// minimum spanning tree is unique.
inline bool operator<(const WeightedEdge& x, const WeightedEdge& y) {
  if (x.weight != y.weight) return x.weight < y.weight;
  if (x.a != y.a) return x.a < y.a;
  return x.b < y.b;
}

// Squared distance summed in a fixed order, x then y then z: the k-d tree's
// box bounds are summed the same way, so a bound never exceeds the distance
// of a point in the box, even in the last bit (Eigen's squaredNorm
// associates differently).
inline float SquaredDistance(const Vec3f& p, const Vec3f& q) {
  const float dx = p.x() - q.x(), dy = p.y() - q.y(), dz = p.z() - q.z();
  return (dx * dx + dy * dy) + dz * dz;
}

// Mutual reachability distance max(core_a, core_b, |p_a - p_b|), in float as
// the spanning tree computes it.
inline float MutualReachability(const std::vector<Vec3f>& points, const std::vector<float>& core,
                                uint32_t a, uint32_t b) {
  const float d = std::sqrt(SquaredDistance(points[a], points[b]));
  return std::max(d, std::max(core[a], core[b]));
}

// The minimum spanning tree of the complete mutual-reachability graph: n - 1
// edges in ascending order.
std::vector<WeightedEdge> MutualReachabilityTree(const std::vector<Vec3f>& points,
                                                 const std::vector<float>& core);

}  // namespace pb::pipeline
