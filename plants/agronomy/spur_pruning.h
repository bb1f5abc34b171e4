// Spur-pruning rules of the grapevine-winter-pruning paper (fig. 5): per
// pruning region, decide base-bud, spur and replacement cuts from the number
// of canes and the thickness of the lowest (basal) cane, and place each cut
// as the paper does: on a cane at the midpoint between the last kept node
// and the node above it; on the old spur at the midpoint between the lower
// extremities of the two canes.
#pragma once

#include <vector>

#include "core/config.h"
#include "plants/agronomy/plant_graph.h"

namespace pb::agronomy {

struct SpurPruningParams {
  double thickness_threshold = 0.007;  // m; canes thinner than this are cut to the base bud
  int spur_nodes = 2;                  // count nodes kept by spur and replacement cuts
  int base_bud_nodes = 1;              // nodes kept by a base-bud cut
  double interval_margin = 0.15;       // share of the internode kept clear at each end of valid_s

  template <class A>
  void Visit(A& a) {
    a("thickness_threshold", thickness_threshold,
      "cane diameter (m) below which a cane is cut to its base bud", Range{0.001, 0.03});
    a("spur_nodes", spur_nodes, "count nodes kept by spur and replacement cuts", Range{1, 10});
    a("base_bud_nodes", base_bud_nodes, "nodes kept by a base-bud cut", Range{1, 5});
    a("interval_margin", interval_margin,
      "share of the internode excluded at each end of a cut's valid interval", Range{0.0, 0.45});
  }
  void Validate() const;
};

// Mean diameter of a cane over its basal `span` metres (arc-length weighted),
// from its axis radii: the thickness definition the rules use for the truth.
double MeanBasalDiameter(const GraphOrgan& organ, double span);

// Cuts for one pruning region; ids are left at -1.
std::vector<Cut> PruneSpurRegion(const PlantGraph& graph, const GraphRegion& region,
                                 const SpurPruningParams& params);
// Cuts for every region of the graph, ids numbered from 0.
std::vector<Cut> PruneSpurRegions(const PlantGraph& graph, const SpurPruningParams& params);

}  // namespace pb::agronomy
