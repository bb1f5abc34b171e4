#include "pipeline/organ_graph.h"

#include <gtest/gtest.h>

#include "pipeline/voxel_fusion.h"
#include "tests/pipeline/synthetic.h"

namespace pb::pipeline {
namespace {

using agronomy::GraphOrgan;
using agronomy::PlantGraph;

// The truth cane whose axis is nearest (on average) to an estimated axis.
int MatchCane(const testing::SpurRegion& truth, const GraphOrgan& organ) {
  int best = -1;
  double best_d = 1e9;
  for (size_t c = 0; c < truth.cane_axes.size(); ++c) {
    double sum = 0;
    for (const Vec3& p : organ.axis.points())
      sum += (testing::PointAlong(truth.cane_axes[c],
                                  testing::ArcLengthOf(truth.cane_axes[c], p)) - p).norm();
    const double d = sum / organ.axis.points().size();
    if (d < best_d) {
      best_d = d;
      best = int(c);
    }
  }
  return best;
}

// Checks the graph of a spur region against its truth: one region on the
// spur, canes in basal order, thickness, nodes in order at the right place.
void ExpectRegionMatches(const PlantGraph& graph, const testing::SpurRegion& truth,
                         double diameter_tol, double node_tol, double base_tol = 0.004) {
  ASSERT_EQ(graph.regions.size(), 1u);
  const agronomy::GraphRegion& region = graph.regions[0];
  const GraphOrgan& spur = graph.organ(region.base_organ);
  EXPECT_EQ(spur.cls, SemanticClass::kSpur);
  ASSERT_GE(spur.parent, 0);
  EXPECT_EQ(graph.organ(spur.parent).cls, SemanticClass::kCordon);
  EXPECT_LT((region.anchor - truth.spur_axis.front()).norm(), 0.004);
  ASSERT_EQ(region.canes.size(), truth.cane_axes.size());
  for (size_t k = 0; k < region.canes.size(); ++k) {
    const GraphOrgan& cane = graph.organ(region.canes[k]);
    SCOPED_TRACE("cane " + std::to_string(k));
    EXPECT_EQ(cane.cls, SemanticClass::kCane);
    EXPECT_EQ(cane.parent, region.base_organ);
    ASSERT_EQ(MatchCane(truth, cane), int(k));  // basal cane first
    EXPECT_NEAR(cane.diameter, truth.cane_diameters[k], diameter_tol);
    // The base sits on the spur axis where the cane starts.
    EXPECT_LT((cane.axis.points().front() - truth.cane_axes[k].front()).norm(), base_tol);
    const std::vector<int> nodes = graph.ChildrenOfClass(cane.id, SemanticClass::kNode);
    ASSERT_EQ(nodes.size(), truth.node_s[k].size());
    for (size_t n = 0; n < nodes.size(); ++n) {
      const GraphOrgan& node = graph.organ(nodes[n]);
      EXPECT_NEAR(node.attach_s, truth.node_s[k][n], node_tol) << "node " << n;
      EXPECT_LT((node.position - truth.node_centres[k][n]).norm(), node_tol) << "node " << n;
    }
  }
}

// The camera-facing side from three viewpoints, fused at 1 mm.
SemanticCloud ThreeViews(const testing::Scene& scene) {
  VoxelFusion fusion({});
  const Vec3 target(0, 0, 1.05);
  for (const Vec3& dir : {Vec3(0, 1, 0.1), Vec3(0.6, 1, 0.2), Vec3(-0.6, 1, 0.0)})
    fusion.Add(testing::SampleFacing(scene, target + 0.4 * dir.normalized(), 0.0007));
  return fusion.Cloud();
}

TEST(OrganGraph, SpurWithThreeCanesGivesRegionOrderThicknessAndNodes) {
  const testing::SpurRegion truth = testing::MakeSpurRegion({0.0080, 0.0064, 0.0092});
  const std::vector<Instance> instances = ClusterInstances(ThreeViews(truth.scene), {});
  const PlantGraph graph = BuildOrganGraph(instances, {}, 0.15);
  ExpectRegionMatches(graph, truth, 0.0002, 0.003);
}

TEST(OrganGraph, SpurWithTwoCanesAndOrganIdsAreIndices) {
  const testing::SpurRegion truth = testing::MakeSpurRegion({0.0066, 0.0075});
  const std::vector<Instance> instances = ClusterInstances(ThreeViews(truth.scene), {});
  const PlantGraph graph = BuildOrganGraph(instances, {}, 0.15);
  ExpectRegionMatches(graph, truth, 0.0002, 0.003);
  for (size_t i = 0; i < graph.organs.size(); ++i) {
    EXPECT_EQ(graph.organs[i].id, int(i));
    if (graph.organs[i].cls != SemanticClass::kNode) {
      EXPECT_EQ(graph.organs[i].axis.points().size(), graph.organs[i].radius.size());
    }
  }
}

TEST(OrganGraph, SameInputSameGraph) {
  const testing::SpurRegion truth = testing::MakeSpurRegion({0.0080, 0.0064});
  const std::vector<Instance> instances = ClusterInstances(ThreeViews(truth.scene), {});
  const PlantGraph a = BuildOrganGraph(instances, {}, 0.15);
  const PlantGraph b = BuildOrganGraph(instances, {}, 0.15);
  ASSERT_EQ(a.organs.size(), b.organs.size());
  for (size_t i = 0; i < a.organs.size(); ++i) {
    EXPECT_EQ(a.organs[i].diameter, b.organs[i].diameter);
    EXPECT_EQ(a.organs[i].axis.points(), b.organs[i].axis.points());
  }
}

}  // namespace
}  // namespace pb::pipeline

namespace pb::pipeline {
namespace {

TEST(OrganGraph, SpurCutInTwoByAnOccluderIsOneSpur) {
  const testing::SpurRegion truth = testing::MakeSpurRegion({0.0080, 0.0064, 0.0092});
  // A band of the spur between the second and third cane hidden (as by a
  // cane in front of it): the spur's top is a separate instance.
  SemanticCloud cloud = ThreeViews(truth.scene);
  std::erase_if(cloud, [](const SemanticPoint& p) {
    return p.cls == ToId(SemanticClass::kSpur) && p.p.z() > 1.001f && p.p.z() < 1.007f;
  });
  const std::vector<Instance> instances = ClusterInstances(cloud, {});
  ASSERT_EQ(std::count_if(instances.begin(), instances.end(),
                          [](const Instance& i) { return i.cls == SemanticClass::kSpur; }),
            2);
  const PlantGraph graph = BuildOrganGraph(instances, {}, 0.15);
  int spurs = 0;
  for (const GraphOrgan& o : graph.organs) spurs += o.cls == SemanticClass::kSpur;
  EXPECT_EQ(spurs, 1);
  ExpectRegionMatches(graph, truth, 0.0002, 0.003);
}

// Two spurs 8 cm apart whose canes cross, their surfaces 1 mm apart where
// they pass: one instance, two canes, each in its own region.
TEST(OrganGraph, CrossingCanesOfTwoSpursAreSeparated) {
  testing::Scene scene;
  const double cordon_r = 0.019, top = 0.95 + cordon_r;
  scene.tubes.push_back({{Vec3(-0.2, 0, 0.95), Vec3(0.2, 0, 0.95)}, cordon_r, SemanticClass::kCordon});
  for (double x : {-0.04, 0.04})
    scene.tubes.push_back({{Vec3(x, 0, 0.95), Vec3(x, 0, top + 0.05)}, 0.00575, SemanticClass::kSpur});
  const double ra = 0.0040, rb = 0.0033;
  // Cane a leans right, cane b leans left and runs a little behind it.
  const std::vector<Vec3> a = {Vec3(-0.04, 0, top + 0.012), Vec3(-0.024, 0, top + 0.014),
                               Vec3(0.06, 0, top + 0.26)};
  const double behind = -(ra + rb + 0.001);
  const std::vector<Vec3> b = {Vec3(0.04, 0, top + 0.030), Vec3(0.026, behind, top + 0.032),
                               Vec3(-0.07, behind, top + 0.27)};
  const auto densify = [](const std::vector<Vec3>& pts) {
    std::vector<Vec3> out{pts[0]};
    for (size_t i = 0; i + 1 < pts.size(); ++i)
      for (int k = 1; k <= 40; ++k) out.push_back(pts[i] + (pts[i + 1] - pts[i]) * (k / 40.0));
    return out;
  };
  scene.tubes.push_back({densify(a), ra, SemanticClass::kCane});
  scene.tubes.push_back({densify(b), rb, SemanticClass::kCane});
  // Seen from both sides, so that the facing surfaces at the crossing are
  // both there and the crossing joins the canes into one instance.
  VoxelFusion fusion({});
  fusion.Add(ThreeViews(scene));
  fusion.Add(testing::SampleFacing(scene, Vec3(0.0, -0.4, 1.05), 0.0007));
  const std::vector<Instance> instances = ClusterInstances(fusion.Cloud(), {});
  ASSERT_EQ(std::count_if(instances.begin(), instances.end(),
                          [](const Instance& i) { return i.cls == SemanticClass::kCane; }),
            1);

  const PlantGraph graph = BuildOrganGraph(instances, {}, 0.15);
  ASSERT_EQ(graph.regions.size(), 2u);
  for (const agronomy::GraphRegion& region : graph.regions) {
    ASSERT_EQ(region.canes.size(), 1u);
    const GraphOrgan& cane = graph.organ(region.canes[0]);
    const bool left = graph.organ(region.base_organ).axis.points().front().x() < 0;
    SCOPED_TRACE(left ? "left spur" : "right spur");
    const std::vector<Vec3>& truth = left ? a : b;
    EXPECT_NEAR(cane.diameter, 2 * (left ? ra : rb), 0.0002);
    EXPECT_LT((cane.axis.points().front() - truth.front()).norm(), 0.004);
    EXPECT_LT((cane.axis.points().back() - truth.back()).norm(), 0.01);
  }
}

}  // namespace
}  // namespace pb::pipeline

namespace pb::pipeline {
namespace {

// Two canes of one spur leaving it on the same side, joined near their
// bases by a basal bud (cane-class, as the renderer labels basal buds): one
// instance, yet two canes in basal order, each based where it leaves the
// spur.
TEST(OrganGraph, CanesJoinedAtTheirBasesStaySeparateAndOrdered) {
  testing::SpurRegion truth = testing::MakeSpurRegion({});
  const double top = 0.95 + 0.019;
  const std::vector<double> diameters = {0.0080, 0.0070};
  const Vec3 dirs[] = {Vec3(1, 0.3, 0), Vec3(0.8, 0.7, 0)};
  for (int c = 0; c < 2; ++c) {
    const Vec3 start(0, 0, top + 0.008 + 0.018 * c);
    truth.cane_axes.push_back(
        testing::BentAxis(start, dirs[c], 0.012 + 0.5 * diameters[c], 0.02, 0.22, 0.002));
    truth.cane_diameters.push_back(diameters[c]);
    truth.scene.tubes.push_back({truth.cane_axes.back(), 0.5 * diameters[c], SemanticClass::kCane});
    truth.node_s.emplace_back();
    truth.node_centres.emplace_back();
  }
  // The bud between the two, touching both.
  const Vec3 bud = 0.5 * (testing::PointAlong(truth.cane_axes[0], 0.013) +
                          testing::PointAlong(truth.cane_axes[1], 0.013));
  truth.scene.balls.push_back({bud, 0.005, SemanticClass::kCane});
  const std::vector<Instance> instances = ClusterInstances(ThreeViews(truth.scene), {});
  ASSERT_EQ(std::count_if(instances.begin(), instances.end(),
                          [](const Instance& i) { return i.cls == SemanticClass::kCane; }),
            1);
  const PlantGraph graph = BuildOrganGraph(instances, {}, 0.15);
  // The bud sits on the upper cane's base and pulls it down by up to 1.5 cm;
  // still above the lower cane's base, so the order holds.
  ExpectRegionMatches(graph, truth, 0.0002, 0.003, 0.015);
}

}  // namespace
}  // namespace pb::pipeline
