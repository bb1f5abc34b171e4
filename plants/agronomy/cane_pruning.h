// Gentle pruning of cane-pruned vines, after the Vid2Cuts paper (sec. IV-E):
// rank the branches of each side of the vine by rewards and penalties,
// choose up to two fruiting canes and two future spurs (one per side where
// possible; scenarios 1-4), and place the cuts by its table 1:
//   future spur          after the 2nd suitable node, middle of the edge
//   other one-year cane  after its basal bud, at an epsilon distance
//   two-year-old wood    at (min_d + max_d) / 2 past its source
//   dry wood             at its base, without distance
// The sides are the two halves of the vine along the row (x) either side of
// the head (the top of the trunk, the graph's root).
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "plants/agronomy/plant_graph.h"

namespace pb::agronomy {

struct CanePruningParams {
  double thickness_min = 0.007;      // m; adequate thickness of a fruiting cane or future spur ...
  double thickness_max = 0.012;      // m; ... up to this (thicker: bull canes)
  double fruiting_min_length = 0.5;  // m; a fruiting cane is at least this long
  int fruiting_min_nodes = 8;        // count nodes a fruiting cane needs
  double short_length = 0.2;         // m; shorter branches are penalised
  double far_distance = 0.3;         // m from the head; farther branches are penalised
  int future_spur_max_node = 4;      // the future spur's suitable node pair lies in its first nodes
  double bud_vertical_deg = 30.0;    // a bud more than this above (below) horizontal points up (down)
  double eps_distance = 0.005;       // m; the table's epsilon above a basal bud
  double interval_margin = 0.15;     // share of an edge kept clear at each end of valid_s
  // Rewards and penalties of the ranking (step 1).
  double reward_one_year = 3.0;
  double reward_length = 1.0;     // scaled by length / (2 fruiting_min_length), capped at 1
  double reward_nodes = 1.0;      // scaled by count nodes / (2 fruiting_min_nodes), capped at 1
  double reward_buds = 1.0;       // a future-spur node pair exists
  double reward_thickness = 1.0;  // thickness within [thickness_min, thickness_max]
  double reward_position = 1.0;   // scaled by closeness to the head
  double penalty_two_year = 3.0;
  double penalty_broken = 2.0;
  double penalty_dry = 4.0;
  double penalty_short = 1.0;
  double penalty_far = 1.0;

  template <class A>
  void Visit(A& a) {
    a("thickness_min", thickness_min, "least adequate cane thickness (m)", Range{0.001, 0.05});
    a("thickness_max", thickness_max, "greatest adequate cane thickness (m)", Range{0.001, 0.05});
    a("fruiting_min_length", fruiting_min_length, "least length of a fruiting cane (m)", Range{0.05, 3.0});
    a("fruiting_min_nodes", fruiting_min_nodes, "fewest count nodes of a fruiting cane", Range{1, 40});
    a("short_length", short_length, "branches shorter than this are penalised (m)", Range{0.0, 2.0});
    a("far_distance", far_distance, "branches starting farther from the head are penalised (m)",
      Range{0.01, 3.0});
    a("future_spur_max_node", future_spur_max_node,
      "the future spur's suitable node pair lies within this many count nodes", Range{2, 20});
    a("bud_vertical_deg", bud_vertical_deg, "bud elevation (deg) beyond which it points up or down",
      Range{1.0, 89.0});
    a("eps_distance", eps_distance, "cut distance above a basal bud (m)", Range{0.0005, 0.05});
    a("interval_margin", interval_margin, "share of an edge excluded at each end of a valid interval",
      Range{0.0, 0.45});
    a("reward_one_year", reward_one_year, "reward: one-year-old wood", Range{0.0, 100.0});
    a("reward_length", reward_length, "reward: length", Range{0.0, 100.0});
    a("reward_nodes", reward_nodes, "reward: number of count nodes", Range{0.0, 100.0});
    a("reward_buds", reward_buds, "reward: bud directions fit a future spur", Range{0.0, 100.0});
    a("reward_thickness", reward_thickness, "reward: adequate thickness", Range{0.0, 100.0});
    a("reward_position", reward_position, "reward: close to the head", Range{0.0, 100.0});
    a("penalty_two_year", penalty_two_year, "penalty: two-year-old or older wood", Range{0.0, 100.0});
    a("penalty_broken", penalty_broken, "penalty: broken", Range{0.0, 100.0});
    a("penalty_dry", penalty_dry, "penalty: dry", Range{0.0, 100.0});
    a("penalty_short", penalty_short, "penalty: shorter than short_length", Range{0.0, 100.0});
    a("penalty_far", penalty_far, "penalty: farther than far_distance from the head", Range{0.0, 100.0});
  }
  void Validate() const;
};

enum class BudOrientation { kUnknown, kUp, kDown, kSide };
std::string_view BudOrientationName(BudOrientation b);  // "unknown", "up", "down", "side"

// Up, down or sideways: the elevation of the bud's direction perpendicular
// to its branch against `vertical_deg` (a bud on the upper side of a leaning
// cane points up; on a vertical cane every bud points sideways).
BudOrientation ClassifyBud(const Vec3& bud_direction, const Vec3& branch_tangent, double vertical_deg);

// The two sides of the vine (A: -x of the head, B: +x), each a region whose
// base organ is the trunk and whose canes are the one-year canes on that
// side ordered by their distance from the head; sides without any wood are
// left out. Region ids number the kept sides from 0.
std::vector<GraphRegion> CaneSides(const PlantGraph& graph);

// A one-year cane's standing in the ranking (step 1).
struct CaneRank {
  int organ = -1;
  int side = 0;                    // 0 = A (-x), 1 = B (+x)
  double score = 0.0;              // all rewards minus all penalties
  double fruiting_score = 0.0;     // the fruiting-cane subset, normalised to <= 1
  double future_spur_score = 0.0;  // the future-spur subset, normalised to <= 1
  bool fruiting_ok = false;        // may be a fruiting cane
  bool future_spur_ok = false;     // may be a future spur
};

// Every one-year cane that is not dry, best first per side (score, then id).
std::vector<CaneRank> RankCanes(const PlantGraph& graph, const CanePruningParams& params);

// The gentle-pruning cuts of the whole vine, ids numbered from 0. Each rule
// reads "<scenario>; <role or removal>: <table-1 placement>".
std::vector<Cut> PruneCanes(const PlantGraph& graph, const CanePruningParams& params);

}  // namespace pb::agronomy
