// Poses and small geometry helpers on Eigen. A pose X_AB maps coordinates in
// frame B to frame A; X_WC is the camera C in the world W (optical frame:
// x right, y down, z forward).
#pragma once

#include <Eigen/Geometry>

namespace pb {

using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Pose = Eigen::Isometry3d;

// Camera pose at `eye` looking at `target`, optical frame, with image "up"
// (-y of the camera) as close to `up_W` as possible.
Pose LookAt(const Vec3& eye, const Vec3& target, const Vec3& up_W = Vec3::UnitZ());

// Any unit vector perpendicular to `v` (deterministic).
Vec3 AnyPerpendicular(const Vec3& v);

// Distance between two rotations in radians.
double RotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace pb
