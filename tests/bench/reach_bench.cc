// Arm reachability (issue 12): one cut with the default approach sampling,
// and all true cuts of a vine, in the VINUM setting (Gen3, fixed base in
// front of a potted vine) and a field vine (UR5e, per_region stops), each
// in its scene with neighbours and trellis.
#include <benchmark/benchmark.h>

#include "core/rng.h"
#include "plants/agronomy/pruning_rules.h"
#include "plants/grapevine.h"
#include "sim/arm/reachability.h"
#include "sim/scene.h"

namespace pb::sim {
namespace {

struct Setting {
  plants::PlantModel plant;
  Scene scene;
  ArmParams arm;
};

Setting MakeSetting(bool vinum) {
  Setting s;
  plants::GrapevineParams vine;
  if (vinum) vine.ApplyPreset("vinum_potted");
  s.plant = plants::GrowGrapevine(vine, agronomy::PruningRules{}, 3);
  // The episode's scene: the default neighbours (a vine either side in the
  // rows in front and behind) and the trellis.
  const SceneParams scene;
  Neighbours neighbours;
  uint64_t seed = 100;
  for (const Vec3& offset : NeighbourOffsets(scene, s.plant))
    neighbours.push_back(plants::Translated(plants::GrowGrapevine(vine, agronomy::PruningRules{}, seed++), offset));
  s.scene = AssembleScene(scene, s.plant, neighbours);
  s.arm.model = vinum ? "gen3" : "ur5e";
  s.arm.placement = vinum ? "fixed" : "per_region";
  return s;
}

void BM_ReachCut(benchmark::State& state) {
  const Setting s = MakeSetting(state.range(0) == 1);
  const Reachability reach(s.arm, s.scene, s.plant);
  size_t k = 0;
  for (auto _ : state) {
    Rng rng(k);
    benchmark::DoNotOptimize(reach.Evaluate(s.plant.cuts[k % s.plant.cuts.size()], true, rng));
    ++k;
  }
  state.SetLabel(state.range(0) == 1 ? "gen3 vinum_potted" : "ur5e field per_region");
}
BENCHMARK(BM_ReachCut)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// The arm model and the collision world of a vine's scene.
void BM_ReachSetup(benchmark::State& state) {
  const Setting s = MakeSetting(state.range(0) == 1);
  for (auto _ : state) benchmark::DoNotOptimize(Reachability(s.arm, s.scene, s.plant).BaseFor(Vec3::Zero()));
  state.SetLabel(state.range(0) == 1 ? "gen3 vinum_potted" : "ur5e field per_region");
}
BENCHMARK(BM_ReachSetup)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// A vine's true cuts, with the collision world and the arm built per vine
// (as an episode does).
void BM_ReachVine(benchmark::State& state) {
  const Setting s = MakeSetting(state.range(0) == 1);
  for (auto _ : state) {
    const Reachability reach(s.arm, s.scene, s.plant);
    Rng rng(1);
    benchmark::DoNotOptimize(reach.EvaluateAll(s.plant.cuts, true, rng));
  }
  state.counters["cuts"] = double(s.plant.cuts.size());
  state.SetLabel(state.range(0) == 1 ? "gen3 vinum_potted" : "ur5e field per_region");
}
BENCHMARK(BM_ReachVine)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pb::sim
