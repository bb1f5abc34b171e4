// Skeletons of woody organs from their surface points: geodesic ordering
// from the base into branches, then an axis refined by circle fits of cross
// sections perpendicular to it, and the robust basal thickness of a cane.
//
// Our own code rather than PCL: only the camera-facing half of a thin branch
// is seen, so centroids sit off the axis and cylinder RANSAC is biased; a
// cross-section circle fit recovers both the axis and the radius.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "core/polyline.h"

namespace pb::pipeline {

// A point in the local coordinates of an axis: arc length s (beyond the ends
// the end segments are extended, so s may be < 0 or > length) and x, y in the
// plane perpendicular to the axis (parallel-transported frames, no twist).
struct AxisCoords {
  double s = 0.0;
  double x = 0.0;
  double y = 0.0;
  int segment = 0;
};

class AxisFrames {
 public:
  explicit AxisFrames(const Polyline& axis);
  // Local coordinates of p; `hint` is a segment index to search around
  // (-1: search all segments).
  AxisCoords Local(const Vec3& p, int hint = -1) const;
  // World point of local coordinates (s, x, y).
  Vec3 World(double s, double x, double y) const;
  int num_segments() const { return int(tangent_.size()); }

 private:
  double SegmentDistance2(const Vec3& p, int i, double* t) const;
  int SegmentAt(double s) const;

  std::vector<Vec3> points_;
  std::vector<double> s_;
  std::vector<Vec3> tangent_, u_, v_;  // per segment
};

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

struct TubeFit {
  Polyline axis;               // base to tip, spanning the points
  std::vector<double> radius;  // per axis vertex (m)
  std::vector<AxisCoords> coords;  // the input points in the final axis' coordinates
  int measured_slices = 0;     // slices whose radius came from a free circle fit
};

struct TubeFitOptions {
  double slice_length = 0.004;  // m
  int iterations = 3;           // axis refinement passes
  int min_slice_points = 8;     // fewer points: the slice gives no axis point
};

// Refines `rough_axis` into the axis of the tube through `points`: per slice
// a circle fit in the plane perpendicular to the current axis gives the axis
// point (the circle centre) and the radius; the axis is then lightly
// smoothed. `hints` (optional, one per point) are segment indices of
// rough_axis near each point.
TubeFit FitTube(const std::vector<Vec3f>& points, const Polyline& rough_axis,
                const std::vector<int>& hints, const TubeFitOptions& options);

// Starts `axis` (with its per-vertex `radius`) at `base`, a point on the
// parent's axis where the organ starts: vertices behind the base (a child
// continuing out of its parent's end, or a fit reaching into the parent,
// overlaps it a little) are dropped, so the axis does not fold back, and
// the base is prepended with the first radius. Returns how far that moved
// the start of the arc length (the part prepended minus the part dropped).
double StartAxisAt(const Vec3& base, Polyline* axis, std::vector<double>* radius);
// Runs `axis` (with its per-vertex `radius`) the other way.
void ReverseAxis(Polyline* axis, std::vector<double>* radius);

struct ThicknessEstimate {
  double diameter = 0.0;        // m; 0 when nothing could be measured
  std::vector<double> segment_s;  // centre arc length of each kept segment
  std::vector<double> segment_diameter;
};

// Mean diameter over [s0, s1] of a tube from its points in axis coordinates:
// the span split into `segments` parts, a circle fit per part, outlier parts
// dropped by median/MAD, then the mean of a least-squares line through the
// kept parts over [s0, s1] (so parts missing near one end, e.g. hidden at the
// parent, do not shift the mean of a tapering cane).
ThicknessEstimate EstimateThickness(const std::vector<AxisCoords>& coords, double s0, double s1,
                                    int segments);

}  // namespace pb::pipeline
