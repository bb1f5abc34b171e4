// VINUM's cane thickness (grapevine-winter-pruning-2d-3d sec. 2.6, fig. 6):
// the cane is divided into 20 "vertical" segments; per segment the distance
// between its lateral edges; outlier distances dropped; the mean of the rest.
//
// How the paper's words are read here:
//  - "vertical" is along the cane's main direction, the first principal axis
//    of its points (the canes of a VSP cordon grow upright), and the
//    segments have equal lengths over the points' whole extent on it.
//  - The lateral edges of a segment are its two extremity points along the
//    widest direction across the cane: the principal direction of its points
//    projected on the plane perpendicular to the main direction. Their
//    distance is measured in that cross-section plane, so the segment's own
//    length (its extent along the main direction) is never taken as
//    thickness.
//  - The paper names no outlier rule: Tukey's fences (a width more than
//    1.5 IQR outside the quartiles of the segment widths) need no
//    distribution and no scale of ours, and with 20 widths the quartiles
//    hold even when a few segments straddle a node or a stray point.
// A curved cane keeps the one global axis, as the paper's vertical segments
// do: its segments then see the bend as extra width.
#pragma once

#include <vector>

#include "core/config.h"
#include "core/geometry.h"

namespace pb::pipeline {

struct LateralThicknessParams {
  int segments = 20;  // VINUM: 20 vertical segments
  // A segment with fewer points gives no width (two points always have a
  // distance; a width needs some cross-section to find the edges in).
  int min_segment_points = 3;
  // Tukey fences: widths beyond this many IQRs outside [Q1, Q3] are outliers.
  double outlier_iqr = 1.5;
  // m; the fences lie at least this far outside the quartiles. Widths that
  // agree to rounding (a clean cylinder) have an IQR near 0, and Tukey's
  // fences alone would then call micrometre differences outliers; 0.1 mm is
  // a tenth of the 1 mm fusion voxel, below any width difference it shows.
  double fence_floor_m = 0.0001;
  // Fewer cane points than this: no thickness (0).
  int min_points = 10;

  template <class A>
  void Visit(A& a) {
    a("segments", segments, "VINUM thickness: segments the cane is divided into along its main axis",
      Range{1, 1000});
    a("min_segment_points", min_segment_points, "VINUM thickness: fewest points of a segment with a width",
      Range{2, 100000});
    a("outlier_iqr", outlier_iqr,
      "VINUM thickness: Tukey fence, in IQRs outside the quartiles of the segment widths", Range{0.0, 100.0});
    a("fence_floor_m", fence_floor_m, "VINUM thickness: least distance of the fences from the quartiles (m)",
      Range{0.0, 0.1});
    a("min_points", min_points, "VINUM thickness: fewest cane points for a thickness (else 0)",
      Range{2, 10000000});
  }
};

// One segment of the measurement, for figures and checks.
struct LateralSegment {
  Vec3 centre = Vec3::Zero();  // mean of its points
  Vec3 edge_a = Vec3::Zero();  // the two extremity points (cane points)
  Vec3 edge_b = Vec3::Zero();
  double width_m = 0.0;  // their distance in the cross-section plane
  int points = 0;
  bool measured = false;  // had min_segment_points, so a width
  bool kept = false;      // measured and inside the fences
};

struct LateralThickness {
  double diameter_m = 0.0;     // mean of the kept widths; 0 when none
  Vec3 axis = Vec3::UnitZ();   // the main direction
  std::vector<LateralSegment> segments;  // along the axis, `segments` of them
};

// The measurement with its segments; diameter 0 (and no segments) when
// there are fewer than min_points points.
LateralThickness MeasureLateralThickness(const std::vector<Vec3f>& cane_points,
                                         const LateralThicknessParams& params);

// The cane diameter (m); 0 when too few points.
double LateralEdgeThickness(const std::vector<Vec3f>& cane_points, const LateralThicknessParams& params);

}  // namespace pb::pipeline
