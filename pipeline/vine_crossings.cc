#include "pipeline/vine_crossings.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "pipeline/disjoint_sets.h"
#include "pipeline/vine_graph.h"

namespace pb::pipeline {
namespace {

using Adjacency = std::vector<std::vector<uint32_t>>;
using Pair = std::pair<uint32_t, uint32_t>;

Pair Ordered(uint32_t a, uint32_t b) { return {std::min(a, b), std::max(a, b)}; }

void RemoveEdge(Adjacency* adj, uint32_t a, uint32_t b) {
  auto drop = [&](uint32_t x, uint32_t y) {
    auto& l = (*adj)[x];
    l.erase(std::remove(l.begin(), l.end(), y), l.end());
  };
  drop(a, b);
  drop(b, a);
}

void AddEdge(Adjacency* adj, uint32_t a, uint32_t b) {
  (*adj)[a].push_back(b);
  (*adj)[b].push_back(a);
  std::sort((*adj)[a].begin(), (*adj)[a].end());
  std::sort((*adj)[b].begin(), (*adj)[b].end());
}

// A walk from `from` through its neighbour `next` along degree-2 vertices:
// the vertices passed, `from` excluded, at most `steps`, stopping after a
// vertex of another degree.
std::vector<uint32_t> Walk(const Adjacency& adj, uint32_t from, uint32_t next, int steps) {
  std::vector<uint32_t> path;
  uint32_t prev = from, cur = next;
  for (int k = 0; k < steps; ++k) {
    path.push_back(cur);
    if (adj[cur].size() != 2) break;
    const uint32_t nxt = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
    prev = cur;
    cur = nxt;
  }
  return path;
}

class Splitter {
 public:
  Splitter(const VineCrossingParams& params, const VineGraph& g, Adjacency* adj)
      : params_(params), g_(g), adj_(*adj), touched_(g.vertices.size(), 0) {}

  CrossingSplits Run() {
    CrossingSplits out;
    for (int k = 0; k < params_.max_splits && Leaves() >= params_.min_leaves; ++k) {
      if (!SplitX(&out) && !SplitHOrY(&out)) break;
      Reattach();
    }
    return out;
  }

 private:
  // Unit direction of the edge v-u at v, over direction_steps.
  Vec3 Direction(uint32_t v, uint32_t u) const {
    const std::vector<uint32_t> path = Walk(adj_, v, u, params_.direction_steps);
    const Vec3 d = (g_.vertices[path.back()].p - g_.vertices[v].p).cast<double>();
    return d.norm() > 0 ? Vec3(d.normalized()) : d;
  }

  static double Angle(const Vec3& a, const Vec3& b) {
    return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / M_PI;
  }
  // One-year wood: canes and their nodes.
  bool Young(uint32_t v) const { return WoodRank(g_.vertices[v].cls) == 0; }
  bool Straight(double deg) const { return deg >= 180.0 - params_.straight_tolerance_deg; }
  bool Right(double deg) const { return std::abs(deg - 90.0) <= params_.right_tolerance_deg; }

  // Degree-1 vertices of the root's tree.
  int Leaves() const {
    int n = 0;
    for (uint32_t i : Reached()) n += adj_[i].size() == 1;
    return n;
  }

  std::vector<uint32_t> Reached() const {
    std::vector<uint32_t> out;
    if (g_.root < 0) return out;
    std::vector<char> seen(adj_.size(), 0);
    out.push_back(uint32_t(g_.root));
    seen[g_.root] = 1;
    for (size_t k = 0; k < out.size(); ++k)
      for (uint32_t j : adj_[out[k]])
        if (!seen[j]) seen[j] = 1, out.push_back(j);
    return out;
  }

  void Remove(uint32_t a, uint32_t b) {
    RemoveEdge(&adj_, a, b);
    removed_.insert(Ordered(a, b));
    touched_[a] = touched_[b] = 1;
  }
  void Join(uint32_t a, uint32_t b) {
    AddEdge(&adj_, a, b);
    touched_[a] = touched_[b] = 1;
  }

  bool SplitX(CrossingSplits* out) {
    for (uint32_t v : Reached()) {
      if (adj_[v].size() != 4 || !Young(v)) continue;
      const std::vector<uint32_t> nb = adj_[v];
      std::array<Vec3, 4> d;
      for (int k = 0; k < 4; ++k) d[k] = Direction(v, nb[k]);
      int bi = 0, bj = 1;
      double best = -1;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
          if (Angle(d[i], d[j]) > best) best = Angle(d[i], d[j]), bi = i, bj = j;
      std::vector<uint32_t> other;
      for (int k = 0; k < 4; ++k)
        if (k != bi && k != bj) other.push_back(nb[k]);
      Remove(v, other[0]);
      Remove(v, other[1]);
      Join(other[0], other[1]);
      ++out->x;
      return true;
    }
    return false;
  }

  // The shapes of a degree-3 vertex: the straight pair of an H with its rung
  // at ~pi/2 to both, or the acute pair of a Y; `third` is the other edge's
  // neighbour.
  enum class Shape { kNone, kH, kY };
  Shape ShapeOf(uint32_t v, std::array<uint32_t, 2>* pair, uint32_t* third) const {
    const std::vector<uint32_t>& nb = adj_[v];
    std::array<Vec3, 3> d;
    for (int k = 0; k < 3; ++k) d[k] = Direction(v, nb[k]);
    // alpha[k]: the angle between the two edges other than k.
    std::array<double, 3> alpha;
    for (int k = 0; k < 3; ++k) alpha[k] = Angle(d[(k + 1) % 3], d[(k + 2) % 3]);
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      if (Straight(alpha[k]) && Right(alpha[i]) && Right(alpha[j])) {
        *pair = {nb[i], nb[j]};
        *third = nb[k];
        return Shape::kH;
      }
    }
    for (int k = 0; k < 3; ++k)
      if (alpha[k] < 90.0) {
        *pair = {nb[(k + 1) % 3], nb[(k + 2) % 3]};
        *third = nb[k];
        return Shape::kY;
      }
    return Shape::kNone;
  }

  bool SplitHOrY(CrossingSplits* out) {
    for (uint32_t v1 : Reached()) {
      if (adj_[v1].size() != 3 || !Young(v1)) continue;
      std::array<uint32_t, 2> pair1;
      uint32_t third1;
      const Shape shape = ShapeOf(v1, &pair1, &third1);
      if (shape == Shape::kNone) continue;
      const int dist = shape == Shape::kH ? params_.h_search_dist : params_.y_search_dist;
      const std::vector<uint32_t> path = Walk(adj_, v1, third1, dist);
      const uint32_t v2 = path.back();
      if (adj_[v2].size() != 3 || !Young(v2)) continue;
      const uint32_t back = path.size() > 1 ? path[path.size() - 2] : v1;
      std::array<uint32_t, 2> pair2;
      uint32_t third2;
      if (ShapeOf(v2, &pair2, &third2) != shape || third2 != back) continue;
      if (shape == Shape::kH) {
        uint32_t prev = v1;
        for (uint32_t u : path) Remove(prev, u), prev = u;
        ++out->h;
        return true;
      }
      // Y: the parting edge at v1 and the edge at v2 that continue each
      // other best, straight.
      double best = -1;
      uint32_t e = 0, f = 0;
      for (uint32_t a : pair1)
        for (uint32_t b : pair2) {
          const double angle = Angle(Direction(v1, a), Direction(v2, b));
          if (angle > best) best = angle, e = a, f = b;
        }
      if (!Straight(best)) continue;
      Remove(v1, e);
      Remove(v2, f);
      Join(e, f);
      ++out->y;
      return true;
    }
    return false;
  }

  // Pieces cut off the root's tree re-attach by the shortest graph edge or
  // bridge no split removed and touching no vertex a split changed.
  void Reattach() {
    const size_t n = adj_.size();
    DisjointSets sets(n);
    for (uint32_t i = 0; i < n; ++i)
      for (uint32_t j : adj_[i]) sets.Union(i, j);
    struct Candidate {
      float d2;
      uint32_t a, b;
      bool operator<(const Candidate& o) const {
        return d2 != o.d2 ? d2 < o.d2 : a != o.a ? a < o.a : b < o.b;
      }
    };
    std::vector<Candidate> candidates;
    for (const auto* list : {&g_.edges, &g_.bridges})
      for (const auto& [a, b] : *list) {
        if (g_.component[a] != 0 || touched_[a] || touched_[b] || removed_.count(Ordered(a, b))) continue;
        if (sets.Find(a) == sets.Find(b)) continue;
        candidates.push_back({(g_.vertices[a].p - g_.vertices[b].p).squaredNorm(), a, b});
      }
    std::sort(candidates.begin(), candidates.end());
    for (const Candidate& c : candidates)
      if (sets.Union(c.a, c.b)) AddEdge(&adj_, c.a, c.b);
  }

  const VineCrossingParams& params_;
  const VineGraph& g_;
  Adjacency& adj_;
  std::vector<char> touched_;
  std::set<Pair> removed_;
};

}  // namespace

CrossingSplits SplitVineCrossings(const VineCrossingParams& params, VineGraph* graph) {
  CrossingSplits out;
  if (!params.enabled || graph->root < 0) return out;
  Adjacency adj = TreeAdjacency(*graph);
  out = Splitter(params, *graph, &adj).Run();
  size_t before = graph->order.size();
  RootTree(adj, graph);
  out.dropped = int(before) - int(graph->order.size());
  return out;
}

}  // namespace pb::pipeline
