#include "pipeline/circle_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "core/stats.h"

namespace pb::pipeline {
namespace {

// Angle covered by the points about c: 2 pi minus the largest angular gap.
double ArcSpan(const std::vector<Vec2>& pts, const Vec2& c) {
  if (pts.size() < 2) return 0.0;
  std::vector<double> a(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) a[i] = std::atan2(pts[i].y() - c.y(), pts[i].x() - c.x());
  std::sort(a.begin(), a.end());
  double gap = a.front() + 2 * M_PI - a.back();
  for (size_t i = 1; i < a.size(); ++i) gap = std::max(gap, a[i] - a[i - 1]);
  return 2 * M_PI - gap;
}

// Kasa: x^2 + y^2 + D x + E y + F = 0 by linear least squares, on centred
// coordinates for conditioning. False when degenerate (collinear points).
bool AlgebraicFit(const std::vector<Vec2>& pts, Vec2* centre, double* radius) {
  Vec2 mean = Vec2::Zero();
  for (const Vec2& p : pts) mean += p;
  mean /= double(pts.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const Vec2& p : pts) {
    const Vec2 q = p - mean;
    const Eigen::Vector3d row(q.x(), q.y(), 1.0);
    A += row * row.transpose();
    b -= row * q.squaredNorm();
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::Vector3d x = ldlt.solve(b);
  const Vec2 c(-0.5 * x[0], -0.5 * x[1]);
  const double r2 = c.squaredNorm() - x[2];
  if (!(r2 > 0) || !x.allFinite()) return false;
  *centre = c + mean;
  *radius = std::sqrt(r2);
  return true;
}

// Geometric refinement (Levenberg-damped Gauss-Newton) of centre and, unless
// fixed, radius. Returns the smallest eigenvalue ratio of the normal matrix
// (a conditioning measure; 1 for a full circle, -> 0 for a tiny arc).
double GeometricFit(const std::vector<Vec2>& pts, bool fix_radius, int iterations, Vec2* c,
                    double* r) {
  double lambda = 1e-6;
  const auto cost = [&](const Vec2& cc, double rr) {
    double s = 0;
    for (const Vec2& p : pts) {
      const double e = (p - cc).norm() - rr;
      s += e * e;
    }
    return s;
  };
  double current = cost(*c, *r);
  Eigen::Matrix3d JtJ = Eigen::Matrix3d::Identity();
  for (int it = 0; it < iterations; ++it) {
    JtJ.setZero();
    Eigen::Vector3d Jte = Eigen::Vector3d::Zero();
    for (const Vec2& p : pts) {
      const Vec2 d = p - *c;
      const double dist = std::max(d.norm(), 1e-12);
      const Eigen::Vector3d J(-d.x() / dist, -d.y() / dist, -1.0);
      JtJ += J * J.transpose();
      Jte += J * (dist - *r);
    }
    if (fix_radius) {
      JtJ.row(2).setZero();
      JtJ.col(2).setZero();
      JtJ(2, 2) = 1.0;
      Jte[2] = 0.0;
    }
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::Matrix3d H = JtJ;
      for (int k = 0; k < 3; ++k) H(k, k) += lambda * std::max(JtJ(k, k), 1e-12);
      const Eigen::Vector3d step = H.ldlt().solve(-Jte);
      if (!step.allFinite()) break;
      const Vec2 nc = *c + step.head<2>();
      const double nr = *r + step[2];
      const double next = cost(nc, nr);
      if (next <= current) {
        const double gain = current - next;
        *c = nc;
        *r = nr;
        current = next;
        lambda = std::max(lambda * 0.1, 1e-9);
        improved = true;
        if (gain <= 1e-10 * std::max(current, 1e-30) || step.norm() < 1e-9) it = iterations;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  // Conditioning from the pivots of the normal matrix (cheaper than its
  // eigenvalues, and as telling for a short arc).
  Eigen::VectorXd d;
  if (fix_radius)
    d = Eigen::LDLT<Eigen::Matrix2d>(JtJ.topLeftCorner<2, 2>()).vectorD().cwiseAbs();
  else
    d = Eigen::LDLT<Eigen::Matrix3d>(JtJ).vectorD().cwiseAbs();
  const double hi = d.maxCoeff();
  return hi > 0 ? d.minCoeff() / hi : 0.0;
}

CircleFit Finish(const std::vector<Vec2>& pts, const Vec2& c, double r, double conditioning,
                 const CircleFitOptions& options, bool fixed_radius) {
  CircleFit fit;
  fit.centre = c;
  fit.radius = r;
  fit.inliers = int(pts.size());
  double ss = 0;
  for (const Vec2& p : pts) ss += std::pow((p - c).norm() - r, 2);
  fit.rms = pts.empty() ? 0.0 : std::sqrt(ss / pts.size());
  fit.arc_span = ArcSpan(pts, c);
  fit.ok = fit.inliers >= options.min_points && std::isfinite(r) && r > 0 &&
           conditioning > 1e-8 && (fixed_radius || fit.arc_span >= options.min_arc_span);
  return fit;
}

// Rounds of fit + rejection shared by the free and the fixed-radius fits.
CircleFit RobustFit(const std::vector<Vec2>& points, Vec2 c, double r, bool fix_radius,
                    const CircleFitOptions& options) {
  std::vector<Vec2> inliers = points;
  double conditioning = GeometricFit(inliers, fix_radius, options.iterations, &c, &r);
  for (int round = 0; round < options.rejection_rounds; ++round) {
    std::vector<double> res(points.size());
    for (size_t i = 0; i < points.size(); ++i) res[i] = (points[i] - c).norm() - r;
    const double med = Median(res);
    std::vector<double> dev(res.size());
    for (size_t i = 0; i < res.size(); ++i) dev[i] = std::abs(res[i] - med);
    const double sigma = 1.4826 * Median(dev);
    const double limit = std::max(options.outlier_sigmas * sigma, options.min_residual_floor);
    std::vector<Vec2> kept;
    kept.reserve(points.size());
    // Residuals are measured from the circle itself (not the median), so a
    // biased fit cannot keep its own bias.
    for (size_t i = 0; i < points.size(); ++i)
      if (std::abs(res[i]) <= limit) kept.push_back(points[i]);
    if (int(kept.size()) < options.min_points) break;
    const bool same = kept.size() == inliers.size();
    inliers = std::move(kept);
    if (same && round > 0) break;
    conditioning = GeometricFit(inliers, fix_radius, options.iterations, &c, &r);
  }
  return Finish(inliers, c, r, conditioning, options, fix_radius);
}

}  // namespace

CircleFit FitCircle(const std::vector<Vec2>& points, const CircleFitOptions& options) {
  CircleFit fit;
  if (int(points.size()) < std::max(options.min_points, 3)) return fit;
  Vec2 c;
  double r;
  if (!AlgebraicFit(points, &c, &r)) return fit;
  return RobustFit(points, c, r, false, options);
}

CircleFit FitCircleFixedRadius(const std::vector<Vec2>& points, double radius,
                               const Vec2& initial_centre, const CircleFitOptions& options) {
  CircleFit fit;
  if (int(points.size()) < std::max(options.min_points, 2) || !(radius > 0)) return fit;
  return RobustFit(points, initial_centre, radius, true, options);
}

}  // namespace pb::pipeline
