// Multi-view labels of Vid2Cuts (vid2cuts-grapevine-ar sec. IV-C2, steps
// 1-4): each point of a fused cloud takes the most commonly predicted class
// over the keyframes in which it is visible, instead of the label of its
// most confident observation (voxel_fusion.h).
//
// The paper finds the visible points of a view with hidden-point removal
// (Katz et al.) on its MVS cloud, since a monocular video has no depth. We
// have each keyframe's depth image, so visibility is tested against it
// directly: a point votes in a keyframe when it lies in front of the camera
// (z > 0), projects inside the image (nearest pixel, centres at integer
// coordinates), that pixel has depth and a valid label (not 255), and the
// depth there is within depth_tolerance of the point's depth. Nearer depth
// means the point is occluded; farther depth means the point floats in
// front of what the camera saw (noise, or a pose error): neither votes.
//
// Decisions where the paper is silent:
//  - Every predicted class votes, background included: the most common
//    prediction is the paper's rule, and a point most keyframes call
//    background is likely a segmentation bleed of the fused cloud.
//  - Ties: the point's fused class if it is among the tied classes (it
//    already summarises every frame, keyframe or not), else the lowest
//    class id.
//  - A point visible in no keyframe keeps its fused class and probability.
//    A voted point's prob becomes the winning share of its votes (the
//    multi-view estimate of its class probability), and node_prob follows
//    it as SemanticPoint defines (prob where the class is node, else 0).
//  - Secondary labels (cut wounds, dry wood, buds: SecondaryFlag bits) are
//    voted flag by flag over the same keyframes: a voted point has a flag
//    when at least half of the keyframes in which it is visible show it at
//    its pixel (a tie sets it: the flags are rare, and a network misses
//    them far more often than it invents them). A keyframe without a
//    secondary image shows no flags. An unvoted point keeps its fused flags.
#pragma once

#include <cstdint>
#include <vector>

#include "core/config.h"
#include "core/semantic_cloud.h"
#include "core/sensor_stream.h"

namespace pb::pipeline {

struct MultiviewLabelParams {
  // Largest difference between a keyframe's depth at the point's pixel and
  // the point's depth for the point to count as seen (m). Above the depth
  // noise of the cameras at plant distance (REFERENCE.md section 2: a few
  // mm at 0.3-0.6 m) and below the gap between a cane and what it hides.
  double depth_tolerance = 0.01;

  template <class A>
  void Visit(A& a) {
    a("depth_tolerance", depth_tolerance,
      "visibility: largest keyframe depth difference from the point's depth (m)", Range{0.0001, 1.0});
  }
};

struct MultiviewLabels {
  SemanticCloud cloud;           // the input with its voted classes
  std::vector<uint16_t> votes;   // per point: keyframes in which it is visible
  std::vector<uint16_t> winner;  // per point: votes for the class it took (0 if unvoted)
};

// `keyframes`: indices into stream.frames; `X_WC`: the pose of each frame of
// the stream (the reported ones, or the pipeline's registered poses).
// Throws InputError when a keyframe index is out of range or a keyframe's
// depth, segmentation or (when present) secondary image is not of the
// camera's size.
MultiviewLabels VoteMultiviewLabels(const SemanticCloud& cloud, const SensorStream& stream,
                                    const std::vector<int>& keyframes, const std::vector<Pose>& X_WC,
                                    const MultiviewLabelParams& params);

}  // namespace pb::pipeline
