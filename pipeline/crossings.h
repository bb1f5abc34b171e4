// Crossing canes within one instance: the traced branches cut at their
// junctions and re-joined into paths that each run through a crossing.
#pragma once

#include <vector>

#include "core/geometry.h"
#include "pipeline/branch_tracing.h"

namespace pb::pipeline {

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
                                      double root_zone);

}  // namespace pb::pipeline
