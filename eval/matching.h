// Gated optimal one-to-one matching of proposed to true cuts.
#pragma once

#include <vector>

#include "core/geometry.h"
#include "plants/agronomy/plant_graph.h"
#include "plants/plant_model.h"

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

// Whether a cut made at `p` severs `organ` inside `cut`'s valid interval:
// p projects onto the organ's axis within [valid_s0, valid_s1] and lies
// within the branch surface plus `tolerance` (m).
bool InsideValidInterval(const plants::Organ& organ, const agronomy::Cut& cut, const Vec3& p,
                         double tolerance);

}  // namespace pb::eval
