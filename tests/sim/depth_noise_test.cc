// Depth error models, calibrated against the formulas of REFERENCE.md
// section 2 on rendered scenes.
#include "sim/depth_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/classes.h"
#include "sim/camera.h"
#include "sim/renderer.h"
#include "sim_test_util.h"

namespace pb::sim {
namespace {

using testing::MakeTube;

// An axis-aligned rectangle facing the camera at depth z (camera at the
// origin looking along +z, so optical frame = world frame).
Mesh Rectangle(double x0, double x1, double y0, double y1, double z, SemanticClass cls,
               uint16_t instance) {
  Mesh m;
  m.vertices = {Vec3f(x0, y0, z), Vec3f(x1, y0, z), Vec3f(x1, y1, z), Vec3f(x0, y1, z)};
  m.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  m.cls = ToId(cls);
  m.instance = instance;
  return m;
}

Scene Plane(double z) {
  Scene s;
  s.meshes.push_back(Rectangle(-20, 20, -20, 20, z, SemanticClass::kGround, 0));
  return s;
}

// A vertical bar (flat front face at z_fg, 10 cm wide) in front of a plane.
Scene BarBeforePlane(double z_fg, double z_bg) {
  Scene s = Plane(z_bg);
  s.meshes.push_back(Rectangle(-0.05, 0.05, -5, 5, z_fg, SemanticClass::kPost, 0));
  return s;
}

const Pose kAtOrigin = Pose::Identity();

struct Stats {
  double mean = 0, std = 0;
  size_t n = 0;
};

// Depth error statistics over valid pixels in a central window, away from the
// image borders and the stereo left band.
Stats ErrorStats(const DepthImage& noisy, const DepthImage& truth, int u0, int margin) {
  double s = 0, s2 = 0;
  size_t n = 0;
  for (int v = margin; v < truth.height - margin; ++v) {
    for (int u = std::max(u0, margin); u < truth.width - margin; ++u) {
      const float z = noisy.at(u, v), zt = truth.at(u, v);
      if (z <= 0 || zt <= 0) continue;
      const double e = double(z) - zt;
      s += e;
      s2 += e * e;
      ++n;
    }
  }
  Stats st;
  st.n = n;
  if (n == 0) return st;
  st.mean = s / n;
  st.std = std::sqrt(std::max(0.0, s2 / n - st.mean * st.mean));
  return st;
}

TEST(StereoDepthNoise, PlaneStdFollowsTheRmsFormulaForEachPreset) {
  for (const char* preset : {"realsense_d405", "realsense_d435"}) {
    for (double z : {0.2, 0.3, 0.5}) {
      SCOPED_TRACE(std::string(preset) + " z=" + std::to_string(z));
      CameraParams cam = CameraParams::FromPreset(preset);
      if (z < cam.min_depth) {
        // Below min-Z the sensor returns nothing (the D435 at 0.2 m) ...
        const CameraIntrinsics k = cam.Intrinsics();
        const RenderedFrame frame = EmbreeRenderer(Plane(z)).Render(kAtOrigin, k);
        DepthImage out;
        Rng rng(1);
        DepthNoiseModel(cam.depth, k).Apply(frame, rng, &out);
        for (float d : out.data) ASSERT_EQ(d, 0.0f);
        // ... so the noise model itself is checked with min-Z lowered.
        cam.min_depth = 0.1;
      }
      const CameraIntrinsics k = cam.Intrinsics();
      const RenderedFrame frame = EmbreeRenderer(Plane(z)).Render(kAtOrigin, k);
      DepthImage out;
      Rng rng(42);
      DepthNoiseModel model(cam.depth, k);
      model.Apply(frame, rng, &out);
      const double f = k.fx, B = cam.depth.baseline_m, s = cam.depth.subpixel_px;
      const double rms = z * z * s / (f * B);  // Intel tuning guide, as a std
      const int left_band = int(std::ceil(f * B / z)) + 2;
      const Stats st = ErrorStats(out, frame.depth, left_band, 4);
      std::printf("[calib] %s z=%.2f m: std %.4f mm, formula %.4f mm, ratio %.3f, bias %.4f mm\n",
                  preset, z, st.std * 1e3, rms * 1e3, st.std / rms, st.mean * 1e3);
      ASSERT_GT(st.n, size_t(100000));
      EXPECT_NEAR(st.std / rms, 1.0, 0.15);
      EXPECT_LT(std::abs(st.mean), 0.2 * rms);
    }
  }
}

TEST(StereoDepthNoise, DisparityIsQuantisedToTheStep) {
  CameraParams cam = CameraParams::FromPreset("realsense_d405");
  cam.depth.depth_unit_m = 0;  // look at the raw disparity lattice
  const CameraIntrinsics k = cam.Intrinsics();
  const RenderedFrame frame = EmbreeRenderer(Plane(0.3)).Render(kAtOrigin, k);
  DepthImage out;
  Rng rng(3);
  DepthNoiseModel(cam.depth, k).Apply(frame, rng, &out);
  const double fB = k.fx * cam.depth.baseline_m;
  int checked = 0;
  for (float z : out.data) {
    if (z <= 0) continue;
    const double steps = fB / z * 32.0;
    ASSERT_NEAR(steps, std::round(steps), 1e-2);
    ++checked;
  }
  EXPECT_GT(checked, 100000);
}

// Holes of the occlusion shadow per row: counts in windows left and right of
// the bar's edges, which come from the true labels.
struct ShadowCounts {
  double left = 0, right = 0, rows = 0;
};
ShadowCounts CountShadow(const RenderedFrame& truth, const DepthImage& out, int window) {
  ShadowCounts c;
  for (int v = 20; v < truth.depth.height - 20; ++v) {
    int first = -1, last = -1;
    for (int u = 0; u < truth.depth.width; ++u) {
      if (truth.semantic.at(u, v) != ToId(SemanticClass::kPost)) continue;
      if (first < 0) first = u;
      last = u;
    }
    if (first < window || last + window >= truth.depth.width) continue;
    for (int u = first - window; u < first; ++u) c.left += out.at(u, v) == 0.0f;
    for (int u = last + 1; u <= last + window; ++u) c.right += out.at(u, v) == 0.0f;
    c.rows += 1;
  }
  c.left /= c.rows;
  c.right /= c.rows;
  return c;
}

TEST(StereoDepthNoise, OcclusionHolesFallLeftOfForegroundEdges) {
  // The second imager sits at +x; background just left of the bar is hidden
  // from it, over f B (1/z_fg - 1/z_bg) px.
  const CameraParams cam = CameraParams::FromPreset("realsense_d405");
  const CameraIntrinsics k = cam.Intrinsics();
  const double z_fg = 0.3, z_bg = 0.6;
  const RenderedFrame frame = EmbreeRenderer(BarBeforePlane(z_fg, z_bg)).Render(kAtOrigin, k);
  DepthImage out;
  Rng rng(5);
  DepthNoiseModel(cam.depth, k).Apply(frame, rng, &out);
  const double expected = k.fx * cam.depth.baseline_m * (1 / z_fg - 1 / z_bg);
  const ShadowCounts c = CountShadow(frame, out, 30);
  std::printf("[calib] D405 shadow: %.2f px left, %.2f px right of the bar; expected %.2f px left\n",
              c.left, c.right, expected);
  ASSERT_GT(c.rows, 100);
  EXPECT_NEAR(c.left, expected, 2.0);
  EXPECT_LT(c.right, 1.0);  // edge speckle only

  // Without occlusion holes the band is gone: it is not edge speckle.
  DepthNoiseParams no_holes = cam.depth;
  no_holes.occlusion_holes = false;
  Rng rng2(5);
  DepthNoiseModel(no_holes, k).Apply(frame, rng2, &out);
  EXPECT_LT(CountShadow(frame, out, 30).left, 1.0);
}

TEST(StereoDepthNoise, LeftColumnsUnseenByTheSecondImagerHaveNoDepth) {
  const CameraParams cam = CameraParams::FromPreset("realsense_d435");
  const CameraIntrinsics k = cam.Intrinsics();
  const double z = 0.5;
  const RenderedFrame frame = EmbreeRenderer(Plane(z)).Render(kAtOrigin, k);
  DepthImage out;
  Rng rng(6);
  DepthNoiseModel(cam.depth, k).Apply(frame, rng, &out);
  const int band = int(std::floor(k.fx * cam.depth.baseline_m / z));
  const int v = k.height / 2;
  for (int u = 0; u < band - 1; ++u) EXPECT_EQ(out.at(u, v), 0.0f) << "u=" << u;
  int valid = 0;
  for (int u = band + 2; u < k.width; ++u) valid += out.at(u, v) > 0;
  EXPECT_GT(valid, (k.width - band) * 9 / 10);
}

// Dropout of a cylinder `width_px` wide at 0.5 m before a plane at 1 m, over
// several frames. It runs across the image with a slight slope, so that its
// rendered rows average to its true width. Also the mean length (px along
// the cylinder) of the stretches where most of it is lost.
struct Dropout {
  double rate = 0, stretch = 0;
};
Dropout CylinderDropout(const CameraParams& cam, double width_px) {
  const CameraIntrinsics k = cam.Intrinsics();
  const double z = 0.5;
  const double r = 0.5 * width_px * z / k.fy;
  Scene scene = Plane(1.0);
  scene.tubes.push_back(MakeTube({{-2, -0.1, z}, {2, 0.1, z}}, float(r), SemanticClass::kCane, 9));
  const RenderedFrame frame = EmbreeRenderer(scene).Render(kAtOrigin, k);
  DepthNoiseModel model(cam.depth, k);
  DepthImage out;
  double dropped = 0, total = 0, stretches = 0, lost_columns = 0;
  for (int seed = 0; seed < 6; ++seed) {
    Rng rng(100 + seed);
    model.Apply(frame, rng, &out);
    bool in_stretch = false;
    for (int u = 40; u < k.width - 40; ++u) {
      int n = 0, lost = 0;
      for (int v = 0; v < k.height; ++v) {
        if (frame.instance.at(u, v) != 9) continue;
        ++n;
        lost += out.at(u, v) == 0.0f;
      }
      total += n;
      dropped += lost;
      const bool column_lost = n > 0 && 2 * lost > n;
      lost_columns += column_lost;
      stretches += column_lost && !in_stretch;
      in_stretch = column_lost;
    }
  }
  return {dropped / total, stretches > 0 ? lost_columns / stretches : 0.0};
}

TEST(StereoDepthNoise, ThinCylindersDropOutMoreAsTheyNarrow) {
  const CameraParams cam = CameraParams::FromPreset("realsense_d435");
  const double widths[] = {10.0, 6.0, 4.0, 3.0, 2.5, 2.0, 1.5, 1.0, 0.7};
  double previous = -1;
  std::vector<Dropout> results;
  for (double w : widths) {
    const Dropout d = CylinderDropout(cam, w);
    results.push_back(d);
    std::printf("[calib] D435 cylinder %.1f px wide: dropout %.3f, lost stretches %.1f px long\n",
                w, d.rate, d.stretch);
    EXPECT_GE(d.rate, previous - 0.03) << "width " << w;
    previous = d.rate;
  }
  EXPECT_LT(results.front().rate, 0.08);  // edge speckle only
  EXPECT_GT(results.back().rate, 0.9);
  // Coherent along the organ: where about half of it is lost, the lost
  // stretches are more than twice as long as independent columns would give
  // (1 / (1 - rate)).
  const Dropout& half = results[4];  // 2.5 px
  EXPECT_GT(half.rate, 0.2);
  EXPECT_LT(half.rate, 0.8);
  EXPECT_GT(half.stretch, 2.0 / (1.0 - half.rate));
}

TEST(TofDepthNoise, RangeNoiseFollowsTheDatasheetLine) {
  const CameraParams cam = CameraParams::FromPreset("realsense_l515");
  const CameraIntrinsics k = cam.Intrinsics();
  for (double z : {0.5, 1.0, 3.0}) {
    SCOPED_TRACE(z);
    const RenderedFrame frame = EmbreeRenderer(Plane(z)).Render(kAtOrigin, k);
    DepthImage out;
    Rng rng(7);
    DepthNoiseModel(cam.depth, k).Apply(frame, rng, &out);
    // Range error in a small central window, where range ~ z.
    double s2 = 0;
    int n = 0;
    for (int v = k.height / 2 - 40; v < k.height / 2 + 40; ++v)
      for (int u = k.width / 2 - 40; u < k.width / 2 + 40; ++u) {
        if (out.at(u, v) <= 0) continue;
        const Vec3 ray = k.Ray(u, v);
        const double e = (out.at(u, v) - frame.depth.at(u, v)) * ray.norm();
        s2 += e * e;
        ++n;
      }
    const double measured = std::sqrt(s2 / n);
    const double expected = cam.depth.tof_sigma_m + cam.depth.tof_sigma_per_m * z;
    std::printf("[calib] L515 z=%.1f m: range std %.2f mm, model %.2f mm\n", z, measured * 1e3,
                expected * 1e3);
    EXPECT_NEAR(measured / expected, 1.0, 0.1);
  }
  // The datasheet anchors: ~5 mm near (1 m), ~14 mm at 9 m.
  EXPECT_NEAR(cam.depth.tof_sigma_m + cam.depth.tof_sigma_per_m * 1.0, 0.005, 0.0005);
  EXPECT_NEAR(cam.depth.tof_sigma_m + cam.depth.tof_sigma_per_m * 9.0, 0.014, 0.0005);
}

TEST(TofDepthNoise, FlyingPixelsLieBetweenForegroundAndBackground) {
  const CameraParams cam = CameraParams::FromPreset("realsense_l515");
  const CameraIntrinsics k = cam.Intrinsics();
  const double z_fg = 0.5, z_bg = 1.0;
  const RenderedFrame frame = EmbreeRenderer(BarBeforePlane(z_fg, z_bg)).Render(kAtOrigin, k);
  DepthImage out;
  Rng rng(8);
  DepthNoiseModel(cam.depth, k).Apply(frame, rng, &out);
  const double tol = 5 * (cam.depth.tof_sigma_m + cam.depth.tof_sigma_per_m * 1.5);
  int flying = 0, far_from_edges = 0, outside = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 1; u + 1 < k.width; ++u) {
      const double z = out.at(u, v);
      if (z <= 0) continue;
      if (z < z_fg - tol || z > z_bg + tol) ++outside;
      if (std::abs(z - z_fg) <= tol || std::abs(z - z_bg) <= tol) continue;
      ++flying;
      // A flying pixel sits on a discontinuity of the true depth.
      const bool at_edge = frame.semantic.at(u - 1, v) != frame.semantic.at(u, v) ||
                           frame.semantic.at(u + 1, v) != frame.semantic.at(u, v);
      far_from_edges += !at_edge;
    }
  }
  std::printf("[calib] L515 flying pixels between 0.5 and 1.0 m: %d (%d rows x 2 edges)\n", flying,
              k.height);
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(far_from_edges, 0);
  EXPECT_GT(flying, k.height / 2);  // about half of the edge pixels on each side
}

TEST(KinectDepthNoise, AxialNoiseFollowsNguyenWithDisparitySteps) {
  const CameraParams cam = CameraParams::FromPreset("kinect_v1");
  const CameraIntrinsics k = cam.Intrinsics();
  for (double z : {1.0, 2.0}) {
    SCOPED_TRACE(z);
    const RenderedFrame frame = EmbreeRenderer(Plane(z)).Render(kAtOrigin, k);
    DepthImage out;
    Rng rng(9);
    DepthNoiseModel(cam.depth, k).Apply(frame, rng, &out);
    const Stats st = ErrorStats(out, frame.depth, int(k.fx * cam.depth.baseline_m / z) + 4, 6);
    const double axial = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
    // The 1/8 px disparity step adds its uniform quantisation variance.
    const double step = z * z / (k.fx * cam.depth.baseline_m) / 8.0;
    const double expected = std::sqrt(axial * axial + step * step / 12.0);
    std::printf("[calib] Kinect z=%.1f m: std %.2f mm, Nguyen %.2f mm, with 1/8 px steps %.2f mm\n",
                z, st.std * 1e3, axial * 1e3, expected * 1e3);
    EXPECT_NEAR(st.std / expected, 1.0, 0.1);
  }
}

TEST(DepthNoise, SameSeedSameImageForEveryModel) {
  for (const char* preset : {"realsense_d405", "realsense_d435", "realsense_l515", "kinect_v1"}) {
    SCOPED_TRACE(preset);
    const CameraParams cam = CameraParams::FromPreset(preset);
    const CameraIntrinsics k = cam.Intrinsics();
    Scene scene = BarBeforePlane(0.6, 1.2);
    scene.tubes.push_back(MakeTube({{-1, 0.1, 0.55}, {1, 0.1, 0.55}}, 0.002f, SemanticClass::kCane, 3));
    const RenderedFrame frame = EmbreeRenderer(scene).Render(kAtOrigin, k);
    DepthNoiseModel model(cam.depth, k);
    DepthImage a, b, c;
    Rng r1(11), r2(11), r3(12);
    model.Apply(frame, r1, &a);
    model.Apply(frame, r2, &b);
    model.Apply(frame, r3, &c);
    EXPECT_EQ(a.data, b.data);
    EXPECT_NE(a.data, c.data);
    // A second model instance (fresh buffers) agrees too.
    Rng r4(11);
    DepthNoiseModel(cam.depth, k).Apply(frame, r4, &c);
    EXPECT_EQ(a.data, c.data);
  }
}

TEST(DepthNoise, IdealModelCopiesTheRenderedDepth) {
  const CameraIntrinsics k = CameraParams{}.Intrinsics();
  const RenderedFrame frame = EmbreeRenderer(BarBeforePlane(0.6, 1.2)).Render(kAtOrigin, k);
  DepthImage out;
  Rng rng(1);
  DepthNoiseModel(DepthNoiseParams{}, k).Apply(frame, rng, &out);
  EXPECT_EQ(out.data, frame.depth.data);
}

}  // namespace
}  // namespace pb::sim
