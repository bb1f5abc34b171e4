// Back-projection of labelled depth into a camera-frame semantic cloud (the
// pepper paper's eq. 5), placed in the world by a pose, optionally after a
// label-aware depth filter that takes per-pixel noise and flying pixels out
// of a noisy sensor's depth (FilterDepth).
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "core/image.h"
#include "core/semantic_cloud.h"
#include "core/sensor_stream.h"

namespace pb::pipeline {

struct BackprojectParams {
  double max_depth = 1.5;  // m; farther points are dropped (pepper paper)
  int stride = 1;          // use every stride-th pixel in u and v
  // Label-aware depth filter (FilterDepth): "on", "off", or "auto", which
  // is on where the pepper path runs (RunPipeline decides) and off on the
  // grapevine path, whose baselined results predate the filter.
  std::string depth_filter = "auto";
  // Window radius (px). 2 (5x5) takes a ToF's 4 mm per-pixel noise to
  // about 1 mm and still holds 10+ pixels of a 3 mm petiole at 0.4 m.
  int filter_radius_px = 2;
  // A pixel deviating from its window's median by more than this many
  // times the frame's estimated noise is an outlier (a flying pixel).
  double filter_gate_sigmas = 3.0;
  // Frames whose estimated depth noise is below this are left as they are:
  // exact or near-exact depth gains nothing from smoothing but its bias on
  // curved organs.
  double filter_min_noise = 0.0005;
  // A pixel with fewer same-label, valid pixels in its window (itself
  // included) is dropped when filtering: a speck of a label cannot be
  // checked against its neighbours, and is mostly segmentation noise.
  int filter_min_support = 6;
  // Mask clean-up before back-projection (VINUM sec. 2): per frame and
  // plant class, an 8-connected component of the predicted label image with
  // fewer pixels than this is taken as a segmentation error and its depth is
  // masked out (RemoveSmallMasks). 0: off (our stack; its baselines predate
  // it).
  int min_mask_px = 0;

  template <class A>
  void Visit(A& a) {
    a("max_depth", max_depth, "drop points farther than this (m)", Range{0.05, 20.0});
    a("stride", stride, "pixel step in u and v", Range{1, 16});
    a("depth_filter", depth_filter,
      "label-aware depth filter: auto (on for the pepper path), on or off", Choices{"auto", "on", "off"});
    a("filter_radius_px", filter_radius_px, "depth filter window radius (px)", Range{1, 8});
    a("filter_gate_sigmas", filter_gate_sigmas,
      "depth filter outlier gate, in estimated noise standard deviations", Range{1.0, 20.0});
    a("filter_min_noise", filter_min_noise,
      "depth filter: frames with less estimated noise are left unfiltered (m)", Range{0.0, 0.1});
    a("filter_min_support", filter_min_support,
      "depth filter: fewest same-label pixels in a pixel's window", Range{1, 289});
    a("min_mask_px", min_mask_px,
      "mask clean-up: 8-connected components of a plant label with fewer pixels lose their depth (0 = off)",
      Range{0, 1000000});
  }
};

// Label-aware depth filter of one frame's plant pixels (non-plant pixels
// are not back-projected and are left alone). Each plant pixel is compared
// with the median depth of the pixels of its label in its window; the
// frame's noise is estimated from those residuals (1.4826 x their median
// absolute value, robust to the flying pixels and mislabelled pixels it is
// meant to find). If that noise reaches filter_min_noise, a pixel farther
// than the gate from its median is dropped (a flying pixel between
// foreground and background, or a pixel of a label bled onto another
// surface), and each other pixel gets the depth at its centre of a plane
// fitted to its window's inliers: a plane rather than the median, so that
// sloping leaves and the sides of stems keep their slope.
DepthImage FilterDepth(const SensorFrame& frame, const BackprojectParams& params);

// VINUM's mask clean-up (sec. 2), in the domain of our segmentation: a
// per-pixel label image, which is already one mask per class, so VINUM's
// first step (merging overlapping masks of the same class) has nothing left
// to merge. Its second step, removing masks too small to be anything but
// errors, is done here: every 8-connected component of one plant label with
// fewer than `min_mask_px` pixels gets depth 0 in `depth`, so it is not
// back-projected (VINUM's depth masked by the segmentation; non-plant
// pixels are dropped by back-projection already). Returns the number of
// pixels masked out. min_mask_px <= 1 changes nothing.
size_t RemoveSmallMasks(const LabelImage& labels, int min_mask_px, DepthImage* depth);

// A filtered depth image held as its differences from the frame's depth
// (FilterDepth changes plant pixels only): a scan's filtered frames kept for
// a second pass at a small share of the images' size.
struct DepthChanges {
  std::vector<uint32_t> pixel;  // row-major index
  std::vector<float> z;         // the filtered depth there
};
DepthChanges ChangesOf(const DepthImage& original, const DepthImage& filtered);
DepthImage ApplyChanges(const DepthImage& original, const DepthChanges& changes);

// A point of a frame in its camera's optical frame. Kept in double so that
// placing it in the world later gives the same float point as placing it
// while back-projecting would.
struct CameraPoint {
  Vec3 p_C;
  uint8_t cls = 0;
  float prob = 1.0f;
  float node_prob = 0.0f;  // SemanticPoint::node_prob
  uint8_t secondary = 0;   // the pixel's secondary flags (SensorFrame::secondary), 0 without
};
using CameraCloud = std::vector<CameraPoint>;

// Points of plant classes only, in the camera frame: the pipeline's first
// stage, before registration decides the pose each frame is placed with.
// With `filter` the depth is first passed through FilterDepth.
// With `plant_only` false every pixel with valid depth is taken, whatever
// its label (registration on the whole view).
CameraCloud BackprojectToCamera(const SensorFrame& frame, const CameraIntrinsics& camera,
                                const BackprojectParams& params, bool filter = false, bool plant_only = true);
// The same with the depth to use given (the frame's own, or filtered).
CameraCloud BackprojectDepth(const SensorFrame& frame, const DepthImage& depth, const CameraIntrinsics& camera,
                             const BackprojectParams& params, bool plant_only = true);

// A camera-frame cloud placed in the world by X_WC.
SemanticCloud ToWorld(const CameraCloud& cloud_C, const Pose& X_WC);

// Both at once with the frame's reported pose (tests, benchmarks).
SemanticCloud BackprojectFrame(const SensorFrame& frame, const CameraIntrinsics& camera,
                               const BackprojectParams& params, bool filter = false);

}  // namespace pb::pipeline
