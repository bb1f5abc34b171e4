#include "pipeline/pipeline.h"

#include <chrono>

namespace pb::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Whether the depth filter runs (BackprojectParams::depth_filter). "auto"
// turns it on for the pepper path: pipeline.crop pepper, or auto with the
// first frame's labels choosing pepper (the fused cloud that decides the
// crop later does not exist yet).
bool FilterDepthFor(const SensorStream& stream, const PipelineParams& params) {
  const std::string& mode = params.backproject.depth_filter;
  if (mode != "auto") return mode == "on";
  if (params.crop != "auto") return params.crop == "pepper";
  for (const SensorFrame& frame : stream.frames)
    if (!frame.depth.empty())
      return ChooseCrop(BackprojectFrame(frame, stream.camera, params.backproject), "auto") == "pepper";
  return false;
}

}  // namespace

std::string ChooseCrop(const SemanticCloud& cloud, const std::string& crop) {
  if (crop != "auto") return crop;
  size_t vine = 0, pepper = 0;
  for (const SemanticPoint& p : cloud) {
    switch (FromId(p.cls)) {
      case SemanticClass::kTrunk:
      case SemanticClass::kCordon:
      case SemanticClass::kArm:
      case SemanticClass::kSpur:
      case SemanticClass::kCane:
      case SemanticClass::kNode:
        ++vine;
        break;
      case SemanticClass::kStem:
      case SemanticClass::kPetiole:
      case SemanticClass::kLeaf:
      case SemanticClass::kFruit:
        ++pepper;
        break;
      default:
        break;
    }
  }
  return pepper > vine ? "pepper" : "grapevine";
}

PipelineResult RunPipeline(const SensorStream& stream, const PipelineParams& params,
                           const agronomy::SpurPruningParams& rules,
                           const agronomy::DeleafingParams& deleafing) {
  PipelineResult result;
  double backproject_s = 0.0, fusion_s = 0.0;
  const bool filter = FilterDepthFor(stream, params);
  VoxelFusion fusion(params.fusion);
  result.poses.reserve(stream.frames.size());
  for (const SensorFrame& frame : stream.frames) {
    result.poses.push_back(frame.X_WC);
    if (frame.depth.empty()) continue;
    auto t0 = Clock::now();
    const SemanticCloud cloud = BackprojectFrame(frame, stream.camera, params.backproject, filter);
    backproject_s += Seconds(t0);
    t0 = Clock::now();
    fusion.Add(cloud);
    fusion_s += Seconds(t0);
  }
  auto t0 = Clock::now();
  result.cloud = fusion.Cloud();
  fusion_s += Seconds(t0);
  result.timings_s["backproject"] = backproject_s;
  result.timings_s["fusion"] = fusion_s;

  result.crop = ChooseCrop(result.cloud, params.crop);
  if (result.crop == "pepper") {
    t0 = Clock::now();
    PepperGraph pepper = BuildPepperGraph(result.cloud, params.cluster, params.pepper);
    result.graph = std::move(pepper.graph);
    result.instances = std::move(pepper.instances);
    result.timings_s["pepper"] = Seconds(t0);
    t0 = Clock::now();
    result.cuts = agronomy::DeleafPetioles(result.graph, deleafing);
    result.timings_s["rules"] = Seconds(t0);
    return result;
  }

  t0 = Clock::now();
  result.instances = ClusterInstances(result.cloud, params.cluster);
  result.timings_s["cluster"] = Seconds(t0);

  t0 = Clock::now();
  result.graph = BuildOrganGraph(result.instances, params.graph, rules.thickness_span);
  result.timings_s["graph"] = Seconds(t0);

  t0 = Clock::now();
  result.cuts = agronomy::PruneSpurRegions(result.graph, rules);
  result.timings_s["rules"] = Seconds(t0);
  return result;
}

}  // namespace pb::pipeline
