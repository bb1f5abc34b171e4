#include "sim/arm/reachability.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "core/classes.h"
#include "core/error.h"
#include "plants/organ_axis.h"

namespace pb::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kLinkMargin = 0.1;  // m, beyond any link's or the shear's half width
double Rad(double deg) { return deg * kPi / 180.0; }

// Stages an approach can fail at, furthest last.
enum Stage { kIk = 1, kCollision = 2, kApproach = 3 };

Pose BasePose(double x, double y, double z, double yaw_deg) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(Rad(yaw_deg), Vec3::UnitZ()).toRotationMatrix();
  X.translation() = Vec3(x, y, z);
  return X;
}

// Instances of the cut branch in the blade slot: the organ and the nodes on it.
std::vector<uint16_t> SlotInstances(const plants::PlantModel& truth, int organ) {
  std::vector<uint16_t> out;
  if (organ < 0 || organ >= int(truth.organs.size())) return out;
  out.push_back(uint16_t(organ + 1));
  for (const plants::Organ& o : truth.organs)
    if (o.parent == organ && o.cls == SemanticClass::kNode) out.push_back(uint16_t(o.id + 1));
  return out;
}

struct NearestOrgan {
  int organ = -1;
  double radius = 0.0;  // at the nearest point
};

// The true woody organ whose surface is nearest to `p` (where a proposed cut
// would close the shear).
NearestOrgan FindNearestOrgan(const plants::PlantModel& truth, const Vec3& p) {
  NearestOrgan best;
  double best_gap = std::numeric_limits<double>::infinity();
  for (const plants::Organ& o : truth.organs) {
    if (o.skeleton.size() < 2) continue;
    const plants::OrganProjection at = plants::ProjectOntoOrgan(o, p);
    if (at.distance - at.radius < best_gap) {
      best_gap = at.distance - at.radius;
      best = {o.id, at.radius};
    }
  }
  return best;
}

// Blade normals: the branch axis, then `count` tilted by `tilt` around it.
std::vector<Vec3> BladeNormals(const Vec3& axis, double tilt, int count) {
  std::vector<Vec3> out{axis};
  if (tilt <= 0.0) return out;
  const Vec3 u = AnyPerpendicular(axis);
  for (int k = 0; k < count; ++k) {
    const Vec3 about = Eigen::AngleAxisd(2 * kPi * k / count, axis) * u;
    out.push_back(Eigen::AngleAxisd(tilt, about) * axis);
  }
  return out;
}

// Rolls in (-90, 90) deg from facing the robot, nearest first: 0, +s, -s, ...
std::vector<double> Rolls(double step) {
  std::vector<double> out{0.0};
  for (int k = 1; k * step < 90.0 - 1e-9; ++k) {
    out.push_back(Rad(k * step));
    out.push_back(-Rad(k * step));
  }
  return out;
}

}  // namespace

void ArmParams::Validate() const {
  if (base.size() != 4)
    throw InputError("base: expected [x, y, z, yaw_deg], got " + std::to_string(base.size()) + " values");
  if (ik_tolerance_m > 0.5 * opening_m)
    throw InputError("ik_tolerance_m (" + FormatNumber(ik_tolerance_m) + ") must be below half of opening_m (" +
                     FormatNumber(opening_m) + ")");
}

IkParams ArmParams::ik() const {
  IkParams p;
  p.tolerance_m = ik_tolerance_m;
  p.tolerance_rad = Rad(ik_tolerance_deg);
  p.iterations = ik_iterations;
  p.restarts = ik_restarts;
  return p;
}

ShearGeometry ArmParams::shear() const {
  ShearGeometry s;
  s.opening = opening_m;
  return s;
}

Json CutReachToJson(const CutReach& r) {
  Json j;
  j["reachable"] = r.reachable;
  j["reason"] = r.reason;
  if (r.reason.rfind("collision_", 0) == 0) j["blocking_organ"] = r.blocking_organ;
  j["index"] = r.index;
  j["samples"] = r.samples;
  j["successes"] = r.successes;
  const Vec3 b = r.X_WB.translation();
  j["base"] = {b.x(), b.y(), b.z()};
  if (r.reachable) {
    j["joints"] = std::vector<double>(r.q.data(), r.q.data() + r.q.size());
    j["joints_precut"] = std::vector<double>(r.q_precut.data(), r.q_precut.data() + r.q_precut.size());
    j["approach"] = {r.approach.x(), r.approach.y(), r.approach.z()};
    const Vec3 n = r.X_WT.linear().col(0);
    j["blade_normal"] = {n.x(), n.y(), n.z()};
  }
  return j;
}

Reachability::Reachability(const ArmParams& params, const Scene& scene, const plants::PlantModel& truth)
    : params_(params), truth_(truth) {
  PB_CHECK(params.enabled(), "reachability needs an arm model");
  arm_ = std::make_unique<ArmKinematics>(params.model, params.shear());
  const double yaw = params.base[3];
  if (params.placement == "per_region")
    for (const auto& region : truth.regions)
      stops_.push_back(BasePose(region.anchor.x(), region.anchor.y() + params.region_offset_m,
                                params.region_height_m, yaw));
  // What the arm can touch from its bases: the shoulder's reach plus the
  // shoulder's offset, the thickest link and the clearance.
  const double radius = arm_->shoulder().norm() + arm_->reach() + kLinkMargin + params.clearance_m;
  Workspace workspace;
  for (const Pose& X_WB : stops_) workspace.emplace_back(X_WB.translation().x(), X_WB.translation().y(),
                                                         X_WB.translation().z(), radius);
  if (stops_.empty()) {
    const Vec3 b = BaseFor(Vec3::Zero()).translation();
    workspace.emplace_back(b.x(), b.y(), b.z(), radius);
  }
  world_ = std::make_unique<CollisionWorld>(scene, workspace);
}

Reachability::~Reachability() = default;

Pose Reachability::BaseFor(const Vec3& p_W) const {
  if (stops_.empty()) return BasePose(params_.base[0], params_.base[1], params_.base[2], params_.base[3]);
  const Pose* best = &stops_.front();
  for (const Pose& s : stops_)
    if ((s.translation() - p_W).norm() < (best->translation() - p_W).norm()) best = &s;
  return *best;
}

CutReach Reachability::Evaluate(const agronomy::Cut& cut, bool true_cut, Rng& rng) const {
  CutReach out;
  out.X_WB = BaseFor(cut.position);
  // The branch the shear closes on: its diameter decides whether it fits.
  int organ = cut.organ;
  double diameter = cut.diameter;
  if (!true_cut) {
    const NearestOrgan near = FindNearestOrgan(truth_, cut.position);
    organ = near.organ;
    diameter = 2 * near.radius;
  }
  const std::vector<Vec3> normals =
      BladeNormals(cut.axis.normalized(), Rad(params_.tilt_deg), params_.tilt_count);
  const std::vector<double> rolls = Rolls(params_.roll_step_deg);
  out.samples = int(normals.size() * rolls.size());
  if (diameter >= params_.opening_m) {
    out.reason = kReasonBladeTooSmall;
    return out;
  }
  const Pose X_BW = out.X_WB.inverse();
  const IkParams ik = params_.ik();
  const Vec3 p_B = X_BW * cut.position;
  const IkResult at_point = arm_->SolvePositionIk(p_B, arm_->home(), ik, rng);
  if (!at_point.ok) {
    out.reason = kReasonOutOfReach;
    return out;
  }
  const std::vector<uint16_t> slot = SlotInstances(truth_, organ);
  const Vec3 to_robot = out.X_WB.translation() - cut.position;
  JointVector seed = at_point.q;
  int furthest = 0;
  std::map<std::string, int> collisions;
  std::vector<std::string> collision_order;
  std::map<std::string, std::map<int, int>> blockers;  // class -> organ -> count
  auto collide = [&](const JointVector& q) {
    return world_->Check(arm_->Shapes(q), out.X_WB, params_.clearance_m, slot);
  };
  for (const Vec3& n : normals) {
    // Facing the robot: the direction to the base in the blade plane.
    Vec3 face = to_robot - to_robot.dot(n) * n;
    face = face.norm() > 1e-9 ? Vec3(face.normalized()) : AnyPerpendicular(n);
    for (double roll : rolls) {
      const Vec3 d = -(Eigen::AngleAxisd(roll, n) * face);  // travel into the branch
      Pose X_WT = Pose::Identity();
      X_WT.linear().col(0) = n;
      X_WT.linear().col(1) = d.cross(n);
      X_WT.linear().col(2) = d;
      X_WT.translation() = cut.position;
      const IkResult final_ik = arm_->SolveIk(X_BW * X_WT, seed, ik, rng);
      if (!final_ik.ok) {
        furthest = std::max(furthest, int(kIk));
        continue;
      }
      seed = final_ik.q;
      const CollisionHit hit = collide(final_ik.q);
      if (hit.hit) {
        if (furthest <= kCollision) {
          if (furthest < kCollision) {
            collisions.clear();
            collision_order.clear();
            blockers.clear();
          }
          furthest = kCollision;
          if (collisions[hit.name]++ == 0) collision_order.push_back(hit.name);
          ++blockers[hit.name][int(hit.instance) - 1];
        }
        continue;
      }
      // Back out along the approach to the pre-cut pose, checking each step.
      bool clear = true;
      JointVector q = final_ik.q;
      for (int k = 1; k <= params_.path_steps && clear; ++k) {
        Pose X_step = X_WT;
        X_step.translation() -= params_.approach_m * double(k) / params_.path_steps * d;
        const IkResult step = arm_->SolveIk(X_BW * X_step, q, ik, rng);
        clear = step.ok && !collide(step.q).hit;
        q = step.q;
      }
      if (!clear) {
        furthest = std::max(furthest, int(kApproach));
        continue;
      }
      if (out.successes++ == 0) {
        out.q = final_ik.q;
        out.q_precut = q;
        out.X_WT = X_WT;
        out.approach = d;
      }
    }
  }
  out.index = out.samples > 0 ? double(out.successes) / out.samples : 0.0;
  out.reachable = out.successes > 0;
  if (!out.reachable) {
    if (furthest == kApproach) {
      out.reason = kReasonApproachBlocked;
    } else if (furthest == kCollision) {
      std::string top = collision_order.front();
      for (const std::string& c : collision_order)
        if (collisions[c] > collisions[top]) top = c;
      out.reason = "collision_" + top;
      int most = 0;
      for (const auto& [organ, count] : blockers[top])
        if (count > most) most = count, out.blocking_organ = organ;
    } else {
      out.reason = kReasonJointLimits;
    }
  }
  return out;
}

std::vector<CutReach> Reachability::EvaluateAll(const std::vector<agronomy::Cut>& cuts, bool true_cuts,
                                                Rng& rng) const {
  std::vector<CutReach> out;
  out.reserve(cuts.size());
  for (size_t k = 0; k < cuts.size(); ++k) {
    Rng cut_rng = rng.Fork("cut_" + std::to_string(k));
    out.push_back(Evaluate(cuts[k], true_cuts, cut_rng));
  }
  return out;
}

Scene ArmScene(const ArmKinematics& arm, const JointVector& q, const Pose& X_WB, uint8_t cls) {
  Scene scene;
  for (const ArmShape& s : arm.Shapes(q)) {
    const Pose X_WS = X_WB * s.X_BS;
    if (s.kind == ArmShape::Kind::kCapsule) {
      Tube t;
      const Vec3 a = X_WS * Vec3(0, 0, -s.half_length), b = X_WS * Vec3(0, 0, s.half_length);
      t.points.emplace_back(float(a.x()), float(a.y()), float(a.z()), float(s.radius));
      t.points.emplace_back(float(b.x()), float(b.y()), float(b.z()), float(s.radius));
      t.cls = cls;
      scene.tubes.push_back(std::move(t));
      continue;
    }
    Mesh m;
    m.cls = cls;
    for (int k = 0; k < 8; ++k) {
      const Vec3 corner((k & 1 ? 1 : -1) * s.half_extents.x(), (k & 2 ? 1 : -1) * s.half_extents.y(),
                        (k & 4 ? 1 : -1) * s.half_extents.z());
      m.vertices.push_back((X_WS * corner).cast<float>());
    }
    // Two triangles per face of the box (corner bit k: x=1, y=2, z=4).
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
      m.triangles.emplace_back(f[0], f[1], f[2]);
      m.triangles.emplace_back(f[0], f[2], f[3]);
    }
    scene.meshes.push_back(std::move(m));
  }
  return scene;
}

}  // namespace pb::sim
