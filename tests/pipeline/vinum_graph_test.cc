// The VINUM stack's clustering (HDBSCAN) and organ graph (its table 3) on
// synthetic pruning regions with known organs.
//
// Found on the way: on these parametrically sampled clouds HDBSCAN (min
// points 50) cuts the cordon into bands along its length and leaves its top
// row as noise, so the spur no longer touches it within 1 mm; on the
// rendered default vines it does not. HDBSCAN follows density, and the
// sampling here makes density stripes.
#include "pipeline/vinum_graph.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "pipeline/voxel_fusion.h"
#include "tests/pipeline/synthetic.h"

namespace pb::pipeline {
namespace {

using agronomy::GraphOrgan;
using agronomy::PlantGraph;

ClusterParams Hdbscan() {
  ClusterParams p;
  p.method = "hdbscan";
  p.hdbscan.min_points = 50;  // the vinum preset's
  return p;
}

// The region under test at x = 0 and a neighbour 0.3 m along the cordon,
// as VINUM's scans see the adjacent regions: HDBSCAN (without a single
// cluster allowed) splits a class with only one organ in view.
struct TwoRegions {
  testing::SpurRegion truth;
  testing::Scene scene;
};
TwoRegions WithNeighbour(const testing::SpurRegion& truth) {
  TwoRegions out{truth, truth.scene};
  testing::SpurRegion next = testing::MakeSpurRegion({0.0085, 0.0070});
  for (testing::Tube t : next.scene.tubes) {
    for (Vec3& p : t.axis) p.x() += 0.3;
    out.scene.tubes.push_back(t);
  }
  for (testing::Ball b : next.scene.balls) {
    b.centre.x() += 0.3;
    out.scene.balls.push_back(b);
  }
  return out;
}

// The camera-facing side from three viewpoints around each region, fused at 1 mm.
SemanticCloud ThreeViews(const testing::Scene& scene) {
  VoxelFusion fusion({});
  for (double x : {0.0, 0.3})
    for (const Vec3& dir : {Vec3(0, 1, 0.1), Vec3(0.6, 1, 0.2), Vec3(-0.6, 1, 0.0)})
      fusion.Add(testing::SampleFacing(scene, Vec3(x, 0, 1.05) + 0.4 * dir.normalized(), 0.0007));
  return fusion.Cloud();
}

// Three views of one region (the graph tests take their instances from
// Euclidean clustering: the graph does not depend on how they were made).
SemanticCloud OneRegionViews(const testing::Scene& scene) {
  VoxelFusion fusion({});
  for (const Vec3& dir : {Vec3(0, 1, 0.1), Vec3(0.6, 1, 0.2), Vec3(-0.6, 1, 0.0)})
    fusion.Add(testing::SampleFacing(scene, Vec3(0, 0, 1.05) + 0.4 * dir.normalized(), 0.0007));
  return fusion.Cloud();
}

int CountClass(const std::vector<Instance>& instances, SemanticClass cls) {
  return int(std::count_if(instances.begin(), instances.end(),
                           [&](const Instance& i) { return i.cls == cls; }));
}

// Mean distance of an estimated axis to a true one.
double AxisDistance(const Polyline& axis, const std::vector<Vec3>& truth) {
  double sum = 0;
  for (const Vec3& p : axis.points())
    sum += (testing::PointAlong(truth, testing::ArcLengthOf(truth, p)) - p).norm();
  return sum / double(axis.points().size());
}

TEST(VinumClustering, OneInstancePerOrganAndTheNodesOfEachCaneOnTheirOwn) {
  const TwoRegions two = WithNeighbour(testing::MakeSpurRegion({0.0080, 0.0064, 0.0092}));
  const std::vector<Instance> instances = ClusterInstances(ThreeViews(two.scene), Hdbscan());
  EXPECT_GE(CountClass(instances, SemanticClass::kCordon), 1);  // the one cordon may split
  EXPECT_EQ(CountClass(instances, SemanticClass::kSpur), 2);
  ASSERT_EQ(CountClass(instances, SemanticClass::kCane), 5);
  size_t true_nodes = 0;
  for (const auto& n : two.truth.node_s) true_nodes += n.size();
  const testing::SpurRegion next = testing::MakeSpurRegion({0.0085, 0.0070});
  for (const auto& n : next.node_s) true_nodes += n.size();
  EXPECT_EQ(size_t(CountClass(instances, SemanticClass::kNode)), true_nodes);
  // Every node belongs to the cane instance whose region holds it.
  for (const Instance& inst : instances) {
    if (inst.cls != SemanticClass::kNode) continue;
    ASSERT_GE(inst.cane_id, 0);
    EXPECT_EQ(instances[inst.cane_id].cls, SemanticClass::kCane);
  }
}

TEST(VinumGraph, Table3ParentsBasalCaneFirstNodesAndLateralThickness) {
  const testing::SpurRegion truth = testing::MakeSpurRegion({0.0080, 0.0064, 0.0092});
  const std::vector<Instance> instances = ClusterInstances(OneRegionViews(truth.scene), {});
  const PlantGraph graph = BuildVinumGraph(instances, {});
  for (size_t i = 0; i < graph.organs.size(); ++i) EXPECT_EQ(graph.organs[i].id, int(i));

  ASSERT_EQ(graph.regions.size(), 1u);
  const agronomy::GraphRegion& region = graph.regions[0];
  const GraphOrgan& spur = graph.organ(region.base_organ);
  EXPECT_EQ(spur.cls, SemanticClass::kSpur);
  ASSERT_GE(spur.parent, 0);
  EXPECT_EQ(graph.organ(spur.parent).cls, SemanticClass::kCordon);
  EXPECT_EQ(graph.organ(spur.parent).parent, -1);  // the cordon is the root
  ASSERT_EQ(region.canes.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE("cane " + std::to_string(k));
    const GraphOrgan& cane = graph.organ(region.canes[k]);
    EXPECT_EQ(cane.parent, spur.id);
    // Basal cane first: the canes in the order of their distance to the cordon.
    EXPECT_LT(AxisDistance(cane.axis, truth.cane_axes[k]), 0.002);
    // The axis runs from the end touching the spur.
    EXPECT_LT((cane.axis.points().front() - truth.cane_axes[k].front()).norm(), 0.015);
    // Edge to edge across the widest spread of each segment: the cane's
    // diameter where both silhouette edges are seen.
    EXPECT_NEAR(cane.diameter, truth.cane_diameters[k], 0.0008);
    const std::vector<int> nodes = graph.ChildrenOfClass(cane.id, SemanticClass::kNode);
    ASSERT_EQ(nodes.size(), truth.node_s[k].size());
    // The axis starts where the cane's points start, a little out from the
    // spur's axis where the true one starts.
    const double start = testing::ArcLengthOf(truth.cane_axes[k], cane.axis.points().front());
    for (size_t n = 0; n < nodes.size(); ++n) {
      EXPECT_NEAR(start + graph.organ(nodes[n]).attach_s, truth.node_s[k][n], 0.002) << "node " << n;
      // The centre of the node's seen points: on the camera side of the axis.
      EXPECT_LT((graph.organ(nodes[n]).position - truth.node_centres[k][n]).norm(), 0.008)
          << "node " << n;
    }
  }
}

// Table 3's 1 mm: a cane whose points stop 3 mm short of the spur (its base
// hidden) is no child of it, and no region takes it.
TEST(VinumGraph, ACaneNotWithin1mmOfItsSpurHasNoParent) {
  const testing::SpurRegion truth = testing::MakeSpurRegion({0.0080, 0.0064});
  SemanticCloud cloud = OneRegionViews(truth.scene);
  const Vec3 base = truth.cane_axes[1].front();
  const double r_spur = 0.00575;
  std::erase_if(cloud, [&](const SemanticPoint& p) {
    return p.cls == ToId(SemanticClass::kCane) && (p.p.cast<double>() - base).norm() < r_spur + 0.006;
  });
  const PlantGraph graph = BuildVinumGraph(ClusterInstances(cloud, {}), {});
  ASSERT_EQ(graph.regions.size(), 1u);
  ASSERT_EQ(graph.regions[0].canes.size(), 1u);
  EXPECT_LT(AxisDistance(graph.organ(graph.regions[0].canes[0]).axis, truth.cane_axes[0]), 0.002);
  int orphans = 0;
  for (const GraphOrgan& o : graph.organs) orphans += o.cls == SemanticClass::kCane && o.parent < 0;
  EXPECT_EQ(orphans, 1);
}

TEST(VinumGraph, SameInputSameGraph) {
  const testing::SpurRegion truth = testing::MakeSpurRegion({0.0080, 0.0064});
  const std::vector<Instance> instances = ClusterInstances(OneRegionViews(truth.scene), {});
  const PlantGraph a = BuildVinumGraph(instances, {});
  const PlantGraph b = BuildVinumGraph(instances, {});
  ASSERT_EQ(a.organs.size(), b.organs.size());
  for (size_t i = 0; i < a.organs.size(); ++i) {
    EXPECT_EQ(a.organs[i].diameter, b.organs[i].diameter);
    EXPECT_EQ(a.organs[i].parent, b.organs[i].parent);
    EXPECT_EQ(a.organs[i].axis.points(), b.organs[i].axis.points());
  }
}

}  // namespace
}  // namespace pb::pipeline
