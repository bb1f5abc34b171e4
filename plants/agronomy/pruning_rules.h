// The pruning rules of every crop in one block: what the ground truth is cut
// by and what the pipeline applies to its estimate, with one meaning in every
// command (`rules.spur.*`, `rules.cane.*`, `rules.deleafing.*`, and the keys
// they share).
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "plants/agronomy/cane_pruning.h"
#include "plants/agronomy/deleafing.h"
#include "plants/agronomy/plant_graph.h"
#include "plants/agronomy/spur_pruning.h"

namespace pb::agronomy {

struct PruningRules {
  // m; a cane's thickness, the quantity both vine rule sets compare, is its
  // mean diameter over this basal span, for the truth and the estimate alike.
  double thickness_span = 0.15;
  SpurPruningParams spur;       // spur-pruned cordons (VINUM fig. 5)
  CanePruningParams cane;       // gentle pruning of cane-pruned vines (Vid2Cuts)
  DeleafingParams deleafing;    // sweet-pepper leaf removal

  template <class A>
  void Visit(A& a) {
    a("thickness_span", thickness_span,
      "basal length of a cane (m) over which its thickness is averaged", Range{0.01, 1.0});
    a("spur", spur, "spur pruning of cordon-trained vines (base-bud, spur, replacement cuts)");
    a("cane", cane, "gentle pruning of cane-pruned vines (ranking, fruiting canes, future spurs)");
    a("deleafing", deleafing, "sweet-pepper leaf pruning (petiole cuts)");
  }
  void Validate() const;
};

// The rule sets a plant can be pruned by.
enum class RuleSet { kSpur, kCane, kDeleafing };
std::string_view RuleSetName(RuleSet r);  // "spur", "cane", "deleafing"

// Cuts of `graph` by one rule set, ids numbered from 0. The graph's organ
// diameters must follow rules.thickness_span (ToPlantGraph does for the
// truth, the organ graph for the estimate).
std::vector<Cut> Prune(const PlantGraph& graph, const PruningRules& rules, RuleSet set);

}  // namespace pb::agronomy
