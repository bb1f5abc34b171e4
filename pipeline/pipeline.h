// The perception and pruning stack under test: sensor frames in, proposed
// cuts out. Reads only what a robot has (core::SensorStream); never truth.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/sensor_stream.h"
#include "pipeline/backproject.h"
#include "pipeline/clustering.h"
#include "pipeline/organ_graph.h"
#include "pipeline/voxel_fusion.h"
#include "plants/agronomy/spur_pruning.h"

namespace pb::pipeline {

struct PipelineParams {
  BackprojectParams backproject;
  FusionParams fusion;
  ClusterParams cluster;
  GraphParams graph;

  template <class A>
  void Visit(A& a) {
    a("backproject", backproject, "depth back-projection");
    a("fusion", fusion, "max-probability voxel fusion");
    a("cluster", cluster, "organ instance clustering");
    a("graph", graph, "organ graph and thickness");
  }
};

struct PipelineResult {
  std::vector<agronomy::Cut> cuts;
  SemanticCloud cloud;  // fused
  std::vector<Instance> instances;
  agronomy::PlantGraph graph;
  std::vector<Pose> poses;  // the poses the pipeline used, per frame
  std::map<std::string, double> timings_s;  // per stage, wall time
};

PipelineResult RunPipeline(const SensorStream& stream, const PipelineParams& params,
                           const agronomy::SpurPruningParams& rules);

}  // namespace pb::pipeline
