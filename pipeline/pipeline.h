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
#include "pipeline/petioles.h"
#include "pipeline/voxel_fusion.h"
#include "plants/agronomy/deleafing.h"
#include "plants/agronomy/spur_pruning.h"

namespace pb::pipeline {

struct PipelineParams {
  // The crop whose path runs after fusion: grapevine (organ graph, spur
  // pruning rules), pepper (petioles, deleafing rules), or auto (ChooseCrop).
  std::string crop = "auto";
  BackprojectParams backproject;
  FusionParams fusion;
  ClusterParams cluster;
  GraphParams graph;
  PepperParams pepper;

  template <class A>
  void Visit(A& a) {
    a("crop", crop, "crop path: auto (pepper when pepper-class points outnumber grapevine ones), "
      "grapevine or pepper", Choices{"auto", "grapevine", "pepper"});
    a("backproject", backproject, "depth back-projection");
    a("fusion", fusion, "max-probability voxel fusion");
    a("cluster", cluster, "organ instance clustering");
    a("graph", graph, "grapevine organ graph and thickness");
    a("pepper", pepper, "sweet-pepper stems, petioles and fruits");
  }
};

struct PipelineResult {
  std::string crop;  // the path that ran: "grapevine" or "pepper"
  std::vector<agronomy::Cut> cuts;
  SemanticCloud cloud;  // fused
  std::vector<Instance> instances;
  agronomy::PlantGraph graph;
  std::vector<Pose> poses;  // the poses the pipeline used, per frame
  std::map<std::string, double> timings_s;  // per stage, wall time
};

// The crop of a fused cloud for `crop` = "auto": pepper when its stem,
// petiole, leaf and fruit points outnumber its trunk, cordon, arm, spur,
// cane and node points, else grapevine (so an empty cloud takes the
// default experiment's path). Other values are returned as they are.
std::string ChooseCrop(const SemanticCloud& cloud, const std::string& crop);

// `rules` prune a grapevine's estimated graph, `deleafing` a pepper's.
PipelineResult RunPipeline(const SensorStream& stream, const PipelineParams& params,
                           const agronomy::SpurPruningParams& rules,
                           const agronomy::DeleafingParams& deleafing = {});

}  // namespace pb::pipeline
