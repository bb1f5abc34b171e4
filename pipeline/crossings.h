// Crossing canes within one instance: the traced branches cut at their
// junctions and re-joined into paths that each run through a crossing.
#pragma once

#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "pipeline/branch_tracing.h"

namespace pb::pipeline {

struct CrossingParams {
  // Where two canes cross at a shallow angle their points mix over a few
  // centimetres, and the side paths of the crossing leave at different places.
  double merge_distance = 0.03;  // m; children joining a branch this close meet at one junction
  double fit_start = 0.012;      // m; a piece's tube fit starts this far from its junction
  double fit_end = 0.04;         // m; ... and ends this far from it

  template <class A>
  void Visit(A& a) {
    a("merge_distance", merge_distance,
      "children joining a branch this close along it (m) meet at one crossing", Range{0.0, 0.2});
    a("fit_start", fit_start,
      "distance from a crossing (m) where each piece's direction fit starts", Range{0.0, 0.1});
    a("fit_end", fit_end, "distance from a crossing (m) where each piece's direction fit ends",
      Range{0.0, 0.2});
  }
  void Validate() const;
};

// Canes do not branch, so where an instance's branches meet away from its
// root, two or more canes touch or cross. Splits the branches at their
// junctions into pieces and re-joins the pieces meeting at a junction in
// pairs that continue each other best: nearly opposite directions away from
// the junction and similar radii (both from a tube fit of each piece beside
// the junction), so each cane runs through the crossing. Junctions within
// `root_zone` metres of the root are left alone: canes leaving one parent
// together, each of which starts at the root (from_root); their points
// within root_zone of it go to the cane that reaches them first along the
// surface. The other paths (canes met at a crossing) run from an arbitrary
// end. parent_branch is -1 for all; hints index the path's rough axis.
std::vector<WoodBranch> PairCrossings(const std::vector<Vec3f>& points,
                                      const std::vector<WoodBranch>& branches, double slice,
                                      double root_zone, const CrossingParams& params);

}  // namespace pb::pipeline
