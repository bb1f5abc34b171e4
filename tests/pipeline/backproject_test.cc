#include "pipeline/backproject.h"

#include <gtest/gtest.h>

#include <cstring>

#include "core/rng.h"

namespace pb::pipeline {
namespace {

CameraIntrinsics SmallCamera() {
  CameraIntrinsics c;
  c.width = 64;
  c.height = 48;
  c.fx = 60;
  c.fy = 55;
  c.cx = 31.3;
  c.cy = 24.1;
  return c;
}

// A camera at a known oblique pose looking at the plane n . p = offset; the
// depth image is the exact ray-plane intersection per pixel.
struct PlaneShot {
  SensorFrame frame;
  Vec3 n = Vec3(0.2, -0.9, 0.3).normalized();
  double offset = -0.2;
};

PlaneShot MakePlaneShot(const CameraIntrinsics& cam) {
  PlaneShot shot;
  const Vec3 eye(0.05, 0.3, 1.0);
  shot.frame.X_WC = LookAt(eye, eye - 0.45 * shot.n + Vec3(0.02, 0.0, -0.03));
  shot.frame.depth = DepthImage(cam.width, cam.height, 0.0f);
  shot.frame.segmentation = LabelImage(cam.width, cam.height, ToId(SemanticClass::kCane));
  shot.frame.confidence = ConfidenceImage(cam.width, cam.height, 204);
  const Vec3 o = shot.frame.X_WC.translation();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Vec3 d = shot.frame.X_WC.linear() * cam.Ray(u, v);
      shot.frame.depth.at(u, v) = float((shot.offset - shot.n.dot(o)) / shot.n.dot(d));
    }
  return shot;
}

TEST(Backproject, PlaneAtKnownPoseLandsOnThePlane) {
  const CameraIntrinsics cam = SmallCamera();
  const PlaneShot shot = MakePlaneShot(cam);
  const SemanticCloud cloud = BackprojectFrame(shot.frame, cam, {});
  ASSERT_EQ(cloud.size(), size_t(cam.width * cam.height));
  for (const SemanticPoint& pt : cloud) {
    EXPECT_NEAR(shot.n.dot(pt.p.cast<double>()), shot.offset, 1e-6);
    EXPECT_EQ(pt.cls, ToId(SemanticClass::kCane));
    EXPECT_FLOAT_EQ(pt.prob, 0.8f);
  }
}

TEST(Backproject, PixelMapsThroughIntrinsicsAndPose) {
  const CameraIntrinsics cam = SmallCamera();
  SensorFrame f;
  f.X_WC = Pose::Identity();
  f.X_WC.translation() = Vec3(1, 2, 3);
  f.X_WC.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  f.depth = DepthImage(cam.width, cam.height, 0.0f);
  f.segmentation = LabelImage(cam.width, cam.height, 0);
  f.depth.at(40, 10) = 0.5f;
  f.segmentation.at(40, 10) = ToId(SemanticClass::kSpur);
  const SemanticCloud cloud = BackprojectFrame(f, cam, {});
  ASSERT_EQ(cloud.size(), 1u);
  const Vec3 p_C((40 - cam.cx) * 0.5 / cam.fx, (10 - cam.cy) * 0.5 / cam.fy, 0.5);
  const Vec3 expected(1 - p_C.y(), 2 + p_C.x(), 3 + p_C.z());
  EXPECT_LT((cloud[0].p.cast<double>() - expected).norm(), 1e-6);
  EXPECT_FLOAT_EQ(cloud[0].prob, 1.0f);  // no confidence image: certain
}

TEST(Backproject, DropsNonPlantFarAndMissingPixelsAndHonoursStride) {
  const CameraIntrinsics cam = SmallCamera();
  PlaneShot shot = MakePlaneShot(cam);
  shot.frame.segmentation.at(0, 0) = ToId(SemanticClass::kWire);
  shot.frame.segmentation.at(2, 0) = ToId(SemanticClass::kGround);
  shot.frame.segmentation.at(4, 0) = ToId(SemanticClass::kBackground);
  shot.frame.depth.at(6, 0) = 0.0f;
  shot.frame.depth.at(8, 0) = 2.0f;
  BackprojectParams params;
  params.stride = 2;
  params.max_depth = 1.5;
  const SemanticCloud cloud = BackprojectFrame(shot.frame, cam, params);
  EXPECT_EQ(cloud.size(), size_t(32 * 24 - 5));
}

// VINUM's mask clean-up on a label image with known components (x = cane,
// n = node, w = wire, . = background); min_mask_px 5.
TEST(RemoveSmallMasks, DropsTheDepthOfSmallPlantComponentsOnly) {
  const char* rows[] = {
      "xxxxx....n..w",  // a 5 x 3 cane block (14 px); a lone node pixel
      "xxxxn.......n",  // a node pixel inside the block; one at the end
      "xxxxx.x......",  // a diagonal cane chain of 5 px, 8-connected only
      ".......x..nn.",  // a 2 x 2 node block (4 px)
      "........x.nn.",
      ".........x...",
      "..........x..",
      "ww...........",  // wire is no plant mask: never removed
  };
  const int w = 13, h = 8;
  LabelImage labels(w, h, 0);
  DepthImage depth(w, h, 0.4f);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const char c = rows[v][u];
      labels.at(u, v) = ToId(c == 'x'   ? SemanticClass::kCane
                             : c == 'n' ? SemanticClass::kNode
                             : c == 'w' ? SemanticClass::kWire
                                        : SemanticClass::kBackground);
    }
  const size_t removed = RemoveSmallMasks(labels, 5, &depth);
  EXPECT_EQ(removed, 1u + 1u + 1u + 4u);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const bool small = rows[v][u] == 'n';
      EXPECT_EQ(depth.at(u, v), small ? 0.0f : 0.4f) << u << "," << v;
    }
  // At 4 px the node block stays; off (0) nothing changes.
  DepthImage again(w, h, 0.4f);
  EXPECT_EQ(RemoveSmallMasks(labels, 4, &again), 3u);
  EXPECT_EQ(again.at(10, 3), 0.4f);
  DepthImage off(w, h, 0.4f);
  EXPECT_EQ(RemoveSmallMasks(labels, 0, &off), 0u);
}

TEST(Backproject, NodeProbabilityIsTheConfidenceOfNodePixels) {
  const CameraIntrinsics cam = SmallCamera();
  SensorFrame f;
  f.depth = DepthImage(cam.width, cam.height, 0.0f);
  f.segmentation = LabelImage(cam.width, cam.height, 0);
  f.confidence = ConfidenceImage(cam.width, cam.height, 0);
  f.depth.at(3, 4) = f.depth.at(5, 4) = 0.5f;
  f.segmentation.at(3, 4) = ToId(SemanticClass::kNode);
  f.segmentation.at(5, 4) = ToId(SemanticClass::kCane);
  f.confidence.at(3, 4) = 153;
  f.confidence.at(5, 4) = 230;
  const SemanticCloud cloud = BackprojectFrame(f, cam, {});
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_FLOAT_EQ(cloud[0].node_prob, 0.6f);
  EXPECT_FLOAT_EQ(cloud[0].prob, 0.6f);
  EXPECT_EQ(cloud[1].node_prob, 0.0f);
  EXPECT_FLOAT_EQ(cloud[1].prob, 230.0f / 255.0f);
}

TEST(Backproject, SecondaryFlagsOfThePixelGoWithItsPoint) {
  const CameraIntrinsics cam = SmallCamera();
  SensorFrame f;
  f.depth = DepthImage(cam.width, cam.height, 0.0f);
  f.segmentation = LabelImage(cam.width, cam.height, ToId(SemanticClass::kCane));
  f.depth.at(3, 4) = f.depth.at(5, 4) = f.depth.at(7, 2) = 0.5f;
  // Without a secondary image every point has none.
  for (const SemanticPoint& pt : BackprojectFrame(f, cam, {})) EXPECT_EQ(pt.secondary, 0);
  f.secondary = LabelImage(cam.width, cam.height, 0);
  f.secondary.at(3, 4) = kSecondaryBud;
  f.secondary.at(7, 2) = kSecondaryDry | kSecondaryWound;
  f.secondary.at(6, 4) = kSecondaryBud;  // no depth: no point
  const SemanticCloud cloud = BackprojectFrame(f, cam, {});
  ASSERT_EQ(cloud.size(), 3u);
  // Row by row: (7, 2), then (3, 4) and (5, 4).
  EXPECT_EQ(cloud[0].secondary, kSecondaryDry | kSecondaryWound);
  EXPECT_EQ(cloud[1].secondary, kSecondaryBud);
  EXPECT_EQ(cloud[2].secondary, 0);
  EXPECT_EQ(BackprojectToCamera(f, cam, {})[1].secondary, kSecondaryBud);
}

TEST(Backproject, MismatchedImagesAreAnInputError) {
  const CameraIntrinsics cam = SmallCamera();
  PlaneShot shot = MakePlaneShot(cam);
  shot.frame.secondary = LabelImage(10, 10, 0);
  EXPECT_THROW(BackprojectFrame(shot.frame, cam, {}), InputError);
  shot.frame.secondary = {};
  shot.frame.segmentation = LabelImage(10, 10, 5);
  EXPECT_THROW(BackprojectFrame(shot.frame, cam, {}), InputError);
}

}  // namespace
}  // namespace pb::pipeline

namespace pb::pipeline {
namespace {

// The filtered depth the pipeline keeps between registration and fusion is
// the filtered image, bit for bit, and back-projects to the same points.
TEST(Backproject, FilteredDepthKeptAsChangesIsTheFilteredImage) {
  const CameraIntrinsics cam = SmallCamera();
  PlaneShot shot = MakePlaneShot(cam);
  Rng rng(7);
  for (float& z : shot.frame.depth.data) z += float(rng.Normal(0.0, 0.003));
  shot.frame.depth.at(10, 10) += 0.2f;  // a flying pixel
  BackprojectParams params;
  const DepthImage filtered = FilterDepth(shot.frame, params);
  const DepthChanges changes = ChangesOf(shot.frame.depth, filtered);
  EXPECT_GT(changes.pixel.size(), shot.frame.depth.data.size() / 2);  // the noise was smoothed
  const DepthImage restored = ApplyChanges(shot.frame.depth, changes);
  ASSERT_EQ(restored.data.size(), filtered.data.size());
  EXPECT_EQ(std::memcmp(restored.data.data(), filtered.data.data(), filtered.data.size() * sizeof(float)), 0);
  EXPECT_EQ(restored.at(10, 10), 0.0f);  // dropped, and kept dropped

  const CameraCloud direct = BackprojectToCamera(shot.frame, cam, params, /*filter=*/true);
  const CameraCloud kept = BackprojectDepth(shot.frame, restored, cam, params);
  ASSERT_EQ(direct.size(), kept.size());
  for (size_t i = 0; i < direct.size(); ++i) {
    EXPECT_EQ(direct[i].p_C, kept[i].p_C);
    EXPECT_EQ(direct[i].cls, kept[i].cls);
  }
  // A depth image of another size is refused, not read out of bounds.
  EXPECT_ANY_THROW(BackprojectDepth(shot.frame, DepthImage(8, 8, 0.5f), cam, params));
}

}  // namespace
}  // namespace pb::pipeline
