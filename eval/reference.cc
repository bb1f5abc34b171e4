#include "eval/reference.h"

#include <cmath>

#include "core/error.h"
#include "sim/sensor_model.h"

namespace pb::eval {

ExperimentConfig ReferenceConfig(const ExperimentConfig& config) {
  // The config reader admits no other kind, and "none" has no reference run.
  PB_CHECK(config.reference == "ideal_sensors",
           "reference kind '" + config.reference + "' has no reference config");
  ExperimentConfig ref = config;
  ref.reference = "none";
  ref.episode.sensors = sim::IdealSensors(config.episode.sensors);
  for (Variant& v : ref.variant_configs) v.episode.sensors = sim::IdealSensors(v.episode.sensors);
  return ref;
}

ReferenceResult RunReference(const ExperimentConfig& config, const ExperimentResult& run,
                             const std::filesystem::path& figure_dir, const ProgressFn& progress) {
  ReferenceResult out;
  out.kind = config.reference;
  const ExperimentConfig ref = ReferenceConfig(config);
  ExperimentConfig self = config;
  self.reference = "none";
  // Equal resolved configs give equal results (determinism), so an already
  // ideal run is its own reference and is not run twice.
  bool same = ToYaml(ref) == ToYaml(self);
  for (size_t k = 0; same && k < ref.variant_configs.size(); ++k)
    same = ToYaml(ref.variant_configs[k].episode) == ToYaml(self.variant_configs[k].episode);
  if (same) {
    out.result = run;
    out.same_as_run = true;
    return out;
  }
  if (!figure_dir.empty()) std::filesystem::create_directories(figure_dir);
  out.result = RunExperiment(ref, figure_dir, progress);
  return out;
}

Metrics MetricDeltas(const Metrics& run, const Metrics& reference) {
  Metrics delta;
  for (const auto& [key, value] : run) {
    const auto it = reference.find(key);
    delta[key] = it == reference.end() ? std::nan("") : value - it->second;  // NaN stays NaN
  }
  return delta;
}

}  // namespace pb::eval
