// Where world points land in a top-down or side-view picture: the bounds of
// what is drawn, and the mapping of two world axes onto pixel columns and
// rows (rows grow downward while the vertical world axis grows upward).
// Shared by the plant preview, the episode figures and the trajectory
// preview.
#pragma once

#include <Eigen/Core>

#include <limits>

#include "core/geometry.h"

namespace pb {

// An axis-aligned box grown around points; empty until the first one.
struct PlotBounds {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());

  // Grows the box to hold a ball of radius r (m) around p.
  void Extend(const Vec3& p, double r = 0.0) {
    lo = lo.cwiseMin(p - Vec3::Constant(r));
    hi = hi.cwiseMax(p + Vec3::Constant(r));
  }
  bool Empty() const { return !(lo.x() <= hi.x()); }
  // Adds `margin` m of air on every side.
  void Pad(double margin) {
    lo -= Vec3::Constant(margin);
    hi += Vec3::Constant(margin);
  }
  Vec3 Size() const { return hi - lo; }
};

// One panel of a picture: world axis `h_axis` runs right along the pixel
// columns, world axis `v_axis` up against the rows, `scale` pixels per metre.
struct PlotPanel {
  int h_axis = 0, v_axis = 2;  // 0 x, 1 y, 2 z
  double scale = 1.0;          // pixels per metre
  double h0 = 0.0, v0 = 0.0;   // world coordinates (m) at pixel column `left` and pixel row `row0`
  double left = 0.0, row0 = 0.0;

  // Pixel coordinates (column, row) of p; not rounded.
  Eigen::Vector2d Project(const Vec3& p) const {
    return {left + scale * (p[h_axis] - h0), row0 - scale * (p[v_axis] - v0)};
  }
};

}  // namespace pb
