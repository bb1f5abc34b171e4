// Scan trajectories: timestamped true camera poses around targets.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"

namespace pb::sim {

struct TrajectoryParams {
  std::string type = "region_arc";  // an arc of views in front of each target
  double distance = 0.40;           // m from the camera to the target
  int views_per_region = 6;         // views per target
  double arc_deg = 80.0;            // horizontal sweep of the arc (deg)
  double elevation_deg = 10.0;      // camera elevation above the target (deg)
  double elevation_sweep_deg = 20.0;  // elevation varies by +- half this along the arc
  double target_height = 0.10;      // m the look-at point sits above each target
  double frame_rate = 1.0;          // images per second

  template <class A>
  void Visit(A& a) {
    a("type", type, "trajectory shape", Choices{"region_arc"});
    a("distance", distance, "camera distance to the target (m)", Range{0.05, 5.0});
    a("views_per_region", views_per_region, "views per pruning region", Range{1, 200});
    a("arc_deg", arc_deg, "horizontal sweep of the arc (deg)", Range{0.0, 180.0});
    a("elevation_deg", elevation_deg, "camera elevation above the target (deg)", Range{-80.0, 80.0});
    a("elevation_sweep_deg", elevation_sweep_deg, "elevation change along the arc (deg)", Range{0.0, 90.0});
    a("target_height", target_height, "look-at point above the target (m)", Range{-1.0, 1.0});
    a("frame_rate", frame_rate, "images per second", Range{0.01, 1000.0});
  }
  // Cross-field checks (InputError naming the fields): the arc must stay
  // short of the zenith, where "up" is undefined.
  void Validate() const;
};

struct TimedPose {
  double t = 0.0;  // s
  Pose X_WC = Pose::Identity();
};

// Poses for all targets, in order, from the robot side (+y) of the row.
std::vector<TimedPose> MakeTrajectory(const TrajectoryParams& params,
                                      const std::vector<Vec3>& targets);

}  // namespace pb::sim
