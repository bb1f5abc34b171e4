// Robust circle fits for cross-sections of half-visible branches. PCL's
// SACMODEL_CYLINDER is biased up by noise and unstable on the camera-facing
// half of a thin cane; an algebraic fit refined geometrically, with outliers
// (buds, neighbouring organs) rejected by the median absolute deviation, is
// exact on ideal data and unbiased to first order on noisy data.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace pb::pipeline {

using Vec2 = Eigen::Vector2d;

struct CircleFit {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
  double rms = 0.0;        // rms geometric residual of the inliers (m)
  int inliers = 0;
  double arc_span = 0.0;   // angle the inliers cover about the centre (rad)
  bool ok = false;         // converged, well conditioned, enough points
};

struct CircleFitOptions {
  int min_points = 6;         // fewer points: not ok
  int iterations = 15;        // Gauss-Newton steps per round
  int rejection_rounds = 2;   // refits after dropping outliers
  double outlier_sigmas = 3.0;  // rejection threshold in robust standard deviations
  double min_residual_floor = 5e-5;  // m; residuals below this are never outliers
  double min_arc_span = 1.0;  // rad; a shorter arc leaves the radius undetermined
};

// Algebraic (Kasa) fit, then geometric Gauss-Newton with MAD outlier rejection.
CircleFit FitCircle(const std::vector<Vec2>& points, const CircleFitOptions& options = {});

// Centre only, with the radius fixed (for sections too short to fix the radius).
CircleFit FitCircleFixedRadius(const std::vector<Vec2>& points, double radius,
                               const Vec2& initial_centre, const CircleFitOptions& options = {});

}  // namespace pb::pipeline
