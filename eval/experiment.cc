#include "eval/experiment.h"

#include <algorithm>
#include <optional>
#include <sstream>

#include "eval/arm_reach.h"
#include "eval/figures.h"
#include "eval/vinum_table4.h"
#include "sim/trajectory.h"

namespace pb::eval {
namespace {

// The config one variant runs with: the experiment's, with the variant's
// episode and pipeline blocks.
ExperimentConfig VariantRun(const ExperimentConfig& config, int variant) {
  if (variant < 0) return config;
  PB_CHECK(variant < int(config.variant_configs.size()), "variant index beyond the resolved variants");
  ExperimentConfig run = config;
  run.episode = config.variant_configs[variant].episode;
  run.pipeline = config.variant_configs[variant].pipeline;
  return run;
}

}  // namespace

ExperimentConfig LoadExperiment(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  ConfigDocument doc;
  ExperimentConfig config = LoadConfig<ExperimentConfig>(file, overrides, &doc);
  config.file = file.string();
  ResolveVariants(doc, &config);
  return config;
}

void ResolveVariants(const ConfigDocument& doc, ExperimentConfig* config) {
  config->variant_configs.clear();
  ExperimentConfig defaults;
  config_detail::KeyLister keys;
  defaults.Visit(keys);
  const std::string file = doc.file.empty() ? std::string("<defaults>") : doc.file;
  for (size_t k = 0; k < config->variants.size(); ++k) {
    const std::string& text = config->variants[k];
    // Nodes are handles (assigning one writes through to the shared tree):
    // each variant edits a deep copy of the document.
    ConfigDocument variant_doc = doc;
    variant_doc.root.reset(YAML::Clone(doc.root));
    variant_doc.override_origin = file + ": variants[" + std::to_string(k) + "]";
    std::istringstream words(text);
    int n = 0;
    for (std::string assignment; words >> assignment; ++n) {
      const std::string key = assignment.substr(0, assignment.find('='));
      const std::string top = key.substr(0, key.find('.'));
      for (const char* shared : {"name", "seed", "episodes", "eval", "reference", "variants"})
        if (top == shared)
          throw InputError(variant_doc.override_origin + " '" + assignment + "': '" + key +
                           "' cannot differ between variants (they share the experiment's plants and scoring); "
                           "set episode or pipeline keys");
      config_detail::ApplyOverride(variant_doc, assignment, keys);
    }
    if (n == 0) throw InputError(variant_doc.override_origin + ": an empty variant; expected 'key=value ...'");
    const ExperimentConfig resolved = ReadConfig<ExperimentConfig>(variant_doc);
    config->variant_configs.push_back({text, resolved.episode, resolved.pipeline});
  }
}

std::string EpisodeStem(int index, int variant) {
  return "episode_" + std::to_string(index) + (variant < 0 ? "" : "_v" + std::to_string(variant));
}

EpisodeResult RunEpisode(const ExperimentConfig& experiment, int index, const std::filesystem::path& figure_dir,
                         const DatasetObserver& observe, int variant) {
  const ExperimentConfig config = VariantRun(experiment, variant);
  const std::string stem = EpisodeStem(index, variant);
  EpisodeResult ep;
  ep.index = index;
  ep.variant = variant;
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

  auto lowest_of = [](const std::vector<agronomy::Cut>& cuts) -> std::optional<Vec3> {
    for (const agronomy::Cut& c : cuts)
      if (c.lowest) return c.position;
    return std::nullopt;
  };
  ep.pred_lowest = lowest_of(result.cuts);
  ep.true_lowest = lowest_of(plant.cuts);
  {
    ScopedStageTimer t(ep.timing_s, "eval");
    ep.tally = ScoreEpisode({plant, dataset.X_WC_true, result, reach ? &*reach : nullptr}, config.eval);
    if (WantsVinumTable4(config))
      ep.tally.Add(RegionUseTally(result, int(sim::TrajectoryTargets(config.episode.trajectory, plant).size())));
    ep.metrics = ComputeMetrics(ep.tally, config.eval);
    if (!figure_dir.empty())
      WriteEpisodeFigure(figure_dir / (stem + ".png"), plant, result.cloud,
                         result.cuts, config.eval.headline_gate_mm * 1e-3);
    // The MuJoCo picture of the arm: a figure like the one above, timed
    // with it (about 0.7 s for a vine with neighbours), not as reach.
    if (reach && !figure_dir.empty())
      WriteArmFigure(figure_dir / (stem + "_arm.png"), episode.scene, *arm, plant,
                     result.cuts, *reach);
  }
  return ep;
}

ExperimentResult RunExperiment(const ExperimentConfig& config, const std::filesystem::path& figure_dir,
                               const ProgressFn& progress) {
  ExperimentResult out;
  Tally total;
  // Without variants one run per episode (variant -1), else one per variant.
  const int runs = std::max<int>(1, int(config.variant_configs.size()));
  for (int i = 0; i < config.episodes; ++i)
    for (int v = 0; v < runs; ++v) {
      out.episodes.push_back(RunEpisode(config, i, figure_dir, {}, config.variant_configs.empty() ? -1 : v));
      const EpisodeResult& ep = out.episodes.back();
      total.Add(ep.tally);
      for (const auto& [k, t] : ep.timing_s) out.timing_s[k] += t;
      if (progress) progress(i * runs + v + 1, config.episodes * runs, ep);
    }
  out.metrics = ComputeMetrics(total, config.eval);
  return out;
}

}  // namespace pb::eval
