// The arms (issue 12): MJCF kinematics against the published tables, IK,
// and the reachability verdicts of small hand-made scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/classes.h"
#include "core/config.h"
#include "core/rng.h"
#include "sim/arm/arm_kinematics.h"
#include "sim/arm/reachability.h"
#include "sim/scene.h"

namespace pb::sim {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Isometry3d Trans(double x, double y, double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}
Eigen::Isometry3d Rot(const Vec3& axis, double angle) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(angle, axis));
}
// URDF origin: translation, then R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d Origin(double x, double y, double z, double roll, double pitch, double yaw) {
  return Trans(x, y, z) * Rot(Vec3::UnitZ(), yaw) * Rot(Vec3::UnitY(), pitch) * Rot(Vec3::UnitX(), roll);
}

// The Gen3 flange from REFERENCE.md's joint table, independently of the MJCF.
Eigen::Isometry3d Gen3Flange(const JointVector& q) {
  const double t[8][6] = {{0, 0, 0.15643, kPi, 0, 0},          {0, 0.005375, -0.12838, kPi / 2, 0, 0},
                          {0, -0.21038, -0.006375, -kPi / 2, 0, 0}, {0, 0.006375, -0.21038, kPi / 2, 0, 0},
                          {0, -0.20843, -0.006375, -kPi / 2, 0, 0}, {0, 0.00017505, -0.10593, kPi / 2, 0, 0},
                          {0, -0.10593, -0.00017505, -kPi / 2, 0, 0}, {0, 0, -0.061525, kPi, 0, 0}};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int j = 0; j < 7; ++j) X = X * Origin(t[j][0], t[j][1], t[j][2], t[j][3], t[j][4], t[j][5]) * Rot(Vec3::UnitZ(), q[j]);
  return X * Origin(t[7][0], t[7][1], t[7][2], t[7][3], t[7][4], t[7][5]);
}

// The UR5e flange from its standard DH parameters.
Eigen::Isometry3d Ur5eFlange(const JointVector& q) {
  const double d[6] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  const double a[6] = {0, -0.425, -0.3922, 0, 0, 0};
  const double alpha[6] = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i)
    X = X * Rot(Vec3::UnitZ(), q[i]) * Trans(0, 0, d[i]) * Trans(a[i], 0, 0) * Rot(Vec3::UnitX(), alpha[i]);
  return X;
}

TEST(ArmKinematics, ForwardKinematicsMatchesThePublishedTables) {
  for (const std::string model : {"gen3", "ur5e"}) {
    const ArmKinematics arm(model, ShearGeometry{});
    ASSERT_EQ(arm.dof(), model == "gen3" ? 7 : 6);
    Rng rng(7);
    for (int k = 0; k < 200; ++k) {
      const JointVector q = arm.RandomJoints(rng);
      const Eigen::Isometry3d expected = model == "gen3" ? Gen3Flange(q) : Ur5eFlange(q);
      const Pose X = arm.FlangePose(q);
      EXPECT_LT((X.translation() - expected.translation()).norm(), 1e-6) << model << " sample " << k;
      EXPECT_LT(RotationAngle(X.linear(), expected.linear()), 1e-6) << model << " sample " << k;
    }
  }
}

TEST(ArmKinematics, ReachMatchesTheDataSheets) {
  // Gen3: 902 mm from the shoulder to the flange, plus the shear.
  const ShearGeometry shear;
  const ArmKinematics gen3("gen3", shear);
  EXPECT_NEAR(gen3.reach() - shear.tool_z(), 0.902, 0.01);
}

TEST(ArmKinematics, IkRecoversRandomReachablePosesWithinLimits) {
  for (const std::string model : {"gen3", "ur5e"}) {
    const ArmKinematics arm(model, ShearGeometry{});
    Rng rng(11);
    IkParams params;
    int recovered = 0;
    const int trials = 200;
    for (int k = 0; k < trials; ++k) {
      const JointVector q = arm.RandomJoints(rng);
      const Pose target = arm.ToolPose(q);
      const IkResult r = arm.SolveIk(target, arm.home(), params, rng);
      const Pose got = arm.ToolPose(r.q);
      const bool ok = (got.translation() - target.translation()).norm() < 1e-3 &&
                      RotationAngle(got.linear(), target.linear()) < kPi / 180.0;
      recovered += ok;
      EXPECT_EQ(ok, r.ok) << model << " sample " << k << ": the verdict must match the pose reached";
      for (int j = 0; j < arm.dof(); ++j) {
        EXPECT_GE(r.q[j], std::max(arm.lower()[j], -2 * kPi)) << model << " joint " << j;
        EXPECT_LE(r.q[j], std::min(arm.upper()[j], 2 * kPi)) << model << " joint " << j;
      }
    }
    EXPECT_GE(recovered, int(0.99 * trials)) << model;
  }
}

// A horizontal cane along x at height 1 m in front of a Gen3 whose base
// stands at y = 0.5, facing it.
struct CaneScene {
  plants::PlantModel plant;
  Scene scene;
  agronomy::Cut cut;

  explicit CaneScene(double radius = 0.004) {
    plants::Organ cane;
    cane.id = 0;
    cane.cls = SemanticClass::kCane;
    for (int k = 0; k <= 10; ++k) cane.skeleton.emplace_back(-0.25 + 0.05 * k, 0.0, 1.0, radius);
    plant.species = "grapevine";
    plant.organs.push_back(cane);
    Tube t;
    for (const auto& s : cane.skeleton) t.points.push_back(s.cast<float>());
    t.cls = ToId(SemanticClass::kCane);
    t.instance = 1;
    scene.tubes.push_back(t);
    cut.id = 0;
    cut.organ = 0;
    cut.position = Vec3(0.0, 0.0, 1.0);
    cut.axis = Vec3::UnitX();
    cut.diameter = 2 * radius;
  }
  void AddWire(double y, double z) {
    Tube w;
    w.points = {Eigen::Vector4f(-1.0f, float(y), float(z), 0.00125f), Eigen::Vector4f(1.0f, float(y), float(z), 0.00125f)};
    w.cls = ToId(SemanticClass::kWire);
    scene.tubes.push_back(w);
  }
};

ArmParams Gen3InFront() {
  ArmParams p;
  p.model = "gen3";
  p.base = {0.0, 0.5, 0.75, -90.0};
  return p;
}

TEST(Reachability, AFreeCaneInFrontIsReachable) {
  const CaneScene s;
  const Reachability reach(Gen3InFront(), s.scene, s.plant);
  Rng rng(3);
  const CutReach r = reach.Evaluate(s.cut, true, rng);
  EXPECT_TRUE(r.reachable) << r.reason;
  EXPECT_GT(r.index, 0.3);
  EXPECT_EQ(r.samples, 5 * 5);  // untilted + 4 tilts, rolls 0, +-30, +-60
  // The chosen pose puts the tool on the cut with the blade across the branch.
  const Pose X = r.X_WB * reach.kinematics().ToolPose(r.q);
  EXPECT_LT((X.translation() - s.cut.position).norm(), 1e-3);
  EXPECT_GT(std::abs(X.linear().col(0).dot(s.cut.axis)), std::cos(25.0 * kPi / 180.0));
  EXPECT_GT(r.approach.dot(s.cut.position - r.X_WB.translation()), 0.0);  // from the robot's side
}

TEST(Reachability, TargetBeyondReachIsOutOfReach) {
  CaneScene s;
  s.cut.position = Vec3(0.0, -1.5, 1.0);
  const Reachability reach(Gen3InFront(), s.scene, s.plant);
  Rng rng(3);
  const CutReach r = reach.Evaluate(s.cut, true, rng);
  EXPECT_FALSE(r.reachable);
  EXPECT_EQ(r.reason, kReasonOutOfReach);
  EXPECT_EQ(r.index, 0.0);
}

TEST(Reachability, WireAcrossTheApproachBlocksIt) {
  ArmParams p = Gen3InFront();
  p.roll_step_deg = 90;  // the one approach straight from the robot
  p.tilt_count = 0;
  CaneScene free;
  {
    const Reachability reach(p, free.scene, free.plant);
    Rng rng(5);
    EXPECT_TRUE(reach.Evaluate(free.cut, true, rng).reachable);
  }
  CaneScene wired;
  wired.AddWire(0.07, 1.0);  // 7 cm in front of the cane, where the shear's body goes
  const Reachability reach(p, wired.scene, wired.plant);
  Rng rng(5);
  const CutReach r = reach.Evaluate(wired.cut, true, rng);
  EXPECT_FALSE(r.reachable);
  EXPECT_EQ(r.reason, "collision_wire");
}

TEST(Reachability, BranchThickerThanTheOpeningIsBladeTooSmall) {
  const CaneScene s(0.015);  // 30 mm across, the shear opens 20 mm
  const Reachability reach(Gen3InFront(), s.scene, s.plant);
  Rng rng(3);
  const CutReach r = reach.Evaluate(s.cut, true, rng);
  EXPECT_FALSE(r.reachable);
  EXPECT_EQ(r.reason, kReasonBladeTooSmall);
}

TEST(Reachability, SameSeedSameResults) {
  CaneScene s;
  std::vector<agronomy::Cut> cuts;
  for (int k = 0; k < 4; ++k) {
    agronomy::Cut c = s.cut;
    c.position.x() = -0.15 + 0.1 * k;
    cuts.push_back(c);
  }
  const Reachability reach(Gen3InFront(), s.scene, s.plant);
  Rng a(9), b(9);
  const auto ra = reach.EvaluateAll(cuts, true, a);
  const auto rb = reach.EvaluateAll(cuts, true, b);
  ASSERT_EQ(ra.size(), rb.size());
  for (size_t k = 0; k < ra.size(); ++k) {
    EXPECT_EQ(CutReachToJson(ra[k]).dump(), CutReachToJson(rb[k]).dump());
  }
}

struct ArmHolder {
  ArmParams arm;
  template <class A>
  void Visit(A& a) {
    a("arm", arm, "robot arm");
  }
};

// Clearance is a distance: a wire 4 mm from a box counts at 5 mm clearance
// and not at 3 mm, beside a box face and beyond the box's bounding box.
TEST(CollisionWorld, ClearanceIsTheDistanceToTheShape) {
  for (const double gap : {0.004, 0.006}) {
    Scene scene;
    Tube wire;
    wire.points = {Eigen::Vector4f(-1.0f, 0.0f, float(0.02 + gap + 0.001), 0.001f),
                   Eigen::Vector4f(1.0f, 0.0f, float(0.02 + gap + 0.001), 0.001f)};
    wire.cls = ToId(SemanticClass::kWire);
    scene.tubes.push_back(wire);
    const CollisionWorld world(scene);
    ArmShape box;
    box.kind = ArmShape::Kind::kBox;
    box.half_extents = Vec3(0.03, 0.03, 0.02);
    const CollisionHit at5 = world.Check({box}, Pose::Identity(), 0.005, {});
    const CollisionHit at3 = world.Check({box}, Pose::Identity(), 0.003, {});
    EXPECT_EQ(at5.hit, gap < 0.005) << "gap " << gap;
    EXPECT_FALSE(at3.hit) << "gap " << gap;
    if (at5.hit) {
      EXPECT_EQ(at5.name, "wire");
    }
  }
}

// The cut branch may sit against the jaws (in the blade slot), never
// against the shear's body or the links.
TEST(CollisionWorld, TheCutBranchIsExemptOnlyAtTheJaws) {
  Scene scene;
  Tube cane;
  cane.points = {Eigen::Vector4f(-0.2f, 0.0f, 0.022f, 0.004f), Eigen::Vector4f(0.2f, 0.0f, 0.022f, 0.004f)};
  cane.cls = ToId(SemanticClass::kCane);
  cane.instance = 5;
  scene.tubes.push_back(cane);
  const CollisionWorld world(scene);
  ArmShape part;
  part.kind = ArmShape::Kind::kBox;
  part.half_extents = Vec3(0.01, 0.01, 0.02);
  part.jaw = true;
  EXPECT_FALSE(world.Check({part}, Pose::Identity(), 0.005, {5}).hit);
  EXPECT_TRUE(world.Check({part}, Pose::Identity(), 0.005, {6}).hit);
  part.jaw = false;
  const CollisionHit body = world.Check({part}, Pose::Identity(), 0.005, {5});
  EXPECT_TRUE(body.hit);
  EXPECT_EQ(body.name, "cane");
}

TEST(ArmParams, BadValuesNameTheKey) {
  using Holder = ArmHolder;
  auto message = [](const std::vector<std::string>& overrides) -> std::string {
    try {
      LoadConfig<Holder>("", overrides);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({"arm.model=ur10"}).find("arm.model"), std::string::npos);
  EXPECT_NE(message({"arm.placement=moving"}).find("arm.placement"), std::string::npos);
  EXPECT_NE(message({"arm.tilt_deg=90"}).find("arm.tilt_deg"), std::string::npos);
  EXPECT_NE(message({"arm.base=[1, 2]"}).find("arm"), std::string::npos);
  EXPECT_NE(message({"arm.base=[1, 2]"}).find("base"), std::string::npos);
  EXPECT_EQ(message({"arm.model=ur5e", "arm.placement=per_region"}), "");
}

}  // namespace
}  // namespace pb::sim
