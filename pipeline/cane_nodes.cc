#include "pipeline/cane_nodes.h"

#include <algorithm>

namespace pb::pipeline {

std::vector<CaneNode> MergeCaneNodes(std::vector<CaneNode> nodes,
                                     const std::vector<agronomy::GraphOrgan>& organs, double distance) {
  std::stable_sort(nodes.begin(), nodes.end(), [](const CaneNode& a, const CaneNode& b) {
    return a.cane != b.cane ? a.cane < b.cane : a.s < b.s;
  });
  std::vector<CaneNode> merged;
  for (const CaneNode& c : nodes) {
    if (!merged.empty() && merged.back().cane == c.cane && merged.back().basal == c.basal &&
        c.s - merged.back().s < distance) {
      CaneNode& m = merged.back();
      m.sum += c.sum;
      m.n += c.n;
      m.s = organs[size_t(m.cane)].axis.Project(m.sum / double(m.n));
      continue;
    }
    merged.push_back(c);
  }
  return merged;
}

}  // namespace pb::pipeline
