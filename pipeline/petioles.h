// The sweet-pepper path: stems, the petioles attached to them and fruits
// from the fused cloud, as the plant graph the deleafing rules read
// (plants/agronomy/deleafing.h).
//
// The pepper paper's pruning region is where a petiole meets the stem:
// petiole points within a small distance of stem points, grouped by radius
// search, one group per petiole. Here each group is the root of a petiole
// instance: the petiole points reached first from it along the petiole
// surface (so two petioles touching each other are split between their
// roots). Each instance gets an axis and radii from a tube fit, pieces that
// something in front cut off are joined to the petiole they continue, and
// the axis is extended back into the stem to its axis, so that arc length
// along the petiole is the distance from the stem axis the rules measure.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "core/semantic_cloud.h"
#include "pipeline/clustering.h"
#include "plants/agronomy/plant_graph.h"

namespace pb::pipeline {

struct PepperPathParams {
  // The stack on the pepper path: prunebench (ours: this file's graph and
  // the deleafing rules) or lowest_region (the pepper paper's: the centre
  // of the lowest fused 2D pruning region, lowest_region.h).
  std::string method = "prunebench";
  double attach_distance = 0.003;  // m; a petiole point this close to a stem point touches the stem
  // Touching points closer than this are one root (the paper's radius
  // search, which used 1.5 voxels; wider here so that a root seen in
  // patches stays one: two petioles of one node still lie farther apart).
  double root_tolerance = 0.003;
  int root_min_points = 3;         // fewer touching points are noise, not a root
  int petiole_min_points = 15;     // fewest points of a petiole piece (about 4 mm of a 3 mm petiole)
  double slice_length = 0.003;     // m; skeleton slice along a petiole
  double stem_slice_length = 0.004;  // m; skeleton slice along a stem
  double stem_branch_min_length = 0.03;  // m; a side path of a stem this long is a branch
  double stem_gap = 0.05;          // m; a stem piece starting this close to a lower stem continues it
  double piece_gap = 0.03;         // m; longest hidden stretch of petiole bridged between pieces
  // A petiole piece not touching the stem (its base hidden) is attached
  // when it starts this close to the stem surface, pointing away from it.
  double base_gap = 0.01;
  // A petiole leaves the stem: its axis reaches at least this far beyond
  // the stem surface (a patch of stem labelled petiole does not).
  double min_reach = 0.01;
  int fruit_min_points = 100;      // fewer fruit points are no fruit (a flower bud, noise)

  template <class A>
  void Visit(A& a) {
    a("method", method,
      "pepper stack: prunebench (petiole graph and deleafing rules) or lowest_region (the pepper paper's "
      "lowest 2D pruning region, see pipeline.lowest_region)",
      Choices{"prunebench", "lowest_region"});
    a("attach_distance", attach_distance, "petiole-to-stem point distance that counts as touching (m)",
      Range{0.0002, 0.05});
    a("root_tolerance", root_tolerance, "touching points this close are one petiole root (m)",
      Range{0.0002, 0.05});
    a("root_min_points", root_min_points, "fewest touching points of a petiole root", Range{1, 100000});
    a("petiole_min_points", petiole_min_points, "fewest points of a petiole piece", Range{1, 1000000});
    a("slice_length", slice_length, "skeleton slice along a petiole (m)", Range{0.001, 0.05});
    a("stem_slice_length", stem_slice_length, "skeleton slice along a stem (m)", Range{0.001, 0.05});
    a("stem_branch_min_length", stem_branch_min_length, "side path of a stem long enough to be a branch (m)",
      Range{0.001, 1.0});
    a("stem_gap", stem_gap, "farthest a stem piece may start from a lower stem's axis to continue it (m)",
      Range{0.0, 0.5});
    a("piece_gap", piece_gap, "longest hidden stretch bridged between petiole pieces (m)", Range{0.0, 0.2});
    a("base_gap", base_gap, "farthest a petiole not touching the stem may start from its surface (m)",
      Range{0.0, 0.1});
    a("min_reach", min_reach, "least distance a petiole reaches beyond the stem surface (m)",
      Range{0.0, 0.2});
    a("fruit_min_points", fruit_min_points, "fewest points of a fruit", Range{1, 1000000});
  }
};

struct PepperGraph {
  // Stem organs (axis and radii; a forking stem is its longest path from
  // the base, through one branch, with the other branches on it as its
  // children), then petioles attached to a stem (ordered by attachment
  // height), then fruits (position and diameter); organ id = index.
  agronomy::PlantGraph graph;
  // Stems, petioles (one per petiole of the graph, then pieces that could
  // not be placed) and fruits; id = index. Leaves are not clustered.
  std::vector<Instance> instances;
};

// `cluster` clusters stems and fruits (and, by its tolerance, petiole
// pieces). Leaf points and points of other classes are ignored.
PepperGraph BuildPepperGraph(const SemanticCloud& cloud, const ClusterParams& cluster,
                             const PepperPathParams& params);

}  // namespace pb::pipeline
