// An arm's kinematics through MuJoCo 2.2.2 (forward kinematics and site
// Jacobians of the MJCF of arm_model.h) and damped least-squares IK with
// joint limits and seeded restarts (REFERENCE.md section 3). Poses are in
// the arm's base frame B. MuJoCo stays inside arm_kinematics.cc.
#pragma once

#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry.h"
#include "core/rng.h"
#include "sim/arm/arm_model.h"

namespace pb::sim {

using JointVector = Eigen::VectorXd;

// A collision shape of the arm, posed in the base frame: a capsule (radius,
// half_length along the shape's z) or a box (half extents).
struct ArmShape {
  enum class Kind { kCapsule, kBox } kind = Kind::kCapsule;
  Vec3 half_extents = Vec3::Zero();  // box
  double radius = 0.0, half_length = 0.0;  // capsule
  Pose X_BS = Pose::Identity();
  bool base = false;  // the base link: mounted on the platform, never checked
  bool jaw = false;   // a jaw of the shear: the cut branch may sit against it
};

struct IkParams {
  double tolerance_m = 1e-4;     // position error accepted
  double tolerance_rad = 0.05 * std::numbers::pi / 180.0;  // orientation error accepted
  double rotation_weight = 0.2;  // m per rad in err = |e_pos| + w |e_rot|
  int iterations = 200;          // per start
  int restarts = 8;              // random starts after the seed
};

struct IkResult {
  bool ok = false;
  JointVector q;            // the best solution found, within the limits
  double position_error = 0.0;  // m
  double rotation_error = 0.0;  // rad
  int starts = 0;               // starts tried
};

class ArmKinematics {
 public:
  // InputError for an unknown model.
  ArmKinematics(const std::string& model, const ShearGeometry& shear);
  ~ArmKinematics();
  ArmKinematics(const ArmKinematics&) = delete;
  ArmKinematics& operator=(const ArmKinematics&) = delete;

  int dof() const;
  const JointVector& lower() const;  // -inf for continuous joints
  const JointVector& upper() const;
  const JointVector& home() const;  // the first IK start
  // Upper bound on the tool's distance from the shoulder (joint 2's frame
  // at the home pose, in the base frame): the sum of the link lengths.
  double reach() const;
  const Vec3& shoulder() const;
  const std::string& mjcf() const;
  const ShearGeometry& shear() const;

  Pose ToolPose(const JointVector& q) const;    // X_BT, site "tool"
  Pose FlangePose(const JointVector& q) const;  // X_BF, site "flange"
  // Every link and shear geom at q.
  std::vector<ArmShape> Shapes(const JointVector& q) const;

  // Joints putting the tool at X_BT: damped least squares from `seed`, then
  // from `params.restarts` random in-limit starts drawn from `rng`. Joint
  // values stay inside the limits; continuous joints are wrapped to
  // [-pi, pi].
  IkResult SolveIk(const Pose& X_BT, const JointVector& seed, const IkParams& params, Rng& rng) const;
  // The same for the tool's position alone, any orientation: whether the
  // point is within the arm's reach at all.
  IkResult SolvePositionIk(const Vec3& p_BT, const JointVector& seed, const IkParams& params, Rng& rng) const;
  // A random joint vector inside the limits (continuous joints in [-pi, pi]).
  JointVector RandomJoints(Rng& rng) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pb::sim
