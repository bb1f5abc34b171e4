#include "pipeline/branch_tracing.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <unordered_map>
#include <utility>

#include "pipeline/axis_frames.h"
#include "pipeline/disjoint_sets.h"
#include "pipeline/neighbors.h"

namespace pb::pipeline {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The trace's graph nodes: centroids of a voxel grid of half a slice.
struct VoxelNodes {
  std::vector<int> node_of;   // per point
  std::vector<Vec3> sum;      // per node: sum of its points
  std::vector<int> count;     // per node: number of its points
  std::vector<Vec3f> centre;  // per node
};

VoxelNodes MakeVoxelNodes(const std::vector<Vec3f>& points, double slice) {
  const size_t n = points.size();
  const double inv_g = 2.0 / slice;
  VoxelNodes v;
  std::unordered_map<uint64_t, int> node_of_key;
  v.node_of.resize(n);
  for (size_t i = 0; i < n; ++i) {
    int64_t x, y, z;
    CellOf(points[i], inv_g, &x, &y, &z);
    const auto [it, inserted] = node_of_key.try_emplace(PackCell(x, y, z), int(v.sum.size()));
    if (inserted) {
      v.sum.push_back(Vec3::Zero());
      v.count.push_back(0);
    }
    v.node_of[i] = it->second;
    v.sum[it->second] += points[i].cast<double>();
    ++v.count[it->second];
  }
  const int m = int(v.sum.size());
  v.centre.resize(m);
  for (int k = 0; k < m; ++k) v.centre[k] = (v.sum[k] / v.count[k]).cast<float>();
  return v;
}

using Adjacency = std::vector<std::vector<std::pair<int, float>>>;

// Edges between nodes within 1.5 slices, weighted by their length.
Adjacency RadiusGraph(const std::vector<Vec3f>& nodes, double slice) {
  const double radius = 1.5 * slice;
  Adjacency adj(nodes.size());
  const PointGrid grid(nodes, radius);
  grid.ForEachUniquePairWithin(radius, [&](uint32_t i, uint32_t j, float d2) {
    adj[i].emplace_back(int(j), std::sqrt(d2));
    adj[j].emplace_back(int(i), std::sqrt(d2));
  });
  return adj;
}

// Geodesic distances over the radius graph from the nodes seeded so far.
class Dijkstra {
 public:
  explicit Dijkstra(const Adjacency& adj) : dist(adj.size(), kInf), adj_(adj) {}

  void Seed(int k) {
    dist[k] = 0.0;
    queue_.emplace(0.0, k);
  }
  bool seeded() const { return !queue_.empty(); }
  void Reset() { std::fill(dist.begin(), dist.end(), kInf); }
  void Run() {
    while (!queue_.empty()) {
      const auto [d, k] = queue_.top();
      queue_.pop();
      if (d > dist[k]) continue;
      for (const auto& [j, w] : adj_[k])
        if (d + w < dist[j]) {
          dist[j] = d + w;
          queue_.emplace(dist[j], j);
        }
    }
  }
  // The lowest node not reached yet (-1: none).
  int LowestUnreached(const std::vector<Vec3f>& nodes) const {
    int best = -1;
    for (int k = 0; k < int(dist.size()); ++k)
      if (dist[k] == kInf && (best < 0 || nodes[k].z() < nodes[best].z())) best = k;
    return best;
  }

  std::vector<double> dist;

 private:
  using Item = std::pair<double, int>;
  const Adjacency& adj_;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue_;
};

// The source nodes split into patches connected in the radius graph.
std::vector<std::vector<int>> SourcePatches(const Adjacency& adj,
                                            const std::vector<int>& source_nodes) {
  std::vector<int> patch_of(adj.size(), -1);
  std::vector<std::vector<int>> patches;
  for (int k : source_nodes) patch_of[k] = -2;
  for (int k : source_nodes) {
    if (patch_of[k] != -2) continue;
    patches.emplace_back();
    std::vector<int> stack{k};
    patch_of[k] = int(patches.size()) - 1;
    while (!stack.empty()) {
      const int a = stack.back();
      stack.pop_back();
      patches.back().push_back(a);
      for (const auto& [j, w] : adj[a])
        if (patch_of[j] == -2) {
          patch_of[j] = patch_of[k];
          stack.push_back(j);
        }
    }
  }
  return patches;
}

// Per patch: the farthest geodesic distance reached from it alone.
std::vector<double> PatchReach(const std::vector<std::vector<int>>& patches, Dijkstra* dijkstra) {
  std::vector<double> reach(patches.size(), 0.0);
  for (size_t p = 0; p < patches.size(); ++p) {
    dijkstra->Reset();
    for (int k : patches[p]) dijkstra->Seed(k);
    dijkstra->Run();
    for (double d : dijkstra->dist)
      if (d != kInf) reach[p] = std::max(reach[p], d);
  }
  dijkstra->Reset();
  return reach;
}

// Geodesic distance of every node from the roots of the trace (marked in
// *is_source); pieces the radius graph does not connect start their own
// trees at their lowest node.
std::vector<double> TraceDistances(const Adjacency& adj, const std::vector<Vec3f>& nodes,
                                   const std::vector<int>& source_nodes,
                                   std::vector<char>* is_source) {
  Dijkstra dijkstra(adj);
  // Sources in separate patches: roots are the patches at an end of the
  // organ, from which it reaches (nearly) farthest, not a touch half-way
  // along (a cane brushing its spur again higher up).
  if (!source_nodes.empty()) {
    const std::vector<std::vector<int>> patches = SourcePatches(adj, source_nodes);
    std::vector<double> reach(patches.size(), 0.0);
    if (patches.size() > 1) reach = PatchReach(patches, &dijkstra);
    // Patches that reach nearly as far are ends too: bases of several canes
    // that touch one another near the parent.
    const double best_reach = *std::max_element(reach.begin(), reach.end());
    for (size_t p = 0; p < patches.size(); ++p) {
      if (reach[p] < 0.9 * best_reach) continue;
      for (int k : patches[p]) {
        dijkstra.Seed(k);
        (*is_source)[k] = 1;
      }
    }
  }
  if (!dijkstra.seeded()) {
    const int k = dijkstra.LowestUnreached(nodes);
    dijkstra.Seed(k);
    (*is_source)[k] = 1;
  }
  dijkstra.Run();
  for (int k = dijkstra.LowestUnreached(nodes); k >= 0; k = dijkstra.LowestUnreached(nodes)) {
    dijkstra.Seed(k);
    dijkstra.Run();
  }
  return std::move(dijkstra.dist);
}

// Slices of geodesic distance, split into connected pieces.
struct Pieces {
  std::vector<int> bin;        // per node: its slice
  std::vector<int> piece_of;   // per node
  int count = 0;
  std::vector<int> slice;      // per piece: its slice
  std::vector<char> source;    // per piece: holds a root of the trace
  std::vector<double> dmax, dmin;  // per piece: geodesic distance range
  std::vector<Vec3> sum;       // per piece: sum of its points
  std::vector<int> points;     // per piece: number of its points
};

Pieces SlicePieces(const Adjacency& adj, const VoxelNodes& nodes, const std::vector<double>& dist,
                   const std::vector<char>& is_source, double slice) {
  const int m = int(adj.size());
  Pieces pc;
  pc.bin.resize(m);
  for (int k = 0; k < m; ++k) pc.bin[k] = int(std::floor(dist[k] / slice));
  DisjointSets sets(m);
  for (int k = 0; k < m; ++k)
    for (const auto& [j, w] : adj[k])
      if (pc.bin[j] == pc.bin[k]) sets.Union(k, j);
  std::vector<int> piece_of_root(m, -1);
  pc.piece_of.assign(m, -1);
  for (int k = 0; k < m; ++k) {
    const int r = sets.Find(k);
    if (piece_of_root[r] < 0) piece_of_root[r] = pc.count++;
    pc.piece_of[k] = piece_of_root[r];
  }
  const int nc = pc.count;
  pc.slice.assign(nc, 0);
  pc.source.assign(nc, 0);
  pc.dmax.assign(nc, 0.0);
  pc.dmin.assign(nc, kInf);
  pc.sum.assign(nc, Vec3::Zero());
  pc.points.assign(nc, 0);
  for (int k = 0; k < m; ++k) {
    const int c = pc.piece_of[k];
    pc.slice[c] = pc.bin[k];
    pc.dmax[c] = std::max(pc.dmax[c], dist[k]);
    pc.dmin[c] = std::min(pc.dmin[c], dist[k]);
    pc.sum[c] += nodes.sum[k];
    pc.points[c] += nodes.count[k];
    pc.source[c] |= is_source[k];
  }
  return pc;
}

// Each piece's parent: the linked piece of the nearest lower slice that
// shares the most graph edges with it.
std::vector<int> PieceParents(const Adjacency& adj, const Pieces& pc) {
  std::vector<std::unordered_map<int, int>> links(pc.count);
  for (int k = 0; k < int(adj.size()); ++k)
    for (const auto& [j, w] : adj[k])
      if (pc.bin[j] < pc.bin[k]) ++links[pc.piece_of[k]][pc.piece_of[j]];
  std::vector<int> parent(pc.count, -1);
  for (int c = 0; c < pc.count; ++c) {
    int best = -1, best_bin = -1, best_count = 0;
    for (const auto& [p, cnt] : links[c]) {
      const bool better = pc.slice[p] > best_bin ||
                          (pc.slice[p] == best_bin &&
                           (cnt > best_count || (cnt == best_count && p < best)));
      if (better) {
        best = p;
        best_bin = pc.slice[p];
        best_count = cnt;
      }
    }
    parent[c] = best;
  }
  return parent;
}

// A branch as a path of pieces, before it gets its points and axis.
struct BranchPath {
  std::vector<int> path;  // base to tip
  int parent_branch = -1;
  int parent_pos = 0;
  double length = 0.0;
  bool from_root = false;
};

struct BranchAssignment {
  std::vector<BranchPath> branches;
  std::vector<int> branch_of;  // per piece
  std::vector<int> axis_pos;   // per piece: its vertex on its branch's rough axis
};

// Branches: repeatedly the farthest unassigned piece, traced back to an
// assigned piece (the junction) or a root.
BranchAssignment AssignBranches(const Pieces& pc, const std::vector<int>& parent,
                                double min_branch_length) {
  const int nc = pc.count;
  std::vector<int> order(nc);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return pc.dmax[a] != pc.dmax[b] ? pc.dmax[a] > pc.dmax[b] : a < b;
  });
  BranchAssignment as;
  std::vector<int>& assigned = as.branch_of;
  std::vector<int>& axis_pos = as.axis_pos;
  std::vector<BranchPath>& builds = as.branches;
  assigned.assign(nc, -1);
  axis_pos.assign(nc, 0);
  for (int c : order) {
    if (assigned[c] >= 0) continue;
    std::vector<int> path;
    int x = c;
    while (x >= 0 && assigned[x] < 0) {
      path.push_back(x);
      x = parent[x];
    }
    const int junction = x;
    const double base_d = junction >= 0 ? pc.dmax[junction] : pc.dmin[path.back()];
    const double length = pc.dmax[c] - base_d;
    if (builds.empty() || length >= min_branch_length) {
      std::reverse(path.begin(), path.end());
      const int b = int(builds.size());
      for (size_t k = 0; k < path.size(); ++k) {
        assigned[path[k]] = b;
        axis_pos[path[k]] = int(k);
      }
      builds.push_back({path, junction >= 0 ? assigned[junction] : -1,
                        junction >= 0 ? axis_pos[junction] : 0, length,
                        junction < 0 && pc.source[path.front()]});
    } else {
      const int b = junction >= 0 ? assigned[junction] : 0;
      const int pos = junction >= 0 ? axis_pos[junction] : 0;
      for (int p : path) {
        assigned[p] = b;
        axis_pos[p] = pos;
      }
    }
  }
  return as;
}

// The branches with their points, rough axes and hints.
std::vector<WoodBranch> MakeBranches(const std::vector<Vec3f>& points, const VoxelNodes& nodes,
                                     const Pieces& pc, const BranchAssignment& as) {
  const std::vector<int>& node_of = nodes.node_of;
  std::vector<WoodBranch> out(as.branches.size());
  for (size_t i = 0; i < points.size(); ++i)
    out[as.branch_of[pc.piece_of[node_of[i]]]].points.push_back(uint32_t(i));
  for (size_t b = 0; b < as.branches.size(); ++b) {
    const BranchPath& build = as.branches[b];
    WoodBranch& br = out[b];
    br.parent_branch = build.parent_branch;
    br.parent_pos = build.parent_pos;
    br.from_root = b == 0 || build.from_root;
    br.length = build.length;
    // One rough-axis vertex per piece of the path (kept so that a point's
    // hint is also its position along the path).
    std::vector<Vec3> centres;
    for (int c : build.path) centres.push_back(pc.sum[c] / pc.points[c]);
    centres = Smooth121(Smooth121(centres));
    if (DistinctVertices(centres).size() >= 2) {
      br.rough_axis = Polyline(centres);
    } else {
      const Vec3 from = centres.empty() ? Vec3(points[br.points.front()].cast<double>()) : centres[0];
      br.rough_axis = PrincipalLine(points, br.points, from);
    }
    const int nseg = int(br.rough_axis.points().size()) - 1;
    br.hints.resize(br.points.size());
    for (size_t k = 0; k < br.points.size(); ++k)
      br.hints[k] =
          std::clamp(as.axis_pos[pc.piece_of[node_of[br.points[k]]]], 0, std::max(nseg - 1, 0));
  }
  return out;
}

}  // namespace

std::vector<WoodBranch> TraceBranches(const std::vector<Vec3f>& points,
                                      const std::vector<uint32_t>& sources, double slice,
                                      double min_branch_length) {
  const size_t n = points.size();
  if (n == 0) return {};
  const VoxelNodes nodes = MakeVoxelNodes(points, slice);
  const Adjacency adj = RadiusGraph(nodes.centre, slice);
  std::vector<int> source_nodes;
  for (uint32_t i : sources)
    if (i < n) source_nodes.push_back(nodes.node_of[i]);
  std::sort(source_nodes.begin(), source_nodes.end());
  source_nodes.erase(std::unique(source_nodes.begin(), source_nodes.end()), source_nodes.end());
  std::vector<char> is_source(adj.size(), 0);
  const std::vector<double> dist = TraceDistances(adj, nodes.centre, source_nodes, &is_source);
  const Pieces pieces = SlicePieces(adj, nodes, dist, is_source, slice);
  const std::vector<int> parent = PieceParents(adj, pieces);
  const BranchAssignment assignment = AssignBranches(pieces, parent, min_branch_length);
  return MakeBranches(points, nodes, pieces, assignment);
}

}  // namespace pb::pipeline
