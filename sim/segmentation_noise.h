// What a segmentation network gives the pipeline, made from the true labels:
// a predicted class image and the predicted class probability.
//
// The model is budgeted. For each scored class c it is told its recall r_c
// (share of true c pixels predicted c) and its false-positive ratio q_c (pixels
// wrongly predicted c per true c pixel); its IoU is then r_c / (1 + q_c), and
// the presets pick r and q to meet the IoUs the papers report. Each frame it
// mislabels exactly that many pixels (up to a small per-frame jitter), and
// chooses WHICH pixels by how a network fails:
//  - misses rank pixels by nearness to the class boundary (erosion), by a
//    world-anchored noise field (coherent patches), by a per-organ bias
//    seeded by the organ's instance id, and small parts first (an organ with
//    fewer than small_part_px visible pixels is dropped whole);
//  - a missed pixel goes to another class by the sparse confusion entries
//    ("cane>spur 0.06": 6 % of true cane pixels become spur; near-boundary
//    misses go to the background), capped by that class's FP budget so its
//    IoU holds; the rest becomes background;
//  - the remaining false positives are dilation of the class into
//    neighbouring background (dilation_share) and false-positive blobs where
//    a world-anchored field peaks on background within blob_radius_px of the
//    class (networks hallucinate a class next to where it really is).
// Because the fields live in world coordinates and the bias on the instance
// id, nearby views of the same organ get the same errors. Classes not in the
// list are predicted background, as a network trained without them would.
// A class absent from a frame gets no false positives in it.
//
// Confidence (probability * 255): high on correct pixels, lower near the
// predicted class boundaries, low on wrong pixels.
//
// Secondary labels (Vid2Cuts' second mask: cut wounds, dry wood, buds;
// SecondaryFlag bits) come from the true ones (sim/secondary_labels.h) by
// ApplySecondary, after Apply. Each listed secondary class keeps a share
// secondary_recall of its true pixels in the frame (jittered by
// frame_jitter); a flag sits on top of wood, so it is only predicted where
// the primary prediction is a plant class, and the pixels the primary
// prediction lost count as misses. Which pixels are missed is ranked like
// the primary misses, minus the boundary term: the world-anchored patch
// field, the per-organ bias (per instance and flag) and small parts first,
// so a bud is mostly found whole or not at all, the same in nearby views
// (the paper: many buds are not detected). There are no false positives,
// a simplification: the paper's secondary precision (0.44-0.54, Table 3)
// says a real network has about as many false as true secondary pixels,
// but not where they fall, so this model places none. Classes not listed
// are never predicted. Secondary noise draws from its own Rng, so the
// primary images do not change with it.
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "core/camera.h"
#include "core/config.h"
#include "core/geometry.h"
#include "core/image.h"
#include "core/rng.h"
#include "sim/renderer.h"

namespace pb::sim {

const std::vector<std::string>& SegmentationPresetNames();

struct SegmentationParams {
  // The defaults are the "perfect" preset: every class of the table, right.
  std::string preset = "perfect";      // fills every field below
  std::vector<std::string> classes = {"trunk", "cordon", "arm",  "spur",    "cane",
                                      "node",  "wire",   "post", "stem",    "petiole",
                                      "leaf",  "fruit",  "pot",  "ground"};  // scored classes; the rest is predicted background
  std::vector<double> recall = std::vector<double>(14, 1.0);  // per class: share of its pixels predicted right
  std::vector<double> false_positive_ratio = std::vector<double>(14, 0.0);  // per class: wrong pixels predicted as it / its true pixels
  std::vector<std::string> confusion;  // "from>to share": where missed pixels go (rest: background)
  double error_scale = 1.0;            // scales every error (1 - recall, confusion, FP ratio, 1 - secondary_recall)
  double boundary_weight = 1.0;        // miss ranking: nearness to the class boundary
  double patch_weight = 1.0;           // miss ranking: coherent world-anchored patches
  double organ_weight = 0.5;           // miss ranking: per-organ bias (consistent over views)
  double patch_size_m = 0.03;          // size of error patches and false-positive blobs (m)
  int small_part_px = 30;              // organs with fewer visible pixels are missed first
  double dilation_share = 0.6;         // share of false positives from dilation (rest: blobs)
  int max_dilation_px = 6;             // farthest a class is dilated (px)
  int blob_radius_px = 20;             // blobs of a class lie within this distance of it (px)
  double frame_jitter = 0.1;           // relative std of each frame's error budgets
  double confidence_correct = 0.95;    // probability on correct pixels away from boundaries
  double confidence_boundary_drop = 0.35;  // its drop on a predicted boundary
  double confidence_wrong = 0.55;      // mean probability on wrong pixels
  double confidence_noise = 0.05;      // std of the probability's per-pixel noise
  // Secondary classes predicted (names of SecondaryClassNames()); the rest never.
  std::vector<std::string> secondary_classes = {"wound", "dry", "bud"};
  // Per secondary class: share of its true pixels predicted.
  std::vector<double> secondary_recall = {1.0, 1.0, 1.0};

  // The parameters of a preset; InputError naming it and the valid ones.
  static SegmentationParams FromPreset(const std::string& name);
  // Config loading calls this before reading the block's other keys.
  void ApplyPreset(const std::string& name) { *this = FromPreset(name); }

  template <class A>
  void Visit(A& a) {
    Choices presets{};
    presets.values = SegmentationPresetNames();
    a("preset", preset, "segmentation preset; fills every other segmentation field", presets);
    a("classes", classes, "scored classes; others are predicted background");
    a("recall", recall, "per class: share of its pixels predicted right", Range{0.0, 1.0});
    a("false_positive_ratio", false_positive_ratio,
      "per class: pixels wrongly predicted as it per true pixel", Range{0.0, 10.0});
    a("confusion", confusion, "'from>to share' entries: where missed pixels go");
    a("error_scale", error_scale, "multiplier of every error", Range{0.0, 10.0});
    a("boundary_weight", boundary_weight, "miss ranking weight: class boundary", Range{0.0, 100.0});
    a("patch_weight", patch_weight, "miss ranking weight: coherent patches", Range{0.0, 100.0});
    a("organ_weight", organ_weight, "miss ranking weight: per-organ bias", Range{0.0, 100.0});
    a("patch_size_m", patch_size_m, "size of error patches and blobs (m)", Range{0.001, 10.0});
    a("small_part_px", small_part_px, "organs with fewer pixels are missed first", Range{0, 100000});
    a("dilation_share", dilation_share, "share of false positives from dilation", Range{0.0, 1.0});
    a("max_dilation_px", max_dilation_px, "largest dilation (px)", Range{0, 50});
    a("blob_radius_px", blob_radius_px, "blobs lie within this distance of their class (px)",
      Range{0, 2000});
    a("frame_jitter", frame_jitter, "relative std of per-frame error budgets", Range{0.0, 1.0});
    a("confidence_correct", confidence_correct, "probability on correct pixels", Range{0.0, 1.0});
    a("confidence_boundary_drop", confidence_boundary_drop,
      "probability drop on predicted boundaries", Range{0.0, 1.0});
    a("confidence_wrong", confidence_wrong, "mean probability on wrong pixels", Range{0.0, 1.0});
    a("confidence_noise", confidence_noise, "std of per-pixel probability noise", Range{0.0, 1.0});
    a("secondary_classes", secondary_classes,
      "secondary classes predicted (wound, dry, bud); others never");
    a("secondary_recall", secondary_recall, "per secondary class: share of its pixels predicted",
      Range{0.0, 1.0});
  }
  // Cross-field checks (list lengths, class names, confusion entries, the
  // secondary lists), InputError naming the field and the entry.
  void Validate() const;
};

// The secondary class names, in the order of their SecondaryFlag bits:
// "wound", "dry", "bud".
const std::vector<std::string>& SecondaryClassNames();

// Applies one SegmentationParams. `seed` fixes the world-anchored fields and
// the per-organ biases for a whole episode (so that views agree); the Rng of
// each Apply call drives the per-frame jitter. Holds scratch buffers: one
// instance per thread.
class SegmentationErrorModel {
 public:
  SegmentationErrorModel(const SegmentationParams& params, uint64_t seed);

  // Predicted classes and confidence of the view X_WC of `truth` (rendered
  // with `camera`; its true depth anchors the fields in the world).
  void Apply(const RenderedFrame& truth, const CameraIntrinsics& camera, const Pose& X_WC,
             Rng& rng, LabelImage* segmentation, ConfidenceImage* confidence);
  // Predicted secondary flags of the same view from its true flags
  // (LabelTrueSecondary) and the predicted classes Apply gave. `rng` drives
  // the per-frame jitter: give it a stream of its own.
  void ApplySecondary(const RenderedFrame& truth, const LabelImage& true_secondary,
                      const LabelImage& segmentation, const CameraIntrinsics& camera, const Pose& X_WC,
                      Rng& rng, LabelImage* secondary);

 private:
  struct Route {
    int from, to;  // class indices
    double share;
  };
  void Resize(size_t n);
  void DistanceToBoundary(const std::vector<int8_t>& labels, int w, int h, bool with_adjacent);
  template <bool kAdjacent>
  void ChamferSweeps(int w, int h);
  void MissRanking(const RenderedFrame& truth, const CameraIntrinsics& camera, const Pose& X_WC);
  void FalsePositiveField(const RenderedFrame& truth, const CameraIntrinsics& camera,
                          const Pose& X_WC);

  SegmentationParams params_;
  uint64_t seed_;
  bool perfect_ = false;
  int num_ = 0;                      // scored classes
  std::vector<uint8_t> ids_;         // class id of each index
  int8_t index_of_[256];             // class id -> index, -1 for background
  std::vector<double> recall_, fpr_; // scaled by error_scale
  std::vector<Route> routes_;
  std::vector<uint8_t> secondary_flag_;      // SecondaryFlag of each listed secondary class
  std::vector<double> secondary_recall_;     // scaled by error_scale
  std::vector<int64_t> routed_;     // this frame's pixel count per route
  // Scratch, sized to the image once.
  std::vector<int8_t> label_;        // true index, -1 background
  std::vector<uint8_t> pred_;        // predicted class id
  std::vector<uint8_t> wrong_;       // 1 where pred differs from truth
  std::vector<uint16_t> dist_;       // chamfer distance to a boundary (1/3 px)
  std::vector<int8_t> adjacent_;     // nearest scored class across the boundary
  std::vector<float> patch_, route_; // world-anchored fields on scored pixels
  std::vector<float> blob_grid_;     // false-positive field on a coarse grid
  std::vector<uint64_t> keys_;       // selection keys
  std::vector<uint32_t> near_;       // background pixels near a scored class
  std::vector<uint32_t> organ_pixels_;  // visible pixels per instance id
  std::vector<int8_t> pred_index_;   // predicted index, for the confidence boundary
};

}  // namespace pb::sim
