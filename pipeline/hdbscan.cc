#include "pipeline/hdbscan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/error.h"
#include "pipeline/disjoint_sets.h"

namespace pb::pipeline {

void HdbscanParams::Validate() const {
  if (min_cluster_size == 1) {
    std::ostringstream os;
    os << "min_cluster_size (" << min_cluster_size
       << ") must be 0 (min_points) or at least 2: a one-point cluster never falls apart";
    throw InputError(os.str());
  }
}

namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr WeightedEdge kNoEdge{kInfF, ~0u, ~0u};

// A k-d tree of our own, not PointGrid: neither query here has a fixed
// radius. A core distance is a k-th neighbour distance (a millimetre on a
// dense cane, centimetres on a stray point), and Boruvka asks for the nearest
// point of another component, which in the last rounds lies between organs
// centimetres apart; a grid serves neither without cells sized to the
// largest answer or ring-by-ring growth. The tree bounds both by boxes and
// keeps per node what Boruvka prunes on (the smallest core distance below
// it, and the component when all its points share one). Nodes are stored in
// preorder, so a reverse scan visits children before parents.
class KdTree {
 public:
  static constexpr uint32_t kLeafSize = 16;
  struct Node {
    Vec3f lo = Vec3f::Zero(), hi = Vec3f::Zero();  // bounding box of the node's points
    uint32_t begin = 0, end = 0;                   // tree positions [begin, end)
    int32_t left = -1, right = -1;
  };

  explicit KdTree(const std::vector<Vec3f>& points) : perm_(points.size()) {
    std::iota(perm_.begin(), perm_.end(), 0u);
    if (!points.empty()) Build(points, 0, uint32_t(points.size()));
    pos_.resize(points.size());
    for (uint32_t k = 0; k < perm_.size(); ++k) pos_[k] = points[perm_[k]];
  }

  const std::vector<Node>& nodes() const { return nodes_; }
  // Original index of tree position k, and the point there.
  uint32_t index(uint32_t k) const { return perm_[k]; }
  const Vec3f& point(uint32_t k) const { return pos_[k]; }
  size_t size() const { return pos_.size(); }

  // Nearest-first descent from the root for query point q: a node is skipped
  // when prune(id, squared box distance) says so, a leaf's points go to
  // leaf(node).
  template <class Prune, class Leaf>
  void Descend(const Vec3f& q, Prune&& prune, Leaf&& leaf) const {
    if (!nodes_.empty()) Descend(0, BoxDistance2(nodes_[0], q), q, prune, leaf);
  }

  // Squared distance from q to the node's box, summed as SquaredDistance:
  // each gap rounds to at most the coordinate difference of any point in the
  // box, so the bound is exact, not just up to rounding.
  static float BoxDistance2(const Node& n, const Vec3f& q) {
    const Vec3f gap = (n.lo - q).cwiseMax(q - n.hi).cwiseMax(0.0f);
    return SquaredDistance(gap, Vec3f::Zero());
  }

 private:
  // Splits [begin, end) at the median of the box's widest axis; ties in the
  // coordinate go by index, so the tree depends on the points only.
  int32_t Build(const std::vector<Vec3f>& points, uint32_t begin, uint32_t end) {
    const int32_t id = int32_t(nodes_.size());
    nodes_.push_back({});
    Node n;
    n.begin = begin;
    n.end = end;
    n.lo = n.hi = points[perm_[begin]];
    for (uint32_t k = begin; k < end; ++k) {
      n.lo = n.lo.cwiseMin(points[perm_[k]]);
      n.hi = n.hi.cwiseMax(points[perm_[k]]);
    }
    if (end - begin > kLeafSize) {
      int axis = 0;
      (n.hi - n.lo).maxCoeff(&axis);
      const uint32_t mid = begin + (end - begin) / 2;
      std::nth_element(perm_.begin() + begin, perm_.begin() + mid, perm_.begin() + end,
                       [&](uint32_t a, uint32_t b) {
                         const float pa = points[a][axis], pb = points[b][axis];
                         return pa < pb || (pa == pb && a < b);
                       });
      n.left = Build(points, begin, mid);
      n.right = Build(points, mid, end);
    }
    nodes_[id] = n;
    return id;
  }

  template <class Prune, class Leaf>
  void Descend(int32_t id, float box2, const Vec3f& q, Prune& prune, Leaf& leaf) const {
    if (prune(id, box2)) return;
    const Node& n = nodes_[id];
    if (n.left < 0) {
      leaf(n);
      return;
    }
    const float dl = BoxDistance2(nodes_[n.left], q), dr = BoxDistance2(nodes_[n.right], q);
    if (dl <= dr) {
      Descend(n.left, dl, q, prune, leaf);
      Descend(n.right, dr, q, prune, leaf);
    } else {
      Descend(n.right, dr, q, prune, leaf);
      Descend(n.left, dl, q, prune, leaf);
    }
  }

  std::vector<uint32_t> perm_;  // tree position -> original index
  std::vector<Vec3f> pos_;      // points in tree order
  std::vector<Node> nodes_;
};

// Core distance of each tree position: the k-th smallest distance, itself
// (0) included, by a best-first descent keeping a max-heap of k squared
// distances.
std::vector<float> TreeCoreDistances(const KdTree& tree, int k) {
  std::vector<float> core(tree.size(), 0.0f);
  std::vector<float> heap;
  for (uint32_t q = 0; q < tree.size(); ++q) {
    const Vec3f& p = tree.point(q);
    heap.clear();
    tree.Descend(
        p,
        // A point enters the heap only when strictly nearer than its top.
        [&](int32_t, float box2) { return heap.size() == size_t(k) && box2 >= heap.front(); },
        [&](const KdTree::Node& n) {
          for (uint32_t j = n.begin; j < n.end; ++j) {
            const float d2 = SquaredDistance(tree.point(j), p);
            if (heap.size() < size_t(k)) {
              heap.push_back(d2);
              std::push_heap(heap.begin(), heap.end());
            } else if (d2 < heap.front()) {
              std::pop_heap(heap.begin(), heap.end());
              heap.back() = d2;
              std::push_heap(heap.begin(), heap.end());
            }
          }
        });
    core[q] = std::sqrt(heap.front());
  }
  return core;
}

// Boruvka on the tree: per round every point looks for its lightest
// mutual-reachability edge to another component, pruning a node when all its
// points are in the query's component, or when its lower bound
// max(core_q, smallest core below, box distance) exceeds the best edge of
// the query's component so far. Each round at least halves the number of
// components. Exact: every pruned edge is provably no lighter than one kept,
// and as the edge order is total, the lightest edges leaving the components
// all belong to the one minimum spanning tree (the cut property), so adding
// them together never closes a cycle.
std::vector<WeightedEdge> TreeBoruvka(const KdTree& tree, const std::vector<float>& core) {
  const std::vector<KdTree::Node>& nodes = tree.nodes();
  const uint32_t n = uint32_t(tree.size());
  std::vector<WeightedEdge> edges;
  if (n < 2) return edges;
  edges.reserve(n - 1);

  // Smallest core distance and smallest original index below each node.
  std::vector<float> node_core(nodes.size());
  std::vector<uint32_t> node_index(nodes.size());
  for (size_t id = nodes.size(); id-- > 0;) {
    const KdTree::Node& nd = nodes[id];
    if (nd.left < 0) {
      node_core[id] = *std::min_element(core.begin() + nd.begin, core.begin() + nd.end);
      node_index[id] = ~0u;
      for (uint32_t j = nd.begin; j < nd.end; ++j) node_index[id] = std::min(node_index[id], tree.index(j));
    } else {
      node_core[id] = std::min(node_core[nd.left], node_core[nd.right]);
      node_index[id] = std::min(node_index[nd.left], node_index[nd.right]);
    }
  }

  DisjointSets sets(n);  // over tree positions
  std::vector<uint32_t> comp(n);
  std::iota(comp.begin(), comp.end(), 0u);
  std::vector<int64_t> node_comp(nodes.size());  // -1: mixed
  std::vector<WeightedEdge> best(n);
  std::vector<uint32_t> pos_of(n);  // original index -> tree position
  for (uint32_t k = 0; k < n; ++k) pos_of[tree.index(k)] = k;

  while (edges.size() + 1 < n) {
    for (size_t id = nodes.size(); id-- > 0;) {
      const KdTree::Node& nd = nodes[id];
      if (nd.left < 0) {
        int64_t c = comp[nd.begin];
        for (uint32_t j = nd.begin + 1; j < nd.end && c >= 0; ++j)
          if (comp[j] != uint32_t(c)) c = -1;
        node_comp[id] = c;
      } else {
        node_comp[id] = node_comp[nd.left] == node_comp[nd.right] ? node_comp[nd.left] : -1;
      }
    }
    std::fill(best.begin(), best.end(), kNoEdge);

    for (uint32_t q = 0; q < n; ++q) {
      const uint32_t c = comp[q];
      WeightedEdge& bc = best[c];
      const float core_q = core[q];
      if (core_q > bc.weight) continue;
      const Vec3f& p = tree.point(q);
      const uint32_t iq = tree.index(q);
      tree.Descend(
          p,
          [&](int32_t id, float box2) {
            if (node_comp[id] == int64_t(c)) return true;
            // Lower bound of every edge from q into the node: its weight,
            // and (for equal weights, which are common: max(core_q, core_j)
            // often wins) its index pair. Without the pair, duplicate points
            // would make every query scan all of them.
            const float bound = std::max({core_q, node_core[id], std::sqrt(box2)});
            if (bound != bc.weight) return bound > bc.weight;
            const uint32_t m = node_index[id];
            return !(WeightedEdge{bound, std::min(iq, m), std::max(iq, m)} < bc);
          },
          [&](const KdTree::Node& nd) {
            for (uint32_t j = nd.begin; j < nd.end; ++j) {
              if (comp[j] == c) continue;
              WeightedEdge e;
              e.weight = std::max({std::sqrt(SquaredDistance(tree.point(j), p)), core_q, core[j]});
              if (e.weight > bc.weight) continue;
              const uint32_t ij = tree.index(j);
              e.a = std::min(iq, ij);
              e.b = std::max(iq, ij);
              if (e < bc) bc = e;
            }
          });
    }

    // Add every component's lightest edge (two components may pick the same
    // one); endpoints are tree positions again through the inverse map.
    size_t added = 0;
    for (uint32_t c = 0; c < n; ++c) {
      if (comp[c] != c || best[c].weight == kInfF) continue;
      const WeightedEdge& e = best[c];
      if (sets.Union(pos_of[e.a], pos_of[e.b])) {
        edges.push_back(e);
        ++added;
      }
    }
    PB_CHECK(added > 0, "Boruvka round added no edge");
    for (uint32_t k = 0; k < n; ++k) comp[k] = sets.Find(k);
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

// The condensed tree, flattened: clusters in creation order (a child after
// its parent), and for every point the cluster it falls out of and when.
struct CondensedTree {
  std::vector<int> parent;         // per cluster; -1 for the root (cluster 0)
  std::vector<double> birth;       // lambda at which the cluster appears
  std::vector<double> stability;   // sum over its points of (lambda_out - birth)
  std::vector<double> max_child_lambda;  // largest lambda of the root's direct children
  std::vector<int> point_cluster;  // per point
  std::vector<double> point_lambda;
};

// lambda = 1 / distance; a zero distance (duplicate points) gets the largest
// finite float so that stabilities stay finite.
double Lambda(float w) {
  return w > 0 ? 1.0 / double(w) : double(std::numeric_limits<float>::max());
}

// Single-linkage merges of the sorted spanning tree, then the condensed tree:
// walking down from the root, a split into two parts of at least
// min_cluster_size points makes two child clusters; a smaller part's points
// fall out of the cluster at that lambda, which continues in the larger part.
CondensedTree Condense(const std::vector<WeightedEdge>& mst, uint32_t n, int min_cluster_size) {
  // Dendrogram: leaves 0..n-1, merge k is node n + k.
  const uint32_t num_nodes = 2 * n - 1;
  std::vector<uint32_t> left(num_nodes), right(num_nodes), size(num_nodes, 1);
  std::vector<float> weight(num_nodes, 0.0f);
  {
    DisjointSets sets(n);
    std::vector<uint32_t> node_of_root(n);
    std::iota(node_of_root.begin(), node_of_root.end(), 0u);
    for (uint32_t k = 0; k < mst.size(); ++k) {
      const uint32_t ra = sets.Find(mst[k].a), rb = sets.Find(mst[k].b);
      const uint32_t id = n + k;
      left[id] = node_of_root[ra];
      right[id] = node_of_root[rb];
      size[id] = size[left[id]] + size[right[id]];
      weight[id] = mst[k].weight;
      sets.Union(ra, rb);
      node_of_root[sets.Find(ra)] = id;
    }
  }

  CondensedTree t;
  t.point_cluster.assign(n, -1);
  t.point_lambda.assign(n, 0.0);
  t.parent.push_back(-1);
  t.birth.push_back(0.0);
  t.stability.push_back(0.0);
  t.max_child_lambda.push_back(0.0);
  const uint32_t mcs = uint32_t(min_cluster_size);

  std::vector<uint32_t> leaves;
  const auto fall_out = [&](uint32_t subtree, int cluster, double lambda) {
    leaves.assign(1, subtree);
    while (!leaves.empty()) {
      const uint32_t x = leaves.back();
      leaves.pop_back();
      if (x < n) {
        t.point_cluster[x] = cluster;
        t.point_lambda[x] = lambda;
      } else {
        leaves.push_back(left[x]);
        leaves.push_back(right[x]);
      }
    }
    t.stability[cluster] += (lambda - t.birth[cluster]) * size[subtree];
    if (cluster == 0) t.max_child_lambda[0] = std::max(t.max_child_lambda[0], lambda);
  };
  const auto new_cluster = [&](int parent, double lambda, uint32_t points) {
    t.parent.push_back(parent);
    t.birth.push_back(lambda);
    t.stability.push_back(0.0);
    t.stability[parent] += (lambda - t.birth[parent]) * points;
    if (parent == 0) t.max_child_lambda[0] = std::max(t.max_child_lambda[0], lambda);
    return int(t.parent.size()) - 1;
  };

  // Every node on the stack is a merge (a cluster part has >= 2 points).
  std::vector<std::pair<uint32_t, int>> stack = {{num_nodes - 1, 0}};
  while (!stack.empty()) {
    const auto [x, cluster] = stack.back();
    stack.pop_back();
    const double lambda = Lambda(weight[x]);
    const uint32_t l = left[x], r = right[x];
    const bool big_l = size[l] >= mcs, big_r = size[r] >= mcs;
    if (big_l && big_r) {
      const int cl = new_cluster(cluster, lambda, size[l]);
      const int cr = new_cluster(cluster, lambda, size[r]);
      stack.push_back({r, cr});
      stack.push_back({l, cl});
    } else {
      if (big_l) stack.push_back({l, cluster});
      else fall_out(l, cluster, lambda);
      if (big_r) stack.push_back({r, cluster});
      else fall_out(r, cluster, lambda);
    }
  }
  return t;
}

}  // namespace

std::vector<float> CoreDistances(const std::vector<Vec3f>& points, int k) {
  PB_CHECK(k >= 1, "core distance needs k >= 1");
  const KdTree tree(points);
  const std::vector<float> by_pos =
      TreeCoreDistances(tree, std::min<int>(k, int(std::max<size_t>(points.size(), 1))));
  std::vector<float> core(points.size());
  for (uint32_t q = 0; q < points.size(); ++q) core[tree.index(q)] = by_pos[q];
  return core;
}

std::vector<WeightedEdge> MutualReachabilityTree(const std::vector<Vec3f>& points,
                                                 const std::vector<float>& core) {
  PB_CHECK(core.size() == points.size(), "one core distance per point");
  const KdTree tree(points);
  std::vector<float> by_pos(points.size());
  for (uint32_t q = 0; q < points.size(); ++q) by_pos[q] = core[tree.index(q)];
  return TreeBoruvka(tree, by_pos);
}

std::vector<int> Hdbscan(const std::vector<Vec3f>& points, const HdbscanParams& params) {
  params.Validate();
  const uint32_t n = uint32_t(points.size());
  std::vector<int> label(n, -1);
  if (n < 2) return label;
  for (const Vec3f& p : points) PB_CHECK(p.allFinite(), "HDBSCAN needs finite points");

  const KdTree tree(points);
  const std::vector<float> core = TreeCoreDistances(tree, std::min<int>(params.min_points, int(n)));
  const std::vector<WeightedEdge> mst = TreeBoruvka(tree, core);
  const CondensedTree t = Condense(mst, n, params.ClusterSize());

  // Excess of mass, children before parents: a cluster is kept when it is
  // at least as stable as its selected descendants together, else it
  // passes their stability up. The root competes only when a single
  // cluster is allowed.
  const int num_clusters = int(t.parent.size());
  std::vector<double> stability = t.stability;
  std::vector<double> children_stability(num_clusters, 0.0);
  std::vector<char> selected(num_clusters, 0);
  for (int c = num_clusters - 1; c >= 0; --c) {
    if (c > 0 || params.allow_single_cluster) {
      if (children_stability[c] > stability[c]) {
        stability[c] = children_stability[c];
      } else {
        selected[c] = 1;
      }
    }
    if (c > 0) children_stability[t.parent[c]] += stability[c];
  }
  // A selected cluster owns its whole subtree; below it nothing is selected.
  std::vector<int> owner(num_clusters, -1);
  for (int c = 0; c < num_clusters; ++c) {
    const int up = c > 0 ? owner[t.parent[c]] : -1;
    owner[c] = up >= 0 ? up : (selected[c] ? c : -1);
  }

  // The reference's rule for the root as the one cluster: a point that
  // left it before the last split-or-fall of its direct children is noise.
  std::vector<int> final_label(num_clusters, -1);
  std::vector<uint32_t> first_point(num_clusters, n);
  for (uint32_t i = 0; i < n; ++i) {
    const int o = owner[t.point_cluster[i]];
    if (o < 0) continue;
    if (o == 0 && t.point_lambda[i] < t.max_child_lambda[0]) continue;
    label[i] = o;
    first_point[o] = std::min(first_point[o], i);
  }
  // Number the clusters by their lowest point index.
  std::vector<int> order;
  for (int c = 0; c < num_clusters; ++c)
    if (first_point[c] < n) order.push_back(c);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return first_point[a] < first_point[b]; });
  for (size_t k = 0; k < order.size(); ++k) final_label[order[k]] = int(k);
  for (int& l : label)
    if (l >= 0) l = final_label[l];
  return label;
}

}  // namespace pb::pipeline
