// Registration cost per frame at 640x480 on a synthetic spur region (seven
// views along an arc, reported poses drifting 1 mm and 0.3 deg per frame):
// each method with its defaults, and as a baseline PCL point-to-point ICP on
// the full-resolution frame clouds (no voxel reduction). The counters give
// the worst camera position error (mm) each leaves.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "pipeline/registration.h"
#include "tests/pipeline/synthetic.h"

namespace pb::pipeline {
namespace {

const testing::DriftingScan& DriftingArc() {
  static const testing::DriftingScan scan =
      testing::MakeDriftingArc(testing::MakeSpurRegion({0.0080, 0.0064, 0.0092}).scene, Vec3(0, 0, 1.06));
  return scan;
}

void BM_Registration(benchmark::State& state, const std::string& method, const std::string& objective,
                     double voxel) {
  const testing::DriftingScan& scan = DriftingArc();
  RegistrationParams params;
  params.method = method;
  params.objective = objective;
  params.voxel_size = voxel;
  params.max_correspondence_distance = 0.01;
  auto cloud_of = [&](size_t k) { return BackprojectToCamera(scan.stream.frames[k], scan.stream.camera, {}); };
  Registration reg;
  for (auto _ : state) {
    reg = RegisterFrames(scan.stream, cloud_of, params);
    benchmark::DoNotOptimize(reg.X_WC.data());
  }
  double worst = 0;
  for (size_t k = 0; k < scan.truth.size(); ++k)
    worst = std::max(worst, (reg.X_WC[k].translation() - scan.truth[k].translation()).norm());
  const double frames = double(scan.stream.frames.size());
  // Seconds per frame: frames per second, inverted.
  state.counters["s_per_frame"] =
      benchmark::Counter(frames, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["worst_error_mm"] = worst * 1e3;
}
BENCHMARK_CAPTURE(BM_Registration, none, std::string("none"), std::string("point_to_plane"), 0.002)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Registration, frame_to_frame, std::string("frame_to_frame"), std::string("point_to_plane"),
                  0.002)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Registration, pose_graph, std::string("pose_graph"), std::string("point_to_plane"), 0.002)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Registration, pcl_point_to_point_full_resolution, std::string("frame_to_frame"),
                  std::string("point_to_point"), 0.0002)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pb::pipeline
