// Pipeline benchmarks on synthetic inputs (no sim/ or plants/ code):
// back-projection + fusion of one labelled 640x480 frame into a grid that
// already holds a vine's worth of points, and clustering + organ graph of a
// synthetic vine-sized cloud, and HDBSCAN (VINUM's clustering) of that cloud.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "pipeline/backproject.h"
#include "pipeline/clustering.h"
#include "pipeline/hdbscan.h"
#include "pipeline/organ_graph.h"
#include "pipeline/voxel_fusion.h"

namespace pb::pipeline {
namespace {

CameraIntrinsics Camera() {
  CameraIntrinsics c;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 570;
  c.cx = 319.5;
  c.cy = 239.5;
  return c;
}

// A frame looking along -y at a field of vertical "canes" 0.4 m away: about
// 30 % of the pixels are cane-class wood, the rest background.
SensorFrame CaneFrame(const CameraIntrinsics& cam, double shift) {
  SensorFrame f;
  f.X_WC = LookAt(Vec3(shift, 0.4, 1.0), Vec3(shift, 0.0, 1.0));
  f.depth = DepthImage(cam.width, cam.height, 0.0f);
  f.segmentation = LabelImage(cam.width, cam.height, 0);
  f.confidence = ConfidenceImage(cam.width, cam.height, 230);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      // Canes of 8 mm every 27 mm, curved a little with height.
      const double x = (u - cam.cx) / cam.fx * 0.4 + 0.002 * std::sin(v * 0.01);
      const double period = 0.027, r = 0.004;
      const double local = std::fmod(x + 10 * period, period) - 0.5 * period;
      if (std::abs(local) >= r) continue;
      f.depth.at(u, v) = float(0.4 - std::sqrt(r * r - local * local));
      f.segmentation.at(u, v) = ToId(SemanticClass::kCane);
    }
  return f;
}

void BM_BackprojectAndFuseFrame(benchmark::State& state) {
  const CameraIntrinsics cam = Camera();
  // A grid already holding ~200k points (earlier views of the same wood).
  VoxelFusion base({});
  for (int k = 0; k < 5; ++k) base.Add(BackprojectFrame(CaneFrame(cam, 0.05 * k), cam, {}));
  const SensorFrame frame = CaneFrame(cam, 0.013);
  size_t pixels = 0;
  for (uint8_t l : frame.segmentation.data) pixels += l != 0;
  state.counters["grid_points"] = double(base.size());
  state.counters["plant_pixel_share"] = double(pixels) / (cam.width * cam.height);
  for (auto _ : state) {
    state.PauseTiming();
    VoxelFusion fusion = base;
    state.ResumeTiming();
    fusion.Add(BackprojectFrame(frame, cam, {}));
    benchmark::DoNotOptimize(fusion.size());
  }
}
BENCHMARK(BM_BackprojectAndFuseFrame)->Unit(benchmark::kMillisecond);

// A synthetic vine's fused cloud: a cordon along x, spurs on it, each with
// two canes (with node swellings) sampled on their camera-facing half at
// 1 mm, about what fusion of a 40-60 frame scan gives. The default takes of
// each ring only the half-ring 0..pi of the tube's own frame, and of that
// what faces the camera (+y), about a quarter of the surface; `facing_half`
// takes the whole camera-facing half (twice the points).
SemanticCloud VineCloud(bool facing_half = false) {
  SemanticCloud cloud;
  Rng rng(3);
  const auto add_tube = [&](const Vec3& a, const Vec3& b, double r, SemanticClass cls,
                            const std::vector<double>& nodes_s) {
    const Vec3 d = b - a;
    const double len = d.norm();
    const Vec3 n = d / len, u = AnyPerpendicular(n), v = n.cross(u);
    for (double s = 0; s < len; s += 0.001) {
      bool in_node = false;
      for (double ns : nodes_s) in_node |= std::abs(s - ns) < 0.004;
      const int around = int(std::ceil(M_PI * r / 0.001));
      for (int k = 0; k <= (facing_half ? 2 * around - 1 : around); ++k) {
        const double ang = M_PI * k / around;
        const Vec3 normal = std::cos(ang) * u + std::sin(ang) * v;
        if (normal.y() < 0) continue;
        SemanticPoint pt;
        pt.p = (a + s * n + (in_node ? 1.3 * r : r) * normal).cast<float>();
        pt.cls = ToId(in_node ? SemanticClass::kNode : cls);
        cloud.push_back(pt);
      }
    }
  };
  add_tube(Vec3(-0.6, 0, 0.95), Vec3(0.6, 0, 0.95), 0.018, SemanticClass::kCordon, {});
  for (int k = 0; k < 10; ++k) {
    const double x = -0.5 + 0.11 * k;
    add_tube(Vec3(x, 0, 0.95 + 0.016), Vec3(x, 0, 1.02), 0.0055, SemanticClass::kSpur, {});
    for (int c = 0; c < 2; ++c) {
      const Vec3 base(x + (c ? -0.011 : 0.011), 0, 0.985 + 0.018 * c);
      const Vec3 tip = base + Vec3(rng.Uniform(-0.1, 0.1), 0.0, 0.45);
      add_tube(base, tip, 0.0035 + 0.001 * c, SemanticClass::kCane, {0.04, 0.1, 0.16, 0.22, 0.3});
    }
  }
  return cloud;
}

void BM_ClusterAndGraph(benchmark::State& state) {
  const SemanticCloud cloud = VineCloud();
  state.counters["points"] = double(cloud.size());
  size_t organs = 0;
  for (auto _ : state) {
    const std::vector<Instance> instances = ClusterInstances(cloud, {});
    const agronomy::PlantGraph graph = BuildOrganGraph(instances, {}, 0.15);
    organs = graph.organs.size();
    benchmark::DoNotOptimize(organs);
  }
  state.counters["organs"] = double(organs);
}
BENCHMARK(BM_ClusterAndGraph)->Unit(benchmark::kMillisecond);

// HDBSCAN of the synthetic vine's camera-facing half at two min_points:
// arg 1 = 0 clusters every point at once (the hardest case, one tree over
// the whole cloud), 1 the cane class alone (VINUM clusters per class). The
// peak resident size shows there is no n x n matrix (at 10^5 points one
// would take tens of GB).
void BM_HdbscanVine(benchmark::State& state) {
  const SemanticCloud cloud = VineCloud(/*facing_half=*/true);
  const bool canes_only = state.range(1) == 1;
  std::vector<Vec3f> points;
  for (const SemanticPoint& p : cloud)
    if (!canes_only || p.cls == ToId(SemanticClass::kCane)) points.push_back(p.p);
  HdbscanParams params;
  params.min_points = int(state.range(0));
  int clusters = 0;
  size_t noise = 0;
  for (auto _ : state) {
    const std::vector<int> labels = Hdbscan(points, params);
    clusters = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end()) + 1;
    noise = size_t(std::count(labels.begin(), labels.end(), -1));
    benchmark::DoNotOptimize(labels.data());
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["points"] = double(points.size());
  state.counters["clusters"] = clusters;
  state.counters["noise_share"] = double(noise) / double(points.size());
  state.counters["max_rss_mb"] = double(usage.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_HdbscanVine)
    ->Args({10, 0})
    ->Args({30, 0})
    ->Args({10, 1})
    ->Args({30, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pb::pipeline
