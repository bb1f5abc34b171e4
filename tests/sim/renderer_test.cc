#include "sim/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "core/classes.h"
#include "core/error.h"
#include "core/polyline.h"
#include "plants/grapevine.h"
#include "sim/camera.h"
#include "sim/trajectory.h"
#include "sim_test_util.h"

namespace pb::sim {
namespace {

using testing::BackProject;
using testing::Luma;
using testing::MakeTube;
using testing::OddCamera;

constexpr double kDepthTol = 1e-4;    // 0.1 mm
constexpr double kSurfaceTol = 2e-4;  // 0.2 mm

// A horizontal tube along x through the origin, seen head-on from +y.
struct HeadOnTube {
  double r = 0.005;
  double d = 0.4;  // camera to axis
  Scene scene;
  Pose X_WC;
  HeadOnTube() {
    scene.tubes.push_back(MakeTube({{-1, 0, 0}, {1, 0, 0}}, float(r), SemanticClass::kCane, 7));
    X_WC = LookAt(Vec3(0, d, 0), Vec3::Zero());
  }
};

TEST(EmbreeRenderer, TubeHeadOnHasAnalyticDepthLabelsAndWidth) {
  const HeadOnTube f;
  const CameraIntrinsics k = OddCamera();
  const RenderedFrame frame = EmbreeRenderer(f.scene).Render(f.X_WC, k);
  const int cu = int(k.cx), cv = int(k.cy);

  EXPECT_NEAR(frame.depth.at(cu, cv), f.d - f.r, kDepthTol);
  EXPECT_EQ(frame.semantic.at(cu, cv), ToId(SemanticClass::kCane));
  EXPECT_EQ(frame.instance.at(cu, cv), 7);

  // The tube crosses the whole image horizontally ...
  for (int u = 0; u < k.width; ++u) ASSERT_EQ(frame.instance.at(u, cv), 7) << "u=" << u;
  // ... and is 2 r f / z pixels tall (the exact silhouette of a cylinder).
  int rows = 0;
  for (int v = 0; v < k.height; ++v) rows += frame.instance.at(cu, v) == 7;
  const double expected = 2.0 * f.r * k.fy / std::sqrt(f.d * f.d - f.r * f.r);
  EXPECT_NEAR(rows, expected, 1.0);
  EXPECT_NEAR(rows, 2.0 * f.r * k.fx / f.d, 1.0);
}

TEST(EmbreeRenderer, SphereOnAxisHasAnalyticDepthAndSilhouette) {
  const double r = 0.02, d = 0.3;
  Scene scene;
  scene.spheres.push_back(Sphere{Vec3f(0.1f, 0.2f, 1.0f), float(r), ToId(SemanticClass::kNode), 12});
  const Vec3 centre(0.1, 0.2, 1.0);
  const Pose X_WC = LookAt(centre + d * Vec3(0.3, 0.8, 0.2).normalized(), centre);
  const CameraIntrinsics k = OddCamera();
  const RenderedFrame frame = EmbreeRenderer(scene).Render(X_WC, k);
  const int cu = int(k.cx), cv = int(k.cy);

  EXPECT_NEAR(frame.depth.at(cu, cv), d - r, kDepthTol);
  EXPECT_EQ(frame.semantic.at(cu, cv), ToId(SemanticClass::kNode));
  EXPECT_EQ(frame.instance.at(cu, cv), 12);
  // Silhouette radius of a sphere on the axis: f r / sqrt(d^2 - r^2).
  int cols = 0;
  for (int u = 0; u < k.width; ++u) cols += frame.instance.at(u, cv) == 12;
  EXPECT_NEAR(cols, 2.0 * k.fx * r / std::sqrt(d * d - r * r), 1.0);
  // Every hit lies on the sphere.
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      if (frame.depth.at(u, v) == 0.0f) continue;
      ASSERT_NEAR((X_WC * BackProject(k, u, v, frame.depth.at(u, v)) - centre).norm(), r,
                  kSurfaceTol);
    }
  }
}

TEST(EmbreeRenderer, GroundPlaneDepthMatchesTheRayPlaneIntersection) {
  const SceneParams params;  // 6 m ground centred on the (empty) plant at the origin
  const Scene scene = AssembleScene(params, plants::PlantModel{});
  const Vec3 eye(0.2, 1.0, 0.8);
  const Pose X_WC = LookAt(eye, Vec3::Zero());
  const CameraIntrinsics k = OddCamera(0.1, 3.0);
  const RenderedFrame frame = EmbreeRenderer(scene).Render(X_WC, k);

  const double half = 0.5 * params.ground_size, margin = 0.01;
  int in_range = 0, too_far = 0, sky = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Vec3 dir = X_WC.linear() * k.Ray(u, v);
      const float depth = frame.depth.at(u, v);
      const uint8_t cls = frame.semantic.at(u, v);
      const double t = dir.z() < 0 ? -eye.z() / dir.z() : -1.0;  // = optical depth
      const Vec3 p = eye + t * dir;
      const bool on_ground = t > 0 && std::abs(p.x()) < half && std::abs(p.y()) < half;
      if (t > 0 && (std::abs(std::abs(p.x()) - half) < margin ||
                    std::abs(std::abs(p.y()) - half) < margin))
        continue;  // the ground's edge
      if (!on_ground) {
        ASSERT_EQ(cls, ToId(SemanticClass::kBackground)) << u << "," << v;
        ASSERT_EQ(depth, 0.0f);
        ++sky;
      } else if (t <= k.max_depth) {
        ASSERT_EQ(cls, ToId(SemanticClass::kGround));
        ASSERT_NEAR(depth, t, kDepthTol) << u << "," << v;
        ++in_range;
      } else {
        ASSERT_EQ(cls, ToId(SemanticClass::kGround));  // seen, but beyond the sensor
        ASSERT_EQ(depth, 0.0f) << u << "," << v;
        ++too_far;
      }
    }
  }
  EXPECT_GT(in_range, 100000);
  EXPECT_GT(too_far, 1000);
  EXPECT_GT(sky, 1000);
}

TEST(EmbreeRenderer, BackProjectedHitsLieOnTheSurfaceOfABentTubeAndItsNode) {
  // A bent cane with a sharp joint, and a node on it: joints must be round
  // and the inside of overlapping segments never visible.
  const double r = 0.004, node_r = 0.006;
  const std::vector<Vec3> axis = {{-0.3, 0, 0}, {0, 0, 0.05}, {0.05, 0.05, 0.25}, {0.3, 0.0, 0.3}};
  const Vec3 node(0, 0, 0.05);
  Scene scene;
  scene.tubes.push_back(MakeTube(axis, float(r), SemanticClass::kCane, 3));
  scene.spheres.push_back(Sphere{node.cast<float>(), float(node_r), ToId(SemanticClass::kNode), 4});
  const CameraIntrinsics k = OddCamera();
  const Polyline line(axis);
  int tube_hits = 0, node_hits = 0;
  for (const Pose& X_WC : {LookAt(Vec3(0.1, 0.35, 0.15), Vec3(0, 0, 0.08)),
                           LookAt(Vec3(-0.2, 0.25, 0.4), Vec3(0.02, 0.01, 0.1))}) {
    const RenderedFrame frame = EmbreeRenderer(scene).Render(X_WC, k);
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const float z = frame.depth.at(u, v);
        if (z == 0.0f) continue;
        const Vec3 p_W = X_WC * BackProject(k, u, v, z);
        double to_axis = 0;
        line.Project(p_W, &to_axis);
        const double to_node = (p_W - node).norm();
        if (frame.instance.at(u, v) == 3) {
          ASSERT_EQ(frame.semantic.at(u, v), ToId(SemanticClass::kCane));
          ASSERT_NEAR(to_axis, r, kSurfaceTol) << u << "," << v;
          ASSERT_GE(to_node, node_r - kSurfaceTol);  // not inside the node
          ++tube_hits;
        } else {
          ASSERT_EQ(frame.instance.at(u, v), 4);
          ASSERT_EQ(frame.semantic.at(u, v), ToId(SemanticClass::kNode));
          ASSERT_NEAR(to_node, node_r, kSurfaceTol) << u << "," << v;
          ASSERT_GE(to_axis, r - kSurfaceTol);
          ++node_hits;
        }
      }
    }
  }
  EXPECT_GT(tube_hits, 5000);
  EXPECT_GT(node_hits, 100);
}

TEST(EmbreeRenderer, RepeatedSkeletonPointsRenderLikeAPlainTube) {
  // Generators may emit a point twice (a zero-length segment).
  const HeadOnTube f;
  Scene twice;
  twice.tubes.push_back(MakeTube({{-1, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}}, float(f.r),
                                 SemanticClass::kCane, 7));
  const CameraIntrinsics k = OddCamera();
  const RenderedFrame a = EmbreeRenderer(f.scene).Render(f.X_WC, k);
  const RenderedFrame b = EmbreeRenderer(twice).Render(f.X_WC, k);
  size_t differ = 0;
  for (size_t i = 0; i < a.depth.data.size(); ++i) {
    ASSERT_TRUE(std::isfinite(b.depth.data[i]));
    differ += a.instance.data[i] != b.instance.data[i] ||
              std::abs(a.depth.data[i] - b.depth.data[i]) > kDepthTol;
  }
  EXPECT_EQ(differ, 0u);
}

TEST(EmbreeRenderer, MissesHaveNoDepthNorLabelsAndABackgroundOfTheirDirection) {
  const HeadOnTube f;
  const CameraIntrinsics k = OddCamera();
  // Looking away from the tube, and the same view of an empty scene.
  const Pose away = LookAt(Vec3(0, f.d, 0.5), Vec3(0, 2 * f.d, 0.5));
  const RenderedFrame frame = EmbreeRenderer(f.scene).Render(away, k);
  const RenderedFrame empty = EmbreeRenderer(Scene{}).Render(away, k);
  for (const RenderedFrame* fr : {&frame, &empty}) {
    for (size_t i = 0; i < fr->depth.data.size(); ++i) {
      ASSERT_EQ(fr->depth.data[i], 0.0f);
      ASSERT_EQ(fr->semantic.data[i], ToId(SemanticClass::kBackground));
      ASSERT_EQ(fr->instance.data[i], 0);
    }
  }
  // The tube is not drawn in the background; above the horizon (sky and far
  // rows, at infinity) it is the same from another place with the same
  // orientation, below it the ground plane goes on.
  Pose moved = away;
  moved.translation() += Vec3(0.7, -0.3, 0.2);
  const RenderedFrame elsewhere = EmbreeRenderer(Scene{}).Render(moved, k);
  ASSERT_EQ(frame.rgb.data.size(), empty.rgb.data.size());
  size_t above = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Rgb8 a = frame.rgb.at(u, v), b = empty.rgb.at(u, v), c = elsewhere.rgb.at(u, v);
      ASSERT_TRUE(a.r == b.r && a.g == b.g && a.b == b.b) << u << "," << v;
      if ((away.linear() * k.Ray(u, v)).z() <= 0.0) continue;
      ASSERT_TRUE(a.r == c.r && a.g == c.g && a.b == c.b) << u << "," << v;
      ++above;
    }
  }
  EXPECT_GT(above, size_t(k.width) * k.height / 3);
  // ... and not flat: clouds, far rows and the ground beyond the scene give
  // it structure.
  double mean = 0, var = 0;
  for (const Rgb8& c : frame.rgb.data) mean += Luma(c) / double(frame.rgb.data.size());
  for (const Rgb8& c : frame.rgb.data) var += std::pow(Luma(c) - mean, 2) / double(frame.rgb.data.size());
  EXPECT_GT(std::sqrt(var), 5.0);
  // The tube stands out against what lies behind it (here the far rows at
  // the horizon).
  const RenderedFrame hit = EmbreeRenderer(f.scene).Render(f.X_WC, k);
  const RenderedFrame behind = EmbreeRenderer(Scene{}).Render(f.X_WC, k);
  const Rgb8 tube = hit.rgb.at(int(k.cx), int(k.cy)), back = behind.rgb.at(int(k.cx), int(k.cy));
  EXPECT_GT(std::hypot(tube.r - back.r, tube.g - back.g, tube.b - back.b), 30.0);
}

TEST(EmbreeRenderer, DepthOutsideTheSensorRangeIsZeroButStillLabelled) {
  const HeadOnTube f;
  const EmbreeRenderer renderer(f.scene);
  const double z = f.d - f.r;
  struct Case {
    double min_depth, max_depth;
    bool valid;
  };
  for (const Case& c : {Case{0.05, 0.3, false}, Case{0.5, 3.0, false}, Case{0.3, 0.5, true},
                        Case{z - 1e-3, z + 1e-3, true}}) {
    const CameraIntrinsics k = OddCamera(c.min_depth, c.max_depth);
    const RenderedFrame frame = renderer.Render(f.X_WC, k);
    const int cu = int(k.cx), cv = int(k.cy);
    if (c.valid) {
      EXPECT_NEAR(frame.depth.at(cu, cv), z, kDepthTol);
    } else {
      EXPECT_EQ(frame.depth.at(cu, cv), 0.0f) << c.min_depth << ".." << c.max_depth;
    }
    EXPECT_EQ(frame.instance.at(cu, cv), 7);
    for (float d : frame.depth.data)
      ASSERT_TRUE(d == 0.0f || (d >= c.min_depth && d <= c.max_depth));
  }
}

TEST(EmbreeRenderer, MixedPrimitivesKeepTheirOwnLabels) {
  Scene scene;
  scene.tubes.push_back(MakeTube({{-0.1, 0, -0.2}, {-0.1, 0, 0.2}}, 0.01f, SemanticClass::kTrunk, 1));
  scene.tubes.push_back(MakeTube({{0.0, 0, -0.2}, {0.0, 0, 0.2}}, 0.01f, SemanticClass::kSpur, 2));
  scene.spheres.push_back(Sphere{Vec3f(0.1f, 0, 0), 0.02f, ToId(SemanticClass::kNode), 3});
  Mesh back;  // a wall behind everything, and a second small mesh in front of it
  back.vertices = {Vec3f(-1, -0.5f, -1), Vec3f(1, -0.5f, -1), Vec3f(1, -0.5f, 1), Vec3f(-1, -0.5f, 1)};
  back.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  back.cls = ToId(SemanticClass::kPost);
  Mesh pot = back;
  for (Vec3f& p : pot.vertices) p = Vec3f(0.2f + 0.02f * p.x(), -0.2f, 0.02f * p.z());
  pot.cls = ToId(SemanticClass::kPot);
  pot.instance = 9;
  scene.meshes = {back, pot};

  const Pose X_WC = LookAt(Vec3(0, 0.5, 0), Vec3::Zero());
  const CameraIntrinsics k = OddCamera();
  const RenderedFrame frame = EmbreeRenderer(scene).Render(X_WC, k);
  auto pixel_of = [&](const Vec3& p_W) {
    const Eigen::Vector2d px = k.Project(X_WC.inverse() * p_W);
    return std::pair<int, int>(int(std::lround(px.x())), int(std::lround(px.y())));
  };
  struct Expect {
    Vec3 p;
    SemanticClass cls;
    uint16_t instance;
  };
  for (const Expect& e : {Expect{{-0.1, 0.01, 0}, SemanticClass::kTrunk, 1},
                          Expect{{0.0, 0.01, 0.1}, SemanticClass::kSpur, 2},
                          Expect{{0.1, 0.02, 0}, SemanticClass::kNode, 3},
                          Expect{{0.2, -0.2, 0}, SemanticClass::kPot, 9},
                          Expect{{-0.3, -0.5, 0.3}, SemanticClass::kPost, 0}}) {
    const auto [u, v] = pixel_of(e.p);
    EXPECT_EQ(frame.semantic.at(u, v), ToId(e.cls)) << ClassName(e.cls);
    EXPECT_EQ(frame.instance.at(u, v), e.instance) << ClassName(e.cls);
  }
}

TEST(EmbreeRenderer, SunLitSideIsBrighterThanTheShadedSide) {
  Scene scene;
  scene.spheres.push_back(Sphere{Vec3f::Zero(), 0.05f, ToId(SemanticClass::kNode), 1});
  const CameraIntrinsics k = OddCamera();
  const Pose X_WC = LookAt(Vec3(0, 0.5, 0), Vec3::Zero());
  const RenderedFrame frame = EmbreeRenderer(scene).Render(X_WC, k);
  // The sun is overhead: the top of the sphere (image up) is lit.
  const double r_px = 0.05 * k.fy / 0.5;
  const int cu = int(k.cx), cv = int(k.cy);
  const double top = Luma(frame.rgb.at(cu, cv - int(0.8 * r_px)));
  const double bottom = Luma(frame.rgb.at(cu, cv + int(0.8 * r_px)));
  EXPECT_GT(top, bottom + 30.0);
}

TEST(EmbreeRenderer, OutputIsDeterministic) {
  const HeadOnTube f;
  Scene scene = f.scene;
  scene.tubes.push_back(MakeTube({{0, -0.1, -0.3}, {0.02, 0.05, 0.3}}, 0.003f, SemanticClass::kCane, 2));
  scene.spheres.push_back(Sphere{Vec3f(0, 0, 0), 0.006f, ToId(SemanticClass::kNode), 3});
  const CameraIntrinsics k = OddCamera();
  const Pose X_WC = LookAt(Vec3(0.1, 0.3, 0.05), Vec3::Zero());
  const RenderedFrame a = EmbreeRenderer(scene).Render(X_WC, k);
  const EmbreeRenderer renderer(scene);
  const RenderedFrame b = renderer.Render(X_WC, k);
  const RenderedFrame c = renderer.Render(X_WC, k);
  for (const RenderedFrame* o : {&b, &c}) {
    EXPECT_EQ(a.depth.data, o->depth.data);
    EXPECT_EQ(a.semantic.data, o->semantic.data);
    EXPECT_EQ(a.instance.data, o->instance.data);
    ASSERT_EQ(a.rgb.data.size(), o->rgb.data.size());
    for (size_t i = 0; i < a.rgb.data.size(); ++i)
      ASSERT_TRUE(a.rgb.data[i].r == o->rgb.data[i].r && a.rgb.data[i].g == o->rgb.data[i].g &&
                  a.rgb.data[i].b == o->rgb.data[i].b);
  }
}

TEST(EmbreeRenderer, ImageSizesThatAreNotMultiplesOfThePacketRenderEveryPixel) {
  // 4 x 2 packets: a 7 x 5 image has partial packets on both edges.
  Mesh wall;
  wall.vertices = {Vec3f(-1, 0, -1), Vec3f(1, 0, -1), Vec3f(1, 0, 1), Vec3f(-1, 0, 1)};
  wall.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  wall.cls = ToId(SemanticClass::kPost);
  Scene scene;
  scene.meshes.push_back(wall);
  const CameraIntrinsics k = CameraIntrinsics::FromHfov(7, 5, 1.0, 0.05, 5.0);
  const RenderedFrame frame = EmbreeRenderer(scene).Render(LookAt(Vec3(0, 0.5, 0), Vec3::Zero()), k);
  for (float d : frame.depth.data) EXPECT_NEAR(d, 0.5, kDepthTol);  // a fronto-parallel wall
}

TEST(EmbreeRenderer, TrajectoryViewOfAnAssembledVineCentresTheTargetNode) {
  plants::PlantModel plant;
  plants::Organ cane;
  cane.id = 0;
  cane.cls = SemanticClass::kCane;
  cane.skeleton = {Eigen::Vector4d(0.1, 0, 0.9, 0.004), Eigen::Vector4d(0.1, 0, 1.3, 0.003)};
  plant.organs.push_back(cane);
  plant.organs.push_back(testing::NodeOrgan(1, 0, Vec3(0.1, 0, 1.05), 0.005, Vec3(0, 0, 1)));
  const Scene scene = AssembleScene(SceneParams{}, plant);
  TrajectoryParams tp;
  tp.target_height = 0.0;
  tp.views_per_region = 3;
  const auto poses = MakeTrajectory(tp, {plant.organs[1].position});
  const CameraIntrinsics k = OddCamera();
  const EmbreeRenderer renderer(scene);
  for (const TimedPose& pose : poses) {
    const RenderedFrame frame = renderer.Render(pose.X_WC, k);
    const int cu = int(k.cx), cv = int(k.cy);
    EXPECT_EQ(frame.instance.at(cu, cv), 2);
    EXPECT_EQ(frame.semantic.at(cu, cv), ToId(SemanticClass::kNode));
    EXPECT_NEAR(frame.depth.at(cu, cv), tp.distance - 0.005, kDepthTol);
  }
}

// A tube or sphere narrower than a pixel keeps its label along its length,
// and each of its labelled pixels back-projects onto it (within the
// sub-sample offset, well under 1 mm here), never at the depth of the wall
// behind it.
struct ThinStructures {
  static constexpr double kDistance = 0.5;  // camera to the structures (m)
  CameraIntrinsics camera = OddCamera();
  Pose X_WC = LookAt(Vec3(0, kDistance, 0), Vec3::Zero());
  double metres_per_px = kDistance / camera.fx;
  Scene scene;
  ThinStructures() {
    Mesh wall;  // behind everything, so that missed centre rays have a depth
    wall.vertices = {Vec3f(-1, -0.3f, -1), Vec3f(1, -0.3f, -1), Vec3f(1, -0.3f, 1), Vec3f(-1, -0.3f, 1)};
    wall.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
    wall.cls = ToId(SemanticClass::kPost);
    scene.meshes.push_back(wall);
  }
};

TEST(EmbreeRenderer, TubesNarrowerThanAPixelKeepTheirLabelAlongTheirLength) {
  for (const double width_px : {0.4, 0.8}) {
    for (const bool upright : {true, false}) {
      ThinStructures f;
      const double r = 0.5 * width_px * f.metres_per_px;
      // 0.3 m long, slanting by ~20 px across it so that the tube passes
      // every sub-pixel phase; upright tubes run down the rows, lying ones
      // along the columns.
      const double half = 0.15, slant = 0.02;
      const Vec3 a = upright ? Vec3(-slant / 2, 0, -half) : Vec3(-half, 0, -slant / 2);
      const Vec3 b = upright ? Vec3(slant / 2, 0, half) : Vec3(half, 0, slant / 2);
      f.scene.tubes.push_back(MakeTube({a, b}, float(r), SemanticClass::kCane, 7));
      const Polyline axis({a, b});
      const RenderedFrame frame = EmbreeRenderer(f.scene).Render(f.X_WC, f.camera);
      EmbreeRendererParams single;
      single.supersample = false;
      const RenderedFrame centre_only = EmbreeRenderer(f.scene, single).Render(f.X_WC, f.camera);

      // Rows (or columns) the tube crosses, without its ends.
      const Eigen::Vector2d pa = f.camera.Project(f.X_WC.inverse() * a);
      const Eigen::Vector2d pb = f.camera.Project(f.X_WC.inverse() * b);
      const int along0 = int(std::ceil(upright ? std::min(pa.y(), pb.y()) : std::min(pa.x(), pb.x()))) + 2;
      const int along1 = int(std::floor(upright ? std::max(pa.y(), pb.y()) : std::max(pa.x(), pb.x()))) - 2;
      const int across = upright ? f.camera.width : f.camera.height;
      auto at = [&](const auto& image, int s, int c) { return upright ? image.at(c, s) : image.at(s, c); };
      int lines = 0, kept = 0, kept_centre_only = 0, widest = 0;
      for (int s = along0; s <= along1; ++s) {
        int n = 0, n_centre = 0;
        for (int c = 0; c < across; ++c) {
          n_centre += at(centre_only.instance, s, c) == 7;
          if (at(frame.instance, s, c) != 7) continue;
          ++n;
          ASSERT_EQ(at(frame.semantic, s, c), ToId(SemanticClass::kCane));
          const int u = upright ? c : s, v = upright ? s : c;
          const float z = frame.depth.at(u, v);
          ASSERT_GT(z, 0.0f) << u << "," << v;
          double to_axis = 0;
          axis.Project(f.X_WC * BackProject(f.camera, u, v, z), &to_axis);
          ASSERT_LT(to_axis, 1e-3) << width_px << " px, " << u << "," << v;
          EXPECT_LT(to_axis, r + std::sqrt(2.0) / 3 * f.metres_per_px + 1e-5) << width_px << " px, " << u << "," << v;
        }
        ++lines;
        kept += n > 0;
        kept_centre_only += n_centre > 0;
        widest = std::max(widest, n);
      }
      ASSERT_GT(lines, 200);
      const double share = double(kept) / lines, share_centre_only = double(kept_centre_only) / lines;
      const std::string name = (upright ? "upright_" : "lying_") + std::to_string(int(10 * width_px));
      RecordProperty(name + "_px_rows_kept", std::to_string(share));
      RecordProperty(name + "_px_rows_kept_centre_only", std::to_string(share_centre_only));
      EXPECT_GE(share, 0.9) << width_px << " px, upright " << upright;
      // One ray per pixel loses it about as often as it is narrower than a pixel ...
      EXPECT_LT(share_centre_only, width_px + 0.1) << width_px << " px, upright " << upright;
      // ... and its label spreads at most to the two pixels it can touch.
      EXPECT_LE(widest, 2) << width_px << " px, upright " << upright;
    }
  }
}

TEST(EmbreeRenderer, SpheresNarrowerThanAPixelAreNotLost) {
  // Buds 1.2 px across at every sub-pixel phase: one ray per pixel misses
  // those centred near a pixel corner.
  ThinStructures f;
  const double r = 0.6 * f.metres_per_px;
  const int n = 7;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      // 12 px apart, shifted by 1/7 px per step in each direction.
      const double x = (12.0 * (i - n / 2) + i / double(n)) * f.metres_per_px;
      const double z = (12.0 * (j - n / 2) + j / double(n)) * f.metres_per_px;
      f.scene.spheres.push_back(Sphere{Vec3f(float(x), 0, float(z)), float(r), ToId(SemanticClass::kNode),
                                       uint16_t(1 + i * n + j)});
    }
  }
  const RenderedFrame frame = EmbreeRenderer(f.scene).Render(f.X_WC, f.camera);
  std::vector<int> pixels(n * n + 1, 0);
  for (int v = 0; v < f.camera.height; ++v) {
    for (int u = 0; u < f.camera.width; ++u) {
      const uint16_t id = frame.instance.at(u, v);
      if (id == 0) continue;
      ++pixels[id];
      const Sphere& s = f.scene.spheres[id - 1];
      const Vec3 p_W = f.X_WC * BackProject(f.camera, u, v, frame.depth.at(u, v));
      ASSERT_LT(std::abs((p_W - s.center.cast<double>()).norm() - r), 0.5 * f.metres_per_px) << u << "," << v;
    }
  }
  for (int id = 1; id <= n * n; ++id) EXPECT_GE(pixels[id], 1) << "sphere " << id;
}

TEST(EmbreeRenderer, SupersamplingLeavesWideSurfacesAlone) {
  // Canes 10 px wide are sampled by their centre rays only: labels and
  // depth are those of the renderer without supersampling.
  const HeadOnTube f;
  const CameraIntrinsics k = OddCamera();
  EmbreeRendererParams single;
  single.supersample = false;
  const RenderedFrame a = EmbreeRenderer(f.scene).Render(f.X_WC, k);
  const RenderedFrame b = EmbreeRenderer(f.scene, single).Render(f.X_WC, k);
  EXPECT_EQ(a.depth.data, b.depth.data);
  EXPECT_EQ(a.instance.data, b.instance.data);
}

TEST(EmbreeRenderer, SurfaceColourIsTheSameFromEveryView) {
  // Points on a textured cane and on the ground, each seen through the
  // centre pixel of two cameras from different directions and distances:
  // Lambert shading and a texture fixed to the surface give both the same
  // colour, and the texture makes the points differ from one another.
  Scene scene;
  scene.tubes.push_back(MakeTube({{-0.3, 0, 0.3}, {0.3, 0, 0.32}}, 0.006f, SemanticClass::kCane, 1));
  scene.meshes.push_back(AssembleScene(SceneParams{}, plants::PlantModel{}).meshes.at(0));  // the ground
  ASSERT_EQ(scene.meshes[0].cls, ToId(SemanticClass::kGround));
  const EmbreeRenderer renderer(scene);
  CameraIntrinsics k;  // a small window around the optical axis of the odd camera
  k.width = k.height = 33;
  k.fx = k.fy = OddCamera().fx;
  k.cx = k.cy = 16;
  k.min_depth = 0.05;
  k.max_depth = 5.0;
  struct Point {
    Vec3 p, normal;
  };
  std::vector<Point> points;
  for (int i = 0; i < 12; ++i) {
    const double x = -0.25 + 0.045 * i;
    points.push_back({Vec3(x, 0.006, 0.3 + 0.02 * (x + 0.3) / 0.6), Vec3::UnitY()});  // the cane's front
    points.push_back({Vec3(x, 0.2 + 0.013 * i, 0.0), Vec3::UnitZ()});                  // the ground
  }
  std::vector<double> luma;
  for (const Point& pt : points) {
    const Vec3 side = pt.normal.cross(Vec3::UnitX());  // both normals are perpendicular to x
    std::array<Rgb8, 2> seen;
    for (int view = 0; view < 2; ++view) {
      const double distance = view == 0 ? 0.3 : 0.42, tilt = view == 0 ? 0.35 : -0.3;  // rad off the normal
      const Vec3 eye = pt.p + distance * (std::cos(tilt) * pt.normal + std::sin(tilt) * side);
      const RenderedFrame frame = renderer.Render(LookAt(eye, pt.p), k);
      ASSERT_NEAR(frame.depth.at(16, 16), (pt.p - eye).norm(), 2e-4);
      seen[size_t(view)] = frame.rgb.at(16, 16);
    }
    EXPECT_LE(std::abs(seen[0].r - seen[1].r), 2) << pt.p.transpose();
    EXPECT_LE(std::abs(seen[0].g - seen[1].g), 2) << pt.p.transpose();
    EXPECT_LE(std::abs(seen[0].b - seen[1].b), 2) << pt.p.transpose();
    luma.push_back(Luma(seen[0]));
  }
  // The texture, not just the shading, varies from point to point.
  for (int kind = 0; kind < 2; ++kind) {
    double lo = 255, hi = 0;
    for (size_t i = size_t(kind); i < luma.size(); i += 2) {
      lo = std::min(lo, luma[i]);
      hi = std::max(hi, luma[i]);
    }
    EXPECT_GT(hi - lo, 10.0) << (kind == 0 ? "cane" : "ground");
  }
}

TEST(EmbreeRenderer, TexturedVineRendersByteIdentically) {
  // Same scene, same pose: the same bytes, from a second renderer and after
  // rendering other views (no state carries over between frames).
  const testing::VineScan vine = testing::GrownVineScan();
  const Scene& scene = vine.scene;
  const std::vector<TimedPose>& poses = vine.poses;
  ASSERT_GE(poses.size(), 2u);
  const CameraIntrinsics k = CameraParams{}.Intrinsics();
  const EmbreeRenderer first(scene), second(scene);
  const RenderedFrame a = first.Render(poses[0].X_WC, k);
  RenderedFrame b;
  second.Render(poses[1].X_WC, k, &b);
  second.Render(poses[0].X_WC, k, &b);
  EXPECT_EQ(a.depth.data, b.depth.data);
  EXPECT_EQ(a.semantic.data, b.semantic.data);
  EXPECT_EQ(a.instance.data, b.instance.data);
  ASSERT_EQ(a.rgb.data.size(), b.rgb.data.size());
  EXPECT_EQ(0, std::memcmp(a.rgb.data.data(), b.rgb.data.data(), a.rgb.data.size() * sizeof(Rgb8)));
}

TEST(EmbreeRendererParams, RejectsAThinThresholdOutOfRangeNamingTheField) {
  EmbreeRendererParams params;
  params.thin_px = 0.0;
  try {
    EmbreeRenderer renderer(Scene{}, params);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("thin_px"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(EmbreeRendererParams{}.Validate());
}

}  // namespace
}  // namespace pb::sim
