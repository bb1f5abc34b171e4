// The Vid2Cuts vine graph on small synthetic vines: a trunk, a cordon and two
// parallel canes 3 cm apart; a cane broken by a short and by a long gap.
#include "pipeline/vine_graph.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/pipeline/synthetic.h"

namespace pb::pipeline {
namespace {

using testing::Scene;
using testing::Tube;

constexpr double kCaneX[2] = {0.20, 0.23};  // 3 cm apart

// A vertical trunk 2 cm in radius from z = 0.3 up to the cordon at z = 0.95,
// the cordon along x to 0.4, two vertical canes (4 mm radius) rising 30 cm
// from its axis; seen from the front.
SemanticCloud SmallVine() {
  Scene scene;
  scene.tubes.push_back(Tube{{{0, 0, 0.3}, {0, 0, 0.95}}, 0.02, SemanticClass::kTrunk});
  scene.tubes.push_back(Tube{{{0, 0, 0.95}, {0.4, 0, 0.95}}, 0.015, SemanticClass::kCordon});
  for (double x : kCaneX)
    scene.tubes.push_back(Tube{{{x, 0, 0.95}, {x, 0, 1.25}}, 0.004, SemanticClass::kCane});
  return testing::SampleFacing(scene, Vec3(0.2, -1.0, 0.9), 0.002);
}

// A vertical cane without trunk: 20 cm, a gap, 10 cm more.
SemanticCloud BrokenCane(double gap) {
  Scene scene;
  scene.tubes.push_back(Tube{{{0, 0, 1.0}, {0, 0, 1.2}}, 0.004, SemanticClass::kCane});
  scene.tubes.push_back(Tube{{{0, 0, 1.2 + gap}, {0, 0, 1.3 + gap}}, 0.004, SemanticClass::kCane});
  return testing::SampleFacing(scene, Vec3(0, -1.0, 1.1), 0.002);
}

// Which of the two canes a cane vertex is on.
int CaneOf(const VineVertex& v) { return v.p.x() < 0.5 * (kCaneX[0] + kCaneX[1]) ? 0 : 1; }

TEST(VineGraph, SmallVineIsOneTreeRootedAtTheTrunkBottom) {
  const VineGraph g = BuildVineGraph(SmallVine(), {});
  ASSERT_GT(g.vertices.size(), 50u);
  EXPECT_EQ(g.num_components, 1);
  ASSERT_GE(g.root, 0);
  EXPECT_EQ(g.vertices[g.root].cls, SemanticClass::kTrunk);
  for (const VineVertex& v : g.vertices) EXPECT_GE(v.p.z(), g.vertices[g.root].p.z());
  EXPECT_LT(g.vertices[g.root].p.z(), 0.3 + VineGraphParams{}.vertex_spacing);
  EXPECT_EQ(g.order.size(), g.vertices.size());
  EXPECT_EQ(g.order.front(), uint32_t(g.root));
}

TEST(VineGraph, CanesReachTheRootThroughTheCordon) {
  const VineGraph g = BuildVineGraph(SmallVine(), {});
  const size_t n = g.vertices.size();
  int canes_seen = 0;
  for (size_t i = 0; i < n; ++i) {
    if (g.vertices[i].cls != SemanticClass::kCane) continue;
    ++canes_seen;
    // Towards the trunk: wood never gets younger on the way to the root,
    // and the way passes the cordon.
    bool through_cordon = false;
    int v = int(i), steps = 0;
    for (; g.parent[v] >= 0 && steps <= int(n); ++steps) {
      const int p = g.parent[v];
      EXPECT_GE(WoodRank(g.vertices[p].cls), WoodRank(g.vertices[v].cls)) << "vertex " << v;
      through_cordon = through_cordon || g.vertices[p].cls == SemanticClass::kCordon;
      v = p;
    }
    EXPECT_EQ(v, g.root) << "cane vertex " << i << " does not reach the root";
    EXPECT_TRUE(through_cordon) << "cane vertex " << i;
    // Its parent is not above it (the tree runs from the cane base up).
    const int p = g.parent[i];
    if (g.vertices[p].cls == SemanticClass::kCane) {
      EXPECT_LE(g.vertices[p].p.z(), g.vertices[i].p.z() + 0.5 * VineGraphParams{}.vertex_spacing);
    }
  }
  EXPECT_GT(canes_seen, 40);
}

// The canes' tips are 3 cm apart, within the same-age bridge distance, but
// each points up, not at the other: the angle rule keeps them apart.
TEST(VineGraph, NoEdgeBetweenParallelCanes) {
  const VineGraph g = BuildVineGraph(SmallVine(), {});
  for (const auto* list : {&g.edges, &g.bridges})
    for (const auto& [a, b] : *list) {
      const VineVertex &va = g.vertices[a], &vb = g.vertices[b];
      if (va.cls == SemanticClass::kCane && vb.cls == SemanticClass::kCane) {
        EXPECT_EQ(CaneOf(va), CaneOf(vb)) << "edge " << a << "-" << b;
      }
    }
}

// A thin straight cane: one column of vertices. Without the cylinder rule
// each vertex also reaches the one after next (a triangle); with it the
// edges form a single path.
TEST(VineGraph, CylinderRuleLeavesAPathAlongAThinCane) {
  Scene scene;
  scene.tubes.push_back(Tube{{{0, 0, 1.0}, {0, 0, 1.3}}, 0.001, SemanticClass::kCane});
  const SemanticCloud cloud = testing::SampleFacing(scene, Vec3(0, -1.0, 1.1), 0.001);
  const VineGraph g = BuildVineGraph(cloud, {});
  ASSERT_GT(g.vertices.size(), 20u);
  EXPECT_EQ(g.edges.size(), g.vertices.size() - 1);
  std::vector<int> degree(g.vertices.size(), 0);
  for (const auto& [a, b] : g.edges) ++degree[a], ++degree[b];
  for (int d : degree) EXPECT_LE(d, 2);
  VineGraphParams no_cylinder;
  no_cylinder.cylinder_radius = 0;
  EXPECT_GT(BuildVineGraph(cloud, no_cylinder).edges.size(), g.vertices.size());
}

// A node (a bud ball on the cane) gets vertices of its own and joins its
// cane's tree: nodes are one-year wood for the edges.
TEST(VineGraph, NodeHasVerticesInTheCanesTree) {
  Scene scene;
  scene.tubes.push_back(Tube{{{0, 0, 1.0}, {0, 0, 1.3}}, 0.004, SemanticClass::kCane});
  scene.balls.push_back(testing::Ball{Vec3(0, -0.004, 1.15), 0.004, SemanticClass::kNode});
  const VineGraph g = BuildVineGraph(testing::SampleFacing(scene, Vec3(0, -1.0, 1.1), 0.002), {});
  int nodes = 0;
  for (const VineVertex& v : g.vertices) nodes += v.cls == SemanticClass::kNode;
  EXPECT_GE(nodes, 1);
  EXPECT_EQ(g.num_components, 1);
  EXPECT_EQ(g.order.size(), g.vertices.size());
}

TEST(VineGraph, ShortGapIsBridged) {
  const VineGraph g = BuildVineGraph(BrokenCane(0.02), {});
  EXPECT_EQ(g.num_components, 1);
  EXPECT_FALSE(g.bridges.empty());
  EXPECT_EQ(g.order.size(), g.vertices.size());
  // No trunk: the root is the lowest vertex.
  for (const VineVertex& v : g.vertices) EXPECT_GE(v.p.z(), g.vertices[g.root].p.z());
}

TEST(VineGraph, LongGapIsNotBridgedAndTheTreeSpansTheLargerPiece) {
  const double gap = 0.08;  // longer than same_age.max_distance
  ASSERT_GT(gap, VineGraphParams{}.same_age.max_distance);
  const VineGraph g = BuildVineGraph(BrokenCane(gap), {});
  EXPECT_EQ(g.num_components, 2);
  size_t lower = 0;
  for (size_t i = 0; i < g.vertices.size(); ++i) {
    const bool in_lower = g.vertices[i].p.z() < 1.2 + 0.5 * gap;
    lower += in_lower;
    EXPECT_EQ(g.component[i], in_lower ? 0 : 1);
  }
  EXPECT_EQ(g.order.size(), lower);
  for (uint32_t i : g.order) EXPECT_LT(g.vertices[i].p.z(), 1.2 + 0.5 * gap);
}

TEST(VineGraph, SameCloudSameGraph) {
  const SemanticCloud cloud = SmallVine();
  const VineGraph a = BuildVineGraph(cloud, {}), b = BuildVineGraph(cloud, {});
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_EQ(a.vertices[i].p, b.vertices[i].p);
    EXPECT_EQ(a.vertices[i].members, b.vertices[i].members);
  }
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.bridges, b.bridges);
  EXPECT_EQ(a.parent, b.parent);
  EXPECT_EQ(a.order, b.order);
}

TEST(VineGraph, SmallVineHasNoCrossingToSplit) {
  const VineGraph g = BuildVineGraph(SmallVine(), {});
  EXPECT_EQ(g.splits.x + g.splits.h + g.splits.y, 0);
  EXPECT_EQ(g.order.size(), g.vertices.size());
}

// Distance from p to the segment a-b.
double SegmentDistance(const Vec3f& p, const Vec3f& a, const Vec3f& b) {
  const Vec3f ab = b - a;
  const float t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f) : 0.0f;
  return (p - (a + t * ab)).norm();
}

// A cane bent from horizontal to vertical with two nodes, on the small vine.
SemanticCloud BentVine() {
  Scene scene;
  scene.tubes.push_back(Tube{{{0, 0, 0.3}, {0, 0, 0.95}}, 0.02, SemanticClass::kTrunk});
  scene.tubes.push_back(Tube{{{0, 0, 0.95}, {0.4, 0, 0.95}}, 0.015, SemanticClass::kCordon});
  const std::vector<Vec3> axis = testing::BentAxis({0.2, 0, 0.95}, {1, 0, 0}, 0.05, 0.06, 0.2, 0.005);
  scene.tubes.push_back(Tube{axis, 0.004, SemanticClass::kCane});
  for (double s : {0.12, 0.22})
    scene.balls.push_back(testing::Ball{testing::PointAlong(axis, s) + Vec3(0, -0.004, 0), 0.005,
                                        SemanticClass::kNode});
  return testing::SampleFacing(scene, Vec3(0.2, -1.0, 0.9), 0.002);
}

TEST(VineGraph, SimplificationKeepsNodesJunctionsEndsAndTheShape) {
  const SemanticCloud cloud = BentVine();
  const VineGraph g = BuildVineGraph(cloud, {});
  ASSERT_EQ(g.kept.size(), g.vertices.size());
  // On the cane (a narrow ladder of vertices) most go; on the trunk and
  // the cordon, wider than the spacing, more of the tree's junctions stay.
  size_t cane = 0, cane_kept = 0;
  int tip = -1;
  for (uint32_t i : g.order) {
    const VineVertex& v = g.vertices[i];
    const int p = g.parent[i];
    cane += v.cls == SemanticClass::kCane;
    cane_kept += v.cls == SemanticClass::kCane && g.kept[i];
    if (v.cls == SemanticClass::kCane && (tip < 0 || v.p.z() > g.vertices[tip].p.z())) tip = int(i);
    if (p < 0 || v.cls == SemanticClass::kNode) {
      EXPECT_TRUE(g.kept[i]) << "root or node vertex " << i << " dropped";
    }
  }
  ASSERT_GE(tip, 0);
  EXPECT_TRUE(g.kept[tip]) << "the cane's end is dropped";
  // The cane's junction with the cordon.
  int junctions = 0;
  for (uint32_t i : g.order) {
    const int p = g.parent[i];
    if (p >= 0 && g.vertices[i].cls == SemanticClass::kCane && g.vertices[p].cls == SemanticClass::kCordon) {
      ++junctions;
      EXPECT_TRUE(g.kept[i] && g.kept[p]) << "junction " << p << "-" << i;
    }
  }
  EXPECT_EQ(junctions, 1);
  ASSERT_GT(cane, 30u);
  EXPECT_LT(cane_kept, cane / 3) << "simplification keeps too much of the cane";
  // Each dropped vertex lies within the tolerance of the simplified edge
  // between its kept neighbours along the chain; the bend keeps some
  // vertices that are not essential.
  const double tol = VineGraphParams{}.simplify_tolerance;
  int shape_kept = 0;
  const auto children = TreeChildren(g);
  for (uint32_t i : g.order) {
    if (!g.kept[i] || g.parent[i] < 0) continue;
    std::vector<uint32_t> between;
    int a = g.parent[i];
    for (; !g.kept[a]; a = g.parent[a]) between.push_back(uint32_t(a));
    for (uint32_t b : between)
      EXPECT_LE(SegmentDistance(g.vertices[b].p, g.vertices[a].p, g.vertices[i].p), tol + 1e-6) << b;
    const int p = g.parent[i];
    const bool essential = children[i].size() != 1 || g.vertices[i].cls == SemanticClass::kNode ||
                           g.vertices[p].cls != g.vertices[i].cls;
    shape_kept += g.vertices[i].cls == SemanticClass::kCane && !essential;
  }
  EXPECT_GE(shape_kept, 2) << "the bend is not followed";
}

TEST(VineGraph, EdgeDistanceBelowTheSpacingIsRefused) {
  VineGraphParams params;
  params.edge_distance = 0.5 * params.vertex_spacing;
  try {
    params.Validate();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("edge_distance (0.004)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pb::pipeline
