#include "pipeline/voxel_fusion.h"

#include <gtest/gtest.h>

namespace pb::pipeline {
namespace {

SemanticPoint Pt(float x, float y, float z, SemanticClass cls, float prob) {
  SemanticPoint p;
  p.p = Vec3f(x, y, z);
  p.cls = ToId(cls);
  p.prob = prob;
  return p;
}

TEST(VoxelFusion, HigherProbabilityReplacesAndTiesKeepTheFirst) {
  VoxelFusion fusion({});
  fusion.Add({Pt(0.0102f, 0.0203f, 0.0304f, SemanticClass::kCane, 0.6f)});
  fusion.Add({Pt(0.0107f, 0.0201f, 0.0309f, SemanticClass::kNode, 0.9f)});
  // Same voxel, equal probability: the first 0.9 point stays, exactly.
  fusion.Add({Pt(0.0101f, 0.0206f, 0.0302f, SemanticClass::kCane, 0.9f)});
  // Lower probability: no change.
  fusion.Add({Pt(0.0105f, 0.0205f, 0.0305f, SemanticClass::kSpur, 0.3f)});
  const SemanticCloud cloud = fusion.Cloud();
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(cloud[0].cls, ToId(SemanticClass::kNode));
  EXPECT_FLOAT_EQ(cloud[0].prob, 0.9f);
  EXPECT_EQ(cloud[0].p, Vec3f(0.0107f, 0.0201f, 0.0309f));
}

// VINUM keeps class, class probability and node probability per point; a
// more confident observation replaces all of them together.
TEST(VoxelFusion, NodeProbabilityTravelsWithTheSelectedObservation) {
  SemanticPoint node = Pt(0.0102f, 0.0203f, 0.0304f, SemanticClass::kNode, 0.7f);
  node.node_prob = 0.7f;
  const SemanticPoint cane = Pt(0.0107f, 0.0201f, 0.0309f, SemanticClass::kCane, 0.9f);
  SemanticPoint weak_node = Pt(0.0101f, 0.0206f, 0.0302f, SemanticClass::kNode, 0.5f);
  weak_node.node_prob = 0.5f;
  VoxelFusion fusion({});
  fusion.Add({node});
  fusion.Add({weak_node});  // less confident: the 0.7 node stays
  ASSERT_EQ(fusion.Cloud().size(), 1u);
  EXPECT_FLOAT_EQ(fusion.Cloud()[0].node_prob, 0.7f);
  fusion.Add({cane});  // more confident cane: its node_prob 0 comes with it
  const SemanticCloud cloud = fusion.Cloud();
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(cloud[0].cls, ToId(SemanticClass::kCane));
  EXPECT_FLOAT_EQ(cloud[0].prob, 0.9f);
  EXPECT_EQ(cloud[0].node_prob, 0.0f);
}

// The secondary flags (wound, dry, bud) are those of the observation kept,
// like its class.
TEST(VoxelFusion, SecondaryFlagsTravelWithTheSelectedObservation) {
  SemanticPoint bud = Pt(0.0102f, 0.0203f, 0.0304f, SemanticClass::kNode, 0.7f);
  bud.secondary = kSecondaryBud;
  SemanticPoint weak = Pt(0.0101f, 0.0206f, 0.0302f, SemanticClass::kCane, 0.5f);
  weak.secondary = kSecondaryDry;
  SemanticPoint strong = Pt(0.0107f, 0.0201f, 0.0309f, SemanticClass::kCane, 0.9f);
  strong.secondary = kSecondaryWound;
  VoxelFusion fusion({});
  fusion.Add({bud});
  fusion.Add({weak});  // less confident: the bud stays, without the dry flag
  ASSERT_EQ(fusion.Cloud().size(), 1u);
  EXPECT_EQ(fusion.Cloud()[0].secondary, kSecondaryBud);
  fusion.Add({strong});  // more confident: its flags replace the bud's
  EXPECT_EQ(fusion.Cloud()[0].cls, ToId(SemanticClass::kCane));
  EXPECT_EQ(fusion.Cloud()[0].secondary, kSecondaryWound);
}

TEST(VoxelFusion, DensePatchGivesOnePointPerVoxel) {
  FusionParams params;
  params.voxel_size = 0.001;
  VoxelFusion fusion(params);
  // A 10 x 10 mm patch sampled every 0.25 mm inside one voxel layer.
  SemanticCloud patch;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      patch.push_back(Pt(0.000125f + 0.00025f * i, -0.009875f + 0.00025f * j, 0.0005f,
                         SemanticClass::kCordon, 1.0f));
  fusion.Add(patch);
  fusion.Add(patch);
  EXPECT_EQ(fusion.size(), 100u);
  EXPECT_EQ(fusion.Cloud().size(), 100u);
}

TEST(VoxelFusion, NegativeCoordinatesFloorIntoSeparateVoxels) {
  VoxelFusion fusion({});
  fusion.Add({Pt(-0.0004f, 0.0f, 0.0f, SemanticClass::kCane, 1.0f),
              Pt(0.0004f, 0.0f, 0.0f, SemanticClass::kCane, 1.0f)});
  EXPECT_EQ(fusion.size(), 2u);
}

TEST(VoxelFusion, CloudIsOrderedAndIndependentOfInsertionOrder) {
  SemanticCloud pts;
  for (int i = 0; i < 200; ++i)
    pts.push_back(Pt(0.0013f * float(i % 17) - 0.01f, 0.0021f * float(i % 7), 0.0007f * float(i),
                     SemanticClass::kCane, 0.5f + 0.002f * float(i)));
  VoxelFusion a({}), b({});
  a.Add(pts);
  SemanticCloud reversed(pts.rbegin(), pts.rend());
  b.Add(reversed);
  const SemanticCloud ca = a.Cloud(), cb = b.Cloud();
  ASSERT_EQ(ca.size(), cb.size());
  for (size_t i = 0; i < ca.size(); ++i) {
    EXPECT_EQ(ca[i].p, cb[i].p);
    EXPECT_EQ(ca[i].prob, cb[i].prob);
  }
}

}  // namespace
}  // namespace pb::pipeline
