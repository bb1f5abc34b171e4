// Rendering cost of one 640x480 frame (depth, labels and RGB) of a full grown
// vine (seed 1, default parameters) seen along its scan trajectory, and of
// building the renderer for it. BM_RenderFrame is the default renderer
// (supersampled thin structures, textured RGB); BM_RenderFrameFlat leaves
// both out, one ray per pixel and flat albedo, to show what they cost.
#include <benchmark/benchmark.h>

#include "plants/grapevine.h"
#include "sim/camera.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/trajectory.h"

namespace pb::sim {
namespace {

struct BenchScene {
  plants::PlantModel plant;
  std::vector<Vec3> targets;
  Scene scene;
  CameraIntrinsics camera = CameraParams{}.Intrinsics();  // 640 x 480
  std::vector<TimedPose> poses;
  BenchScene() {
    plant = plants::GrowGrapevine(plants::GrapevineParams{}, agronomy::PruningRules{}, 1);
    for (const auto& region : plant.regions) targets.push_back(region.anchor);
    scene = AssembleScene(SceneParams{}, plant);
    poses = MakeTrajectory(TrajectoryParams{}, targets);
  }
};

void SetRayCounters(benchmark::State& state, const BenchScene& b, size_t hits) {
  const double rays = double(b.camera.width) * b.camera.height;
  state.counters["Mrays/s"] =
      benchmark::Counter(rays * double(state.iterations()) * 1e-6, benchmark::Counter::kIsRate);
  state.counters["hit_share"] = double(hits) / (rays * double(state.iterations()));
}

size_t CountHits(const RenderedFrame& frame) {
  size_t hits = 0;
  for (float z : frame.depth.data) hits += z > 0.0f;
  return hits;
}

// Steady-state cost: one frame rendered into reused buffers.
void RenderFrames(benchmark::State& state, const EmbreeRendererParams& params) {
  const BenchScene b;
  const EmbreeRenderer renderer(b.scene, params);
  size_t i = 0, hits = 0;
  RenderedFrame frame;
  for (auto _ : state) {
    // Cycle through the trajectory so that the figure is a scan's average.
    renderer.Render(b.poses[i++ % b.poses.size()].X_WC, b.camera, &frame);
    benchmark::DoNotOptimize(frame.depth.data.data());
    state.PauseTiming();
    hits += CountHits(frame);
    state.ResumeTiming();
  }
  SetRayCounters(state, b, hits);
  size_t segments = 0;
  for (const Tube& t : b.scene.tubes) segments += t.points.size() - 1;
  state.counters["tube_segments"] = double(segments);
  state.counters["spheres"] = double(b.scene.spheres.size());
  state.counters["views"] = double(b.poses.size());
}

void BM_RenderFrame(benchmark::State& state) { RenderFrames(state, EmbreeRendererParams{}); }
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond);

void BM_RenderFrameFlat(benchmark::State& state) {
  EmbreeRendererParams flat;
  flat.supersample = false;
  flat.texture = false;
  RenderFrames(state, flat);
}
BENCHMARK(BM_RenderFrameFlat)->Unit(benchmark::kMillisecond);

// The same with a fresh frame each time, as a dataset that keeps every frame
// pays it (first touch of 3 MB of new memory).
void BM_RenderNewFrame(benchmark::State& state) {
  const BenchScene b;
  const EmbreeRenderer renderer(b.scene);
  size_t i = 0, hits = 0;
  for (auto _ : state) {
    RenderedFrame frame = renderer.Render(b.poses[i++ % b.poses.size()].X_WC, b.camera);
    benchmark::DoNotOptimize(frame.depth.data.data());
    state.PauseTiming();
    hits += CountHits(frame);
    state.ResumeTiming();
  }
  SetRayCounters(state, b, hits);
}
BENCHMARK(BM_RenderNewFrame)->Unit(benchmark::kMillisecond);

void BM_BuildRenderer(benchmark::State& state) {
  const BenchScene b;
  for (auto _ : state) {
    const Scene scene = AssembleScene(SceneParams{}, b.plant);
    EmbreeRenderer renderer(scene);
    benchmark::DoNotOptimize(&renderer);
  }
}
BENCHMARK(BM_BuildRenderer)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pb::sim
