#include "core/geometry.h"

#include <cmath>

#include "core/error.h"

namespace pb {

Pose LookAt(const Vec3& eye, const Vec3& target, const Vec3& up_W) {
  Vec3 z = target - eye;
  PB_CHECK(z.norm() > 1e-12, "eye and target coincide");
  z.normalize();
  Vec3 x = z.cross(up_W);  // right = forward x up for an optical frame
  if (x.norm() < 1e-9) x = AnyPerpendicular(z);
  x.normalize();
  const Vec3 y = z.cross(x);  // down
  Pose X_WC = Pose::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = y;
  X_WC.linear().col(2) = z;
  X_WC.translation() = eye;
  return X_WC;
}

Vec3 AnyPerpendicular(const Vec3& v) {
  const Vec3 a = std::abs(v.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return v.cross(a).normalized();
}

double RotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

}  // namespace pb
