// Registration cost per frame at 640x480 on a synthetic spur region (seven
// views along an arc, reported poses drifting 1 mm and 0.3 deg per frame):
// each method with its defaults, and as a baseline PCL's own point-to-point
// ICP (its kd-tree correspondences, default settings) of each frame's
// full-resolution plant cloud to the previous one's, from the reported
// relative motion. The counters give the worst camera position error and
// the RMSE (mm) each leaves.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include "pipeline/registration.h"
#include "tests/pipeline/synthetic.h"

namespace pb::pipeline {
namespace {

const testing::DriftingScan& DriftingArc() {
  static const testing::DriftingScan scan =
      testing::MakeDriftingArc(testing::MakeSpurRegion({0.0080, 0.0064, 0.0092}).scene, Vec3(0, 0, 1.06));
  return scan;
}

void SetCounters(benchmark::State& state, const testing::DriftingScan& scan, const std::vector<Pose>& X_WC) {
  double worst = 0, sum2 = 0;
  for (size_t k = 0; k < scan.truth.size(); ++k) {
    const double e = (X_WC[k].translation() - scan.truth[k].translation()).norm();
    worst = std::max(worst, e);
    sum2 += e * e;
  }
  const double frames = double(scan.stream.frames.size());
  // Seconds per frame: frames per second, inverted.
  state.counters["s_per_frame"] =
      benchmark::Counter(frames, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["worst_error_mm"] = worst * 1e3;
  state.counters["ate_mm"] = std::sqrt(sum2 / frames) * 1e3;
}

void BM_Registration(benchmark::State& state, const std::string& method) {
  const testing::DriftingScan& scan = DriftingArc();
  RegistrationParams params;
  params.method = method;
  params.max_correspondence_distance = 0.01;
  auto cloud_of = [&](size_t k) { return BackprojectToCamera(scan.stream.frames[k], scan.stream.camera, {}); };
  Registration reg;
  for (auto _ : state) {
    reg = RegisterFrames(scan.stream, cloud_of, params);
    benchmark::DoNotOptimize(reg.X_WC.data());
  }
  SetCounters(state, scan, reg.X_WC);
}

pcl::PointCloud<pcl::PointXYZ>::Ptr FullCloud(const testing::DriftingScan& scan, size_t k) {
  auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const CameraPoint& p : BackprojectToCamera(scan.stream.frames[k], scan.stream.camera, {}))
    out->push_back(pcl::PointXYZ(float(p.p_C.x()), float(p.p_C.y()), float(p.p_C.z())));
  return out;
}

void BM_PclPointToPointFullResolution(benchmark::State& state) {
  const testing::DriftingScan& scan = DriftingArc();
  const size_t n = scan.stream.frames.size();
  std::vector<Pose> X_WC(n);
  for (auto _ : state) {
    X_WC[0] = scan.stream.frames[0].X_WC;
    auto previous = FullCloud(scan, 0);
    for (size_t k = 1; k < n; ++k) {
      auto cloud = FullCloud(scan, k);
      const Pose init = scan.stream.frames[k - 1].X_WC.inverse() * scan.stream.frames[k].X_WC;
      pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
      icp.setInputSource(cloud);
      icp.setInputTarget(previous);
      icp.setMaxCorrespondenceDistance(0.01);
      icp.setMaximumIterations(30);
      pcl::PointCloud<pcl::PointXYZ> aligned;
      icp.align(aligned, init.matrix().cast<float>());
      Pose X = Pose::Identity();
      if (icp.hasConverged()) X.matrix() = icp.getFinalTransformation().cast<double>();
      else X = init;
      X_WC[k] = X_WC[k - 1] * X;
      previous = cloud;
    }
    benchmark::DoNotOptimize(X_WC.data());
  }
  SetCounters(state, scan, X_WC);
}

BENCHMARK_CAPTURE(BM_Registration, none, std::string("none"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Registration, frame_to_frame, std::string("frame_to_frame"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Registration, pose_graph, std::string("pose_graph"))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclPointToPointFullResolution)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pb::pipeline
