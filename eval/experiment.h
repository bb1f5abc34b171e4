// An experiment: a set of seeded episodes (grow -> render -> pipeline ->
// score) described by one YAML file plus key=value overrides.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/stage_timer.h"
#include "eval/episode.h"
#include "eval/metrics.h"
#include "pipeline/pipeline.h"
#include "sim/dataset.h"

namespace pb::eval {

struct ExperimentConfig {
  std::string name = "default";
  uint64_t seed = 1;
  int episodes = 3;
  EpisodeConfig episode;  // plant, rules, scene, sensors, trajectory: top-level keys
  pipeline::PipelineParams pipeline;
  EvalParams eval;
  // A second run of the same episodes to measure this one against
  // (eval/reference.h): none | ideal_sensors.
  std::string reference = "none";
  // The file the config was read from, for messages; not a key.
  std::string file;

  template <class A>
  void Visit(A& a) {
    a("name", name, "experiment name (used in the output folder name)");
    a("seed", seed, "root seed; every component's stream derives from it");
    a("episodes", episodes, "number of episodes (one plant each)", Range{1, 100000});
    episode.Visit(a);
    a("pipeline", pipeline, "perception and pruning pipeline");
    a("eval", eval, "scoring");
    a("reference", reference,
      "also run the same episodes with ideal sensors (same camera geometry, ideal depth, "
      "perfect segmentation, true poses) and report the metrics' deltas",
      Choices{"none", "ideal_sensors"});
  }
};

struct EpisodeResult {
  int index = 0;
  uint64_t plant_seed = 0;
  int regions = 0;
  int frames = 0;
  size_t fused_points = 0;
  int instances = 0;
  std::string crop_rules;  // the crop path and rule set the pipeline applied ("grapevine/spur")
  Tally tally;
  Metrics metrics;
  StageTimes timing_s;  // grow, render, pipeline, eval (and reach with an arm)
  // With an arm: the true and proposed cuts with their reachability
  // (episodes/<i>/cuts.json); null otherwise.
  Json cuts;
};

struct ExperimentResult {
  std::vector<EpisodeResult> episodes;
  Metrics metrics;  // over all episodes (counts summed, errors pooled)
  StageTimes timing_s;
};

// Called after each episode with (episodes done, total, the episode).
using ProgressFn = std::function<void(int, int, const EpisodeResult&)>;
// Sees the frames an episode renders, before the pipeline runs on them.
using DatasetObserver = std::function<void(const sim::Dataset&)>;

// Runs one episode; `figure_dir`, when not empty, receives a picture of it
// (and with an arm, episode_<i>_arm.png: the arm at a cut, rendered by MuJoCo).
EpisodeResult RunEpisode(const ExperimentConfig& config, int index, const std::filesystem::path& figure_dir,
                         const DatasetObserver& observe = {});
ExperimentResult RunExperiment(const ExperimentConfig& config, const std::filesystem::path& figure_dir,
                               const ProgressFn& progress);

}  // namespace pb::eval
