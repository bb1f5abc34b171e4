#include "sim/arm/arm_kinematics.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Dense>

#include "core/error.h"
#include "sim/mujoco_load.h"

namespace pb::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxStep = 1.0;  // rad, cap on |dq| per iteration
constexpr double kMinDamping = 1e-6;
constexpr double kMaxDamping = 1e3;  // refused steps raise lambda up to this: give up the start

Pose PoseOf(const mjtNum* pos, const mjtNum* mat) {
  Pose X = Pose::Identity();
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = mat[3 * r + c];  // row-major
  X.linear() = R;
  X.translation() = Vec3(pos[0], pos[1], pos[2]);
  return X;
}

double Wrap(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace

struct ArmKinematics::Impl {
  ShearGeometry shear;
  std::string xml;
  mjModel* m = nullptr;
  mjData* d = nullptr;  // scratch: every query sets qpos first
  int tool = -1, flange = -1;
  JointVector lo, hi, home;
  double reach = 0.0;
  Vec3 shoulder = Vec3::Zero();

  ~Impl() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }

  void Set(const JointVector& q) const {
    PB_CHECK(q.size() == m->nq, "joint vector of the wrong size");
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = q[i];
    mj_kinematics(m, d);
    mj_comPos(m, d);
  }
  Pose Site(int id) const { return PoseOf(d->site_xpos + 3 * id, d->site_xmat + 9 * id); }

  // Continuous joints wrapped to [-pi, pi]; a limited joint whose range
  // spans a full turn (the UR's +-2 pi) first by whole turns into it, so
  // that it never sticks at a limit it could turn past; then clamped.
  JointVector Clamp(JointVector q) const {
    for (int i = 0; i < q.size(); ++i) {
      if (!std::isfinite(lo[i])) {
        q[i] = Wrap(q[i]);
        continue;
      }
      if (hi[i] - lo[i] >= 2 * kPi) {
        while (q[i] > hi[i]) q[i] -= 2 * kPi;
        while (q[i] < lo[i]) q[i] += 2 * kPi;
      }
      q[i] = std::clamp(q[i], lo[i], hi[i]);
    }
    return q;
  }

  // Pose error of the tool at q: position (m) and rotation vector (rad).
  void Error(const Pose& X_BT, bool orientation, const JointVector& q, Vec3* e_pos, Vec3* e_rot) const {
    Set(q);
    const Pose X = Site(tool);
    *e_pos = X_BT.translation() - X.translation();
    *e_rot = Vec3::Zero();
    if (orientation) {
      const Eigen::AngleAxisd diff(X_BT.linear() * X.linear().transpose());
      *e_rot = diff.angle() * diff.axis();
    }
  }

  // One damped least-squares descent from `q`; rows 3..5 (orientation)
  // only when `X_BT` has one to match. dq = J^T (J J^T + lambda I)^-1 e,
  // with the recipe's lambda = 3e-2 far from the target and nearly plain
  // least squares close in; a step that does not lower err is refused and
  // lambda raised (Levenberg-Marquardt), so the descent cannot be thrown
  // about near a singularity (the UR's stretched elbow).
  IkResult Descend(const Pose& X_BT, bool orientation, JointVector q, const IkParams& p) const {
    const int n = m->nv;
    const int rows = orientation ? 6 : 3;
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, n), jacr(3, n);
    Eigen::MatrixXd J(rows, n);
    Eigen::VectorXd e(rows);
    Vec3 e_pos, e_rot;
    Error(X_BT, orientation, q, &e_pos, &e_rot);
    auto weighted = [&](const Vec3& ep, const Vec3& er) { return ep.norm() + p.rotation_weight * er.norm(); };
    double err = weighted(e_pos, e_rot);
    double lambda = err > 0.1 ? 3e-2 : 1e-4;
    IkResult out;
    for (int it = 0; it < p.iterations; ++it) {
      if (e_pos.norm() < p.tolerance_m && e_rot.norm() < p.tolerance_rad) {
        out.ok = true;
        break;
      }
      // The Jacobian at q (Error left the kinematics at q).
      mj_jacSite(m, d, jacp.data(), orientation ? jacr.data() : nullptr, tool);
      J.topRows(3) = jacp;
      e.head<3>() = e_pos;
      if (orientation) {
        J.bottomRows(3) = jacr;
        e.tail<3>() = e_rot;
      }
      const Eigen::MatrixXd A = J * J.transpose() + lambda * Eigen::MatrixXd::Identity(rows, rows);
      Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(e);
      const double step = dq.norm();
      if (step > kMaxStep) dq *= kMaxStep / step;
      const JointVector q_new = Clamp(q + dq);
      Vec3 ep, er;
      Error(X_BT, orientation, q_new, &ep, &er);
      const double err_new = weighted(ep, er);
      if (err_new < err) {
        q = q_new;
        e_pos = ep;
        e_rot = er;
        err = err_new;
        lambda = std::max(kMinDamping, lambda * (err > 0.1 ? 1.0 : 0.3));
      } else {
        lambda *= 4.0;
        if (lambda > kMaxDamping) break;  // no step helps: a local minimum
        Error(X_BT, orientation, q, &e_pos, &e_rot);  // back to q for the Jacobian
      }
    }
    out.q = q;
    out.position_error = e_pos.norm();
    out.rotation_error = e_rot.norm();
    return out;
  }

  IkResult Solve(const Pose& X_BT, bool orientation, const JointVector& seed, const IkParams& p,
                 Rng& rng, const ArmKinematics& self) const {
    IkResult best;
    best.position_error = best.rotation_error = kInf;
    for (int start = 0; start <= p.restarts; ++start) {
      const JointVector q0 = start == 0 ? Clamp(seed) : self.RandomJoints(rng);
      IkResult r = Descend(X_BT, orientation, q0, p);
      r.starts = start + 1;  // starts tried so far
      const bool better = r.ok || r.position_error + p.rotation_weight * r.rotation_error <
                                      best.position_error + p.rotation_weight * best.rotation_error;
      if (better) best = r;
      if (r.ok) break;
    }
    return best;
  }
};

ArmKinematics::ArmKinematics(const std::string& model, const ShearGeometry& shear)
    : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.shear = shear;
  im.xml = ArmMjcf(model, shear);
  im.m = LoadMjcf(im.xml, "prunebench_arm.xml");
  im.d = mj_makeData(im.m);
  PB_CHECK(im.d != nullptr, "mj_makeData failed");
  PB_CHECK(im.m->nq == im.m->nv, "arm joints must all be hinges");
  im.tool = mj_name2id(im.m, mjOBJ_SITE, "tool");
  im.flange = mj_name2id(im.m, mjOBJ_SITE, "flange");
  PB_CHECK(im.tool >= 0 && im.flange >= 0, "arm MJCF lacks its tool or flange site");
  const int n = im.m->nq;
  im.lo.resize(n);
  im.hi.resize(n);
  for (int j = 0; j < n; ++j) {
    const bool limited = im.m->jnt_limited[j];
    im.lo[j] = limited ? im.m->jnt_range[2 * j] : -kInf;
    im.hi[j] = limited ? im.m->jnt_range[2 * j + 1] : kInf;
  }
  const int home = mj_name2id(im.m, mjOBJ_KEY, "home");
  PB_CHECK(home >= 0, "arm MJCF lacks its home keyframe");
  im.home = Eigen::Map<const JointVector>(im.m->key_qpos + home * n, n);
  // Reach from joint 2 on: the lengths of the frames after it plus the tool.
  const int link2 = mj_name2id(im.m, mjOBJ_BODY, "link2");
  PB_CHECK(link2 >= 0, "arm MJCF lacks link2");
  im.Set(JointVector::Zero(n));
  im.shoulder = Vec3(im.d->xpos[3 * link2], im.d->xpos[3 * link2 + 1], im.d->xpos[3 * link2 + 2]);
  for (int b = link2 + 1; b < im.m->nbody; ++b)
    im.reach += Vec3(im.m->body_pos[3 * b], im.m->body_pos[3 * b + 1], im.m->body_pos[3 * b + 2]).norm();
  im.reach += Vec3(im.m->site_pos[3 * im.tool], im.m->site_pos[3 * im.tool + 1], im.m->site_pos[3 * im.tool + 2])
                  .norm();
}

ArmKinematics::~ArmKinematics() = default;

int ArmKinematics::dof() const { return impl_->m->nq; }
const JointVector& ArmKinematics::lower() const { return impl_->lo; }
const JointVector& ArmKinematics::upper() const { return impl_->hi; }
const JointVector& ArmKinematics::home() const { return impl_->home; }
double ArmKinematics::reach() const { return impl_->reach; }
const Vec3& ArmKinematics::shoulder() const { return impl_->shoulder; }
const std::string& ArmKinematics::mjcf() const { return impl_->xml; }
const ShearGeometry& ArmKinematics::shear() const { return impl_->shear; }

Pose ArmKinematics::ToolPose(const JointVector& q) const {
  impl_->Set(q);
  return impl_->Site(impl_->tool);
}

Pose ArmKinematics::FlangePose(const JointVector& q) const {
  impl_->Set(q);
  return impl_->Site(impl_->flange);
}

std::vector<ArmShape> ArmKinematics::Shapes(const JointVector& q) const {
  const Impl& im = *impl_;
  im.Set(q);
  std::vector<ArmShape> out;
  for (int g = 0; g < im.m->ngeom; ++g) {
    ArmShape s;
    s.X_BS = PoseOf(im.d->geom_xpos + 3 * g, im.d->geom_xmat + 9 * g);
    const mjtNum* size = im.m->geom_size + 3 * g;
    if (im.m->geom_type[g] == mjGEOM_BOX) {
      s.kind = ArmShape::Kind::kBox;
      s.half_extents = Vec3(size[0], size[1], size[2]);
    } else {
      PB_CHECK(im.m->geom_type[g] == mjGEOM_CAPSULE, "arm geoms are capsules and boxes");
      s.radius = size[0];
      s.half_length = size[1];
    }
    const char* name = mj_id2name(im.m, mjOBJ_GEOM, g);
    const std::string nm = name ? name : "";
    s.base = nm == "link_0";
    s.jaw = nm.rfind("jaw_", 0) == 0;
    out.push_back(s);
  }
  return out;
}

JointVector ArmKinematics::RandomJoints(Rng& rng) const {
  const Impl& im = *impl_;
  JointVector q(im.m->nq);
  for (int i = 0; i < q.size(); ++i)
    q[i] = std::isfinite(im.lo[i]) ? rng.Uniform(im.lo[i], im.hi[i]) : rng.Uniform(-kPi, kPi);
  return q;
}

IkResult ArmKinematics::SolveIk(const Pose& X_BT, const JointVector& seed, const IkParams& params,
                                Rng& rng) const {
  return impl_->Solve(X_BT, true, seed, params, rng, *this);
}

IkResult ArmKinematics::SolvePositionIk(const Vec3& p_BT, const JointVector& seed, const IkParams& params,
                                        Rng& rng) const {
  Pose X = Pose::Identity();
  X.translation() = p_BT;
  IkResult r = impl_->Solve(X, false, seed, params, rng, *this);
  r.rotation_error = 0.0;
  return r;
}

}  // namespace pb::sim
