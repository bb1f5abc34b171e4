// Renderer parity (issue 5, "what it must show" 2): the same scene and pose
// rendered by Embree and by MuJoCo/OSMesa agree where both see a surface away
// from edges: median |depth difference| < 1 mm, labels equal on >= 98 %.
// Their RGB images agree too, against Embree's without texture: both take
// albedos and light from sim/appearance.h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/classes.h"
#include "plants/grapevine.h"
#include "sim/camera.h"
#include "sim/mujoco_renderer.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/trajectory.h"
#include "sim_test_util.h"

namespace pb::sim {
namespace {

using testing::MakeTube;

// The thresholds; never loosen them.
constexpr double kMaxMedianDepthDiff = 1e-3;  // m
constexpr double kMinLabelAgreement = 0.98;
// What "away from edges" means: no label or instance change and no depth
// jump above 5 mm within a 2-pixel radius, in either image.
constexpr int kEdgeRadius = 2;
constexpr float kDepthJump = 0.005f;

// Pixels within kEdgeRadius of a label, instance or depth discontinuity.
std::vector<bool> EdgeMask(const RenderedFrame& f) {
  const int w = f.depth.width, h = f.depth.height;
  std::vector<bool> edge(size_t(w) * h, false);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float z = f.depth.at(u, v);
      bool is_edge = false;
      for (int dv = -kEdgeRadius; dv <= kEdgeRadius && !is_edge; ++dv) {
        for (int du = -kEdgeRadius; du <= kEdgeRadius && !is_edge; ++du) {
          if (du * du + dv * dv > kEdgeRadius * kEdgeRadius) continue;
          const int uu = u + du, vv = v + dv;
          if (!f.depth.contains(uu, vv)) continue;
          const float zz = f.depth.at(uu, vv);
          is_edge = f.semantic.at(uu, vv) != f.semantic.at(u, v) ||
                    f.instance.at(uu, vv) != f.instance.at(u, v) ||
                    (z > 0.0f) != (zz > 0.0f) || std::abs(zz - z) > kDepthJump;
        }
      }
      edge[size_t(v) * w + u] = is_edge;
    }
  }
  return edge;
}

double Median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  const size_t mid = x.size() / 2;
  std::nth_element(x.begin(), x.begin() + mid, x.end());
  return x[mid];
}

double Quantile(std::vector<double> x, double q) {
  if (x.empty()) return 0.0;
  const size_t k = std::min(x.size() - 1, size_t(q * double(x.size())));
  std::nth_element(x.begin(), x.begin() + k, x.end());
  return x[k];
}

struct Parity {
  size_t both_hit = 0;      // depth > 0 in both images
  size_t compared = 0;      // ... and away from edges in both
  size_t plant_pixels = 0;  // compared pixels on plant organs (Embree's label)
  size_t labels_equal = 0;
  size_t instances_equal = 0;
  double median_depth_diff = 0.0;  // m, over compared pixels
  double p95_depth_diff = 0.0;
  double plant_median_depth_diff = 0.0;
  double plant_p95_depth_diff = 0.0;
  double label_agreement() const { return compared ? double(labels_equal) / compared : 0.0; }
  double instance_agreement() const {
    return compared ? double(instances_equal) / compared : 0.0;
  }
};

Parity Compare(const RenderedFrame& embree, const RenderedFrame& mujoco) {
  const std::vector<bool> edge_e = EdgeMask(embree), edge_m = EdgeMask(mujoco);
  Parity p;
  std::vector<double> diff, plant_diff;
  for (int v = 0; v < embree.depth.height; ++v) {
    for (int u = 0; u < embree.depth.width; ++u) {
      const float ze = embree.depth.at(u, v), zm = mujoco.depth.at(u, v);
      if (ze <= 0.0f || zm <= 0.0f) continue;
      ++p.both_hit;
      const size_t i = size_t(v) * embree.depth.width + u;
      if (edge_e[i] || edge_m[i]) continue;
      ++p.compared;
      p.labels_equal += embree.semantic.at(u, v) == mujoco.semantic.at(u, v);
      p.instances_equal += embree.instance.at(u, v) == mujoco.instance.at(u, v);
      const double d = std::abs(double(ze) - double(zm));
      diff.push_back(d);
      if (IsPlantClass(FromId(embree.semantic.at(u, v)))) {
        ++p.plant_pixels;
        plant_diff.push_back(d);
      }
    }
  }
  p.median_depth_diff = Median(diff);
  p.p95_depth_diff = Quantile(diff, 0.95);
  p.plant_median_depth_diff = Median(plant_diff);
  p.plant_p95_depth_diff = Quantile(plant_diff, 0.95);
  return p;
}

// Prints the measured values and records them in the test's XML output.
void Report(const std::string& name, const Parity& p) {
  std::printf(
      "[parity] %s: both_hit=%zu compared=%zu plant=%zu median_depth_diff=%.4f mm "
      "p95=%.4f mm plant_median=%.4f mm plant_p95=%.4f mm label_agreement=%.4f%% "
      "instance_agreement=%.4f%%\n",
      name.c_str(), p.both_hit, p.compared, p.plant_pixels, 1e3 * p.median_depth_diff,
      1e3 * p.p95_depth_diff, 1e3 * p.plant_median_depth_diff, 1e3 * p.plant_p95_depth_diff,
      100.0 * p.label_agreement(), 100.0 * p.instance_agreement());
  ::testing::Test::RecordProperty(name + "_compared_pixels", std::to_string(p.compared));
  ::testing::Test::RecordProperty(name + "_plant_pixels", std::to_string(p.plant_pixels));
  ::testing::Test::RecordProperty(name + "_median_depth_diff_mm",
                                  std::to_string(1e3 * p.median_depth_diff));
  ::testing::Test::RecordProperty(name + "_plant_median_depth_diff_mm",
                                  std::to_string(1e3 * p.plant_median_depth_diff));
  ::testing::Test::RecordProperty(name + "_label_agreement",
                                  std::to_string(p.label_agreement()));
}

void ExpectParity(const std::string& name, const Parity& p, size_t min_plant_pixels) {
  Report(name, p);
  // Enough surface to mean something, most of it on the plant.
  EXPECT_GE(p.plant_pixels, min_plant_pixels) << name;
  EXPECT_LT(p.median_depth_diff, kMaxMedianDepthDiff) << name;
  EXPECT_LT(p.plant_median_depth_diff, kMaxMedianDepthDiff) << name;
  EXPECT_GE(p.label_agreement(), kMinLabelAgreement) << name;
}

// Tube through a polyline sampled every ~5 mm (as plant skeletons are), with
// the radius going linearly from r0 to r1.
Tube SampledTube(const std::vector<Vec3>& corners, float r0, float r1, SemanticClass cls,
                 uint16_t instance) {
  std::vector<Vec3> axis;
  for (size_t i = 0; i + 1 < corners.size(); ++i) {
    const int n = std::max(1, int((corners[i + 1] - corners[i]).norm() / 0.005));
    for (int k = 0; k < n; ++k) axis.push_back(corners[i] + (corners[i + 1] - corners[i]) * k / n);
  }
  axis.push_back(corners.back());
  Tube t = MakeTube(axis, r0, cls, instance);
  for (size_t i = 0; i < t.points.size(); ++i) {
    t.points[i].w() = r0 + (r1 - r0) * float(i) / float(t.points.size() - 1);
  }
  return t;
}

// A tapering trunk, a bent cane, a wire, nodes and the ground.
Scene SimpleScene() {
  Scene s;
  s.tubes.push_back(SampledTube({{0, 0, 0}, {0, 0, 0.7}}, 0.025f, 0.018f, SemanticClass::kTrunk, 1));
  s.tubes.push_back(SampledTube({{0, 0, 0.6}, {0.1, 0.02, 0.75}, {0.3, 0.0, 0.8}}, 0.006f, 0.0035f,
                                SemanticClass::kCane, 2));
  s.tubes.push_back(MakeTube({{-1, 0.03, 0.55}, {1, 0.03, 0.55}}, 0.00125f, SemanticClass::kWire, 0));
  s.spheres.push_back(Sphere{Vec3f(0.1f, 0.02f, 0.75f), 0.0075f, ToId(SemanticClass::kNode), 3});
  s.spheres.push_back(Sphere{Vec3f(0.2f, 0.01f, 0.785f), 0.006f, ToId(SemanticClass::kNode), 4});
  Mesh ground;
  ground.vertices = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
  ground.triangles = {{0, 1, 2}, {0, 2, 3}};
  ground.cls = ToId(SemanticClass::kGround);
  s.meshes.push_back(ground);
  return s;
}

TEST(RendererParity, SimpleSceneAgrees) {
  const Scene scene = SimpleScene();
  const CameraIntrinsics camera = CameraParams{}.Intrinsics();
  const EmbreeRenderer embree(scene);
  MujocoRenderer mujoco(scene, camera);
  // Level with the plant, where the ground is too oblique to compare (its
  // depth changes by > 5 mm within 2 pixels) ...
  const Pose side = LookAt(Vec3(0.15, 0.45, 0.75), Vec3(0.1, 0.0, 0.65));
  ExpectParity("simple_side", Compare(embree.Render(side, camera), mujoco.Render(side)), 5000);
  // ... and from above, where it is not.
  const Pose above = LookAt(Vec3(0.15, 0.40, 1.05), Vec3(0.1, 0.0, 0.5));
  const Parity p = Compare(embree.Render(above, camera), mujoco.Render(above));
  ExpectParity("simple_above", p, 2000);
  EXPECT_GE(p.compared - p.plant_pixels, 50000u) << "ground pixels compared";
}

// A full grown vine (seed 1, default parameters, default trellis) from every
// view of its scan trajectory.
TEST(RendererParity, GrownVineAgrees) {
  const testing::VineScan vine = testing::GrownVineScan();
  const Scene& scene = vine.scene;
  const std::vector<TimedPose>& poses = vine.poses;
  ASSERT_FALSE(poses.empty());
  const CameraIntrinsics camera = CameraParams{}.Intrinsics();
  const EmbreeRenderer embree(scene);
  MujocoRenderer mujoco(scene, camera);
  std::printf("[parity] vine: %zu tubes, %zu spheres, %zu meshes -> %d MuJoCo geoms "
              "(%d slices, %d stacks), %zu views\n",
              scene.tubes.size(), scene.spheres.size(), scene.meshes.size(), mujoco.num_geoms(),
              mujoco.num_slices(), mujoco.num_stacks(), poses.size());
  Parity worst;  // the worst value of each figure over the views
  worst.compared = worst.plant_pixels = std::numeric_limits<size_t>::max();
  double min_label_agreement = 1.0;
  RenderedFrame e, m;
  for (size_t i = 0; i < poses.size(); ++i) {
    embree.Render(poses[i].X_WC, camera, &e);
    mujoco.Render(poses[i].X_WC, &m);
    const Parity p = Compare(e, m);
    ExpectParity("vine_view" + std::to_string(i), p, 2000);
    worst.compared = std::min(worst.compared, p.compared);
    worst.plant_pixels = std::min(worst.plant_pixels, p.plant_pixels);
    worst.median_depth_diff = std::max(worst.median_depth_diff, p.median_depth_diff);
    worst.plant_median_depth_diff =
        std::max(worst.plant_median_depth_diff, p.plant_median_depth_diff);
    min_label_agreement = std::min(min_label_agreement, p.label_agreement());
  }
  std::printf("[parity] vine, worst view: median_depth_diff=%.4f mm plant_median=%.4f mm "
              "label_agreement=%.4f%% compared>=%zu plant>=%zu\n",
              1e3 * worst.median_depth_diff, 1e3 * worst.plant_median_depth_diff,
              100.0 * min_label_agreement, worst.compared, worst.plant_pixels);
  RecordProperty("vine_worst_median_depth_diff_mm", std::to_string(1e3 * worst.median_depth_diff));
  RecordProperty("vine_min_label_agreement", std::to_string(min_label_agreement));
}

// RGB where both renderers see the same class away from edges: the largest
// channel difference per pixel (grey levels); and where both see nothing.
struct RgbParity {
  size_t compared = 0, sky = 0, sky_equal = 0;
  double median = 0, p95 = 0;
};

RgbParity CompareRgb(const RenderedFrame& embree, const RenderedFrame& mujoco) {
  const std::vector<bool> edge_e = EdgeMask(embree), edge_m = EdgeMask(mujoco);
  RgbParity p;
  std::vector<double> diff;
  for (int v = 0; v < embree.rgb.height; ++v) {
    for (int u = 0; u < embree.rgb.width; ++u) {
      const size_t i = size_t(v) * embree.rgb.width + u;
      if (edge_e[i] || edge_m[i]) continue;
      const Rgb8 a = embree.rgb.at(u, v), b = mujoco.rgb.at(u, v);
      const int d = std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
      const uint8_t cls = embree.semantic.at(u, v);
      if (cls == ToId(SemanticClass::kBackground) && mujoco.semantic.at(u, v) == cls) {
        ++p.sky;
        p.sky_equal += d == 0;
      } else if (cls == mujoco.semantic.at(u, v)) {
        ++p.compared;
        diff.push_back(d);
      }
    }
  }
  p.median = Median(diff);
  p.p95 = Quantile(diff, 0.95);
  return p;
}

TEST(RendererParity, RgbAgreesWithEmbreeWithoutTexture) {
  EmbreeRendererParams flat;
  flat.texture = false;
  const CameraIntrinsics camera = CameraParams{}.Intrinsics();
  struct View {
    std::string name;
    Scene scene;
    Pose X_WC;
  };
  const testing::VineScan scan = testing::GrownVineScan();
  const std::vector<TimedPose>& poses = scan.poses;
  ASSERT_GT(poses.size(), 3u);
  const Scene& vine = scan.scene;
  for (const View& view : {View{"simple_side", SimpleScene(), LookAt(Vec3(0.15, 0.45, 0.75), Vec3(0.1, 0.0, 0.65))},
                           View{"simple_above", SimpleScene(), LookAt(Vec3(0.15, 0.40, 1.05), Vec3(0.1, 0.0, 0.5))},
                           View{"vine_view0", vine, poses[0].X_WC}, View{"vine_view3", vine, poses[3].X_WC}}) {
    const RenderedFrame e = EmbreeRenderer(view.scene, flat).Render(view.X_WC, camera);
    const RenderedFrame m = MujocoRenderer(view.scene, camera).Render(view.X_WC);
    const RgbParity p = CompareRgb(e, m);
    std::printf("[parity] rgb %s: compared=%zu median=%.1f p95=%.1f sky=%zu sky_equal=%zu\n",
                view.name.c_str(), p.compared, p.median, p.p95, p.sky, p.sky_equal);
    RecordProperty(view.name + "_rgb_median", std::to_string(p.median));
    RecordProperty(view.name + "_rgb_p95", std::to_string(p.p95));
    EXPECT_GE(p.compared, 5000u) << view.name;
    EXPECT_LE(p.median, 2.0) << view.name;
    EXPECT_LE(p.p95, 8.0) << view.name;
    EXPECT_EQ(p.sky_equal, p.sky) << view.name;
  }
}

}  // namespace
}  // namespace pb::sim
