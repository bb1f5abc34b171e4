#include "pipeline/lateral_thickness.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "core/error.h"
#include "core/stats.h"
#include "pipeline/axis_frames.h"
#include "pipeline/circle_fit.h"  // Vec2

namespace pb::pipeline {

LateralThickness MeasureLateralThickness(const std::vector<Vec3f>& cane_points,
                                         const LateralThicknessParams& params) {
  PB_CHECK(params.segments >= 1, "LateralThicknessParams::segments must be at least 1");
  LateralThickness out;
  if (int(cane_points.size()) < std::max(params.min_points, 2)) return out;

  // The main direction: the first principal axis of the points.
  const PointSpread spread = SpreadOf(cane_points);
  const Vec3& mean = spread.mean;
  const Vec3 axis = spread.axes.col(2);
  // A basis (e1, e2) of the cross-section plane.
  const Vec3 e1 = spread.axes.col(1), e2 = spread.axes.col(0);
  out.axis = axis;

  // Equal segments over the points' extent along the axis.
  double lo = INFINITY, hi = -INFINITY;
  for (const Vec3f& p : cane_points) {
    const double t = (p.cast<double>() - mean).dot(axis);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  const int n = params.segments;
  const double length = std::max(hi - lo, 1e-12) / n;
  std::vector<std::vector<int>> members(n);
  for (size_t i = 0; i < cane_points.size(); ++i) {
    const double t = (cane_points[i].cast<double>() - mean).dot(axis);
    members[std::clamp(int((t - lo) / length), 0, n - 1)].push_back(int(i));
  }

  // Per segment: its points in the cross-section plane, their widest
  // direction, the extremity points along it and their distance there.
  std::vector<double> widths;
  out.segments.resize(n);
  for (int s = 0; s < n; ++s) {
    LateralSegment& seg = out.segments[s];
    seg.points = int(members[s].size());
    if (members[s].empty()) continue;
    std::vector<Vec2> xy;
    xy.reserve(members[s].size());
    for (int i : members[s]) {
      const Vec3 p = cane_points[i].cast<double>();
      seg.centre += p;
      xy.emplace_back((p - mean).dot(e1), (p - mean).dot(e2));
    }
    seg.centre /= double(seg.points);
    if (seg.points < params.min_segment_points) continue;
    Vec2 c2 = Vec2::Zero();
    for (const Vec2& q : xy) c2 += q;
    c2 /= double(xy.size());
    Eigen::Matrix2d C2 = Eigen::Matrix2d::Zero();
    for (const Vec2& q : xy) C2 += (q - c2) * (q - c2).transpose();
    const Vec2 across = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(C2).eigenvectors().col(1);
    size_t a = 0, b = 0;
    for (size_t k = 1; k < xy.size(); ++k) {
      if (xy[k].dot(across) < xy[a].dot(across)) a = k;
      if (xy[k].dot(across) > xy[b].dot(across)) b = k;
    }
    seg.edge_a = cane_points[members[s][a]].cast<double>();
    seg.edge_b = cane_points[members[s][b]].cast<double>();
    seg.width_m = (xy[b] - xy[a]).norm();
    seg.measured = true;
    widths.push_back(seg.width_m);
  }
  if (widths.empty()) return out;

  // Tukey's fences over the widths, then the mean of the kept ones.
  const double q1 = Quantile(widths, 0.25), q3 = Quantile(widths, 0.75);
  const double reach = std::max(params.outlier_iqr * (q3 - q1), params.fence_floor_m);
  const double fence_lo = q1 - reach, fence_hi = q3 + reach;
  double sum = 0.0;
  int kept = 0;
  for (LateralSegment& seg : out.segments) {
    seg.kept = seg.measured && seg.width_m >= fence_lo && seg.width_m <= fence_hi;
    if (!seg.kept) continue;
    sum += seg.width_m;
    ++kept;
  }
  out.diameter_m = kept > 0 ? sum / kept : 0.0;
  return out;
}

double LateralEdgeThickness(const std::vector<Vec3f>& cane_points, const LateralThicknessParams& params) {
  return MeasureLateralThickness(cane_points, params).diameter_m;
}

}  // namespace pb::pipeline
