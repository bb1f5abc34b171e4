// Arm reachability in scoring (issue 12): the true cuts and the proposed
// cuts of an episode, both against the true scene (the robot's world, not
// its estimate), their tallies for the metric table, cuts.json, and the
// pictures (the cuts coloured by verdict; the arm at a cut rendered by
// MuJoCo with the plant).
#pragma once

#include <filesystem>
#include <vector>

#include "core/file_io.h"
#include "core/rng.h"
#include "eval/metrics.h"
#include "plants/plant_model.h"
#include "sim/arm/reachability.h"
#include "sim/scene.h"

namespace pb::eval {

struct EpisodeReach {
  std::vector<sim::CutReach> truth;  // per true cut
  std::vector<sim::CutReach> pred;   // per proposed cut
};

// Both sets of cuts; the true ones from rng.Fork("truth"), the proposed
// from rng.Fork("proposed").
EpisodeReach ReachCuts(const sim::Reachability& reach, const plants::PlantModel& truth,
                       const std::vector<agronomy::Cut>& pred, Rng rng);

// Tallies: reachable counts and reasons per set, the true cuts' indices, and
// the true cuts a reachable proposed cut would execute (matched at the
// headline gate and inside the true cut's valid interval).
Tally ScoreReach(const plants::PlantModel& truth, const std::vector<agronomy::Cut>& pred,
                 const EpisodeReach& reach, const EvalParams& params);

// Every reason in the tallies with its counts: (reason, true cuts, proposed cuts).
struct ReasonCount {
  std::string reason;
  int truth = 0;
  int pred = 0;
};
std::vector<ReasonCount> ReachReasons(const Tally& tally);

// {"schema": "prunebench.reach/1", "truth_cuts": [cut + "reach"], "proposed_cuts": [...]}
Json ReachJson(const plants::PlantModel& truth, const std::vector<agronomy::Cut>& pred,
               const EpisodeReach& reach);

// The arm at its chosen pose for the first reachable true cut (else the
// first reachable proposed cut; else at home in front of the first true
// cut), rendered by MuJoCo with the scene. PNG; nothing without cuts.
void WriteArmFigure(const std::filesystem::path& path, const sim::Scene& scene, const sim::Reachability& reach,
                    const plants::PlantModel& truth, const std::vector<agronomy::Cut>& pred,
                    const EpisodeReach& result);

}  // namespace pb::eval
