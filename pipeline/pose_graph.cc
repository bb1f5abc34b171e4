#include "pipeline/pose_graph.h"

#include <ceres/ceres.h>

#include <Eigen/Geometry>

#include "core/error.h"

namespace pb::pipeline {
namespace {

// Error of the relative pose of b in a against its measurement, each part
// divided by its standard deviation: translation (3) and twice the vector
// part of the rotation error quaternion (3, the small-angle rotation vector).
struct RelativePoseError {
  RelativePoseError(const Pose& T_ab, double sigma_m, double sigma_rad)
      : p_ab(T_ab.translation()), q_ab(T_ab.rotation()), w_m(1.0 / sigma_m), w_rad(1.0 / sigma_rad) {}

  template <typename T>
  bool operator()(const T* pa, const T* qa, const T* pb, const T* qb, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p_a(pa), p_b(pb);
    const Eigen::Map<const Eigen::Quaternion<T>> q_a(qa), q_b(qb);
    const Eigen::Quaternion<T> q_a_inv = q_a.conjugate();
    const Eigen::Quaternion<T> q_est = q_a_inv * q_b;
    const Eigen::Matrix<T, 3, 1> p_est = q_a_inv * (p_b - p_a);
    const Eigen::Quaternion<T> dq = q_ab.template cast<T>() * q_est.conjugate();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r.template head<3>() = (p_est - p_ab.template cast<T>()) * T(w_m);
    r.template tail<3>() = T(2.0) * dq.vec() * T(w_rad);
    return true;
  }

  Vec3 p_ab;
  Eigen::Quaterniond q_ab;
  double w_m, w_rad;
};

}  // namespace

PoseGraphResult OptimizePoseGraph(const std::vector<Pose>& initial, const std::vector<PoseGraphEdge>& edges,
                                  const PoseGraphParams& params) {
  PoseGraphResult out;
  out.X_WC = initial;
  if (initial.size() < 2 || edges.empty()) {
    out.usable = true;
    return out;
  }
  std::vector<Vec3> p(initial.size());
  std::vector<Eigen::Quaterniond> q(initial.size());
  for (size_t i = 0; i < initial.size(); ++i) {
    p[i] = initial[i].translation();
    q[i] = Eigen::Quaterniond(initial[i].rotation()).normalized();
  }
  ceres::Problem problem;
  ceres::Manifold* quaternion = new ceres::EigenQuaternionManifold;  // owned by the problem
  for (const PoseGraphEdge& e : edges) {
    PB_CHECK(e.from >= 0 && e.to >= 0 && size_t(e.from) < initial.size() && size_t(e.to) < initial.size() &&
                 e.from != e.to,
             "pose graph edge between unknown or equal vertices");
    PB_CHECK(e.sigma_m > 0 && e.sigma_rad > 0, "pose graph edge standard deviations must be positive");
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseError, 6, 3, 4, 3, 4>(
        new RelativePoseError(e.T_from_to, e.sigma_m, e.sigma_rad));
    problem.AddResidualBlock(cost, new ceres::HuberLoss(params.huber_sigmas), p[e.from].data(),
                             q[e.from].coeffs().data(), p[e.to].data(), q[e.to].coeffs().data());
  }
  for (size_t i = 0; i < initial.size(); ++i) {
    if (!problem.HasParameterBlock(p[i].data())) continue;
    problem.SetManifold(q[i].coeffs().data(), quaternion);
  }
  if (problem.HasParameterBlock(p[0].data())) {
    problem.SetParameterBlockConstant(p[0].data());
    problem.SetParameterBlockConstant(q[0].coeffs().data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = params.max_iterations;
  options.num_threads = 1;  // results must not depend on scheduling
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.iterations = int(summary.iterations.size());
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.report = summary.BriefReport();
  out.usable = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
  if (!out.usable) return out;
  for (size_t i = 0; i < initial.size(); ++i) {
    Pose X = Pose::Identity();
    X.linear() = q[i].normalized().toRotationMatrix();
    X.translation() = p[i];
    if (!X.matrix().allFinite()) {
      out.usable = false;
      out.X_WC = initial;
      return out;
    }
    out.X_WC[i] = X;
  }
  return out;
}

}  // namespace pb::pipeline
