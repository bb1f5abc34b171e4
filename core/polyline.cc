#include "core/polyline.h"

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace pb {

Polyline::Polyline(std::vector<Vec3> points) : points_(std::move(points)) {
  s_.resize(points_.size(), 0.0);
  for (size_t i = 1; i < points_.size(); ++i)
    s_[i] = s_[i - 1] + (points_[i] - points_[i - 1]).norm();
}

void Polyline::Locate(double s, size_t* i, double* t) const {
  PB_CHECK(points_.size() >= 2, "polyline needs two points");
  s = std::clamp(s, 0.0, length());
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  size_t k = it == s_.begin() ? 0 : static_cast<size_t>(it - s_.begin()) - 1;
  k = std::min(k, points_.size() - 2);
  const double len = s_[k + 1] - s_[k];
  *i = k;
  *t = len > 0 ? std::clamp((s - s_[k]) / len, 0.0, 1.0) : 0.0;
}

Vec3 Polyline::PointAt(double s) const {
  if (points_.size() == 1) return points_[0];
  size_t i;
  double t;
  Locate(s, &i, &t);
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

Vec3 Polyline::TangentAt(double s) const {
  size_t i;
  double t;
  Locate(s, &i, &t);
  Vec3 d = points_[i + 1] - points_[i];
  // Skip zero-length segments.
  for (size_t j = i; d.norm() < 1e-12 && j + 1 < points_.size(); ++j)
    d = points_[j + 1] - points_[j];
  return d.norm() > 0 ? Vec3(d.normalized()) : Vec3::UnitZ();
}

double Polyline::Project(const Vec3& p, double* distance) const {
  double best_d2 = std::numeric_limits<double>::infinity();
  double best_s = 0.0;
  if (points_.size() == 1) {
    best_d2 = (p - points_[0]).squaredNorm();
  }
  for (size_t i = 0; i + 1 < points_.size(); ++i) {
    const Vec3 d = points_[i + 1] - points_[i];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - points_[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (points_[i] + t * d - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = s_[i] + t * (s_[i + 1] - s_[i]);
    }
  }
  if (distance) *distance = std::sqrt(best_d2);
  return best_s;
}

double Polyline::Interpolate(const std::vector<double>& values, double s) const {
  PB_CHECK(values.size() == points_.size(), "one value per vertex");
  if (values.size() == 1) return values[0];
  size_t i;
  double t;
  Locate(s, &i, &t);
  return values[i] + t * (values[i + 1] - values[i]);
}

}  // namespace pb
