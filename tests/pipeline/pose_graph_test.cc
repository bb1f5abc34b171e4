// The pose graph on constructed loops: exact measurements give the truth
// back, odometry with injected drift closed by one loop edge is pulled back
// to the truth, and a wrong loop closure is held off by the robust loss.
#include "pipeline/pose_graph.h"

#include <cmath>

#include <gtest/gtest.h>

namespace pb::pipeline {
namespace {

// A camera going round a plant: n poses on a circle looking inward.
std::vector<Pose> Loop(int n) {
  std::vector<Pose> poses;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    const Vec3 eye(0.4 * std::cos(a), 0.4 * std::sin(a), 1.0 + 0.05 * std::sin(2 * a));
    poses.push_back(LookAt(eye, Vec3(0, 0, 1.0)));
  }
  return poses;
}

Pose Drift(double metres, double rad) {
  Pose d = Pose::Identity();
  d.linear() = Eigen::AngleAxisd(rad, Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix();
  d.translation() = Vec3(metres, 0.5 * metres, 0);
  return d;
}

// Odometry edges k -> k+1, each measurement off by `drift`; initial poses
// are the chained measurements (what dead reckoning would report).
void OdometryGraph(const std::vector<Pose>& truth, const Pose& drift, std::vector<Pose>* initial,
                   std::vector<PoseGraphEdge>* edges) {
  initial->assign(1, truth[0]);
  for (size_t k = 0; k + 1 < truth.size(); ++k) {
    PoseGraphEdge e;
    e.from = int(k);
    e.to = int(k + 1);
    e.T_from_to = truth[k].inverse() * truth[k + 1] * drift;
    edges->push_back(e);
    initial->push_back(initial->back() * e.T_from_to);
  }
}

double WorstPositionError(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i].translation() - b[i].translation()).norm());
  return worst;
}

TEST(PoseGraph, ConsistentMeasurementsGiveTheTruthBack) {
  const std::vector<Pose> truth = Loop(24);
  std::vector<Pose> initial;
  std::vector<PoseGraphEdge> edges;
  OdometryGraph(truth, Pose::Identity(), &initial, &edges);
  // Start from a perturbed guess; the fixed first vertex anchors the world.
  for (size_t k = 1; k < initial.size(); ++k) initial[k] = initial[k] * Drift(0.01, 0.02);
  const PoseGraphResult r = OptimizePoseGraph(initial, edges, {});
  ASSERT_TRUE(r.usable) << r.report;
  EXPECT_LT(WorstPositionError(r.X_WC, truth), 1e-6);
  EXPECT_TRUE(r.X_WC[0].isApprox(truth[0]));
}

TEST(PoseGraph, ALoopClosureRemovesInjectedDrift) {
  const std::vector<Pose> truth = Loop(30);
  std::vector<Pose> initial;
  std::vector<PoseGraphEdge> edges;
  OdometryGraph(truth, Drift(0.0008, 0.002), &initial, &edges);
  // Frame-to-frame odometry is less certain than a loop closure against a
  // frame with a well-known pose.
  for (PoseGraphEdge& e : edges) {
    e.sigma_m = 0.003;
    e.sigma_rad = 0.01;
  }
  const double drift_before = WorstPositionError(initial, truth);
  ASSERT_GT(drift_before, 0.01) << "the injected drift must be visible";
  // The last camera seen again from the first: the true relative pose.
  PoseGraphEdge closure;
  closure.from = 29;
  closure.to = 0;
  closure.T_from_to = truth[29].inverse() * truth[0];
  edges.push_back(closure);
  const PoseGraphResult r = OptimizePoseGraph(initial, edges, {});
  ASSERT_TRUE(r.usable) << r.report;
  EXPECT_LT(r.final_cost, r.initial_cost);
  // The loop closes: the last camera sits where the first one sees it.
  auto closure_error = [&](const std::vector<Pose>& X) {
    return ((X[29].inverse() * X[0]).translation() - closure.T_from_to.translation()).norm();
  };
  EXPECT_LT(closure_error(r.X_WC), 0.1 * closure_error(initial));
  // One closure spreads a systematic drift over the loop rather than
  // removing it: the worst pose, half way round, keeps part of it.
  const double drift_after = WorstPositionError(r.X_WC, truth);
  EXPECT_LT(drift_after, 0.4 * drift_before) << "before " << drift_before << " m, after " << drift_after << " m";
}

TEST(PoseGraph, AWrongLoopClosureIsHeldOffByTheRobustLoss) {
  const std::vector<Pose> truth = Loop(20);
  std::vector<Pose> initial;
  std::vector<PoseGraphEdge> edges;
  OdometryGraph(truth, Pose::Identity(), &initial, &edges);
  PoseGraphEdge wrong;
  wrong.from = 19;
  wrong.to = 0;
  wrong.T_from_to = truth[19].inverse() * truth[0] * Drift(0.10, 0.3);  // 10 cm, 17 deg off
  edges.push_back(wrong);
  PoseGraphParams robust;
  const PoseGraphResult r = OptimizePoseGraph(initial, edges, robust);
  ASSERT_TRUE(r.usable) << r.report;
  PoseGraphParams quadratic;
  quadratic.huber_sigmas = 100.0;
  const PoseGraphResult q = OptimizePoseGraph(initial, edges, quadratic);
  EXPECT_LT(WorstPositionError(r.X_WC, truth), 0.5 * WorstPositionError(q.X_WC, truth));
}

TEST(PoseGraph, NoEdgesKeepTheInitialPoses) {
  const std::vector<Pose> truth = Loop(3);
  const PoseGraphResult r = OptimizePoseGraph(truth, {}, {});
  EXPECT_TRUE(r.usable);
  EXPECT_EQ(WorstPositionError(r.X_WC, truth), 0.0);
}

}  // namespace
}  // namespace pb::pipeline
