#include "sim/mujoco_renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/classes.h"
#include "core/error.h"
#include "sim/renderer.h"
#include "sim_test_util.h"

namespace pb::sim {
namespace {

using testing::BackProject;
using testing::MakeTube;
using testing::OddCamera;

// Deepest point of an inscribed polygon of n facets below a circle of radius r.
double FacetSag(double r, int n) { return r * (1.0 - std::cos(std::numbers::pi / n)); }

// Centroid (u, v) of the pixels carrying `instance`, and their count.
Eigen::Vector3d Blob(const RenderedFrame& f, uint16_t instance) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int v = 0; v < f.instance.height; ++v) {
    for (int u = 0; u < f.instance.width; ++u) {
      if (f.instance.at(u, v) == instance) sum += Eigen::Vector3d(u, v, 1);
    }
  }
  return sum.z() > 0 ? Eigen::Vector3d(sum.x() / sum.z(), sum.y() / sum.z(), sum.z()) : sum;
}

TEST(MujocoRenderer, TubeHeadOnHasDepthLabelsAndWidth) {
  const double r = 0.005, d = 0.4;
  Scene scene;
  scene.tubes.push_back(MakeTube({{-1, 0, 0}, {1, 0, 0}}, float(r), SemanticClass::kCane, 7));
  const CameraIntrinsics k = OddCamera();
  MujocoRenderer renderer(scene, k);
  const RenderedFrame frame = renderer.Render(LookAt(Vec3(0, d, 0), Vec3::Zero()));
  const int cu = int(k.cx), cv = int(k.cy);

  // The surface lies between the circle and its inscribed polygon.
  EXPECT_LE(frame.depth.at(cu, cv), d - r + FacetSag(r, renderer.num_slices()) + 1e-5);
  EXPECT_GE(frame.depth.at(cu, cv), d - r - 1e-5);
  EXPECT_EQ(frame.semantic.at(cu, cv), ToId(SemanticClass::kCane));
  EXPECT_EQ(frame.instance.at(cu, cv), 7);
  for (int u = 0; u < k.width; ++u) ASSERT_EQ(frame.instance.at(u, cv), 7) << "u=" << u;
  int rows = 0;
  for (int v = 0; v < k.height; ++v) rows += frame.instance.at(cu, v) == 7;
  EXPECT_NEAR(rows, 2.0 * r * k.fy / d, 1.5);
  // Nothing else: background and no depth off the tube.
  EXPECT_EQ(frame.semantic.at(cu, 10), ToId(SemanticClass::kBackground));
  EXPECT_EQ(frame.depth.at(cu, 10), 0.0f);
}

// A camera rolled and pitched: every hit on a ground mesh back-projects onto
// the plane (pose, projection and depth linearisation agree), and the
// labels of a closed, off-origin box mesh land where Embree puts them.
TEST(MujocoRenderer, MeshesBackProjectOntoTheirSurfaces) {
  Scene scene;
  Mesh ground;
  ground.vertices = {{1, 2, 0.1f}, {3, 2, 0.1f}, {3, 4, 0.1f}, {1, 4, 0.1f}};
  ground.triangles = {{0, 1, 2}, {0, 2, 3}};
  ground.cls = ToId(SemanticClass::kGround);
  scene.meshes.push_back(ground);
  Mesh box;  // a 10 cm cube at (2.2, 3.1, 0.2), outward faces
  for (int i = 0; i < 8; ++i) {
    box.vertices.emplace_back(2.2f + 0.05f * ((i & 1) ? 1 : -1), 3.1f + 0.05f * ((i & 2) ? 1 : -1),
                              0.2f + 0.05f * ((i & 4) ? 1 : -1));
  }
  box.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  box.cls = ToId(SemanticClass::kPot);
  box.instance = 9;
  scene.meshes.push_back(box);

  const CameraIntrinsics k = OddCamera();
  const Pose X_WC = LookAt(Vec3(2.6, 2.5, 0.9), Vec3(2.1, 3.2, 0.1), Vec3(0.3, 0, 1).normalized());
  MujocoRenderer renderer(scene, k);
  const RenderedFrame frame = renderer.Render(X_WC);
  int ground_hits = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      if (frame.semantic.at(u, v) != ToId(SemanticClass::kGround) || frame.depth.at(u, v) == 0.0f)
        continue;
      ++ground_hits;
      const Vec3 p_W = X_WC * BackProject(k, u, v, frame.depth.at(u, v));
      ASSERT_NEAR(p_W.z(), 0.1, 1e-4) << u << ", " << v;
    }
  }
  EXPECT_GT(ground_hits, 10000);

  const RenderedFrame embree = EmbreeRenderer(scene).Render(X_WC, k);
  const Eigen::Vector3d blob_m = Blob(frame, 9), blob_e = Blob(embree, 9);
  ASSERT_GT(blob_e.z(), 1000);
  EXPECT_NEAR(blob_m.x(), blob_e.x(), 0.1);
  EXPECT_NEAR(blob_m.y(), blob_e.y(), 0.1);
  EXPECT_NEAR(blob_m.z(), blob_e.z(), 0.01 * blob_e.z());
}

// Thick tubes get more facets: a 40 mm trellis post seen head-on stays
// within the sag budget, where 12 slices would sink up to 1.4 mm.
TEST(MujocoRenderer, TessellationFollowsTheThickestTube) {
  const double r = 0.04, d = 0.5;
  Scene scene;
  scene.tubes.push_back(MakeTube({{0, 0, 0}, {0, 0, 2}}, float(r), SemanticClass::kPost, 0));
  scene.tubes.push_back(MakeTube({{-1, 0.2, 1}, {1, 0.2, 1}}, 0.002f, SemanticClass::kWire, 0));
  const CameraIntrinsics k = OddCamera();
  const MujocoRendererParams params;
  MujocoRenderer renderer(scene, k, params);
  EXPECT_GE(renderer.num_slices(), 20);
  EXPECT_LE(FacetSag(r, renderer.num_slices()), params.max_facet_sag);
  EXPECT_EQ(renderer.num_stacks(), params.min_stacks);  // no spheres
  // Any view direction: rotate the camera about the post.
  for (double a = 0.0; a < 1.0; a += 0.13) {
    const Pose X_WC = LookAt(Vec3(d * std::cos(a), d * std::sin(a), 0.5), Vec3(0, 0, 0.5));
    const RenderedFrame f = renderer.Render(X_WC);
    const float z = f.depth.at(int(k.cx), int(k.cy));
    EXPECT_GE(z, d - r - 1e-5) << a;
    EXPECT_LE(z, d - r + params.max_facet_sag + 1e-5) << a;
  }
}

// A single triangle (as a leaf would be): MuJoCo wants 4 vertices and culls
// back faces by default; both are handled.
TEST(MujocoRenderer, SingleTriangleIsSeenFromBothSides) {
  Scene scene;
  Mesh leaf;
  leaf.vertices = {{-0.05f, 0, -0.05f}, {0.05f, 0, -0.05f}, {0, 0, 0.06f}};
  leaf.triangles = {{0, 1, 2}};
  leaf.cls = ToId(SemanticClass::kLeaf);
  leaf.instance = 4;
  scene.meshes.push_back(leaf);
  const CameraIntrinsics k = OddCamera();
  MujocoRenderer renderer(scene, k);
  for (double side : {-1.0, 1.0}) {
    const RenderedFrame f = renderer.Render(LookAt(Vec3(0, 0.3 * side, 0), Vec3::Zero()));
    EXPECT_EQ(f.instance.at(int(k.cx), int(k.cy)), 4) << side;
    EXPECT_NEAR(f.depth.at(int(k.cx), int(k.cy)), 0.3, 1e-4) << side;
  }
}

// A steep cone segment (20 mm to 5 mm radius over 40 mm): the capsules of
// interpolated radius reproduce Embree's round cone, where one capsule of the
// mean radius would not. Fine facets, so that only the cone approximation
// is measured.
TEST(MujocoRenderer, SteepConeSegmentMatchesEmbree) {
  Scene scene;
  Tube cone = MakeTube({{0, 0, -0.02}, {0, 0, 0.02}}, 0.02f, SemanticClass::kTrunk, 3);
  cone.points[1].w() = 0.005f;
  scene.tubes.push_back(cone);
  const CameraIntrinsics k = OddCamera();
  const Pose X_WC = LookAt(Vec3(0.25, 0.15, 0.05), Vec3::Zero());
  const RenderedFrame e = EmbreeRenderer(scene).Render(X_WC, k);
  auto compare = [&](double max_radius_step) {
    MujocoRendererParams p;
    p.min_slices = 64;
    p.min_stacks = 32;
    p.max_radius_step = max_radius_step;
    const RenderedFrame m = MujocoRenderer(scene, k, p).Render(X_WC);
    std::vector<double> diff;
    for (size_t i = 0; i < e.depth.data.size(); ++i) {
      if (e.depth.data[i] > 0 && m.depth.data[i] > 0) diff.push_back(std::abs(e.depth.data[i] - m.depth.data[i]));
    }
    std::nth_element(diff.begin(), diff.begin() + diff.size() / 2, diff.end());
    return std::pair{diff[diff.size() / 2], Blob(m, 3).z() / Blob(e, 3).z()};
  };
  const auto [split_median, split_area] = compare(1e-4);
  EXPECT_LT(split_median, 1e-4);
  EXPECT_NEAR(split_area, 1.0, 0.01);
  const auto [mean_median, mean_area] = compare(1.0);  // one capsule of the mean radius
  EXPECT_GT(std::abs(mean_area - 1.0), 0.05);
  EXPECT_GT(mean_median, 10 * split_median);
}

// An off-centre principal point shifts the image as it does in Embree (fine
// tessellation, so that the silhouettes compare projection, not facets).
TEST(MujocoRenderer, OffCentrePrincipalPointMatchesEmbree) {
  MujocoRendererParams fine;
  fine.min_slices = 64;
  fine.min_stacks = 32;
  Scene scene;
  scene.spheres.push_back(Sphere{Vec3f(0.06f, -0.03f, 0.02f), 0.02f, ToId(SemanticClass::kNode), 5});
  scene.spheres.push_back(Sphere{Vec3f(-0.05f, 0.04f, -0.03f), 0.015f, ToId(SemanticClass::kFruit), 6});
  const Pose X_WC = LookAt(Vec3(0.1, 0.35, 0.12), Vec3::Zero());
  for (const auto& [dcx, dcy] : {std::pair{0.0, 0.0}, std::pair{37.3, -21.6}}) {
    CameraIntrinsics k = OddCamera();
    k.cx += dcx;
    k.cy += dcy;
    MujocoRenderer mujoco(scene, k, fine);
    const RenderedFrame m = mujoco.Render(X_WC);
    const RenderedFrame e = EmbreeRenderer(scene).Render(X_WC, k);
    for (uint16_t id : {uint16_t(5), uint16_t(6)}) {
      const Eigen::Vector3d bm = Blob(m, id), be = Blob(e, id);
      ASSERT_GT(be.z(), 500) << id;
      EXPECT_NEAR(bm.x(), be.x(), 0.1) << "cx shift " << dcx << ", sphere " << id;
      EXPECT_NEAR(bm.y(), be.y(), 0.1) << "cy shift " << dcy << ", sphere " << id;
      EXPECT_NEAR(bm.z(), be.z(), 0.005 * be.z()) << id;
    }
  }
}

TEST(MujocoRenderer, DepthOutsideTheSensorRangeIsDroppedButLabelled) {
  Scene scene;
  scene.spheres.push_back(Sphere{Vec3f(0, 0, 0), 0.05f, ToId(SemanticClass::kFruit), 3});
  CameraIntrinsics k = OddCamera(0.05, 0.5);
  MujocoRenderer renderer(scene, k);
  const int cu = int(k.cx), cv = int(k.cy);
  const RenderedFrame near = renderer.Render(LookAt(Vec3(0, 0.4, 0), Vec3::Zero()));
  // On or (by facets, at most twice the sag budget at a quad's centre) behind the sphere.
  EXPECT_GE(near.depth.at(cu, cv), 0.35 - 1e-5);
  EXPECT_LE(near.depth.at(cu, cv), 0.35 + 2 * MujocoRendererParams{}.max_facet_sag);
  const RenderedFrame far = renderer.Render(LookAt(Vec3(0, 0.8, 0), Vec3::Zero()));
  EXPECT_EQ(far.depth.at(cu, cv), 0.0f);
  EXPECT_EQ(far.semantic.at(cu, cv), ToId(SemanticClass::kFruit));
  EXPECT_EQ(far.instance.at(cu, cv), 3);
}

// Each renderer owns its OpenGL context; interleaved renders do not mix.
TEST(MujocoRenderer, TwoRenderersInterleave) {
  Scene a, b;
  a.spheres.push_back(Sphere{Vec3f(0, 0, 0), 0.05f, ToId(SemanticClass::kFruit), 1});
  b.tubes.push_back(MakeTube({{-1, 0, 0}, {1, 0, 0}}, 0.01f, SemanticClass::kWire, 2));
  const CameraIntrinsics k = OddCamera();
  const Pose X_WC = LookAt(Vec3(0, 0.4, 0), Vec3::Zero());
  MujocoRenderer ra(a, k);
  {
    MujocoRenderer rb(b, k);
    EXPECT_EQ(ra.Render(X_WC).instance.at(int(k.cx), int(k.cy)), 1);
    EXPECT_EQ(rb.Render(X_WC).instance.at(int(k.cx), int(k.cy)), 2);
  }
  EXPECT_EQ(ra.Render(X_WC).instance.at(int(k.cx), int(k.cy)), 1);
}

TEST(MujocoRenderer, EmptySceneIsAllBackground) {
  const CameraIntrinsics k = OddCamera();
  MujocoRenderer renderer(Scene{}, k);
  const RenderedFrame f = renderer.Render(LookAt(Vec3(0, 1, 0), Vec3::Zero()));
  ASSERT_EQ(f.depth.width, k.width);
  ASSERT_EQ(f.depth.height, k.height);
  for (size_t i = 0; i < f.depth.data.size(); ++i) {
    ASSERT_EQ(f.depth.data[i], 0.0f);
    ASSERT_EQ(f.semantic.data[i], ToId(SemanticClass::kBackground));
    ASSERT_EQ(f.instance.data[i], 0);
  }
}

TEST(MujocoRenderer, NonSquarePixelsAreRejected) {
  CameraIntrinsics k = OddCamera();
  k.fy *= 1.01;
  try {
    MujocoRenderer renderer(Scene{}, k);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fx"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("MuJoCo"), std::string::npos) << e.what();
  }
  MujocoRendererParams p;
  p.min_stacks = 7;
  EXPECT_THROW(MujocoRenderer(Scene{}, OddCamera(), p), InputError);
}

}  // namespace
}  // namespace pb::sim
