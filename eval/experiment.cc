#include "eval/experiment.h"

#include <optional>

#include "eval/arm_reach.h"
#include "eval/figures.h"
#include "eval/vinum_table4.h"
#include "sim/trajectory.h"

namespace pb::eval {

EpisodeResult RunEpisode(const ExperimentConfig& config, int index, const std::filesystem::path& figure_dir,
                         const DatasetObserver& observe) {
  EpisodeResult ep;
  ep.index = index;
  Episode episode;
  {
    ScopedStageTimer t(ep.timing_s, "grow");
    episode = MakeEpisode(config.episode, config.seed, index, config.file);
  }
  ep.plant_seed = episode.plant_seed;
  const plants::PlantModel& plant = episode.plants.target;
  ep.regions = int(plant.regions.size());

  sim::Dataset dataset;
  {
    ScopedStageTimer t(ep.timing_s, "render");
    dataset = RenderEpisodeDataset(config.episode, episode);
  }
  ep.frames = int(dataset.sensors.frames.size());
  if (observe) observe(dataset);

  pipeline::PipelineResult result;
  {
    ScopedStageTimer t(ep.timing_s, "pipeline");
    result = pipeline::RunPipeline(dataset.sensors, config.pipeline, config.episode.rules);
  }
  ep.fused_points = result.cloud.size();
  ep.instances = int(result.instances.size());
  ep.crop_rules = result.crop + "/" + result.rules;

  // The arm's reach of the true and the proposed cuts, in the true scene.
  std::optional<sim::Reachability> arm;
  std::optional<EpisodeReach> reach;
  if (config.episode.arm.enabled()) {
    ScopedStageTimer t(ep.timing_s, "reach");
    arm.emplace(config.episode.arm, episode.scene, plant);
    reach = ReachCuts(*arm, plant, result.cuts, Rng::Stream(config.seed, uint64_t(index), "arm"));
    ep.cuts = ReachJson(plant, result.cuts, *reach);
  }

  {
    ScopedStageTimer t(ep.timing_s, "eval");
    ep.tally = ScoreEpisode({plant, dataset.X_WC_true, result, reach ? &*reach : nullptr}, config.eval);
    if (WantsVinumTable4(config))
      ep.tally.Add(RegionUseTally(result, int(sim::TrajectoryTargets(config.episode.trajectory, plant).size())));
    ep.metrics = ComputeMetrics(ep.tally, config.eval);
    if (!figure_dir.empty())
      WriteEpisodeFigure(figure_dir / ("episode_" + std::to_string(index) + ".png"), plant, result.cloud,
                         result.cuts, config.eval.headline_gate_mm * 1e-3);
    // The MuJoCo picture of the arm: a figure like the one above, timed
    // with it (about 0.7 s for a vine with neighbours), not as reach.
    if (reach && !figure_dir.empty())
      WriteArmFigure(figure_dir / ("episode_" + std::to_string(index) + "_arm.png"), episode.scene, *arm, plant,
                     result.cuts, *reach);
  }
  return ep;
}

ExperimentResult RunExperiment(const ExperimentConfig& config, const std::filesystem::path& figure_dir,
                               const ProgressFn& progress) {
  ExperimentResult out;
  Tally total;
  for (int i = 0; i < config.episodes; ++i) {
    out.episodes.push_back(RunEpisode(config, i, figure_dir));
    const EpisodeResult& ep = out.episodes.back();
    total.Add(ep.tally);
    for (const auto& [k, v] : ep.timing_s) out.timing_s[k] += v;
    if (progress) progress(i + 1, config.episodes, ep);
  }
  out.metrics = ComputeMetrics(total, config.eval);
  return out;
}

}  // namespace pb::eval
