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
#include "pipeline/neighbors.h"

namespace pb::pipeline {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent[a] = b;
  }
};

}  // namespace

std::vector<WoodBranch> TraceBranches(const std::vector<Vec3f>& points,
                                      const std::vector<uint32_t>& sources, double slice,
                                      double min_branch_length) {
  const size_t n = points.size();
  if (n == 0) return {};

  // Graph nodes: centroids of a voxel grid of half a slice.
  const double inv_g = 2.0 / slice;
  std::unordered_map<uint64_t, int> node_of_key;
  std::vector<int> node_of(n);
  std::vector<Vec3> sum;
  std::vector<int> count;
  for (size_t i = 0; i < n; ++i) {
    int64_t x, y, z;
    CellOf(points[i], inv_g, &x, &y, &z);
    const auto [it, inserted] = node_of_key.try_emplace(PackCell(x, y, z), int(sum.size()));
    if (inserted) {
      sum.push_back(Vec3::Zero());
      count.push_back(0);
    }
    node_of[i] = it->second;
    sum[it->second] += points[i].cast<double>();
    ++count[it->second];
  }
  const int m = int(sum.size());
  std::vector<Vec3f> nodes(m);
  for (int k = 0; k < m; ++k) nodes[k] = (sum[k] / count[k]).cast<float>();

  // Radius graph and Dijkstra from the sources.
  const double radius = 1.5 * slice;
  std::vector<std::vector<std::pair<int, float>>> adj(m);
  {
    const PointGrid grid(nodes, radius);
    grid.ForEachUniquePairWithin(radius, [&](uint32_t i, uint32_t j, float d2) {
      adj[i].emplace_back(int(j), std::sqrt(d2));
      adj[j].emplace_back(int(i), std::sqrt(d2));
    });
  }
  std::vector<double> dist(m, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  const auto run = [&]() {
    while (!queue.empty()) {
      const auto [d, k] = queue.top();
      queue.pop();
      if (d > dist[k]) continue;
      for (const auto& [j, w] : adj[k])
        if (d + w < dist[j]) {
          dist[j] = d + w;
          queue.emplace(dist[j], j);
        }
    }
  };
  const auto lowest_unreached = [&]() {
    int best = -1;
    for (int k = 0; k < m; ++k)
      if (dist[k] == kInf && (best < 0 || nodes[k].z() < nodes[best].z())) best = k;
    return best;
  };
  // Sources in separate patches: roots are the patches at an end of the
  // organ, from which it reaches (nearly) farthest, not a touch half-way
  // along (a cane brushing its spur again higher up).
  std::vector<char> is_source(m, 0);  // a root of the trace
  std::vector<int> source_nodes;
  for (uint32_t i : sources)
    if (i < n) source_nodes.push_back(node_of[i]);
  std::sort(source_nodes.begin(), source_nodes.end());
  source_nodes.erase(std::unique(source_nodes.begin(), source_nodes.end()), source_nodes.end());
  if (!source_nodes.empty()) {
    std::vector<int> patch_of(m, -1);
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
    std::vector<double> reach(patches.size(), 0.0);
    if (patches.size() > 1) {
      for (size_t p = 0; p < patches.size(); ++p) {
        std::fill(dist.begin(), dist.end(), kInf);
        for (int k : patches[p]) {
          dist[k] = 0.0;
          queue.emplace(0.0, k);
        }
        run();
        for (double d : dist)
          if (d != kInf) reach[p] = std::max(reach[p], d);
      }
      std::fill(dist.begin(), dist.end(), kInf);
    }
    // Patches that reach nearly as far are ends too: bases of several canes
    // that touch one another near the parent.
    const double best_reach = *std::max_element(reach.begin(), reach.end());
    for (size_t p = 0; p < patches.size(); ++p) {
      if (reach[p] < 0.9 * best_reach) continue;
      for (int k : patches[p]) {
        dist[k] = 0.0;
        is_source[k] = 1;
        queue.emplace(0.0, k);
      }
    }
  }
  if (queue.empty()) {
    const int k = lowest_unreached();
    dist[k] = 0.0;
    is_source[k] = 1;
    queue.emplace(0.0, k);
  }
  run();
  // Pieces the radius graph does not connect start their own trees.
  for (int k = lowest_unreached(); k >= 0; k = lowest_unreached()) {
    dist[k] = 0.0;
    queue.emplace(0.0, k);
    run();
  }

  // Slices of geodesic distance, split into connected pieces ("components").
  std::vector<int> bin(m);
  for (int k = 0; k < m; ++k) bin[k] = int(std::floor(dist[k] / slice));
  DisjointSets sets(m);
  for (int k = 0; k < m; ++k)
    for (const auto& [j, w] : adj[k])
      if (bin[j] == bin[k]) sets.Union(k, j);
  std::vector<int> comp(m, -1), comp_of_root(m, -1);
  int nc = 0;
  for (int k = 0; k < m; ++k) {
    const int r = sets.Find(k);
    if (comp_of_root[r] < 0) comp_of_root[r] = nc++;
    comp[k] = comp_of_root[r];
  }
  std::vector<int> comp_bin(nc, 0);
  std::vector<char> comp_source(nc, 0);
  std::vector<double> dmax(nc, 0.0), dmin(nc, kInf);
  std::vector<Vec3> csum(nc, Vec3::Zero());
  std::vector<int> cpoints(nc, 0);
  for (int k = 0; k < m; ++k) {
    const int c = comp[k];
    comp_bin[c] = bin[k];
    dmax[c] = std::max(dmax[c], dist[k]);
    dmin[c] = std::min(dmin[c], dist[k]);
    csum[c] += sum[k];
    cpoints[c] += count[k];
    comp_source[c] |= is_source[k];
  }

  // Each piece's parent: the linked piece of the nearest lower slice that
  // shares the most graph edges with it.
  std::vector<std::unordered_map<int, int>> links(nc);
  for (int k = 0; k < m; ++k)
    for (const auto& [j, w] : adj[k])
      if (bin[j] < bin[k]) ++links[comp[k]][comp[j]];
  std::vector<int> parent(nc, -1);
  for (int c = 0; c < nc; ++c) {
    int best = -1, best_bin = -1, best_count = 0;
    for (const auto& [p, cnt] : links[c]) {
      const bool better = comp_bin[p] > best_bin ||
                          (comp_bin[p] == best_bin &&
                           (cnt > best_count || (cnt == best_count && p < best)));
      if (better) {
        best = p;
        best_bin = comp_bin[p];
        best_count = cnt;
      }
    }
    parent[c] = best;
  }

  // Branches: repeatedly the farthest unassigned piece, traced back to an
  // assigned piece (the junction) or a root.
  std::vector<int> order(nc);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return dmax[a] != dmax[b] ? dmax[a] > dmax[b] : a < b;
  });
  std::vector<int> assigned(nc, -1), axis_pos(nc, 0);
  struct Build {
    std::vector<int> path;  // base to tip
    int parent_branch = -1;
    int parent_pos = 0;
    double length = 0.0;
    bool from_root = false;
  };
  std::vector<Build> builds;
  for (int c : order) {
    if (assigned[c] >= 0) continue;
    std::vector<int> path;
    int x = c;
    while (x >= 0 && assigned[x] < 0) {
      path.push_back(x);
      x = parent[x];
    }
    const int junction = x;
    const double base_d = junction >= 0 ? dmax[junction] : dmin[path.back()];
    const double length = dmax[c] - base_d;
    if (builds.empty() || length >= min_branch_length) {
      std::reverse(path.begin(), path.end());
      const int b = int(builds.size());
      for (size_t k = 0; k < path.size(); ++k) {
        assigned[path[k]] = b;
        axis_pos[path[k]] = int(k);
      }
      builds.push_back({path, junction >= 0 ? assigned[junction] : -1,
                        junction >= 0 ? axis_pos[junction] : 0, length,
                        junction < 0 && comp_source[path.front()]});
    } else {
      const int b = junction >= 0 ? assigned[junction] : 0;
      const int pos = junction >= 0 ? axis_pos[junction] : 0;
      for (int p : path) {
        assigned[p] = b;
        axis_pos[p] = pos;
      }
    }
  }

  std::vector<WoodBranch> out(builds.size());
  for (size_t i = 0; i < n; ++i) out[assigned[comp[node_of[i]]]].points.push_back(uint32_t(i));
  for (size_t b = 0; b < builds.size(); ++b) {
    WoodBranch& br = out[b];
    br.parent_branch = builds[b].parent_branch;
    br.parent_pos = builds[b].parent_pos;
    br.from_root = b == 0 || builds[b].from_root;
    br.length = builds[b].length;
    // One rough-axis vertex per piece of the path (kept so that a point's
    // hint is also its position along the path).
    std::vector<Vec3> centres;
    for (int c : builds[b].path) centres.push_back(csum[c] / cpoints[c]);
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
      br.hints[k] = std::clamp(axis_pos[comp[node_of[br.points[k]]]], 0, std::max(nseg - 1, 0));
  }
  return out;
}

}  // namespace pb::pipeline
