#include "pipeline/vine_graph.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <tuple>

#include "core/error.h"
#include "pipeline/disjoint_sets.h"
#include "pipeline/neighbors.h"
#include "pipeline/vine_crossings.h"

namespace pb::pipeline {

void VineGraphParams::Validate() const {
  if (!(edge_distance >= vertex_spacing)) {
    std::ostringstream os;
    os << "edge_distance (" << edge_distance << ") must be at least vertex_spacing (" << vertex_spacing
       << "): neighbouring vertices would stay unconnected";
    throw InputError(os.str());
  }
}

int WoodRank(SemanticClass c) {
  switch (c) {
    case SemanticClass::kCane:
    case SemanticClass::kNode:
      return 0;
    case SemanticClass::kSpur:
      return 1;
    case SemanticClass::kArm:
      return 2;
    case SemanticClass::kCordon:
      return 3;
    case SemanticClass::kTrunk:
      return 4;
    default:
      return -1;
  }
}

namespace {

using Pair = std::pair<uint32_t, uint32_t>;

// A vertex pair with its squared length, ordered shortest first with the
// indices breaking ties, so that the result does not depend on scan order.
struct Candidate {
  float d2;
  uint32_t a, b;
  bool operator<(const Candidate& o) const { return std::tie(d2, a, b) < std::tie(o.d2, o.a, o.b); }
};

// Step 1: per class, a point seeds a vertex when no earlier seed lies within
// the spacing (a greedy Poisson-disc sampling in cloud order); each point
// then joins its nearest seed, and the vertex sits at its members' centroid.
void PlaceVertices(const SemanticCloud& cloud, double spacing, std::vector<VineVertex>* vertices) {
  for (int id = 0; id < kNumClasses; ++id) {
    const SemanticClass cls = FromId(uint8_t(id));
    if (WoodRank(cls) < 0) continue;
    std::vector<uint32_t> index;
    std::vector<Vec3f> p;
    for (uint32_t i = 0; i < cloud.size(); ++i)
      if (cloud[i].cls == id) index.push_back(i), p.push_back(cloud[i].p);
    if (p.empty()) continue;
    const PointGrid grid(p, spacing);
    std::vector<char> is_seed(p.size(), 0);
    std::vector<Vec3f> seeds;
    for (uint32_t i = 0; i < p.size(); ++i) {
      bool covered = false;
      grid.ForEachWithin(p[i], spacing, [&](uint32_t j, float) { covered = covered || is_seed[j]; });
      if (!covered) is_seed[i] = 1, seeds.push_back(p[i]);
    }
    const PointGrid seed_grid(seeds, spacing);
    const size_t first = vertices->size();
    vertices->resize(first + seeds.size(), VineVertex{Vec3f::Zero(), cls, {}});
    for (uint32_t i = 0; i < p.size(); ++i) {
      float d2;
      const int s = seed_grid.Nearest(p[i], spacing, &d2);
      PB_CHECK(s >= 0, "a point lies farther than the spacing from every seed");
      (*vertices)[first + s].members.push_back(index[i]);
    }
    for (size_t v = first; v < vertices->size(); ++v) {
      VineVertex& vx = (*vertices)[v];
      Vec3f sum = Vec3f::Zero();
      for (uint32_t m : vx.members) sum += cloud[m].p;
      vx.p = sum / float(vx.members.size());
    }
  }
}

std::vector<Vec3f> Positions(const std::vector<VineVertex>& v) {
  std::vector<Vec3f> p(v.size());
  for (size_t i = 0; i < v.size(); ++i) p[i] = v[i].p;
  return p;
}

// Nodes are one-year wood for edges and bridges.
SemanticClass EdgeClass(SemanticClass c) { return c == SemanticClass::kNode ? SemanticClass::kCane : c; }

// True when an edge of `a` points into the cylinder of `radius` around the
// segment from a to b.
bool EdgeInCylinder(const std::vector<VineVertex>& v, const std::vector<std::vector<uint32_t>>& adj,
                    uint32_t a, uint32_t b, double radius) {
  const Vec3f ab = v[b].p - v[a].p;
  const float len = ab.norm();
  const Vec3f u = ab / len;
  for (uint32_t c : adj[a]) {
    const Vec3f ac = v[c].p - v[a].p;
    const float t = ac.dot(u);
    if (t > 0 && t <= len && (ac - t * u).norm() <= radius) return true;
  }
  return false;
}

// Step 2, shortest pairs first so that the short edges along a branch come
// before the long ones across them.
void ConnectWithinClasses(const std::vector<VineVertex>& v, const VineGraphParams& params,
                          std::vector<Pair>* edges, std::vector<std::vector<uint32_t>>* adj) {
  const std::vector<Vec3f> p = Positions(v);
  const PointGrid grid(p, params.edge_distance);
  std::vector<Candidate> pairs;
  grid.ForEachUniquePairWithin(params.edge_distance, [&](uint32_t i, uint32_t j, float d2) {
    if (EdgeClass(v[i].cls) == EdgeClass(v[j].cls) && d2 > 0)
      pairs.push_back({d2, std::min(i, j), std::max(i, j)});
  });
  std::sort(pairs.begin(), pairs.end());
  for (const Candidate& c : pairs) {
    if (EdgeInCylinder(v, *adj, c.a, c.b, params.cylinder_radius) ||
        EdgeInCylinder(v, *adj, c.b, c.a, params.cylinder_radius))
      continue;
    edges->push_back({c.a, c.b});
    (*adj)[c.a].push_back(c.b);
    (*adj)[c.b].push_back(c.a);
  }
}

// Angle between two vectors (deg); 0 when either is zero (no direction, no
// test).
double AngleDeg(const Vec3f& x, const Vec3f& y) {
  const double n = double(x.norm()) * double(y.norm());
  if (n == 0) return 0;
  return std::acos(std::clamp(double(x.dot(y)) / n, -1.0, 1.0)) * 180.0 / M_PI;
}

double MaxAngle(const VineBridgeParams& b, double d) {
  return b.angle_near_deg + (b.angle_far_deg - b.angle_near_deg) * d / b.max_distance;
}

// Step 3. A segment's local direction at a vertex (fig. 9b's v_a) points out
// of the segment: from the centroid of the segment's other vertices within
// direction_radius towards the vertex. It is an end when none of those lies
// more than cylinder_radius beyond it along that direction; a vertex alone
// in that radius has no direction and passes the angle tests.
void Bridge(const std::vector<VineVertex>& v, const VineGraphParams& params, DisjointSets* sets,
            std::vector<Pair>* bridges) {
  const size_t n = v.size();
  const std::vector<Vec3f> p = Positions(v);
  // The initial components: a bridge joins two of them.
  DisjointSets initial = *sets;
  std::vector<char> is_end(n, 1);
  std::vector<Vec3f> out(n, Vec3f::Zero());
  {
    const PointGrid near(p, params.direction_radius);
    for (uint32_t i = 0; i < n; ++i) {
      std::vector<uint32_t> segment;
      Vec3f sum = Vec3f::Zero();
      near.ForEachNeighborOf(
          i, params.direction_radius,
          [&](uint32_t j, float) {
            if (initial.Find(i) == initial.Find(j)) segment.push_back(j), sum += p[j];
          },
          [](uint32_t) { return false; });
      if (segment.empty()) continue;
      out[i] = p[i] - sum / float(segment.size());
      if (out[i].norm() == 0) continue;
      out[i].normalize();
      for (uint32_t j : segment) is_end[i] = is_end[i] && (p[j] - p[i]).dot(out[i]) <= params.cylinder_radius;
    }
  }
  const double reach = std::max(params.same_age.max_distance, params.to_older.max_distance);
  if (reach <= 0) return;
  const PointGrid grid(p, reach);
  std::vector<Candidate> candidates;
  grid.ForEachUniquePairWithin(reach, [&](uint32_t i, uint32_t j, float d2) {
    if (initial.Find(i) == initial.Find(j)) return;
    const double d = std::sqrt(double(d2));
    const int ri = WoodRank(v[i].cls), rj = WoodRank(v[j].cls);
    bool ok;
    if (ri == rj) {
      // Both ends, each pointing at the other, continuing one direction.
      const VineBridgeParams& b = params.same_age;
      const double max_angle = MaxAngle(b, d);
      const Vec3f conn = p[j] - p[i];
      ok = d <= b.max_distance && is_end[i] && is_end[j] && AngleDeg(out[i], conn) <= max_angle &&
           AngleDeg(out[j], -conn) <= max_angle && AngleDeg(out[i], -out[j]) <= max_angle;
    } else {
      // The younger end pointing at any vertex of the older segment.
      const uint32_t a = ri < rj ? i : j, o = ri < rj ? j : i;
      const VineBridgeParams& b = params.to_older;
      ok = d <= b.max_distance && is_end[a] && AngleDeg(out[a], p[o] - p[a]) <= MaxAngle(b, d);
    }
    if (ok) candidates.push_back({d2, std::min(i, j), std::max(i, j)});
  });
  std::sort(candidates.begin(), candidates.end());
  for (const Candidate& c : candidates)
    if (sets->Union(c.a, c.b)) bridges->push_back({c.a, c.b});
}

// Indices of the chain's vertices that Douglas-Peucker keeps between its
// ends (exclusive) for the tolerance.
void KeepForShape(const std::vector<VineVertex>& v, const std::vector<uint32_t>& chain, size_t lo,
                  size_t hi, double tolerance, std::vector<char>* kept) {
  if (hi <= lo + 1) return;
  const Vec3 a = v[chain[lo]].p.cast<double>(), b = v[chain[hi]].p.cast<double>();
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  double worst = -1;
  size_t at = lo;
  for (size_t k = lo + 1; k < hi; ++k) {
    const Vec3 p = v[chain[k]].p.cast<double>();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (p - (a + t * ab)).norm();
    if (d > worst) worst = d, at = k;
  }
  if (worst <= tolerance) return;
  (*kept)[chain[at]] = 1;
  KeepForShape(v, chain, lo, at, tolerance, kept);
  KeepForShape(v, chain, at, hi, tolerance, kept);
}

}  // namespace

std::vector<std::vector<uint32_t>> TreeAdjacency(const VineGraph& g) {
  std::vector<std::vector<uint32_t>> adj(g.vertices.size());
  for (size_t i = 0; i < g.parent.size(); ++i)
    if (g.parent[i] >= 0) adj[i].push_back(uint32_t(g.parent[i])), adj[g.parent[i]].push_back(uint32_t(i));
  for (auto& l : adj) std::sort(l.begin(), l.end());
  return adj;
}

void RootTree(const std::vector<std::vector<uint32_t>>& adj, VineGraph* g) {
  const size_t n = g->vertices.size();
  g->parent.assign(n, -1);
  g->order.clear();
  if (g->root < 0) return;
  std::vector<char> seen(n, 0);
  g->order.push_back(uint32_t(g->root));
  seen[g->root] = 1;
  for (size_t k = 0; k < g->order.size(); ++k) {
    const uint32_t i = g->order[k];
    std::vector<uint32_t> next = adj[i];
    std::sort(next.begin(), next.end());
    for (uint32_t j : next)
      if (!seen[j]) seen[j] = 1, g->parent[j] = int(i), g->order.push_back(j);
  }
}

std::vector<std::vector<uint32_t>> TreeChildren(const VineGraph& g) {
  std::vector<std::vector<uint32_t>> children(g.vertices.size());
  for (uint32_t i = 0; i < g.parent.size(); ++i)
    if (g.parent[i] >= 0) children[g.parent[i]].push_back(i);
  return children;
}

std::vector<char> SimplifyVineTree(const SemanticCloud& cloud, const VineGraph& g,
                                   const VineGraphParams& params) {
  const auto& v = g.vertices;
  std::vector<char> kept(v.size(), 0);
  // Twigs: side subtrees shorter than twig_length along the tree, except
  // the tallest child of each vertex (its way on).
  std::vector<double> height(v.size(), 0.0);
  auto edge = [&](uint32_t c) { return double((v[c].p - v[g.parent[c]].p).norm()); };
  for (size_t k = g.order.size(); k-- > 1;) {
    const uint32_t c = g.order[k];
    height[g.parent[c]] = std::max(height[g.parent[c]], height[c] + edge(c));
  }
  std::vector<char> twig(v.size(), 0);
  std::vector<int> branches(v.size(), 0);  // children that are no twigs
  for (uint32_t c : g.order) {
    const int p = g.parent[c];
    if (p < 0) continue;
    const bool tallest = height[c] + edge(c) >= height[p];
    twig[c] = twig[p] || (!tallest && height[c] + edge(c) < params.twig_length);
    branches[p] += !twig[c];
  }
  // The essential vertices.
  for (uint32_t i : g.order) {
    int wounds = 0;
    for (uint32_t m : v[i].members) wounds += (cloud[m].secondary & kSecondaryWound) != 0;
    const int p = g.parent[i];
    const bool wound = !v[i].members.empty() && wounds >= params.wound_share * double(v[i].members.size());
    const bool class_change = p >= 0 && !twig[i] && v[p].cls != v[i].cls;
    kept[i] = v[i].cls == SemanticClass::kNode || wound || class_change ||
              (!twig[i] && (p < 0 || branches[i] != 1));
    // Both sides of a class change: one organ ends, the other starts.
    if (class_change) kept[p] = 1;
  }
  // The chain up from each essential vertex to the next one, shape-kept.
  const std::vector<char> essential = kept;
  for (uint32_t i : g.order) {
    if (!essential[i] || g.parent[i] < 0) continue;
    std::vector<uint32_t> chain{i};
    for (int p = g.parent[i]; p >= 0; p = g.parent[p]) {
      chain.push_back(uint32_t(p));
      if (essential[p]) break;
    }
    KeepForShape(v, chain, 0, chain.size() - 1, params.simplify_tolerance, &kept);
  }
  return kept;
}

VineGraph BuildVineGraph(const SemanticCloud& cloud, const VineGraphParams& params) {
  VineGraph g;
  PlaceVertices(cloud, params.vertex_spacing, &g.vertices);
  const auto& v = g.vertices;
  const size_t n = v.size();
  std::vector<std::vector<uint32_t>> adj(n);
  ConnectWithinClasses(v, params, &g.edges, &adj);
  DisjointSets sets(n);
  for (const Pair& e : g.edges) sets.Union(e.first, e.second);
  Bridge(v, params, &sets, &g.bridges);

  // Components, the largest first (ties: the one with the lowest vertex
  // index, which DisjointSets makes the root).
  std::vector<uint32_t> size(n, 0);
  for (uint32_t i = 0; i < n; ++i) ++size[sets.Find(i)];
  std::vector<uint32_t> roots;
  for (uint32_t i = 0; i < n; ++i)
    if (sets.Find(i) == i) roots.push_back(i);
  std::stable_sort(roots.begin(), roots.end(), [&](uint32_t x, uint32_t y) { return size[x] > size[y]; });
  std::vector<int> label(n, -1);
  for (size_t k = 0; k < roots.size(); ++k) label[roots[k]] = int(k);
  g.component.resize(n);
  for (uint32_t i = 0; i < n; ++i) g.component[i] = label[sets.Find(i)];
  g.num_components = int(roots.size());
  g.parent.assign(n, -1);
  if (n == 0) return g;

  // Step 4: Kruskal over edges and bridges by length, within component 0.
  std::vector<Candidate> weighted;
  for (const auto* list : {&g.edges, &g.bridges})
    for (const Pair& e : *list)
      if (g.component[e.first] == 0)
        weighted.push_back({(v[e.first].p - v[e.second].p).squaredNorm(), e.first, e.second});
  std::sort(weighted.begin(), weighted.end());
  DisjointSets tree(n);
  std::vector<std::vector<uint32_t>> tree_adj(n);
  for (const Candidate& c : weighted)
    if (tree.Union(c.a, c.b)) tree_adj[c.a].push_back(c.b), tree_adj[c.b].push_back(c.a);

  // The root: the lowest trunk vertex, else the lowest vertex (ties: the
  // lower index).
  auto lower = [&](int best, uint32_t i) { return best < 0 || v[i].p.z() < v[best].p.z(); };
  for (uint32_t i = 0; i < n; ++i)
    if (g.component[i] == 0 && v[i].cls == SemanticClass::kTrunk && lower(g.root, i)) g.root = int(i);
  if (g.root < 0)
    for (uint32_t i = 0; i < n; ++i)
      if (g.component[i] == 0 && lower(g.root, i)) g.root = int(i);

  RootTree(tree_adj, &g);
  PB_CHECK(g.order.size() == size[roots[0]], "the spanning tree misses vertices of its component");

  // Steps 5 and 6.
  g.splits = SplitVineCrossings(params.crossing, &g);
  g.kept = SimplifyVineTree(cloud, g, params);
  return g;
}

}  // namespace pb::pipeline
