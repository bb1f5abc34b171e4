// MuJoCo/OSMesa against Embree on the frame of bench_render's BM_RenderFrame
// (a full vine, seed 1, default parameters, 640x480, depth + labels + RGB,
// cycling through the scan trajectory), side by side; the last line gives the
// MuJoCo/Embree time ratio.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

#include "plants/grapevine.h"
#include "sim/camera.h"
#include "sim/mujoco_renderer.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/trajectory.h"

namespace pb::sim {
namespace {

struct BenchScene {
  plants::PlantModel plant;
  Scene scene;
  CameraIntrinsics camera = CameraParams{}.Intrinsics();  // 640 x 480
  std::vector<TimedPose> poses;
  BenchScene() {
    plant = plants::GrowGrapevine(plants::GrapevineParams{}, agronomy::PruningRules{}, 1);
    std::vector<Vec3> targets;
    for (const auto& region : plant.regions) targets.push_back(region.anchor);
    scene = AssembleScene(SceneParams{}, plant);
    poses = MakeTrajectory(TrajectoryParams{}, targets);
  }
};

// Renders one frame per iteration into a reused frame, cycling through the
// trajectory as BM_RenderFrame does.
template <class RenderFn>
void RenderLoop(benchmark::State& state, const BenchScene& b, RenderFn render) {
  size_t i = 0;
  RenderedFrame frame;
  for (auto _ : state) {
    render(b.poses[i++ % b.poses.size()].X_WC, &frame);
    benchmark::DoNotOptimize(frame.depth.data.data());
  }
  state.counters["views"] = double(b.poses.size());
}

void BM_EmbreeRenderFrame(benchmark::State& state) {
  const BenchScene b;
  const EmbreeRenderer renderer(b.scene);
  RenderLoop(state, b, [&](const Pose& X_WC, RenderedFrame* f) {
    renderer.Render(X_WC, b.camera, f);
  });
}
BENCHMARK(BM_EmbreeRenderFrame)->Unit(benchmark::kMillisecond);

void BM_MujocoRenderFrame(benchmark::State& state) {
  const BenchScene b;
  MujocoRenderer renderer(b.scene, b.camera);
  RenderLoop(state, b, [&](const Pose& X_WC, RenderedFrame* f) { renderer.Render(X_WC, f); });
  state.counters["geoms"] = double(renderer.num_geoms());
}
BENCHMARK(BM_MujocoRenderFrame)->Unit(benchmark::kMillisecond);

// MJCF generation, compilation and the OpenGL context.
void BM_BuildMujocoRenderer(benchmark::State& state) {
  const BenchScene b;
  for (auto _ : state) {
    MujocoRenderer renderer(b.scene, b.camera);
    benchmark::DoNotOptimize(&renderer);
  }
}
BENCHMARK(BM_BuildMujocoRenderer)->Unit(benchmark::kMillisecond);

// The console output plus the time per frame of each run, for the ratio.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    // One figure per benchmark: the run itself, or the median of repetitions.
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type == Run::RT_Iteration || median) {
        ms_[r.run_name.function_name] = r.GetAdjustedRealTime();  // in the run's unit (ms)
      }
    }
  }
  void PrintRatio() const {
    const auto m = ms_.find("BM_MujocoRenderFrame"), e = ms_.find("BM_EmbreeRenderFrame");
    if (m == ms_.end() || e == ms_.end() || e->second <= 0.0) return;
    std::printf("MuJoCo/Embree frame time ratio: %.2f (%.2f ms / %.2f ms)\n",
                m->second / e->second, m->second, e->second);
  }

 private:
  std::map<std::string, double> ms_;
};

}  // namespace
}  // namespace pb::sim

int main(int argc, char** argv) {
  // JSON and CSV output stay machine-readable: the ratio line is for the console.
  bool console = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--benchmark_format=", 0) == 0) console = arg == "--benchmark_format=console";
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (console) {
    pb::sim::RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    reporter.PrintRatio();
  } else {
    benchmark::RunSpecifiedBenchmarks();
  }
  benchmark::Shutdown();
  return 0;
}
