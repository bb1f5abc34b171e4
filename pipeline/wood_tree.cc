#include "pipeline/wood_tree.h"

#include <limits>
#include <vector>

namespace pb::pipeline {
namespace {

bool IsWood(const agronomy::GraphOrgan& o) { return o.cls != SemanticClass::kNode && !o.axis.empty(); }

}  // namespace

void ConnectWoodToTrunk(agronomy::PlantGraph* graph) {
  auto& organs = graph->organs;
  int root = -1;
  for (const auto& o : organs)
    if (o.cls == SemanticClass::kTrunk && !o.axis.empty() &&
        (root < 0 || o.axis.points().front().z() < organs[root].axis.points().front().z()))
      root = o.id;
  if (root < 0) return;
  organs[root].parent = -1;

  std::vector<bool> in_tree(organs.size(), false);
  std::vector<int> loose;
  for (const auto& o : organs) {
    if (!IsWood(o)) continue;
    if (o.id == root) {
      in_tree[o.id] = true;
    } else if (o.parent < 0) {
      loose.push_back(o.id);
    }
  }
  // Organs already hanging from loose wood join the tree with it.
  auto mark_subtrees = [&] {
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& o : organs)
        if (IsWood(o) && !in_tree[o.id] && o.parent >= 0 && in_tree[o.parent]) in_tree[o.id] = changed = true;
    }
  };
  mark_subtrees();
  while (!loose.empty()) {
    // The loose organ whose base is nearest to the tree goes first.
    size_t best_k = 0;
    int best_parent = -1;
    double best_d = std::numeric_limits<double>::infinity(), best_s = 0;
    for (size_t k = 0; k < loose.size(); ++k) {
      const Vec3 base = organs[loose[k]].axis.points().front();
      for (const auto& p : organs) {
        if (!in_tree[p.id] || !IsWood(p)) continue;
        double d = 0;
        const double s = p.axis.Project(base, &d);
        if (d < best_d) best_d = d, best_s = s, best_k = k, best_parent = p.id;
      }
    }
    auto& child = organs[loose[best_k]];
    child.parent = best_parent;
    child.attach_s = best_s;
    in_tree[child.id] = true;
    loose.erase(loose.begin() + long(best_k));
    mark_subtrees();
  }
  graph->LinkChildren();
}

}  // namespace pb::pipeline
