#include "pipeline/pipeline.h"

#include <gtest/gtest.h>

#include "pipeline/wood_tree.h"
#include "tests/pipeline/synthetic.h"

namespace pb::pipeline {
namespace {

// Six views of the region from the +y side at 0.4 m, about 0.7 mm per pixel.
SensorStream RenderRegion(const testing::Scene& scene) {
  SensorStream stream;
  stream.camera.width = 640;
  stream.camera.height = 480;
  stream.camera.fx = stream.camera.fy = 570;
  stream.camera.cx = 319.5;
  stream.camera.cy = 239.5;
  const Vec3 target(0, 0, 1.06);
  const Vec3 dirs[] = {Vec3(0, 1, 0), Vec3(0.5, 1, 0.3), Vec3(-0.5, 1, 0.3),
                       Vec3(0.6, 1, -0.2), Vec3(-0.6, 1, -0.2), Vec3(0, 1, 0.6)};
  double t = 0;
  for (const Vec3& d : dirs) {
    const Pose X_WC = LookAt(target + 0.4 * d.normalized(), target);
    SensorFrame frame = testing::RenderFrame(scene, stream.camera, X_WC);
    frame.timestamp = t += 1.0;
    stream.frames.push_back(std::move(frame));
  }
  return stream;
}

TEST(PipelineStages, RenderedSpurRegionGivesTheRegionAndThickness) {
  const testing::SpurRegion truth = testing::MakeSpurRegion({0.0080, 0.0064, 0.0092});
  const SensorStream stream = RenderRegion(truth.scene);
  const PipelineParams params;
  VoxelFusion fusion(params.fusion);
  for (const SensorFrame& f : stream.frames)
    fusion.Add(BackprojectFrame(f, stream.camera, params.backproject));
  const std::vector<Instance> instances = ClusterInstances(fusion.Cloud(), params.cluster);
  const agronomy::PlantGraph graph = BuildOrganGraph(instances, params.graph, 0.15);

  ASSERT_EQ(graph.regions.size(), 1u);
  const agronomy::GraphRegion& region = graph.regions[0];
  ASSERT_EQ(region.canes.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const agronomy::GraphOrgan& cane = graph.organ(region.canes[k]);
    SCOPED_TRACE("cane " + std::to_string(k));
    EXPECT_LT((cane.axis.points().front() - truth.cane_axes[k].front()).norm(), 0.004);
    EXPECT_NEAR(cane.diameter, truth.cane_diameters[k], 0.0002);
    const std::vector<int> nodes = graph.ChildrenOfClass(cane.id, SemanticClass::kNode);
    ASSERT_EQ(nodes.size(), truth.node_s[k].size());
    for (size_t n = 0; n < nodes.size(); ++n)
      EXPECT_LT((graph.organ(nodes[n]).position - truth.node_centres[k][n]).norm(), 0.003);
  }
}

TEST(RunPipeline, FillsEveryStageAndUsesTheReportedPoses) {
  const testing::SpurRegion truth = testing::MakeSpurRegion({0.0080, 0.0064});
  SensorStream stream = RenderRegion(truth.scene);
  // One frame without depth (a dropped frame) is skipped, its pose kept.
  stream.frames.push_back(SensorFrame{});
  const PipelineResult result = RunPipeline(stream, {}, {});
  ASSERT_EQ(result.poses.size(), stream.frames.size());
  for (size_t i = 0; i < stream.frames.size(); ++i)
    EXPECT_TRUE(result.poses[i].isApprox(stream.frames[i].X_WC));
  ASSERT_EQ(result.frame_use.size(), stream.frames.size());
  EXPECT_EQ(result.frame_use.back(), FrameUse::kNoDepth);
  EXPECT_EQ(result.frame_use.front(), FrameUse::kUsed);
  EXPECT_EQ(result.crop, "grapevine");
  EXPECT_EQ(result.rules, "spur") << "the region's cordon makes it a spur-pruned vine";
  for (const char* stage : {"backproject", "registration", "fusion", "cluster", "graph", "rules"}) {
    ASSERT_TRUE(result.timings_s.count(stage)) << stage;
    EXPECT_GE(result.timings_s.at(stage), 0.0);
  }
  EXPECT_GT(result.cloud.size(), 10000u);
  EXPECT_EQ(result.graph.regions.size(), 1u);
  EXPECT_FALSE(result.cuts.empty());
  for (const agronomy::Cut& cut : result.cuts) EXPECT_EQ(cut.region, 0);
}

// VINUM's mask clean-up runs on the depth both passes back-project: a speck
// of cane label in every frame reaches the fused cloud without it and not
// with it, with registration off and with ICP (whose second pass reuses the
// prepared depth).
TEST(RunPipeline, SmallMasksNeverReachTheFusedCloud) {
  const testing::SpurRegion truth = testing::MakeSpurRegion({0.0080});
  SensorStream stream = RenderRegion(truth.scene);
  std::vector<Vec3> specks_W;
  for (SensorFrame& frame : stream.frames)
    for (int u : {5, 6}) {
      frame.depth.at(u, 5) = 0.5f;
      frame.segmentation.at(u, 5) = ToId(SemanticClass::kCane);
      specks_W.push_back(frame.X_WC * (0.5 * stream.camera.Ray(u, 5) / stream.camera.Ray(u, 5).z()));
    }
  auto specks_fused = [&](const PipelineResult& r) {
    int n = 0;
    for (const SemanticPoint& p : r.cloud)
      for (const Vec3& s : specks_W) n += (p.p.cast<double>() - s).norm() < 1e-4;
    return n;
  };
  for (const char* method : {"none", "frame_to_frame"}) {
    PipelineParams params;
    params.registration.method = method;
    const PipelineResult kept = RunPipeline(stream, params, {});
    EXPECT_GT(specks_fused(kept), 0) << method;
    params.backproject.min_mask_px = 3;
    const PipelineResult cleaned = RunPipeline(stream, params, {});
    EXPECT_EQ(specks_fused(cleaned), 0) << method;
    EXPECT_GT(cleaned.cloud.size(), 10000u) << method << ": the organs' masks stay";
  }
}

// The trained form picks the vine's rule set: a cordon in view means spur
// pruning; a head without one, cane pruning; the key overrides what is seen.
TEST(TrainingOf, FollowsTheCordonShareUnlessSet) {
  auto cloud = [](int cordon, int cane) {
    SemanticCloud c;
    for (int i = 0; i < cordon; ++i) c.push_back({Vec3f::Zero(), ToId(SemanticClass::kCordon), 1.0f});
    for (int i = 0; i < cane; ++i) c.push_back({Vec3f::Zero(), ToId(SemanticClass::kCane), 1.0f});
    for (int i = 0; i < 5000; ++i) c.push_back({Vec3f::Zero(), ToId(SemanticClass::kLeaf), 1.0f});
    return c;
  };
  PipelineParams params;  // auto, 2 %
  EXPECT_EQ(TrainingOf(cloud(30, 970), params), "spur_cordon");
  EXPECT_EQ(TrainingOf(cloud(10, 990), params), "cane_pruned");
  EXPECT_EQ(TrainingOf(cloud(0, 1000), params), "cane_pruned");
  EXPECT_EQ(TrainingOf({}, params), "spur_cordon") << "nothing seen: the default experiment's form";
  params.training = "spur_cordon";
  EXPECT_EQ(TrainingOf(cloud(0, 1000), params), "spur_cordon");
  params.training = "cane_pruned";
  EXPECT_EQ(TrainingOf(cloud(500, 500), params), "cane_pruned");
}

// Loose wood joins the tree at the organ its base lies on, nearest first,
// so the gentle-pruning rules can walk the vine from its head.
TEST(ConnectWoodToTrunk, HangsLooseWoodFromTheWoodItGrowsFrom) {
  agronomy::PlantGraph g;
  auto add = [&](SemanticClass cls, int parent, std::vector<Vec3> axis) {
    agronomy::GraphOrgan o;
    o.id = int(g.organs.size());
    o.cls = cls;
    o.parent = parent;
    o.axis = Polyline(std::move(axis));
    g.organs.push_back(o);
    return o.id;
  };
  const int arm = add(SemanticClass::kArm, -1, {{0, 0, 0.80}, {0.30, 0, 0.80}});
  const int trunk = add(SemanticClass::kTrunk, -1, {{0, 0, 0}, {0, 0, 0.80}});
  const int spur = add(SemanticClass::kSpur, -1, {{0.20, 0, 0.81}, {0.20, 0, 0.86}});
  const int cane = add(SemanticClass::kCane, spur, {{0.20, 0, 0.86}, {0.20, 0, 1.20}});
  const int lone = add(SemanticClass::kCane, -1, {{-0.01, 0, 0.50}, {-0.30, 0, 0.70}});
  agronomy::GraphOrgan node;
  node.id = int(g.organs.size());
  node.cls = SemanticClass::kNode;
  node.parent = cane;
  node.position = {0.20, 0, 0.95};
  g.organs.push_back(node);

  ConnectWoodToTrunk(&g);
  EXPECT_EQ(g.organ(trunk).parent, -1);
  EXPECT_EQ(g.organ(arm).parent, trunk);
  EXPECT_NEAR(g.organ(arm).attach_s, 0.80, 1e-9);
  EXPECT_EQ(g.organ(spur).parent, arm);
  EXPECT_NEAR(g.organ(spur).attach_s, 0.20, 1e-9);
  EXPECT_EQ(g.organ(cane).parent, spur) << "attached wood keeps its parent";
  EXPECT_EQ(g.organ(lone).parent, trunk);
  EXPECT_NEAR(g.organ(lone).attach_s, 0.50, 1e-9);
  EXPECT_EQ(g.organ(node.id).parent, cane);
  EXPECT_EQ(g.organ(trunk).children.size(), 2u);
}

// The crop table: the path whose classes hold most points, grapevine on a tie.
TEST(ChooseCrop, ThePathWhoseClassesHoldMostPoints) {
  SemanticCloud c;
  for (int i = 0; i < 10; ++i) c.push_back({Vec3f::Zero(), ToId(SemanticClass::kNode), 1.0f});
  for (int i = 0; i < 10; ++i) c.push_back({Vec3f::Zero(), ToId(SemanticClass::kPetiole), 1.0f});
  EXPECT_EQ(ChooseCrop(c, "auto"), "grapevine");
  c.push_back({Vec3f::Zero(), ToId(SemanticClass::kFruit), 1.0f});
  EXPECT_EQ(ChooseCrop(c, "auto"), "pepper");
  c.push_back({Vec3f::Zero(), ToId(SemanticClass::kGround), 1.0f});
  EXPECT_EQ(ChooseCrop(c, "auto"), "pepper") << "ground belongs to no path";
}

}  // namespace
}  // namespace pb::pipeline

namespace pb::pipeline {
namespace {

PipelineParams ReadPipeline(const std::string& yaml) {
  return ReadConfigNode<PipelineParams>(YAML::Load(yaml), "test.yaml", "pipeline");
}

TEST(PipelinePreset, FillsTheStackAndSingleKeysOverrideIt) {
  EXPECT_EQ(ReadPipeline("{}").preset, "prunebench");
  EXPECT_EQ(ReadPipeline("{}").cluster.method, "euclidean");
  const PipelineParams vinum = ReadPipeline("preset: vinum");
  EXPECT_EQ(vinum.cluster.method, "hdbscan");
  EXPECT_EQ(vinum.graph.method, "vinum");
  EXPECT_EQ(vinum.registration.method, "pose_graph");
  EXPECT_EQ(vinum.training, "spur_cordon");
  // A key of the block overrides the preset's value, whatever its order.
  const PipelineParams mixed = ReadPipeline("cluster: {method: euclidean}\npreset: vinum");
  EXPECT_EQ(mixed.cluster.method, "euclidean");
  EXPECT_EQ(mixed.graph.method, "vinum");
  // The resolved config reads back to the same stack.
  const PipelineParams again = ReadPipeline(ToYaml(mixed));
  EXPECT_EQ(ToYaml(again), ToYaml(mixed));
  EXPECT_EQ(ReadPipeline("preset: pepper_lowest").crop, "pepper");
  const PipelineParams v2c = ReadPipeline("preset: vid2cuts\nkeyframes: {min_foreground_share: 0.05}");
  EXPECT_EQ(v2c.graph.method, "vid2cuts");
  EXPECT_EQ(v2c.frames, "keyframes");
  EXPECT_EQ(v2c.labels, "multiview");
  EXPECT_EQ(v2c.training, "cane_pruned");
  EXPECT_EQ(v2c.keyframes.sectors, 4);
  EXPECT_DOUBLE_EQ(v2c.keyframes.min_foreground_share, 0.05);
  EXPECT_EQ(ToYaml(ReadPipeline(ToYaml(v2c))), ToYaml(v2c));
}

// Keyframes decide what is fused: a stream whose frames differ only in
// sharpness (a stripe texture, flat for the blurred ones) fuses the
// sharpest frame of each sector and marks the rest not_keyframe; with
// labels multiview the classes are voted over those keyframes.
TEST(RunPipeline, OnlyKeyframesAreFusedAndLabelsAreVotedOverThem) {
  const testing::SpurRegion truth = testing::MakeSpurRegion({0.0080, 0.0064});
  SensorStream stream = RenderRegion(truth.scene);
  // Sharpness: frames 0-2 are sector 0, 3-5 sector 1; 1 and 5 have the
  // finest stripes, 0 and 3 none at all.
  const int period[6] = {0, 2, 8, 0, 6, 3};
  for (size_t k = 0; k < stream.frames.size(); ++k) {
    RgbImage rgb(stream.camera.width, stream.camera.height, Rgb8{90, 90, 90});
    if (period[k] > 0)
      for (int v = 0; v < rgb.height; ++v)
        for (int u = 0; u < rgb.width; ++u)
          if ((u / period[k]) % 2) rgb.at(u, v) = Rgb8{200, 200, 200};
    stream.frames[k].rgb = std::move(rgb);
  }
  PipelineParams params;
  params.frames = "keyframes";
  params.keyframes.sectors = 2;
  params.keyframes.min_foreground_share = 0.0;
  params.keyframes.min_trunk_px = 0;  // the region has no trunk
  const PipelineResult result = RunPipeline(stream, params, {});
  EXPECT_EQ(result.keyframes, (std::vector<int>{1, 5}));
  ASSERT_EQ(result.frame_use.size(), 6u);
  for (int k = 0; k < 6; ++k)
    EXPECT_EQ(result.frame_use[size_t(k)], k == 1 || k == 5 ? FrameUse::kUsed : FrameUse::kNotKeyframe) << k;
  VoxelFusion only(params.fusion);
  for (int k : {1, 5}) only.Add(BackprojectFrame(stream.frames[size_t(k)], stream.camera, params.backproject));
  EXPECT_EQ(result.cloud.size(), only.Cloud().size());
  EXPECT_EQ(result.keyframe_scores.size(), 6u);
  EXPECT_FALSE(result.timings_s.count("labels"));

  params.labels = "multiview";
  const PipelineResult voted = RunPipeline(stream, params, {});
  EXPECT_TRUE(voted.timings_s.count("labels"));
  ASSERT_EQ(voted.cloud.size(), result.cloud.size());
  // Perfect labels: the vote keeps nearly every class.
  size_t same = 0;
  for (size_t i = 0; i < voted.cloud.size(); ++i) same += voted.cloud[i].cls == result.cloud[i].cls;
  EXPECT_GT(double(same), 0.99 * double(voted.cloud.size()));
}

TEST(PipelinePreset, AnUnknownNameIsRefusedWithTheValidOnes) {
  try {
    ReadPipeline("preset: vinnum");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("test.yaml:1"), std::string::npos) << m;
    EXPECT_NE(m.find("pipeline.preset"), std::string::npos) << m;
    EXPECT_NE(m.find("vinnum"), std::string::npos) << m;
    EXPECT_NE(m.find("prunebench, vinum, pepper_lowest, vid2cuts"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace pb::pipeline
