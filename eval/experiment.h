// An experiment: a set of seeded episodes (grow -> render -> pipeline ->
// score) described by one YAML file plus key=value overrides.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/config.h"
#include "eval/metrics.h"
#include "pipeline/pipeline.h"
#include "plants/agronomy/spur_pruning.h"
#include "plants/grapevine.h"
#include "plants/pepper.h"
#include "plants/agronomy/deleafing.h"
#include "sim/camera.h"
#include "sim/sensor_model.h"
#include "sim/scene.h"
#include "sim/trajectory.h"

namespace pb::eval {

struct PlantSpec {
  std::string species = "grapevine";
  plants::GrapevineParams grapevine;
  // The truth of cane_pruned vines; spur_cordon vines use the experiment's rules.
  agronomy::CanePruningParams cane_rules;
  plants::PepperParams pepper;

  template <class A>
  void Visit(A& a) {
    a("species", species, "plant species", Choices{"grapevine", "pepper"});
    a("grapevine", grapevine, "grapevine generator");
    a("cane_rules", cane_rules, "gentle-pruning rules for the truth of cane_pruned vines");
    a("pepper", pepper, "sweet pepper generator");
  }
};

struct ExperimentConfig {
  std::string name = "default";
  uint64_t seed = 1;
  int episodes = 3;
  PlantSpec plant;
  agronomy::SpurPruningParams rules;  // shared by the ground truth and the pipeline
  agronomy::DeleafingParams deleafing;  // pepper: the same, for leaf pruning
  sim::SceneParams scene;
  sim::SensorParams sensors;  // camera (with depth model), segmentation, pose: top-level keys
  sim::TrajectoryParams trajectory;
  pipeline::PipelineParams pipeline;
  EvalParams eval;
  // A second run of the same episodes to measure this one against
  // (eval/reference.h): none | ideal_sensors.
  std::string reference = "none";

  template <class A>
  void Visit(A& a) {
    a("name", name, "experiment name (used in the output folder name)");
    a("seed", seed, "root seed; every component's stream derives from it");
    a("episodes", episodes, "number of episodes (one plant each)", Range{1, 100000});
    a("plant", plant, "plant generator");
    a("rules", rules, "pruning rules, for the ground truth and the pipeline alike");
    a("deleafing", deleafing, "pepper leaf-pruning rules, for the ground truth and the pipeline alike");
    a("scene", scene, "scene assembly");
    sensors.Visit(a);
    a("trajectory", trajectory, "scan trajectory");
    a("pipeline", pipeline, "perception and pruning pipeline");
    a("eval", eval, "scoring");
    a("reference", reference,
      "also run the same episodes with ideal sensors (same camera geometry, ideal depth, "
      "perfect segmentation, true poses) and report the metrics' deltas",
      Choices{"none", "ideal_sensors"});
  }
};

// The plants of a scene: the target and its neighbours, moved to their places.
struct ScenePlants {
  plants::PlantModel target;
  sim::Neighbours neighbours;
};

// Grows the target from the stream (root_seed, episode, "plant") and each
// neighbour from (root_seed, episode, "neighbour_K"), so a rendered scene
// holds the plants of the experiment episode with the same seed. The truth
// cuts follow `rules` (spur-pruned vines), spec.cane_rules (cane-pruned
// vines) or `deleafing` (pepper).
ScenePlants GrowScenePlants(const PlantSpec& spec, const agronomy::SpurPruningParams& rules,
                            const agronomy::DeleafingParams& deleafing, const sim::SceneParams& scene,
                            uint64_t root_seed, int episode);

struct EpisodeResult {
  int index = 0;
  uint64_t plant_seed = 0;
  int regions = 0;
  int frames = 0;
  size_t fused_points = 0;
  int instances = 0;
  CutScore score;
  Metrics metrics;
  std::map<std::string, double> timing_s;  // grow, render, pipeline, eval
};

struct ExperimentResult {
  std::vector<EpisodeResult> episodes;
  Metrics metrics;  // over all episodes (counts summed, errors pooled)
  std::map<std::string, double> timing_s;
};

// Called after each episode with (episodes done, total, the episode).
using ProgressFn = std::function<void(int, int, const EpisodeResult&)>;

// Runs one episode; `figure_dir`, when not empty, receives a picture of it.
EpisodeResult RunEpisode(const ExperimentConfig& config, int index,
                         const std::filesystem::path& figure_dir);
ExperimentResult RunExperiment(const ExperimentConfig& config, const std::filesystem::path& figure_dir,
                               const ProgressFn& progress);

}  // namespace pb::eval
