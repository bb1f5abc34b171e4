// Pinhole camera intrinsics (no distortion: the renderer produces rectified
// images, as RealSense depth streams are).
#pragma once

#include <string>

#include "core/geometry.h"

namespace pb {

struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double min_depth = 0.1;  // m; nearer returns are dropped
  double max_depth = 3.0;  // m; farther returns are dropped

  // Intrinsics for a horizontal field of view, square pixels, centred
  // principal point.
  static CameraIntrinsics FromHfov(int width, int height, double hfov_rad,
                                   double min_depth, double max_depth);

  // Unit-z ray direction (x, y, 1) in the camera frame for pixel (u, v).
  Vec3 Ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
  // Pixel of a camera-frame point (z > 0).
  Eigen::Vector2d Project(const Vec3& p_C) const {
    return {fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy};
  }

  // Throws InputError naming the field when a value is impossible; `where`
  // names the source (a file or a config path).
  void Validate(const std::string& where) const;
};

}  // namespace pb
