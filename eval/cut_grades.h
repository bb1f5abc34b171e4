// Vid2Cuts' expert grades (vid2cuts-grapevine-ar sec. VI): each proposed
// cut of a cane-pruned vine is graded good, neutral, poor or fatal against
// the gentle-pruning truth, and the shares go next to the paper's (experts
// graded four suggestions per plant: outdoor 45.6 / 15.9 / 16.4 / 20.1 %,
// lab 53.5 / 19.0 / 12.7 / 14.9 %).
//
// The paper gives no written rule for its experts' grades; ours, in order
// (README "Grades of gentle-pruning cuts"):
//  - good: the cut is matched (the headline gate, the one-to-one matching
//    of the cut metrics) to a true cut of the same type and lies inside that
//    cut's valid interval;
//  - fatal: it removes a cane the truth keeps, a fruiting cane (anywhere on
//    it) or a future spur below its cut (taking its two buds), or cuts the
//    wood that carries one of them below where it branches off;
//  - neutral: it only removes wood the truth removes too (at or beyond the
//    start of a true cut's valid interval on the same organ, or on an organ
//    a true cut removes whole): not the prescribed cut, but the vine ends up
//    as the truth leaves it, give or take a stub;
//  - poor: the rest, a cut into wood the truth keeps that costs no chosen
//    cane (a spur or stub it keeps, below a true cut's interval), or a cut
//    on no wood of the plant.
// A cut lies on the wood organ whose surface is nearest to it, when within
// the headline gate of that surface.
//
// The scenario of a set of cuts is the start of their rule ("scenario 1",
// ... from cane_pruning.cc); the truth's and the proposal's agree when they
// name the same one ("none" for no cuts).
#pragma once

#include <string>
#include <vector>

#include "eval/metrics.h"
#include "plants/agronomy/plant_graph.h"
#include "plants/plant_model.h"

namespace pb::eval {

enum class CutGrade { kGood, kNeutral, kPoor, kFatal };
std::string_view CutGradeName(CutGrade g);  // "good", "neutral", "poor", "fatal"

// Whether the truth is gentle pruning (a cut of a Vid2Cuts table 1 type).
bool IsGentlePruning(const std::vector<agronomy::Cut>& truth_cuts);

// One grade per proposed cut.
std::vector<CutGrade> GradeCuts(const plants::PlantModel& truth, const std::vector<agronomy::Cut>& pred,
                                const EvalParams& params);

// The scenario the cuts were chosen under: "scenario 1" .. "scenario 3" (the
// rule up to its first ':'), the rule's first part when it names none ("no
// fruiting cane candidate"), or "none" without cuts.
std::string ScenarioOf(const std::vector<agronomy::Cut>& cuts);

// Tally counts of one episode (empty unless the truth is gentle pruning):
// gentle_episodes, scenario_agree, graded_cuts, grade_<name> per grade.
Tally GradeTally(const plants::PlantModel& truth, const std::vector<agronomy::Cut>& pred,
                 const EvalParams& params);

// The paper's grade shares (%) in CutGrade order.
struct PaperGrades {
  const char* setting;
  double share[4];
};
const std::vector<PaperGrades>& Vid2CutsPaperGrades();

// The report.md section: our grade shares beside the paper's, and the
// scenario agreement; empty when the metrics have no grades.
std::string CutGradesMarkdown(const Metrics& metrics);

}  // namespace pb::eval
