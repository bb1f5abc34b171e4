#include "pipeline/clustering.h"

#include <algorithm>
#include <numeric>

#include "pipeline/disjoint_sets.h"
#include "pipeline/neighbors.h"

namespace pb::pipeline {
namespace {

struct Group {
  std::vector<uint32_t> members;  // cloud indices, ascending
};

// Clusters the cloud points `idx` (ascending cloud indices) and returns the
// clusters, each with ascending members, ordered by their first member
// (both methods number clusters by their first point).
std::vector<Group> ClusterSubset(const SemanticCloud& cloud, const std::vector<uint32_t>& idx,
                                 const ClusterParams& params) {
  std::vector<Vec3f> pts(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) pts[k] = cloud[idx[k]].p;
  int n = 0;
  std::vector<int> label;
  if (params.method == "hdbscan") {
    label = Hdbscan(pts, params.hdbscan);
    for (int l : label) n = std::max(n, l + 1);
  } else {
    label = EuclideanComponents(pts, params.tolerance, &n);
  }
  std::vector<Group> groups(n);
  for (size_t k = 0; k < idx.size(); ++k)
    if (label[k] >= 0) groups[label[k]].members.push_back(idx[k]);
  return groups;
}

}  // namespace

std::vector<int> EuclideanComponents(const std::vector<Vec3f>& points, double tolerance,
                                     int* num_components) {
  DisjointSets sets(points.size());
  const PointGrid grid(points, tolerance);
  grid.ForEachUniquePairWithin(tolerance, [&](uint32_t i, uint32_t j, float) {
    sets.Union(i, j);
  });
  // Number components by their first point; points the grid could not hold
  // (outside the key range) get -1.
  std::vector<int> label(points.size(), -1);
  std::vector<int> root_label(points.size(), -1);
  const double inv_cell = 1.0 / grid.cell_size();
  int n = 0;
  for (uint32_t i = 0; i < points.size(); ++i) {
    int64_t x, y, z;
    CellOf(points[i], inv_cell, &x, &y, &z);
    if (!CellInRange(x, y, z)) continue;
    const uint32_t r = sets.Find(i);
    if (root_label[r] < 0) root_label[r] = n++;
    label[i] = root_label[r];
  }
  *num_components = n;
  return label;
}

std::vector<Instance> ClusterInstances(const SemanticCloud& cloud, const ClusterParams& params) {
  const uint8_t kCane = ToId(SemanticClass::kCane), kNode = ToId(SemanticClass::kNode);
  // HDBSCAN's clusters are already at least its min cluster size; the
  // euclidean min_points does not apply to them.
  const bool hdbscan = params.method == "hdbscan";
  // Cloud indices per class (ascending); cane and node also as one wood set.
  std::vector<std::vector<uint32_t>> by_class(256);
  std::vector<uint32_t> wood;
  for (uint32_t i = 0; i < cloud.size(); ++i) {
    const uint8_t c = cloud[i].cls;
    if (!IsPlantClass(FromId(c))) continue;
    by_class[c].push_back(i);
    if (c == kCane || c == kNode) wood.push_back(i);
  }

  struct Pending {
    uint8_t cls;
    uint32_t first;  // lowest cloud index, the ordering key
    Instance inst;
    int wood_group = -1;  // canes: their cane+node cluster; nodes: the cluster holding them
  };
  std::vector<Pending> pending;
  const auto to_points = [&](const std::vector<uint32_t>& members, uint8_t only) {
    std::vector<Vec3f> out;
    for (uint32_t i : members)
      if (cloud[i].cls == only) out.push_back(cloud[i].p);
    return out;
  };

  // Classes other than cane and node: clustered alone.
  for (int c = 0; c < 256; ++c) {
    if (c == kCane || c == kNode || by_class[c].empty()) continue;
    for (Group& g : ClusterSubset(cloud, by_class[c], params)) {
      if (!hdbscan && int(g.members.size()) < params.min_points) continue;
      Pending p{uint8_t(c), g.members.front(), {}, -1};
      p.inst.cls = FromId(uint8_t(c));
      p.inst.points = to_points(g.members, uint8_t(c));
      pending.push_back(std::move(p));
    }
  }

  // Canes with their nodes: node bands split a cane's surface into pieces,
  // so the cane is the cane+node region, its points the cane-class part.
  std::vector<int> wood_group_of(cloud.size(), -1);
  std::vector<int> cane_pending_of_group;
  {
    const std::vector<Group> groups = ClusterSubset(cloud, wood, params);
    cane_pending_of_group.assign(groups.size(), -1);
    const int min_points = hdbscan ? 1 : params.min_points;
    for (size_t g = 0; g < groups.size(); ++g) {
      for (uint32_t i : groups[g].members) wood_group_of[i] = int(g);
      if (int(groups[g].members.size()) < min_points) continue;
      Instance inst;
      inst.cls = SemanticClass::kCane;
      inst.points = to_points(groups[g].members, kCane);
      if (int(inst.points.size()) < min_points) continue;
      inst.node_points = to_points(groups[g].members, kNode);
      cane_pending_of_group[g] = int(pending.size());
      pending.push_back({kCane, groups[g].members.front(), std::move(inst), int(g)});
    }
    // Nodes alone, so the graph can order them along their cane. A node of a
    // dropped (too small) cane+node region is dropped with it.
    const auto add_node = [&](const Group& g, int wg) {
      Pending p{kNode, g.members.front(), {}, wg};
      p.inst.cls = SemanticClass::kNode;
      p.inst.points = to_points(g.members, kNode);
      pending.push_back(std::move(p));
    };
    if (hdbscan) {
      // VINUM: the nodes of each cane clustered on their own.
      for (size_t g = 0; g < groups.size(); ++g) {
        if (cane_pending_of_group[g] < 0) continue;
        std::vector<uint32_t> nodes;
        for (uint32_t i : groups[g].members)
          if (cloud[i].cls == kNode) nodes.push_back(i);
        for (const Group& n : ClusterSubset(cloud, nodes, params)) add_node(n, int(g));
      }
    } else {
      for (Group& g : ClusterSubset(cloud, by_class[kNode], params)) {
        const int wg = wood_group_of[g.members.front()];
        if (wg < 0 || int(groups[wg].members.size()) < params.min_points) continue;
        add_node(g, wg);
      }
    }
  }

  std::vector<size_t> order(pending.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (pending[a].cls != pending[b].cls) return pending[a].cls < pending[b].cls;
    return pending[a].first < pending[b].first;
  });
  std::vector<int> id_of_pending(pending.size(), -1);
  for (size_t k = 0; k < order.size(); ++k) id_of_pending[order[k]] = int(k);

  std::vector<Instance> out;
  out.reserve(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    Pending& p = pending[order[k]];
    Instance inst = std::move(p.inst);
    inst.id = int(k);
    if (p.cls == kNode) {
      const int cane_pending = cane_pending_of_group[p.wood_group];
      inst.cane_id = cane_pending >= 0 ? id_of_pending[cane_pending] : -1;
    }
    out.push_back(std::move(inst));
  }
  return out;
}

}  // namespace pb::pipeline
