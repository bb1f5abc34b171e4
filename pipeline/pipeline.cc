#include "pipeline/pipeline.h"

#include <chrono>

namespace pb::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

}  // namespace

PipelineResult RunPipeline(const SensorStream& stream, const PipelineParams& params,
                           const agronomy::SpurPruningParams& rules) {
  PipelineResult result;
  double backproject_s = 0.0, fusion_s = 0.0;
  VoxelFusion fusion(params.fusion);
  result.poses.reserve(stream.frames.size());
  for (const SensorFrame& frame : stream.frames) {
    result.poses.push_back(frame.X_WC);
    if (frame.depth.empty()) continue;
    auto t0 = Clock::now();
    const SemanticCloud cloud = BackprojectFrame(frame, stream.camera, params.backproject);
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
