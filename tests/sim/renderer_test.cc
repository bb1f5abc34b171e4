#include "sim/renderer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/classes.h"
#include "core/polyline.h"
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

TEST(EmbreeRenderer, MissesAreEmptySky) {
  const HeadOnTube f;
  const CameraIntrinsics k = OddCamera();
  // Looking away from the tube.
  const RenderedFrame frame =
      EmbreeRenderer(f.scene).Render(LookAt(Vec3(0, f.d, 0), Vec3(0, 2 * f.d, 0)), k);
  const RenderedFrame empty = EmbreeRenderer(Scene{}).Render(f.X_WC, k);
  for (const RenderedFrame* fr : {&frame, &empty}) {
    for (size_t i = 0; i < fr->depth.data.size(); ++i) {
      ASSERT_EQ(fr->depth.data[i], 0.0f);
      ASSERT_EQ(fr->semantic.data[i], ToId(SemanticClass::kBackground));
      ASSERT_EQ(fr->instance.data[i], 0);
    }
  }
  // The sky is one colour, and the tube is not drawn in it.
  const Rgb8 sky = frame.rgb.data[0];
  for (const Rgb8& c : frame.rgb.data) ASSERT_TRUE(c.r == sky.r && c.g == sky.g && c.b == sky.b);
  const RenderedFrame hit = EmbreeRenderer(f.scene).Render(f.X_WC, k);
  const Rgb8 tube = hit.rgb.at(int(k.cx), int(k.cy));
  EXPECT_GT(std::abs(Luma(tube) - Luma(sky)), 20.0);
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

}  // namespace
}  // namespace pb::sim
