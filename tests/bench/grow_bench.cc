// Growing one plant with its ground-truth cuts: a grapevine per preset, a
// sweet pepper per preset and a fully mature one (budget: < 50 ms each).
#include <benchmark/benchmark.h>

#include "plants/grapevine.h"
#include "plants/pepper.h"

namespace {

void BM_GrowGrapevine(benchmark::State& state, const std::string& preset) {
  pb::plants::GrapevineParams params;
  params.ApplyPreset(preset);
  const pb::agronomy::PruningRules rules;
  uint64_t seed = 1;
  size_t organs = 0, cuts = 0;
  for (auto _ : state) {
    const auto plant = pb::plants::GrowGrapevine(params, rules, seed++);
    organs += plant.organs.size();
    cuts += plant.cuts.size();
    benchmark::DoNotOptimize(plant.cuts.data());
  }
  state.counters["organs"] = benchmark::Counter(double(organs), benchmark::Counter::kAvgIterations);
  state.counters["cuts"] = benchmark::Counter(double(cuts), benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(BM_GrowGrapevine, default, std::string("none"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GrowGrapevine, vinum_potted, std::string("vinum_potted"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GrowGrapevine, field_spur_cordon, std::string("field_spur_cordon"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GrowGrapevine, field_cane_pruned, std::string("field_cane_pruned"))
    ->Unit(benchmark::kMillisecond);

// `stage` < 0 keeps the preset's own growth stage; otherwise every plant is
// grown at exactly that stage.
void BM_GrowPepper(benchmark::State& state, const std::string& preset, double stage) {
  pb::plants::PepperParams params;
  params.ApplyPreset(preset);
  if (stage >= 0) {
    params.growth_stage = stage;
    params.growth_stage_spread = 0;
  }
  const pb::agronomy::PruningRules rules;
  uint64_t seed = 1;
  size_t organs = 0, cuts = 0;
  for (auto _ : state) {
    const auto plant = pb::plants::GrowPepper(params, rules, seed++);
    organs += plant.organs.size();
    cuts += plant.cuts.size();
    benchmark::DoNotOptimize(plant.cuts.data());
  }
  state.counters["organs"] = benchmark::Counter(double(organs), benchmark::Counter::kAvgIterations);
  state.counters["cuts"] = benchmark::Counter(double(cuts), benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(BM_GrowPepper, lab_potted, std::string("lab_potted"), -1.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GrowPepper, greenhouse, std::string("greenhouse"), -1.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GrowPepper, mature, std::string("greenhouse"), 1.0)->Unit(benchmark::kMillisecond);

}  // namespace
