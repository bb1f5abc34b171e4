// Branch tracing: the surface points of a woody organ ordered by geodesic
// distance from its base and split into a tree of branches, each with a
// rough axis through slice centroids.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "core/polyline.h"

namespace pb::pipeline {

struct WoodBranch {
  std::vector<uint32_t> points;  // indices into the traced point set
  std::vector<int> hints;        // per point: a segment index of rough_axis near it
  Polyline rough_axis;           // base to tip, through slice centroids
  int parent_branch = -1;        // branch it grows from (-1: none)
  int parent_pos = 0;            // rough_axis vertex of the parent where it joins
  double length = 0.0;           // geodesic length (m)
  bool from_root = false;        // starts at a root of the trace (branch 0 always)
};

// Orders `points` by geodesic distance from `sources` (indices; empty: the
// lowest point, since vine organs grow up from their base) on a radius
// graph over a voxel-downsampled copy (sources in separate patches: the
// patches from which the organ reaches (nearly, 90 %) farthest, i.e. those at
// an end, not a touch half-way along), slices the distance every `slice`
// metres, splits slices into connected pieces and links them into a tree.
// The longest path is branch 0; side paths longer than `min_branch_length`
// become further branches, shorter ones (buds, bumps) stay with their branch.
std::vector<WoodBranch> TraceBranches(const std::vector<Vec3f>& points,
                                      const std::vector<uint32_t>& sources, double slice,
                                      double min_branch_length);

}  // namespace pb::pipeline
