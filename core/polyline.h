// A 3D polyline with arc-length parametrisation: organ skeletons of the true
// plant and of the pipeline's estimate share it, so that "s metres along the
// organ" means the same thing on both sides.
#pragma once

#include <vector>

#include "core/geometry.h"

namespace pb {

class Polyline {
 public:
  Polyline() = default;
  explicit Polyline(std::vector<Vec3> points);

  const std::vector<Vec3>& points() const { return points_; }
  // Cumulative arc length at each vertex; s[0] == 0.
  const std::vector<double>& arc_lengths() const { return s_; }
  double length() const { return s_.empty() ? 0.0 : s_.back(); }
  bool empty() const { return points_.size() < 2; }

  // Point at arc length s (clamped to [0, length]).
  Vec3 PointAt(double s) const;
  // Unit tangent at arc length s.
  Vec3 TangentAt(double s) const;
  // Arc length of the point of the polyline closest to p, and that distance.
  double Project(const Vec3& p, double* distance = nullptr) const;
  // Linear interpolation of per-vertex values at arc length s.
  double Interpolate(const std::vector<double>& values, double s) const;

 private:
  // Segment index i with s_[i] <= s <= s_[i+1], and the fraction within it.
  void Locate(double s, size_t* i, double* t) const;

  std::vector<Vec3> points_;
  std::vector<double> s_;
};

}  // namespace pb
