// Growing one grapevine with its ground-truth cuts (budget: < 50 ms).
#include <benchmark/benchmark.h>

#include "plants/grapevine.h"

namespace {

void BM_GrowGrapevine(benchmark::State& state) {
  const pb::plants::GrapevineParams params;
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
BENCHMARK(BM_GrowGrapevine)->Unit(benchmark::kMillisecond);

}  // namespace
