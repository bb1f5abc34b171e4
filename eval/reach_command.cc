#include "eval/reach_command.h"

#include <cstdio>

#include "core/error.h"
#include "core/staged_dir.h"
#include "eval/arm_reach.h"
#include "eval/figures.h"
#include "eval/metric_table.h"
#include "plants/plant_model.h"

namespace pb::eval {

int RunReachCommand(const std::string& truth_path, const std::string& pred_path,
                    const std::vector<std::string>& overrides, const std::string& out) {
  for (const std::string& o : overrides)
    if (o.find('=') == std::string::npos)
      throw InputError("reach: unexpected argument '" + o + "' (overrides take the form key=value)");
  const ReachCommandConfig config = LoadConfig<ReachCommandConfig>("", overrides);
  if (!config.arm.enabled()) throw InputError("reach: arm.model = 'none': choose gen3 or ur5e");
  const plants::PlantModel truth = plants::ReadPlantJson(truth_path);
  const std::vector<agronomy::Cut> pred = pred_path.empty() ? std::vector<agronomy::Cut>{} : ReadCutsFile(pred_path);
  const sim::Scene scene = sim::AssembleScene(config.scene, truth);
  const sim::Reachability reach(config.arm, scene, truth);
  const EpisodeReach result = ReachCuts(reach, truth, pred, Rng::Stream(truth.seed, 0, "arm"));

  const EvalParams params;
  const Metrics metrics = ComputeMetrics(ScoreReach(truth, pred, result, params), params);
  Json j = ReachJson(truth, pred, result);
  j["truth"] = truth_path;
  j["pred"] = pred_path;
  j["arm"] = ToJson(config.arm);
  j["metrics"] = Json::object();
  for (const MetricDef& def : MetricTable())
    if (def.present == &HasArm && metrics.count(def.name)) j["metrics"][def.name] = metrics.at(def.name);
  if (pred_path.empty())  // nothing proposed: nothing to execute
    for (const char* key : {"proposed_reachable_rate", "cut_executed_rate"}) j["metrics"].erase(key);

  StagedDir staged(out);  // removed again unless published
  WriteFileAtomic(staged.path() / "reach.json", DumpJson(j));
  WriteReachFigure(staged.path() / "reach.png", truth, pred, result.truth, result.pred);
  staged.Publish();
  int reachable = 0;
  for (const auto& r : result.truth) reachable += r.reachable;
  std::printf("%s: %d of %zu true cuts reachable by the %s, %zu proposed cuts -> %s\n", truth_path.c_str(),
              reachable, truth.cuts.size(), config.arm.model.c_str(), pred.size(), out.c_str());
  return 0;
}

}  // namespace pb::eval
