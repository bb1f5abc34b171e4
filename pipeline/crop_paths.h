// The crop paths of the pipeline: what runs on the fused cloud, chosen from
// a small table by the classes the cloud holds. A new crop is one entry.
#pragma once

#include <string>
#include <vector>

#include "core/classes.h"
#include "pipeline/pipeline.h"

namespace pb::pipeline {

struct CropPath {
  std::string name;
  std::vector<SemanticClass> classes;  // points of these classes select the path
  // Builds instances and the graph from result->cloud and applies the
  // rules, filling result's instances, graph, cuts, rules and timings.
  void (*run)(const PipelineParams& params, const agronomy::PruningRules& rules, PipelineResult* result);
};

// grapevine first: it takes a tie.
const std::vector<CropPath>& CropPaths();
const CropPath& CropPathNamed(const std::string& name);

}  // namespace pb::pipeline
