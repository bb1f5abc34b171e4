// Gated optimal one-to-one matching of proposed to true cuts.
#pragma once

#include <vector>

#include "plants/agronomy/plant_graph.h"

namespace pb::eval {

// Minimum-cost assignment (Hungarian / Kuhn-Munkres with potentials) of a
// rows x cols cost matrix; returns for each row its column or -1.
std::vector<int> SolveAssignment(const std::vector<std::vector<double>>& cost);

struct CutMatch {
  int truth = -1;  // index into the truth cuts
  int pred = -1;   // index into the proposed cuts
  double distance = 0.0;       // m
  double along = 0.0;          // m, |component along the true branch axis|
  double perpendicular = 0.0;  // m, the rest
};

struct CutMatching {
  std::vector<CutMatch> matches;
  std::vector<int> missed_truth;  // truth indices without a match
  std::vector<int> false_pred;    // proposed indices without a match
};

// Pairs cuts so that the number of pairs within `gate` (m) is maximal and,
// among those, the summed distance is minimal (cost = distance, infinite
// beyond the gate).
CutMatching MatchCuts(const std::vector<agronomy::Cut>& truth,
                      const std::vector<agronomy::Cut>& pred, double gate);

}  // namespace pb::eval
