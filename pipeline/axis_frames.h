// Local coordinates along an organ's axis polyline (arc length plus a
// cross-section frame), and the vertex-list helpers every axis builder of the
// skeleton code (tracing, crossings, tube fit) shares.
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

// Drops consecutive (near-)duplicate vertices so every segment has a direction.
std::vector<Vec3> DistinctVertices(const std::vector<Vec3>& in);

// One pass of [1 2 1] / 4 smoothing; the end vertices stay.
std::vector<Vec3> Smooth121(const std::vector<Vec3>& v);

// The mean of points and their principal directions, the eigenvectors of
// their scatter matrix: axes.col(2) the direction of most spread, col(0) of
// least. `idx` (optional) picks the points of `pts` used.
struct PointSpread {
  Vec3 mean = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};
PointSpread SpreadOf(const std::vector<Vec3f>& pts, const std::vector<uint32_t>* idx = nullptr);

// Line through the points `idx` of `pts` along their principal direction,
// spanning their extent, oriented from `from` towards the far end.
Polyline PrincipalLine(const std::vector<Vec3f>& pts, const std::vector<uint32_t>& idx,
                       const Vec3& from);

}  // namespace pb::pipeline
