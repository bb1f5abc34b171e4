// Scan trajectories: timestamped true camera poses around targets.
//
// Types (REFERENCE.md sections 1-2 for the papers' scans):
//  - region_arc: an arc of views in front of each target.
//  - pepper_up, pepper_left, pepper_right, pepper_mix (pepper paper, fig. 10):
//    a handheld camera starts at one of three start positions in front of
//    each target, moves in a straight line up, left or right by `travel`
//    (mix: all three legs in turn), always aimed at the target, and stops
//    back at the start.
//  - vinum_scan15 (grapevine paper, fig. 9): 15 poses per target on a sphere
//    of radius `distance`, the target always centred: pose 1 in front,
//    diagonal right-up to 2, yaw sweep along the top row to 7, pitch down
//    to 8, yaw sweep back along the bottom row to 13, pitch up to 14 (= 2),
//    left-down to 15 (= 1). Images at `frame_rate` (1 Hz in the paper).
//  - zigzag (Vid2Cuts fig. 4): one path over all targets, in front of them
//    at `distance`, alternating right-to-left and left-to-right passes that
//    descend from above the targets to below them.
//  - orbit: a full circle around each target at `distance`.
//  - row_sweep: the platform drives along the row (x) past all targets at
//    `distance` and `speed`, the camera fixed on the platform.
//  - file: the poses of a TUM pose list (`file`), as they are.
//
// Timing. Every type emits frame k at t = k / frame_rate. Continuous paths
// (pepper_*, zigzag, orbit, row_sweep) move at `speed`, rounded down so that
// the last frame falls exactly on the path's end (pepper paths end on their
// start); waypoint types (region_arc, vinum_scan15) take one image per pose.
//
// Targets. MakeTrajectory takes target points. TrajectoryTargets resolves
// `target` against a plant: every pruning region's anchor (regions), one
// region, one organ, the plant's bounding-box centre, or a fixed point. The
// camera looks `target_height` above each target point. Per-target types run
// once per target, in order; zigzag and row_sweep span all targets at once.
//
// Hand shake adds a smooth seeded wobble (translation and rotation) to every
// pose of every type; it needs an Rng, the overload without one rejects it.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "core/rng.h"
#include "plants/plant_model.h"

namespace pb::sim {

// The trajectory types, in the order listed above.
const std::vector<std::string>& TrajectoryTypeNames();

struct TrajectoryParams {
  std::string type = "region_arc";  // trajectory shape (see above)
  std::string target = "regions";   // regions | region | organ | plant | point
  int target_id = 0;                // region or organ id for target = region | organ
  std::vector<double> target_point = {0.0, 0.0, 1.0};  // m, world, for target = point
  double distance = 0.40;           // m from the camera to the target
  double speed = 0.05;              // m/s along continuous paths
  double frame_rate = 1.0;          // images per second
  int views_per_region = 6;         // region_arc: views per target
  double arc_deg = 80.0;            // region_arc: horizontal sweep; vinum_scan15: yaw sweep (deg)
  double elevation_deg = 10.0;      // camera elevation above the target (deg)
  // region_arc: elevation change along the arc; vinum_scan15: pitch between the rows (deg)
  double elevation_sweep_deg = 20.0;
  double target_height = 0.10;      // m the look-at point sits above each target
  int start_position = 1;           // pepper_*: which of the three start positions
  double start_spread_deg = 40.0;   // pepper_*: azimuth between neighbouring start positions (deg)
  double travel = 0.15;             // pepper_*: length of each straight handheld leg (m)
  int views_between = 0;            // vinum_scan15: extra views interpolated between poses
  int zigzag_rows = 4;              // zigzag: number of passes
  double sweep_margin = 0.15;       // zigzag, row_sweep: reach beyond the outermost targets (m)
  double shake_m = 0.0;             // hand shake: translation std per axis (m)
  double shake_deg = 0.0;           // hand shake: rotation std per axis (deg)
  std::string file;                 // file: TUM pose list "t tx ty tz qx qy qz qw"

  template <class A>
  void Visit(A& a) {
    Choices types{};
    types.values = TrajectoryTypeNames();
    a("type", type, "trajectory shape", types);
    a("target", target, "what the camera looks at",
      Choices{"regions", "region", "organ", "plant", "point"});
    a("target_id", target_id, "region or organ id (target: region | organ)", Range{0, 1000000});
    a("target_point", target_point, "world point [x, y, z] (target: point) (m)", Range{-100.0, 100.0});
    a("distance", distance, "camera distance to the target (m)", Range{0.05, 5.0});
    a("speed", speed, "camera speed along continuous paths (m/s)", Range{0.001, 10.0});
    a("frame_rate", frame_rate, "images per second", Range{0.01, 1000.0});
    a("views_per_region", views_per_region, "region_arc: views per target", Range{1, 200});
    a("arc_deg", arc_deg, "region_arc: horizontal sweep; vinum_scan15: yaw sweep (deg)", Range{0.0, 180.0});
    a("elevation_deg", elevation_deg, "camera elevation above the target (deg)", Range{-80.0, 80.0});
    a("elevation_sweep_deg", elevation_sweep_deg,
      "region_arc: elevation change along the arc; vinum_scan15: pitch between the rows (deg)",
      Range{0.0, 90.0});
    a("target_height", target_height, "look-at point above the target (m)", Range{-1.0, 1.0});
    a("start_position", start_position, "pepper_*: start position (1, 2 or 3)", Range{1, 3});
    a("start_spread_deg", start_spread_deg, "pepper_*: azimuth between start positions (deg)",
      Range{0.0, 80.0});
    a("travel", travel, "pepper_*: length of each handheld leg (m)", Range{0.0, 2.0});
    a("views_between", views_between, "vinum_scan15: views interpolated between poses", Range{0, 100});
    a("zigzag_rows", zigzag_rows, "zigzag: number of passes", Range{1, 50});
    a("sweep_margin", sweep_margin, "zigzag, row_sweep: reach beyond the outermost targets (m)",
      Range{0.0, 10.0});
    a("shake_m", shake_m, "hand shake: translation std per axis (m)", Range{0.0, 0.1});
    a("shake_deg", shake_deg, "hand shake: rotation std per axis (deg)", Range{0.0, 10.0});
    a("file", file, "file: TUM pose list (t tx ty tz qx qy qz qw), relative to the working folder");
  }
  // Cross-field checks (InputError naming the fields): views must stay short
  // of the zenith, where "up" is undefined; `file` needs a file.
  void Validate() const;
};

struct TimedPose {
  double t = 0.0;  // s
  Pose X_WC = Pose::Identity();
};

// The target points of `params.target` on `plant` (InputError naming
// trajectory.target_id when the region or organ does not exist); none for
// a `file` trajectory, whose poses are given.
std::vector<Vec3> TrajectoryTargets(const TrajectoryParams& params, const plants::PlantModel& plant);

// Poses for all targets, from the robot side (+y) of the row. Hand shake
// draws from `rng`.
std::vector<TimedPose> MakeTrajectory(const TrajectoryParams& params,
                                      const std::vector<Vec3>& targets, Rng& rng);
inline std::vector<TimedPose> MakeTrajectory(const TrajectoryParams& params,
                                             const std::vector<Vec3>& targets, Rng&& rng) {
  return MakeTrajectory(params, targets, rng);
}
// Without hand shake (InputError naming shake_m / shake_deg when set).
std::vector<TimedPose> MakeTrajectory(const TrajectoryParams& params,
                                      const std::vector<Vec3>& targets);
// The targets of `plant` by TrajectoryTargets, then the poses.
std::vector<TimedPose> MakeTrajectory(const TrajectoryParams& params,
                                      const plants::PlantModel& plant, Rng& rng);

}  // namespace pb::sim
