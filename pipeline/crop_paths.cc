#include "pipeline/crop_paths.h"

#include "core/error.h"
#include "pipeline/wood_tree.h"

namespace pb::pipeline {
namespace {

using agronomy::RuleSet;

// Organs, graph and cuts of a vine; the training form picks spur or cane rules.
void RunGrapevine(const PipelineParams& params, const agronomy::PruningRules& rules, PipelineResult* r) {
  if (params.graph.method == "vid2cuts") {
    // The vine graph replaces clustering: its tree is cut into the organs.
    ScopedStageTimer t(r->timings_s, "graph");
    const VineGraph vine = BuildVineGraph(r->cloud, params.graph.vid2cuts.vine);
    r->graph = VineGraphToPlantGraph(r->cloud, vine, params.graph.vid2cuts.organs, rules.thickness_span);
  } else {
    {
      ScopedStageTimer t(r->timings_s, "cluster");
      r->instances = ClusterInstances(r->cloud, params.cluster);
    }
    ScopedStageTimer t(r->timings_s, "graph");
    r->graph = params.graph.method == "vinum"
                   ? BuildVinumGraph(r->instances, params.graph.vinum)
                   : BuildOrganGraph(r->instances, params.graph, rules.thickness_span);
  }
  ScopedStageTimer t(r->timings_s, "rules");
  const bool cane = TrainingOf(r->cloud, params) == "cane_pruned";
  // Gentle pruning walks one tree from the head and works on its two
  // sides, as the truth does.
  if (cane) {
    ConnectWoodToTrunk(&r->graph);
    r->graph.regions = agronomy::CaneSides(r->graph);
  }
  const RuleSet set = cane ? RuleSet::kCane : RuleSet::kSpur;
  r->cuts = agronomy::Prune(r->graph, rules, set);
  r->rules = std::string(agronomy::RuleSetName(set));
}

// The pepper paper's stack: one cut, at the centre of the lowest group of
// fused pruning-region points; the groups are the petiole instances.
void RunLowestRegion(const LowestRegionParams& params, PipelineResult* r) {
  ScopedStageTimer t(r->timings_s, "lowest_region");
  LowestRegion found = FindLowestRegion(r->region_cloud, params);
  if (found.lowest >= 0) r->cuts.push_back(LowestRegionCut(found.groups[found.lowest]));
  for (RegionGroup& g : found.groups) {
    Instance inst;
    inst.id = int(r->instances.size());
    inst.cls = SemanticClass::kPetiole;
    inst.points = std::move(g.points);
    r->instances.push_back(std::move(inst));
  }
  r->rules = "lowest_region";
}

// Stems, petioles and fruits of a pepper; deleafing rules (our stack), or
// the paper's lowest pruning region.
void RunPepper(const PipelineParams& params, const agronomy::PruningRules& rules, PipelineResult* r) {
  if (params.pepper.method == "lowest_region") return RunLowestRegion(params.lowest_region, r);
  {
    ScopedStageTimer t(r->timings_s, "pepper");
    PepperGraph pepper = BuildPepperGraph(r->cloud, params.cluster, params.pepper);
    r->graph = std::move(pepper.graph);
    r->instances = std::move(pepper.instances);
  }
  ScopedStageTimer t(r->timings_s, "rules");
  r->cuts = agronomy::Prune(r->graph, rules, RuleSet::kDeleafing);
  r->rules = std::string(agronomy::RuleSetName(RuleSet::kDeleafing));
}

}  // namespace

const std::vector<CropPath>& CropPaths() {
  using C = SemanticClass;
  static const std::vector<CropPath> paths = {
      {"grapevine", {C::kTrunk, C::kCordon, C::kArm, C::kSpur, C::kCane, C::kNode}, &RunGrapevine},
      {"pepper", {C::kStem, C::kPetiole, C::kLeaf, C::kFruit}, &RunPepper},
  };
  return paths;
}

const CropPath& CropPathNamed(const std::string& name) {
  for (const CropPath& p : CropPaths())
    if (p.name == name) return p;
  throw InputError("pipeline.crop = '" + name + "': no such crop path");
}

std::vector<std::string> CropChoices() {
  std::vector<std::string> names{"auto"};
  for (const CropPath& p : CropPaths()) names.push_back(p.name);
  return names;
}

}  // namespace pb::pipeline
