// The perception and pruning stack under test: sensor frames in, proposed
// cuts out. Reads only what a robot has (core::SensorStream); never truth.
//
// Stages, each timed under its name in PipelineResult::timings_s:
//   backproject   each frame's labelled depth into its camera frame
//   registration  reported poses -> the poses frames are placed with
//   keyframes     (frames keyframes, or labels multiview) Vid2Cuts'
//                 keyframes: per sector of the scan the sharpest informative
//                 frames (keyframes.h)
//   fusion        max-probability voxel fusion of the placed clouds (all
//                 frames registration kept, or only its keyframes)
//   labels        (labels multiview) each fused point's class voted over
//                 the keyframes that see it (multiview_labels.h)
//   regions_2d    pepper.method lowest_region: each fused frame's 2D
//                 pruning regions, back-projected and fused on their own
//   then the crop path chosen from the table in crop_paths.h (grapevine:
//   cluster, graph, rules; pepper: pepper, rules, or with pepper.method
//   lowest_region: lowest_region).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/sensor_stream.h"
#include "core/stage_timer.h"
#include "pipeline/backproject.h"
#include "pipeline/clustering.h"
#include "pipeline/keyframes.h"
#include "pipeline/lowest_region.h"
#include "pipeline/multiview_labels.h"
#include "pipeline/organ_graph.h"
#include "pipeline/petioles.h"
#include "pipeline/registration.h"
#include "pipeline/voxel_fusion.h"
#include "plants/agronomy/pruning_rules.h"

namespace pb::pipeline {

// "auto" and the names of the crop paths (crop_paths.h).
std::vector<std::string> CropChoices();

// The stacks `pipeline.preset` selects, our own first (the default):
//  prunebench     our stack (Euclidean clusters, tube-fitted skeletons,
//                 circle-fit basal thickness, 3D petiole attachment)
//  vinum          the grapevine paper's (grapevine-winter-pruning-2d-3d)
//  pepper_lowest  the pepper paper's (pepper-pruning-points-3d)
//  vid2cuts       the gentle-pruning paper's (vid2cuts-grapevine-ar)
const std::vector<std::string>& PipelinePresetNames();

struct PipelineParams {
  // The stack: a preset fills every field below with its stages and
  // parameters; the other keys of the block then override single fields.
  std::string preset = "prunebench";
  // The crop path that runs after fusion (crop_paths.h), or auto: the path
  // whose classes hold most of the fused points.
  std::string crop = "auto";
  // The form the vines are trained in, which picks their rule set:
  // spur_cordon (rules.spur), cane_pruned (rules.cane), or auto: from what
  // the fused cloud shows (TrainingOf).
  std::string training = "auto";
  // auto: cordon points at least this share of the vine's wood and node
  // points make a spur-pruned cordon; a cane-pruned head has no cordon.
  double training_cordon_share = 0.02;
  // Which frames are fused: all (those registration kept), or keyframes
  // (Vid2Cuts builds its 3D model from its keyframes only).
  std::string frames = "all";
  // How a fused point gets its class: max_probability (the observation
  // fusion keeps, voxel_fusion.h) or multiview (the most common class over
  // the keyframes in which it is visible, multiview_labels.h).
  std::string labels = "max_probability";
  BackprojectParams backproject;
  RegistrationParams registration;
  FusionParams fusion;
  KeyframeParams keyframes;
  MultiviewLabelParams multiview;
  ClusterParams cluster;
  GraphParams graph;
  PepperPathParams pepper;
  LowestRegionParams lowest_region;

  // The parameters of a preset; InputError naming it and the valid ones.
  static PipelineParams FromPreset(const std::string& name);
  // Config loading calls this before reading the block's other keys.
  void ApplyPreset(const std::string& name) { *this = FromPreset(name); }

  template <class A>
  void Visit(A& a) {
    Choices presets{};
    presets.values = PipelinePresetNames();
    a("preset", preset, "the stack under test; fills every other pipeline field", presets);
    a("crop", crop, "crop path: auto (the path whose classes hold most fused points), grapevine or pepper",
      Choices(CropChoices()));
    a("training", training,
      "grapevine training form, picking the rule set: auto (from the fused cloud), spur_cordon "
      "(rules.spur) or cane_pruned (rules.cane)",
      Choices{"auto", "spur_cordon", "cane_pruned"});
    a("training_cordon_share", training_cordon_share,
      "training auto: least share of cordon points among the vine's wood and node points for spur_cordon",
      Range{0.0, 1.0});
    a("frames", frames, "frames fused: all (those registration kept) or keyframes (Vid2Cuts)",
      Choices{"all", "keyframes"});
    a("labels", labels,
      "class of a fused point: max_probability (fusion's observation) or multiview (most common over the "
      "keyframes that see it)",
      Choices{"max_probability", "multiview"});
    a("backproject", backproject, "depth back-projection");
    a("registration", registration, "pose registration of the frames");
    a("fusion", fusion, "max-probability voxel fusion");
    a("keyframes", keyframes, "keyframe selection (frames keyframes or labels multiview)");
    a("multiview", multiview, "multi-view labels (labels multiview)");
    a("cluster", cluster, "organ instance clustering");
    a("graph", graph, "grapevine organ graph and thickness");
    a("pepper", pepper, "sweet-pepper stems, petioles and fruits");
    a("lowest_region", lowest_region, "the pepper paper's lowest pruning region (pepper.method lowest_region)");
  }
};

struct PipelineResult {
  std::string crop;   // the path that ran: "grapevine" or "pepper"
  std::string rules;  // the rule set it applied: "spur", "cane", "deleafing" or "lowest_region"
  std::vector<agronomy::Cut> cuts;
  SemanticCloud cloud;  // fused
  std::vector<Instance> instances;
  agronomy::PlantGraph graph;
  std::vector<Pose> poses;         // the poses the pipeline used, per frame
  std::vector<FrameUse> frame_use;  // per frame: fused, or why not
  std::vector<int> keyframes;       // frames keyframe selection kept (empty when it did not run)
  std::vector<KeyframeScore> keyframe_scores;  // per frame, what the selection saw (empty when it did not run)
  StageTimes timings_s;             // per stage, wall time
  // pepper.method lowest_region: the fused pruning-region points and, per
  // frame (empty for frames not fused), its 2D pruning points.
  SemanticCloud region_cloud;
  std::vector<std::vector<PruningPoint2d>> pruning_points_2d;
};

// The crop of a fused cloud for `crop` = "auto": the path of the table
// whose classes hold most of its points, the first on a tie (so an empty
// cloud takes the grapevine path). Other values are returned as they are.
std::string ChooseCrop(const SemanticCloud& cloud, const std::string& crop);

// "spur_cordon" or "cane_pruned" for `params.training` on a fused cloud.
std::string TrainingOf(const SemanticCloud& cloud, const PipelineParams& params);

PipelineResult RunPipeline(const SensorStream& stream, const PipelineParams& params,
                           const agronomy::PruningRules& rules);

}  // namespace pb::pipeline
