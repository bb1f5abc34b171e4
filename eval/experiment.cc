#include "eval/experiment.h"

#include <chrono>

#include "core/rng.h"
#include "eval/figures.h"
#include "sim/dataset.h"

namespace pb::eval {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

plants::PlantModel GrowPlant(const PlantSpec& spec, const agronomy::SpurPruningParams& rules,
                             const agronomy::DeleafingParams& deleafing, uint64_t seed) {
  if (spec.species == "pepper") return plants::GrowPepper(spec.pepper, deleafing, seed);
  if (spec.species != "grapevine")
    throw InputError("plant.species = '" + spec.species + "': expected grapevine or pepper");
  return plants::GrowGrapevine(spec.grapevine, rules, seed, spec.cane_rules);
}

}  // namespace

ScenePlants GrowScenePlants(const PlantSpec& spec, const agronomy::SpurPruningParams& rules,
                            const agronomy::DeleafingParams& deleafing, const sim::SceneParams& scene,
                            uint64_t root_seed, int episode) {
  ScenePlants out;
  out.target = GrowPlant(spec, rules, deleafing, DeriveSeed(root_seed, uint64_t(episode), "plant"));
  const std::vector<Vec3> offsets = sim::NeighbourOffsets(scene, out.target);
  for (size_t k = 0; k < offsets.size(); ++k)
    out.neighbours.push_back(plants::Translated(
        GrowPlant(spec, rules, deleafing,
                  DeriveSeed(root_seed, uint64_t(episode), "neighbour_" + std::to_string(k))),
        offsets[k]));
  return out;
}

EpisodeResult RunEpisode(const ExperimentConfig& config, int index,
                         const std::filesystem::path& figure_dir) {
  using Clock = std::chrono::steady_clock;
  EpisodeResult ep;
  ep.index = index;
  ep.plant_seed = DeriveSeed(config.seed, uint64_t(index), "plant");

  auto t0 = Clock::now();
  const ScenePlants grown = GrowScenePlants(config.plant, config.rules, config.deleafing, config.scene, config.seed, index);
  const plants::PlantModel& plant = grown.target;
  ep.timing_s["grow"] = Seconds(t0);
  ep.regions = int(plant.regions.size());

  t0 = Clock::now();
  const sim::Scene scene = sim::AssembleScene(config.scene, plant, grown.neighbours);
  Rng trajectory_rng = Rng::Stream(config.seed, uint64_t(index), "trajectory");
  const auto trajectory = sim::MakeTrajectory(config.trajectory, plant, trajectory_rng);
  Rng sensor_rng = Rng::Stream(config.seed, uint64_t(index), "sensors");
  const sim::Dataset dataset = sim::RenderDataset(scene, config.sensors, trajectory, sensor_rng);
  ep.timing_s["render"] = Seconds(t0);
  ep.frames = int(dataset.sensors.frames.size());

  t0 = Clock::now();
  const pipeline::PipelineResult result =
      pipeline::RunPipeline(dataset.sensors, config.pipeline, config.rules, config.deleafing);
  ep.timing_s["pipeline"] = Seconds(t0);
  ep.fused_points = result.cloud.size();
  ep.instances = int(result.instances.size());

  t0 = Clock::now();
  ep.score = ScoreCuts(plant, result.cuts, config.eval);
  ep.metrics = ComputeMetrics(ep.score, config.eval);
  if (!figure_dir.empty())
    WriteEpisodeFigure(figure_dir / ("episode_" + std::to_string(index) + ".png"), plant,
                       result.cloud, result.cuts, config.eval.headline_gate_mm * 1e-3);
  ep.timing_s["eval"] = Seconds(t0);
  return ep;
}

ExperimentResult RunExperiment(const ExperimentConfig& config, const std::filesystem::path& figure_dir,
                               const ProgressFn& progress) {
  ExperimentResult out;
  std::vector<CutScore> scores;
  for (int i = 0; i < config.episodes; ++i) {
    out.episodes.push_back(RunEpisode(config, i, figure_dir));
    scores.push_back(out.episodes.back().score);
    for (const auto& [k, v] : out.episodes.back().timing_s) out.timing_s[k] += v;
    if (progress) progress(i + 1, config.episodes, out.episodes.back());
  }
  out.metrics = ComputeMetrics(Combine(scores), config.eval);
  return out;
}

}  // namespace pb::eval
