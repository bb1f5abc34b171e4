// Algorithm 1 of Vid2Cuts on hand-made trees: a trunk, a cordon along x and
// two canes meeting in an X, an H and a Y. In each the tree joins the canes
// only at the crossing; the second cane's base touches the cordon by a graph
// edge the spanning tree did not take, so it can re-attach there.
#include "pipeline/vine_crossings.h"

#include <gtest/gtest.h>

#include <set>

#include "pipeline/vine_graph.h"

namespace pb::pipeline {
namespace {

constexpr double kStep = 0.008;

using Pair = std::pair<uint32_t, uint32_t>;

class TreeMaker {
 public:
  // Vertices every kStep from a to b (a itself when with_start).
  std::vector<uint32_t> Line(const Vec3& a, const Vec3& b, SemanticClass cls, bool with_start = true) {
    std::vector<uint32_t> out;
    const int n = int(std::lround((b - a).norm() / kStep));
    for (int k = with_start ? 0 : 1; k <= n; ++k) out.push_back(Add(a + (b - a) * (double(k) / n), cls));
    return out;
  }
  uint32_t Add(const Vec3& p, SemanticClass cls) {
    g_.vertices.push_back(VineVertex{p.cast<float>(), cls, {}});
    return uint32_t(g_.vertices.size() - 1);
  }
  // Tree edges along consecutive vertices.
  void Chain(const std::vector<uint32_t>& v) {
    for (size_t k = 0; k + 1 < v.size(); ++k) Tree(v[k], v[k + 1]);
  }
  void Tree(uint32_t a, uint32_t b) { tree_.push_back({a, b}), Graph(a, b); }
  void Graph(uint32_t a, uint32_t b) { g_.edges.push_back({std::min(a, b), std::max(a, b)}); }
  // The nearest vertex of `among` to p.
  uint32_t Nearest(const std::vector<uint32_t>& among, const Vec3& p) const {
    uint32_t best = among[0];
    for (uint32_t v : among)
      if ((Pos(v) - p).norm() < (Pos(best) - p).norm()) best = v;
    return best;
  }
  Vec3 Pos(uint32_t v) const { return g_.vertices[v].p.cast<double>(); }

  VineGraph Finish(uint32_t root) {
    const size_t n = g_.vertices.size();
    g_.component.assign(n, 0);
    g_.num_components = 1;
    g_.root = int(root);
    std::vector<std::vector<uint32_t>> adj(n);
    for (const auto& [a, b] : tree_) adj[a].push_back(b), adj[b].push_back(a);
    RootTree(adj, &g_);
    EXPECT_EQ(g_.order.size(), n) << "the hand-made tree is not connected";
    return g_;
  }

 private:
  VineGraph g_;
  std::vector<Pair> tree_;
};

// Trunk from z = 0.3 to the head at 0.65, cordon along x to 0.4.
struct Vine {
  TreeMaker m;
  std::vector<uint32_t> trunk, cordon;
  Vine() {
    trunk = m.Line({0, 0, 0.3}, {0, 0, 0.65}, SemanticClass::kTrunk);
    cordon = m.Line({0, 0, 0.65}, {0.4, 0, 0.65}, SemanticClass::kCordon, false);
    m.Chain(trunk);
    m.Tree(trunk.back(), cordon.front());
    m.Chain(cordon);
  }
  // A cane from the cordon vertex nearest its first vertex: in the tree, or
  // by a graph edge only.
  void Base(const std::vector<uint32_t>& cane, bool in_tree) {
    const uint32_t c = m.Nearest(cordon, m.Pos(cane.front()));
    in_tree ? m.Tree(c, cane.front()) : m.Graph(c, cane.front());
  }
};

std::vector<std::set<uint32_t>> Neighbours(const VineGraph& g) {
  std::vector<std::set<uint32_t>> nb(g.vertices.size());
  for (size_t i = 0; i < g.parent.size(); ++i)
    if (g.parent[i] >= 0) nb[i].insert(uint32_t(g.parent[i])), nb[g.parent[i]].insert(uint32_t(i));
  return nb;
}

// Every tree edge joins two vertices of one cane (or runs along the trunk
// and cordon, or from the cordon to a cane's base).
void ExpectCanesApart(const VineGraph& g, const std::set<uint32_t>& a, const std::set<uint32_t>& b) {
  for (size_t i = 0; i < g.parent.size(); ++i) {
    const int p = g.parent[i];
    if (p < 0) continue;
    const bool ia = a.count(uint32_t(i)), ib = b.count(uint32_t(i)), pa = a.count(uint32_t(p)),
               pb = b.count(uint32_t(p));
    EXPECT_FALSE((ia && !ib && pb && !pa) || (ib && !ia && pa && !pb)) << "edge " << p << "-" << i
                                                                       << " joins the two canes";
  }
}

TEST(VineCrossings, XKeepsTwoStraightCanesThroughTheCrossing) {
  Vine vine;
  // Cane A vertical at x = 0.2; cane B at 45 deg through A's vertex at
  // z = 0.8, its vertex there being A's.
  const std::vector<uint32_t> a = vine.m.Line({0.2, 0, 0.658}, {0.2, 0, 0.95}, SemanticClass::kCane);
  vine.m.Chain(a);
  vine.Base(a, true);
  const uint32_t v = vine.m.Nearest(a, {0.2, 0, 0.8});
  const Vec3 centre = vine.m.Pos(v);
  const Vec3 dir = Vec3(1, 0, 1).normalized();
  std::vector<uint32_t> b = vine.m.Line(centre - 0.2 * dir, centre - kStep * dir, SemanticClass::kCane);
  b.push_back(v);
  const std::vector<uint32_t> upper = vine.m.Line(centre + kStep * dir, centre + 0.2 * dir, SemanticClass::kCane);
  b.insert(b.end(), upper.begin(), upper.end());
  vine.m.Chain(b);
  vine.Base(b, false);
  VineGraph g = vine.m.Finish(vine.trunk.front());
  ASSERT_EQ(Neighbours(g)[v].size(), 4u);

  const CrossingSplits s = SplitVineCrossings({}, &g);
  EXPECT_EQ(s.x, 1);
  EXPECT_EQ(s.h + s.y, 0);
  EXPECT_EQ(s.dropped, 0);
  EXPECT_EQ(g.order.size(), g.vertices.size());
  const auto nb = Neighbours(g);
  // v keeps one cane, straight through it; the other cane's neighbours of v
  // are joined.
  ASSERT_EQ(nb[v].size(), 2u);
  const uint32_t n0 = *nb[v].begin(), n1 = *nb[v].rbegin();
  const Vec3 d0 = (g.vertices[n0].p - g.vertices[v].p).cast<double>().normalized();
  const Vec3 d1 = (g.vertices[n1].p - g.vertices[v].p).cast<double>().normalized();
  EXPECT_LT(d0.dot(d1), -0.99);
  std::set<uint32_t> sa(a.begin(), a.end()), sb(b.begin(), b.end());
  ExpectCanesApart(g, sa, sb);
  const auto& other = sa.count(n0) ? b : a;
  const auto at = std::find(other.begin(), other.end(), v);
  EXPECT_TRUE(nb[*(at - 1)].count(*(at + 1))) << "the other cane's neighbours of v are not joined";
}

TEST(VineCrossings, HLosesItsRung) {
  Vine vine;
  const std::vector<uint32_t> a = vine.m.Line({0.2, 0, 0.658}, {0.2, 0, 0.95}, SemanticClass::kCane);
  const std::vector<uint32_t> b = vine.m.Line({0.22, 0, 0.658}, {0.22, 0, 0.95}, SemanticClass::kCane);
  vine.m.Chain(a);
  vine.m.Chain(b);
  vine.Base(a, true);
  vine.Base(b, false);
  const uint32_t v1 = vine.m.Nearest(a, {0.2, 0, 0.8}), v2 = vine.m.Nearest(b, {0.22, 0, 0.8});
  const uint32_t rung = vine.m.Add({0.21, 0, vine.m.Pos(v1).z()}, SemanticClass::kCane);
  vine.m.Tree(v1, rung);
  vine.m.Tree(rung, v2);
  VineGraph g = vine.m.Finish(vine.trunk.front());

  const CrossingSplits s = SplitVineCrossings({}, &g);
  EXPECT_EQ(s.h, 1);
  EXPECT_EQ(s.x + s.y, 0);
  EXPECT_EQ(s.dropped, 1);  // the rung's middle vertex
  EXPECT_EQ(g.parent[rung], -1);
  EXPECT_EQ(g.order.size(), g.vertices.size() - 1);
  ExpectCanesApart(g, std::set<uint32_t>(a.begin(), a.end()), std::set<uint32_t>(b.begin(), b.end()));
  // Cane B reaches the root through its own base.
  EXPECT_GE(g.parent[b.front()], 0);
  EXPECT_EQ(g.vertices[g.parent[b.front()]].cls, SemanticClass::kCordon);
}

TEST(VineCrossings, YLetsOneCaneBypassTheMergedStretch) {
  Vine vine;
  // Two straight canes crossing at 23 deg at (0.2, 0.8), their vertices
  // within 2.4 cm of the crossing merged into one vertical chain.
  auto cane = [&](double x0, double x1) {
    std::vector<uint32_t> lower, upper;
    const Vec3 p0(x0, 0, 0.658), p1(x1, 0, 0.95);
    const int n = int(std::lround((p1 - p0).norm() / kStep));
    for (int k = 0; k <= n; ++k) {
      const Vec3 p = p0 + (p1 - p0) * (double(k) / n);
      if (std::abs(p.z() - 0.8) <= 0.026) continue;
      (p.z() < 0.8 ? lower : upper).push_back(vine.m.Add(p, SemanticClass::kCane));
    }
    return std::pair{lower, upper};
  };
  const auto [l1, u1] = cane(0.17, 0.23);
  const auto [l2, u2] = cane(0.23, 0.17);
  const std::vector<uint32_t> merged = vine.m.Line({0.2, 0, 0.776}, {0.2, 0, 0.824}, SemanticClass::kCane);
  for (const auto* part : {&l1, &u1, &l2, &u2, &merged}) vine.m.Chain(*part);
  const uint32_t v2 = merged.front(), v1 = merged.back();
  vine.m.Tree(l1.back(), v2);
  vine.m.Tree(l2.back(), v2);
  vine.m.Tree(v1, u1.front());
  vine.m.Tree(v1, u2.front());
  vine.Base(l1, true);
  vine.Base(l2, false);
  VineGraph g = vine.m.Finish(vine.trunk.front());

  const CrossingSplits s = SplitVineCrossings({}, &g);
  EXPECT_EQ(s.y, 1);
  EXPECT_EQ(s.x + s.h, 0);
  EXPECT_EQ(s.dropped, 0);
  EXPECT_EQ(g.order.size(), g.vertices.size());
  const auto nb = Neighbours(g);
  EXPECT_EQ(nb[v1].size(), 2u);
  EXPECT_EQ(nb[v2].size(), 2u);
  // One cane's lower and upper parts are joined directly, straight.
  const bool first = nb[l1.back()].count(u1.front()), second = nb[l2.back()].count(u2.front());
  EXPECT_NE(first, second);
  // Each cane is a path: the one bypassing keeps away from the merge, the
  // other runs through it.
  std::set<uint32_t> c1(l1.begin(), l1.end()), c2(l2.begin(), l2.end());
  c1.insert(u1.begin(), u1.end());
  c2.insert(u2.begin(), u2.end());
  (first ? c2 : c1).insert(merged.begin(), merged.end());
  ExpectCanesApart(g, c1, c2);
}

TEST(VineCrossings, TooFewBranchEndsAreLeftAlone) {
  Vine vine;
  const std::vector<uint32_t> a = vine.m.Line({0.2, 0, 0.658}, {0.2, 0, 0.95}, SemanticClass::kCane);
  const std::vector<uint32_t> b = vine.m.Line({0.22, 0, 0.658}, {0.22, 0, 0.95}, SemanticClass::kCane);
  vine.m.Chain(a);
  vine.m.Chain(b);
  vine.Base(a, true);
  const uint32_t v1 = vine.m.Nearest(a, {0.2, 0, 0.8}), v2 = vine.m.Nearest(b, {0.22, 0, 0.8});
  vine.m.Tree(v1, v2);
  VineGraph g = vine.m.Finish(vine.trunk.front());
  const std::vector<int> before = g.parent;
  VineCrossingParams params;
  params.min_leaves = 6;  // the tree has 5: root, cordon end, b's base and both tips
  const CrossingSplits s = SplitVineCrossings(params, &g);
  EXPECT_EQ(s.x + s.h + s.y, 0);
  EXPECT_EQ(g.parent, before);
  params.min_leaves = 5;
  EXPECT_EQ(SplitVineCrossings(params, &g).h, 1);
}

}  // namespace
}  // namespace pb::pipeline
