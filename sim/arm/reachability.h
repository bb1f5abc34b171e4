// Arm reachability of cuts (issue 12): for a cut, the blade plane is
// perpendicular to the branch axis at the cut point; approaches are sampled
// as rolls about the branch axis (from the robot's side) and tilts of the
// blade normal in a cone; an approach works when the arm reaches the cut
// pose and a pre-cut pose `approach_m` back within its joint limits, and the
// final pose and the straight path in are collision-free with
// `clearance_m` to everything but the cut branch inside the blade slot.
// The reachability index is the share of sampled approaches that work
// (Zacharias 2007). Collision is always checked against the true scene.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "core/rng.h"
#include "plants/agronomy/plant_graph.h"
#include "plants/plant_model.h"
#include "sim/arm/arm_kinematics.h"
#include "sim/arm/collision_world.h"
#include "sim/scene.h"

namespace pb::sim {

// The `arm.*` block.
struct ArmParams {
  std::string model = "none";  // gen3 | ur5e | none (no reachability)
  // fixed: one base pose for the episode, [x, y, z, yaw_deg] in the world
  // (yaw about z; the arm's base x then points along yaw).
  std::vector<double> base = {0.0, 0.45, 0.70, -90.0};
  // fixed | per_region: a platform stops in front of each pruning region,
  // its base `region_offset_m` from the region's anchor toward the robot's
  // side (+y) at `region_height_m` above the ground, yawed as `base`; each
  // cut is made from the stop nearest to it.
  std::string placement = "fixed";
  double region_offset_m = 0.45;
  double region_height_m = 0.75;
  double approach_m = 0.10;    // pre-cut pose this far back along the approach
  double clearance_m = 0.005;  // least distance from arm and shear to any obstacle
  double roll_step_deg = 30.0;  // approach rolls about the branch axis, within +-90 deg of facing the robot
  double tilt_deg = 20.0;       // tilt of the blade normal off the branch axis
  int tilt_count = 4;           // tilted normals around the axis (besides the untilted one)
  int path_steps = 3;           // poses checked along the straight approach (after the pre-cut pose)
  double opening_m = 0.020;     // shear opening: the thickest branch it can cut
  // IK acceptance and effort; the defaults are IkParams'.
  double ik_tolerance_m = IkParams{}.tolerance_m;
  double ik_tolerance_deg = 0.05;  // IkParams' tolerance_rad
  int ik_iterations = IkParams{}.iterations;
  int ik_restarts = IkParams{}.restarts;

  template <class A>
  void Visit(A& a) {
    a("model", model, "robot arm (none: no reachability)", Choices{"none", "gen3", "ur5e"});
    a("base", base, "fixed base pose [x, y, z, yaw_deg] in the world (m, deg)", Range{-1000.0, 1000.0});
    a("placement", placement, "fixed: the base above; per_region: a platform stop in front of each region",
      Choices{"fixed", "per_region"});
    a("region_offset_m", region_offset_m, "per_region: base distance from a region's anchor toward +y (m)",
      Range{0.0, 5.0});
    a("region_height_m", region_height_m, "per_region: base height above the ground (m)", Range{0.0, 5.0});
    a("approach_m", approach_m, "pre-cut distance back along the approach (m)", Range{0.0, 1.0});
    a("clearance_m", clearance_m, "least distance of arm and shear to obstacles (m)", Range{0.0, 0.2});
    a("roll_step_deg", roll_step_deg, "step of the approach rolls about the branch axis (deg)", Range{1.0, 90.0});
    a("tilt_deg", tilt_deg, "tilt of the blade normal off the branch axis (deg)", Range{0.0, 60.0});
    a("tilt_count", tilt_count, "tilted blade normals around the branch axis", Range{0, 32});
    a("path_steps", path_steps, "poses checked along the straight approach", Range{1, 50});
    a("opening_m", opening_m, "shear opening: thickest branch it cuts (m)", Range{0.001, 0.1});
    a("ik_tolerance_m", ik_tolerance_m, "IK position tolerance (m)", Range{1e-7, 0.01});
    a("ik_tolerance_deg", ik_tolerance_deg, "IK orientation tolerance (deg)", Range{1e-5, 5.0});
    a("ik_iterations", ik_iterations, "IK iterations per start", Range{1, 10000});
    a("ik_restarts", ik_restarts, "IK random restarts after the seeded start", Range{0, 100});
  }
  // Cross-field checks (InputError naming the key).
  void Validate() const;
  bool enabled() const { return model != "none"; }
  IkParams ik() const;
  ShearGeometry shear() const;
};

// The reasons a cut is not reachable, in the order they are decided.
inline constexpr const char* kReasonBladeTooSmall = "blade_too_small";
inline constexpr const char* kReasonOutOfReach = "out_of_reach";
inline constexpr const char* kReasonJointLimits = "joint_limits";
inline constexpr const char* kReasonApproachBlocked = "approach_blocked";
// Collisions: "collision_" + CollisionHit::name.

struct CutReach {
  bool reachable = false;
  // Empty when reachable; else the reason of the approaches that got
  // furthest (joint_limits < collision_<class> < approach_blocked), the
  // most frequent collision class among those.
  std::string reason;
  // With a collision_<class> reason: the true organ that blocked most often
  // (-1 for the trellis, the ground, neighbours); it may be the cut branch
  // itself, bending into the shear's body.
  int blocking_organ = -1;
  int samples = 0;     // approaches sampled
  int successes = 0;   // approaches that work
  double index = 0.0;  // successes / samples
  Pose X_WB = Pose::Identity();  // the base the cut is made from
  // The chosen approach (the working one nearest to facing the robot with
  // an untilted blade); unset when unreachable.
  JointVector q;        // joints at the cut
  JointVector q_precut;  // joints at the pre-cut pose
  Pose X_WT = Pose::Identity();  // tool at the cut: z the approach, x the blade normal
  Vec3 approach = Vec3::Zero();
};

Json CutReachToJson(const CutReach& r);

class Reachability {
 public:
  // The arm of `params` (enabled) in the true scene of `truth` (its regions
  // place per_region stops).
  Reachability(const ArmParams& params, const Scene& scene, const plants::PlantModel& truth);
  ~Reachability();

  // One cut, planned from the cut's own position and axis. `true_cut`:
  // the cut is the truth's (its organ is the cut branch); otherwise the
  // true organ nearest to the point is. Draws only from `rng`.
  CutReach Evaluate(const agronomy::Cut& cut, bool true_cut, Rng& rng) const;
  // Every cut, cut k from rng.Fork("cut_<k>").
  std::vector<CutReach> EvaluateAll(const std::vector<agronomy::Cut>& cuts, bool true_cuts, Rng& rng) const;

  // The base the cut at `p_W` is made from.
  Pose BaseFor(const Vec3& p_W) const;
  const ArmKinematics& kinematics() const { return *arm_; }
  const ArmParams& params() const { return params_; }

 private:
  ArmParams params_;
  const plants::PlantModel& truth_;
  std::unique_ptr<ArmKinematics> arm_;
  std::unique_ptr<CollisionWorld> world_;
  std::vector<Pose> stops_;  // per_region
};

// The arm's shapes at q, placed at X_WB, as scene primitives (capsules as
// two-point tubes, boxes as meshes) of class `cls`, for rendering.
Scene ArmScene(const ArmKinematics& arm, const JointVector& q, const Pose& X_WB, uint8_t cls);

}  // namespace pb::sim
