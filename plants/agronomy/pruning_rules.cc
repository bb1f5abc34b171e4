#include "plants/agronomy/pruning_rules.h"

#include <cmath>

#include "core/error.h"

namespace pb::agronomy {

void PruningRules::Validate() const {
  if (!(std::isfinite(thickness_span) && thickness_span > 0))
    throw InputError("thickness_span (" + FormatDouble(thickness_span) + ") must be a positive length (m)");
  spur.Validate();
  cane.Validate();
  deleafing.Validate();
}

std::string_view RuleSetName(RuleSet r) {
  switch (r) {
    case RuleSet::kSpur: return "spur";
    case RuleSet::kCane: return "cane";
    case RuleSet::kDeleafing: return "deleafing";
  }
  return "?";
}

std::vector<Cut> Prune(const PlantGraph& graph, const PruningRules& rules, RuleSet set) {
  switch (set) {
    case RuleSet::kSpur: return PruneSpurRegions(graph, rules.spur);
    case RuleSet::kCane: return PruneCanes(graph, rules.cane);
    case RuleSet::kDeleafing: return DeleafPetioles(graph, rules.deleafing);
  }
  PB_CHECK(false, "unknown rule set");
  return {};
}

}  // namespace pb::agronomy
