// Vid2Cuts multi-view labels: a point seen with known labels in hand-made
// keyframes (uniform label and depth images, so the pixel the point falls on
// has a known label and depth).
#include "pipeline/multiview_labels.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pb::pipeline {
namespace {

const Vec3 kPoint(0.1, 0.05, 1.0);

// 64 x 48, 56 degrees wide (a half field of view of 28 degrees).
CameraIntrinsics SmallCamera() { return CameraIntrinsics::FromHfov(64, 48, 56.0 * M_PI / 180, 0.1, 3.0); }

// Keyframes of one stream, each with its pose kept beside the stream (the
// frames' own reported poses are left wrong: the given poses must be used).
struct Views {
  SensorStream stream{SmallCamera(), {}};
  std::vector<Pose> X_WC;
  std::vector<int> keyframes;

  // A keyframe at `eye` looking at `target`, every pixel labelled `cls`
  // with depth `depth` (m).
  void Add(const Vec3& eye, const Vec3& target, SemanticClass cls, float depth) {
    SensorFrame f;
    f.X_WC = Pose(Eigen::Translation3d(0, 0, -7));
    f.depth = DepthImage(64, 48, depth);
    f.segmentation = LabelImage(64, 48, ToId(cls));
    f.confidence = ConfidenceImage(64, 48, 255);
    keyframes.push_back(int(stream.frames.size()));
    stream.frames.push_back(f);
    X_WC.push_back(LookAt(eye, target));
  }
  // A keyframe looking straight at kPoint from kPoint + offset: the point
  // is at the image centre, at depth |offset|, plus `depth_error`.
  void AddFacing(const Vec3& offset, SemanticClass cls, float depth_error = 0) {
    Add(kPoint + offset, kPoint, cls, float(offset.norm()) + depth_error);
  }
};

SemanticCloud OnePoint(SemanticClass fused) {
  SemanticPoint pt;
  pt.p = kPoint.cast<float>();
  pt.cls = ToId(fused);
  pt.prob = 0.9f;
  pt.node_prob = fused == SemanticClass::kNode ? 0.9f : 0.0f;
  return {pt};
}

MultiviewLabels Vote(const SemanticCloud& cloud, const Views& views, MultiviewLabelParams params = {}) {
  return VoteMultiviewLabels(cloud, views.stream, views.keyframes, views.X_WC, params);
}

TEST(Multiview, MostCommonClassOverTheKeyframesThatSeeThePoint) {
  Views views;
  views.AddFacing({0, 0.4, 0}, SemanticClass::kCane);
  views.AddFacing({0.1, 0.4, 0.05}, SemanticClass::kCane);
  views.AddFacing({-0.1, 0.4, 0}, SemanticClass::kSpur);
  // Occluded: the keyframe's surface is 5 cm in front of the point.
  views.AddFacing({0, 0.4, 0.1}, SemanticClass::kLeaf, -0.05f);
  // The point floats 5 cm in front of what this keyframe saw.
  views.AddFacing({0.05, 0.4, -0.1}, SemanticClass::kLeaf, 0.05f);
  // No depth at the point's pixel.
  views.AddFacing({-0.05, 0.4, 0.1}, SemanticClass::kLeaf);
  views.stream.frames.back().depth = DepthImage(64, 48, 0.0f);
  // Behind the camera: looking away from the point.
  const Vec3 eye = kPoint + Vec3(0, 0.4, 0);
  views.Add(eye, eye + Vec3(0, 0.4, 0), SemanticClass::kLeaf, 0.4f);
  // In front but 60 degrees off the optical axis: outside the image
  // (its half field of view is 28 degrees), at the depth the point has.
  views.Add(eye, eye + Vec3(std::sin(M_PI / 3), -std::cos(M_PI / 3), 0), SemanticClass::kLeaf, 0.2f);

  const MultiviewLabels out = Vote(OnePoint(SemanticClass::kNode), views);
  ASSERT_EQ(out.cloud.size(), 1u);
  EXPECT_EQ(out.cloud[0].cls, ToId(SemanticClass::kCane));
  EXPECT_EQ(out.votes[0], 3);
  EXPECT_EQ(out.winner[0], 2);
  EXPECT_FLOAT_EQ(out.cloud[0].prob, 2.0f / 3.0f);
  EXPECT_EQ(out.cloud[0].node_prob, 0.0f);
  EXPECT_EQ(out.cloud[0].p, kPoint.cast<float>());
}

TEST(Multiview, PointSeenByNoKeyframeKeepsItsFusedClass) {
  Views views;
  views.AddFacing({0, 0.4, 0}, SemanticClass::kCane);
  views.AddFacing({0.1, 0.4, 0.05}, SemanticClass::kSpur);
  SemanticCloud cloud = OnePoint(SemanticClass::kNode);
  cloud[0].p += Vec3f(0, 0, 3);  // far above every view
  const MultiviewLabels out = Vote(cloud, views);
  EXPECT_EQ(out.votes[0], 0);
  EXPECT_EQ(out.winner[0], 0);
  EXPECT_EQ(out.cloud[0].cls, ToId(SemanticClass::kNode));
  EXPECT_EQ(out.cloud[0].prob, 0.9f);
  EXPECT_EQ(out.cloud[0].node_prob, 0.9f);
}

TEST(Multiview, TieGoesToTheFusedClassElseTheLowestId) {
  Views views;
  views.AddFacing({0, 0.4, 0}, SemanticClass::kCane);
  views.AddFacing({0.1, 0.4, 0.05}, SemanticClass::kSpur);
  // Cane (5) and spur (4) one vote each.
  EXPECT_EQ(Vote(OnePoint(SemanticClass::kCane), views).cloud[0].cls, ToId(SemanticClass::kCane));
  EXPECT_EQ(Vote(OnePoint(SemanticClass::kLeaf), views).cloud[0].cls, ToId(SemanticClass::kSpur));
  views.AddFacing({-0.1, 0.4, 0}, SemanticClass::kNode);
  const MultiviewLabels out = Vote(OnePoint(SemanticClass::kCane), views);
  EXPECT_EQ(out.cloud[0].cls, ToId(SemanticClass::kCane));
  EXPECT_FLOAT_EQ(out.cloud[0].prob, 1.0f / 3.0f);
}

TEST(Multiview, DepthToleranceDecidesVisibility) {
  Views views;
  views.AddFacing({0, 0.4, 0}, SemanticClass::kCane, 0.008f);
  views.AddFacing({0.1, 0.4, 0.05}, SemanticClass::kSpur, -0.012f);
  const MultiviewLabels strict = Vote(OnePoint(SemanticClass::kLeaf), views);
  EXPECT_EQ(strict.votes[0], 1);
  EXPECT_EQ(strict.cloud[0].cls, ToId(SemanticClass::kCane));
  MultiviewLabelParams loose;
  loose.depth_tolerance = 0.02;
  EXPECT_EQ(Vote(OnePoint(SemanticClass::kLeaf), views, loose).votes[0], 2);
}

// Each flag is set by at least half of the keyframes that see the point.
TEST(Multiview, SecondaryFlagsAreVotedFlagByFlag) {
  Views views;
  views.AddFacing({0, 0.4, 0}, SemanticClass::kCane);
  views.AddFacing({0.1, 0.4, 0.05}, SemanticClass::kCane);
  views.AddFacing({-0.1, 0.4, 0}, SemanticClass::kCane);
  // An occluded keyframe showing every flag does not vote.
  views.AddFacing({0, 0.4, 0.1}, SemanticClass::kCane, -0.05f);
  const uint8_t all = kSecondaryWound | kSecondaryDry | kSecondaryBud;
  auto flags = [&](int k, uint8_t bits) {
    views.stream.frames[size_t(k)].secondary = LabelImage(64, 48, bits);
  };
  flags(0, kSecondaryBud | kSecondaryDry);
  flags(1, kSecondaryBud);
  flags(2, 0);
  flags(3, all);
  SemanticCloud cloud = OnePoint(SemanticClass::kCane);
  cloud[0].secondary = kSecondaryWound;  // the fused flag, outvoted
  MultiviewLabels out = Vote(cloud, views);
  ASSERT_EQ(out.votes[0], 3);
  // Bud in 2 of 3: set. Dry in 1 of 3, wound in 0 of 3: cleared.
  EXPECT_EQ(out.cloud[0].secondary, kSecondaryBud);
  // A keyframe without a secondary image shows none: bud in 2 of 4 (a tie) stays set.
  views.AddFacing({0.05, 0.4, -0.1}, SemanticClass::kCane);
  out = Vote(cloud, views);
  ASSERT_EQ(out.votes[0], 4);
  EXPECT_EQ(out.cloud[0].secondary, kSecondaryBud);
  // Another keyframe with dry only: bud and dry 2 of 5 each, both cleared.
  views.AddFacing({-0.05, 0.4, -0.1}, SemanticClass::kCane);
  flags(5, kSecondaryDry);
  out = Vote(cloud, views);
  ASSERT_EQ(out.votes[0], 5);
  EXPECT_EQ(out.cloud[0].secondary, 0);
  // Unseen: the fused flags stay.
  cloud[0].p += Vec3f(0, 0, 3);
  EXPECT_EQ(Vote(cloud, views).cloud[0].secondary, kSecondaryWound);
}

TEST(Multiview, KeyframeOfAnotherSizeIsAnInputError) {
  Views views;
  views.AddFacing({0, 0.4, 0}, SemanticClass::kCane);
  views.stream.frames[0].secondary = LabelImage(32, 24, 0);
  EXPECT_THROW(Vote(OnePoint(SemanticClass::kLeaf), views), InputError);
  views.stream.frames[0].secondary = {};
  views.stream.frames[0].segmentation = LabelImage(32, 24, 0);
  EXPECT_THROW(Vote(OnePoint(SemanticClass::kLeaf), views), InputError);
  views.keyframes = {3};
  EXPECT_THROW(Vote(OnePoint(SemanticClass::kLeaf), views), InputError);
}

}  // namespace
}  // namespace pb::pipeline
