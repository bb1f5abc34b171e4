// Leaf pruning of sweet pepper (the pepper-pruning-points paper; greenhouse
// deleafing): a leaf is removed by cutting its petiole close to the stem,
// starting with the lowest petiole. The same rules give the ground-truth
// cuts (on the true plant graph) and the pipeline's proposals (on its
// estimate), so both sides agree on what "the lowest petiole" and "close to
// the stem" mean.
//
// Geometry the rules expect of the graph: a petiole organ (class petiole)
// whose parent is a stem organ, with its axis starting on the stem's axis at
// the attachment point (the part inside the stem included), so that arc
// length s along the petiole is the distance from the stem axis along it.
// Fruits are organs of class fruit with a position and a diameter.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "plants/agronomy/plant_graph.h"

namespace pb::agronomy {

struct DeleafingParams {
  // Which petioles are cut:
  //  all                 every petiole (the full ground truth of the plant)
  //  lowest_k            the k lowest, by attachment height (k = 1: the paper's task)
  //  below_height        those attached less than `height` above the stem base
  //  below_lowest_fruit  those attached below the lowest fruit (greenhouse
  //                      practice); none when the plant carries no fruit yet
  std::string policy = "all";
  int k = 1;
  double height = 0.25;               // m above the lowest point of the stem axes
  double min_fruit_diameter = 0.03;   // m; smaller fruit-class organs (flower buds, set fruit) do not count
  double stem_clearance = 0.003;      // m between the stem surface and the start of the valid interval
  double interval_length = 0.010;     // m of petiole over which a cut is correct
  double max_axis_distance = 0.020;   // m; the interval ends at most this far from the stem axis

  template <class A>
  void Visit(A& a) {
    a("policy", policy, "which petioles are cut",
      Choices{"all", "lowest_k", "below_height", "below_lowest_fruit"});
    a("k", k, "lowest_k: number of petioles cut, from the lowest", Range{1, 1000});
    a("height", height, "below_height: attachment height above the stem base (m)", Range{0.0, 5.0});
    a("min_fruit_diameter", min_fruit_diameter,
      "below_lowest_fruit: smallest fruit that counts (m)", Range{0.0, 0.3});
    a("stem_clearance", stem_clearance, "gap between the stem surface and the valid interval (m)",
      Range{0.0, 0.05});
    a("interval_length", interval_length, "length of petiole over which a cut is correct (m)",
      Range{0.001, 0.1});
    a("max_axis_distance", max_axis_distance, "farthest end of the valid interval from the stem axis (m)",
      Range{0.002, 0.2});
  }
  void Validate() const;
};

// A petiole of the graph with its attachment: the organ, its stem, and the
// height of its first axis point.
struct PetioleAttachment {
  int petiole = -1;
  int stem = -1;
  double height = 0.0;        // z of the attachment point (m)
  double stem_radius = 0.0;   // stem radius at the attachment (m)
  // Arc length along the petiole where its axis leaves the stem surface:
  // r / sin(angle between the petiole's first segment and the stem axis),
  // the sine floored at 0.5 so a petiole hugging the stem does not push its
  // cut far out.
  double surface_s = 0.0;
  int rank = 0;               // 1 = lowest attachment
};

// Every petiole with a stem parent, ordered by attachment height (ties by
// organ id), ranks numbered from 1.
std::vector<PetioleAttachment> RankPetioles(const PlantGraph& graph);

// The cuts of `params.policy`, ids numbered from 0 in rank order. Each lies
// on its petiole, valid over [surface_s + stem_clearance, min(surface_s +
// stem_clearance + interval_length, max_axis_distance)] (clamped to the
// petiole's length), placed at the middle; the
// lowest petiole's cut (rank 1) has `lowest` set. A petiole too short or
// too thick at the stem for the interval gets no cut.
std::vector<Cut> DeleafPetioles(const PlantGraph& graph, const DeleafingParams& params);

}  // namespace pb::agronomy
