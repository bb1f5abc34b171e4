#include "pipeline/axis_frames.h"

#include <algorithm>
#include <limits>

#include <Eigen/Eigenvalues>

#include "core/error.h"

namespace pb::pipeline {

std::vector<Vec3> DistinctVertices(const std::vector<Vec3>& in) {
  std::vector<Vec3> out;
  for (const Vec3& p : in)
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
  return out;
}

std::vector<Vec3> Smooth121(const std::vector<Vec3>& v) {
  std::vector<Vec3> out = v;
  for (size_t i = 1; i + 1 < v.size(); ++i) out[i] = 0.25 * (v[i - 1] + 2.0 * v[i] + v[i + 1]);
  return out;
}

PointSpread SpreadOf(const std::vector<Vec3f>& pts, const std::vector<uint32_t>* idx) {
  const size_t n = idx ? idx->size() : pts.size();
  const auto at = [&](size_t k) { return pts[idx ? (*idx)[k] : k].cast<double>(); };
  PointSpread out;
  for (size_t k = 0; k < n; ++k) out.mean += at(k);
  out.mean /= double(std::max<size_t>(n, 1));
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < n; ++k) {
    const Vec3 d = at(k) - out.mean;
    C += d * d.transpose();
  }
  out.axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors();
  return out;
}

Polyline PrincipalLine(const std::vector<Vec3f>& pts, const std::vector<uint32_t>& idx,
                       const Vec3& from) {
  const PointSpread spread = SpreadOf(pts, &idx);
  const Vec3& mean = spread.mean;
  Vec3 dir = spread.axes.col(2);
  if (dir.dot(mean - from) < 0) dir = -dir;
  double lo = 0, hi = 0;
  for (uint32_t i : idx) {
    const double t = (pts[i].cast<double>() - mean).dot(dir);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  if (hi - lo < 1e-6) hi = lo + 1e-6;
  return Polyline({mean + lo * dir, mean + hi * dir});
}

AxisFrames::AxisFrames(const Polyline& axis) : points_(DistinctVertices(axis.points())) {
  PB_CHECK(points_.size() >= 2, "an axis needs two distinct points");
  const size_t n = points_.size() - 1;
  s_.assign(points_.size(), 0.0);
  tangent_.resize(n);
  u_.resize(n);
  v_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3 d = points_[i + 1] - points_[i];
    s_[i + 1] = s_[i] + d.norm();
    tangent_[i] = d.normalized();
    // Parallel transport of the previous frame, so x, y do not twist.
    Vec3 u = i == 0 ? AnyPerpendicular(tangent_[0]) : u_[i - 1];
    u -= u.dot(tangent_[i]) * tangent_[i];
    if (u.norm() < 1e-9) u = AnyPerpendicular(tangent_[i]);
    u_[i] = u.normalized();
    v_[i] = tangent_[i].cross(u_[i]);
  }
}

double AxisFrames::SegmentDistance2(const Vec3& p, int i, double* t) const {
  const Vec3 d = points_[i + 1] - points_[i];
  double tt = (p - points_[i]).dot(d) / d.squaredNorm();
  // The end segments extend beyond the ends.
  if (i > 0) tt = std::max(tt, 0.0);
  if (i + 1 < num_segments()) tt = std::min(tt, 1.0);
  *t = tt;
  return (points_[i] + tt * d - p).squaredNorm();
}

AxisCoords AxisFrames::Local(const Vec3& p, int hint) const {
  const int n = num_segments();
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity(), best_t = 0;
  const auto scan = [&](int a, int b) {
    for (int i = a; i <= b; ++i) {
      double t;
      const double d2 = SegmentDistance2(p, i, &t);
      if (d2 < best_d2) {
        best_d2 = d2;
        best = i;
        best_t = t;
      }
    }
  };
  if (hint < 0 || hint >= n) {
    scan(0, n - 1);
  } else {
    // Search around the hint and widen while the best is at the window's edge.
    int lo = std::max(0, hint - 2), hi = std::min(n - 1, hint + 2);
    scan(lo, hi);
    while (best == lo && lo > 0) {
      const int nlo = std::max(0, lo - 4);
      scan(nlo, lo - 1);
      lo = nlo;
    }
    while (best == hi && hi < n - 1) {
      const int nhi = std::min(n - 1, hi + 4);
      scan(hi + 1, nhi);
      hi = nhi;
    }
  }
  const Vec3 d = points_[best + 1] - points_[best];
  const Vec3 q = p - (points_[best] + best_t * d);
  AxisCoords c;
  c.s = s_[best] + best_t * d.norm();
  c.x = q.dot(u_[best]);
  c.y = q.dot(v_[best]);
  c.segment = best;
  return c;
}

int AxisFrames::SegmentAt(double s) const {
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const int k = int(it - s_.begin()) - 1;
  return std::clamp(k, 0, num_segments() - 1);
}

Vec3 AxisFrames::World(double s, double x, double y) const {
  const int i = SegmentAt(s);
  return points_[i] + (s - s_[i]) * tangent_[i] + x * u_[i] + y * v_[i];
}

}  // namespace pb::pipeline
