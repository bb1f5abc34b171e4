// Growing one grapevine with its ground-truth cuts, per preset (budget:
// < 50 ms each).
#include <benchmark/benchmark.h>

#include "plants/grapevine.h"

namespace {

void BM_GrowGrapevine(benchmark::State& state, const std::string& preset) {
  pb::plants::GrapevineParams params;
  params.ApplyPreset(preset);
  const pb::agronomy::SpurPruningParams rules;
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

}  // namespace
