#include "pipeline/pipeline.h"

#include <optional>

#include <array>

#include "core/error.h"
#include "pipeline/crop_paths.h"

namespace pb::pipeline {
namespace {

using agronomy::RuleSet;

std::array<size_t, 256> ClassCounts(const SemanticCloud& cloud) {
  std::array<size_t, 256> counts{};
  for (const SemanticPoint& p : cloud) ++counts[p.cls];
  return counts;
}

size_t CountOf(const std::array<size_t, 256>& counts, const std::vector<SemanticClass>& classes) {
  size_t n = 0;
  for (SemanticClass c : classes) n += counts[ToId(c)];
  return n;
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

const std::vector<std::string>& PipelinePresetNames() {
  static const std::vector<std::string> names = {"prunebench", "vinum", "pepper_lowest", "vid2cuts"};
  return names;
}

PipelineParams PipelineParams::FromPreset(const std::string& name) {
  PipelineParams p;
  p.preset = name;
  if (name == "prunebench") return p;
  if (name == "vinum") {
    p.crop = "grapevine";
    p.training = "spur_cordon";  // VINUM prunes spur-pruned cordons only
    // VINUM removes masks "too small" without a number. 12 px: a D405 at
    // 848 px (fx ~447) sees a 5 mm node, the smallest organ it segments, as
    // about 7 px across at its 30 cm working distance and 4.5 px at 50 cm
    // (~20 px of area), so every organ's mask is kept while specks of up to
    // 3 x 4 px, edge noise of the network, are dropped.
    p.backproject.min_mask_px = 12;
    // Sec. 2.1: point-to-plane ICP against the last kept cloud, the 50 %
    // fitness gate, the transform-threshold discard, the pose graph (the
    // registration stage's defaults are VINUM's).
    p.registration.method = "pose_graph";
    // Sec. 2.3: HDBSCAN, min points its one parameter. The paper gives no
    // value: 50, as 10 broke one arm of the ideal default vines into 40
    // clusters of 10-225 points (25, 50 and 100 gave the same cuts there).
    // allow_single_cluster stays off, the reference implementation's
    // default: a class with one organ in view is then split (a vine's one
    // cordon; the graph does not mind, a spur attaches to the piece it
    // touches). With it on, the reference's labelling of a single cluster
    // keeps only the points that outlive the root's last split, and most of
    // a lone spur's points became noise.
    p.cluster.method = "hdbscan";
    p.cluster.hdbscan.min_points = 50;
    p.graph.method = "vinum";
    return p;
  }
  if (name == "pepper_lowest") {
    p.crop = "pepper";
    p.pepper.method = "lowest_region";
    // ORB-SLAM3's poses refined frame to frame by ICP on the semantic clouds.
    p.registration.method = "frame_to_frame";
    // The paper filters no depth (its only depth limit is max_depth 1.5 m,
    // our default); its clouds are shown at 1 mm, the fusion default.
    p.backproject.depth_filter = "off";
    return p;
  }
  if (name == "vid2cuts") {
    p.crop = "grapevine";
    p.training = "cane_pruned";  // gentle pruning of cane-pruned vines
    // Structure from motion places the paper's keyframes; ours is the pose
    // graph (ICP against the last kept frame, loop closures, Ceres), which
    // refines the handheld camera's tracked poses the same way from the
    // images' own content.
    p.registration.method = "pose_graph";
    // Sec. IV-A: 4 sectors, >= 30 % foreground and some stem, the sharpest.
    // The paper keeps min_n..max_n frames per sector by a variance threshold
    // it does not give. Ours: 6 of the about 17 frames per sector of a 2 fps
    // zigzag (one sweep each). Measured on vid2cuts.yaml with ideal sensors
    // (6 episodes, cut F1 at 10 mm): 3 frames 0.34, 6 frames 0.62, 10
    // frames 0.47; with 3 the cane tips above about 1.3 m are seen from too
    // few views (the longest cane of episode 0 fused 0.52 of its 0.92 m),
    // with more the extra views add wood split into spurious side branches.
    p.frames = "keyframes";
    p.keyframes.frames_per_sector = 6;
    // Sec. IV-C2: each point the most common class over the keyframes in
    // which it is visible.
    p.labels = "multiview";
    p.graph.method = "vid2cuts";
    return p;
  }
  std::string list;
  for (const auto& n : PipelinePresetNames()) list += (list.empty() ? "" : ", ") + n;
  throw InputError("pipeline preset '" + name + "' is unknown; valid presets: " + list);
}

std::string ChooseCrop(const SemanticCloud& cloud, const std::string& crop) {
  if (crop != "auto") return crop;
  const std::array<size_t, 256> counts = ClassCounts(cloud);
  const CropPath* best = &CropPaths().front();
  size_t best_n = CountOf(counts, best->classes);
  for (const CropPath& p : CropPaths()) {
    const size_t n = CountOf(counts, p.classes);
    if (n > best_n) best = &p, best_n = n;
  }
  return best->name;
}

std::string TrainingOf(const SemanticCloud& cloud, const PipelineParams& params) {
  if (params.training != "auto") return params.training;
  const std::array<size_t, 256> counts = ClassCounts(cloud);
  const size_t vine = CountOf(counts, CropPathNamed("grapevine").classes);
  const size_t cordon = counts[ToId(SemanticClass::kCordon)];
  return vine > 0 && double(cordon) < params.training_cordon_share * double(vine) ? "cane_pruned"
                                                                                : "spur_cordon";
}

PipelineResult RunPipeline(const SensorStream& stream, const PipelineParams& params,
                           const agronomy::PruningRules& rules) {
  PipelineResult result;
  const bool filter = FilterDepthFor(stream, params);
  const bool clean_masks = params.backproject.min_mask_px > 1;
  // With registration on, a frame is back-projected twice: its points for
  // ICP first, then for fusion at the registered pose. The depth the first
  // pass prepared (filtered, small masks removed) is kept as its changes
  // for the second, so each frame is prepared once.
  std::vector<std::optional<DepthChanges>> prepared(stream.frames.size());
  auto depth_of = [&](size_t k) {
    const SensorFrame& frame = stream.frames[k];
    if (!filter && !clean_masks) return frame.depth;
    if (prepared[k]) return ApplyChanges(frame.depth, *prepared[k]);
    DepthImage depth = filter ? FilterDepth(frame, params.backproject) : frame.depth;
    if (clean_masks && !depth.empty())
      RemoveSmallMasks(frame.segmentation, params.backproject.min_mask_px, &depth);
    if (params.registration.method != "none") prepared[k] = ChangesOf(frame.depth, depth);
    return depth;
  };

  // Registration aligns the plant's points (VINUM masks depth by the
  // segmentation) or, with points: all, every valid depth pixel.
  const bool plant_only = params.registration.points == "plant";
  auto registration_cloud_of = [&](size_t k) {
    return BackprojectDepth(stream.frames[k], depth_of(k), stream.camera, params.backproject, plant_only);
  };
  Registration registration;
  {
    ScopedStageTimer t(result.timings_s, "registration");
    registration = RegisterFrames(stream, registration_cloud_of, params.registration);
  }

  // Vid2Cuts' keyframes: the frames it builds its model from and votes
  // labels over. Only frames registration placed can be either.
  const bool want_keyframes = params.frames == "keyframes" || params.labels == "multiview";
  if (want_keyframes) {
    ScopedStageTimer t(result.timings_s, "keyframes");
    KeyframeSelection selection = SelectKeyframes(stream, params.keyframes);
    for (int k : selection.keyframes)
      if (registration.use[size_t(k)] == FrameUse::kUsed) result.keyframes.push_back(k);
    result.keyframe_scores = std::move(selection.frames);
    if (params.frames == "keyframes") {
      std::vector<bool> key(stream.frames.size(), false);
      for (int k : result.keyframes) key[size_t(k)] = true;
      for (size_t k = 0; k < key.size(); ++k)
        if (!key[k] && registration.use[k] == FrameUse::kUsed) registration.use[k] = FrameUse::kNotKeyframe;
    }
  }

  // The pepper paper's stack also fuses each frame's 2D pruning regions, on
  // their own grid, from the depth the frame's cloud was made of.
  const bool regions = params.pepper.method == "lowest_region";
  FusionParams region_grid;
  region_grid.voxel_size = params.lowest_region.voxel_size;
  VoxelFusion fusion(params.fusion), region_fusion(region_grid);
  if (regions) result.pruning_points_2d.resize(stream.frames.size());
  for (size_t k = 0; k < stream.frames.size(); ++k) {
    if (registration.use[k] != FrameUse::kUsed) continue;
    const SensorFrame& frame = stream.frames[k];
    DepthImage depth;
    CameraCloud cloud_C;
    {
      ScopedStageTimer t(result.timings_s, "backproject");
      depth = depth_of(k);
      cloud_C = BackprojectDepth(frame, depth, stream.camera, params.backproject);
    }
    if (regions) {
      ScopedStageTimer t(result.timings_s, "regions_2d");
      PruningRegions2d found = FindPruningRegions2d(frame.segmentation, params.lowest_region.regions_2d);
      for (size_t i = 0; i < depth.data.size(); ++i)
        if (!found.mask.data[i]) depth.data[i] = 0.0f;
      region_fusion.Add(ToWorld(BackprojectDepth(frame, depth, stream.camera, params.backproject),
                                registration.X_WC[k]));
      result.pruning_points_2d[k] = std::move(found.points);
    }
    ScopedStageTimer t(result.timings_s, "fusion");
    fusion.Add(ToWorld(cloud_C, registration.X_WC[k]));
  }
  {
    ScopedStageTimer t(result.timings_s, "fusion");
    result.cloud = fusion.Cloud();
    if (regions) result.region_cloud = region_fusion.Cloud();
  }
  if (params.labels == "multiview") {
    ScopedStageTimer t(result.timings_s, "labels");
    result.cloud =
        VoteMultiviewLabels(result.cloud, stream, result.keyframes, registration.X_WC, params.multiview).cloud;
  }
  result.poses = std::move(registration.X_WC);
  result.frame_use = std::move(registration.use);

  result.crop = ChooseCrop(result.cloud, params.crop);
  CropPathNamed(result.crop).run(params, rules, &result);
  return result;
}

}  // namespace pb::pipeline
