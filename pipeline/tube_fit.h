// Tube fitting of thin woody organs: an axis refined by circle fits of cross
// sections perpendicular to it, the radius along it, and the robust basal
// thickness of a cane.
//
// Our own code rather than PCL: only the camera-facing half of a thin branch
// is seen, so centroids sit off the axis and cylinder RANSAC is biased; a
// cross-section circle fit recovers both the axis and the radius.
#pragma once

#include <vector>

#include "core/geometry.h"
#include "core/polyline.h"
#include "pipeline/axis_frames.h"

namespace pb::pipeline {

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
