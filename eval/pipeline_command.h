// `prunebench pipeline DATASET_DIR [key=value ...] --out DIR`
//
// Reads a dataset folder as the pipeline would on a robot
// (pipeline/dataset_reader.h: rgb, depth, segmentation, confidence,
// odometry.txt and camera.json only), runs the pipeline and writes
//   DIR/cuts.json           {"schema": "prunebench.cuts/1", "cuts": [...]}
//   DIR/cloud.ply           the fused semantic cloud
//   DIR/organs.json         the estimated organ graph, regions and instances
//   DIR/timings.json        reading and per-stage wall times
//   DIR/poses.txt           the poses the pipeline placed each frame with (TUM)
//   DIR/config.resolved.yaml  the pipeline parameters used
// Overrides take the dotted paths of an experiment: `pipeline.fusion.*`,
// `pipeline.cluster.*`, ..., and the pruning rules under `rules.`
// (`rules.spur.*`, `rules.cane.*`, `rules.deleafing.*`; `pipeline.crop` and
// `pipeline.training` pick which apply).
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "pipeline/pipeline.h"
#include "plants/agronomy/pruning_rules.h"

namespace pb::eval {

struct PipelineCommandConfig {
  pipeline::PipelineParams pipeline;
  agronomy::PruningRules rules;

  template <class A>
  void Visit(A& a) {
    a("pipeline", pipeline, "perception and pruning pipeline");
    a("rules", rules, "pruning rules the pipeline applies to its estimated graph");
  }
};

// Returns the exit code; bad input (a corrupt dataset, an unknown key)
// throws InputError (exit 2) and leaves no output folder.
int RunPipelineCommand(const std::string& dataset, const std::vector<std::string>& overrides,
                       const std::string& out);

}  // namespace pb::eval
