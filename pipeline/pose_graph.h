// An SE(3) pose graph: camera poses as vertices, measured relative motions
// (ICP between frames, consecutive or loop closures) as edges, optimised by
// Ceres with a robust loss so that a wrong loop closure cannot drag the
// whole scan (VINUM's closed-loop pose graph).
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"

namespace pb::pipeline {

struct PoseGraphEdge {
  int from = -1, to = -1;
  Pose T_from_to = Pose::Identity();  // measured pose of `to` in the frame of `from`
  double sigma_m = 0.001;             // translation standard deviation of the measurement (m)
  double sigma_rad = 0.002;           // rotation standard deviation (rad)
};

struct PoseGraphParams {
  // Residuals (in standard deviations) beyond this are weighed linearly,
  // not quadratically (Huber).
  double huber_sigmas = 3.0;
  int max_iterations = 100;

  template <class A>
  void Visit(A& a) {
    a("huber_sigmas", huber_sigmas, "pose graph: Huber loss threshold, in measurement standard deviations",
      Range{0.1, 100.0});
    a("max_iterations", max_iterations, "pose graph: solver iterations", Range{1, 1000});
  }
};

struct PoseGraphResult {
  std::vector<Pose> X_WC;  // optimised, vertex 0 held fixed
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  bool usable = false;  // the solver ended with a finite solution
  std::string report;   // the solver's one-line report
};

// Optimises `initial` (camera-to-world poses) against `edges`; vertex 0 is
// held fixed so the graph keeps the world frame of its first camera.
PoseGraphResult OptimizePoseGraph(const std::vector<Pose>& initial, const std::vector<PoseGraphEdge>& edges,
                                  const PoseGraphParams& params);

}  // namespace pb::pipeline
