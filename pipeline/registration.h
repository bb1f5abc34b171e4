// The registration stage: turns the poses a robot reports for its frames
// into the poses the pipeline places them with, and says which frames are
// used. It sees every frame before fusion starts, so a method that needs
// the whole scan (a pose graph) fits the same slot as one that works frame
// by frame.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "core/sensor_stream.h"
#include "pipeline/backproject.h"
#include "pipeline/pose_graph.h"

namespace pb::pipeline {

struct RegistrationParams {
  // none: every frame at its reported pose. frame_to_frame: the pepper
  // paper's refinement, each frame's cloud aligned by ICP to the last used
  // frame's, starting from the reported relative motion. pose_graph: VINUM,
  // the same alignments with their gates plus loop closures between kept
  // frames, optimised as a pose graph.
  std::string method = "none";
  // Which points ICP aligns: plant (the plant classes, as VINUM masks the
  // depth by the segmentation) or all (every pixel with valid depth).
  std::string points = "plant";
  // m; clouds are averaged per voxel before ICP. 3 mm: on the pepper_lab
  // and vinum_scan15_d405 scans 2, 3 and 4 mm left the same trajectory
  // error (0.33 mm ATE on the benchmark scan), and 3 mm costs half of 2.
  double voxel_size = 0.003;
  double max_correspondence_distance = 0.005;  // m; farther point pairs are not matched
  int max_iterations = 30;                     // ICP iterations per frame
  // Most points of a frame's reduced cloud that ICP moves and that its
  // fitness is measured on (a stride sample; 0: all). The frame keeps all
  // of them as a target. 1000 estimates a 50 % fitness within about 1.6 %
  // (one standard error).
  int sample_points = 1000;
  std::string objective = "point_to_plane";    // what ICP minimises
  double normal_radius = 0.006;                // m; neighbourhood of a point-to-plane normal
  // Share of the source points with a target point within
  // max_correspondence_distance after alignment, as the papers define
  // fitness (not PCL's getFitnessScore, a mean squared distance).
  double fitness_threshold = 0.5;
  double max_correction_m = 0.05;    // m; a larger ICP correction of the reported motion is rejected
  double max_correction_deg = 10.0;  // deg; ... and a larger turn
  // A frame whose reported camera is farther than this from the last used
  // frame's starts a new scan at its reported pose (a robot moving on to
  // the next pruning region; VINUM registers each region's scan alone).
  double new_scan_distance_m = 0.3;
  // pose_graph: a kept frame is also aligned to up to this many earlier
  // kept frames of its scan, the nearest whose cameras are within the
  // distance (loop closures).
  int loop_closure_window = 4;
  double loop_closure_distance_m = 0.15;
  double edge_sigma_m = 0.001;    // m; standard deviation of an ICP edge's translation
  double edge_sigma_deg = 0.2;    // deg; ... and of its rotation
  PoseGraphParams pose_graph;

  template <class A>
  void Visit(A& a) {
    a("method", method,
      "pose registration of the frames: none (the reported poses as they are) or frame_to_frame "
      "(ICP of each frame to the last used one) or pose_graph (those alignments with loop closures, optimised)",
      Choices{"none", "frame_to_frame", "pose_graph"});
    a("points", points, "ICP (frame_to_frame, pose_graph): the points aligned: plant classes or all valid depth",
      Choices{"plant", "all"});
    a("voxel_size", voxel_size, "ICP (frame_to_frame, pose_graph): voxel edge the clouds are reduced to before ICP (m)",
      Range{0.0002, 0.05});
    a("max_correspondence_distance", max_correspondence_distance,
      "ICP (frame_to_frame, pose_graph): farthest point pair ICP matches (m)", Range{0.0002, 0.2});
    a("max_iterations", max_iterations, "ICP (frame_to_frame, pose_graph): ICP iterations per frame", Range{1, 1000});
    a("sample_points", sample_points,
      "ICP (frame_to_frame, pose_graph): most points of a frame ICP moves and measures the fitness on "
      "(an even sample; 0 = all)",
      Range{0, 10000000});
    a("objective", objective, "ICP (frame_to_frame, pose_graph): ICP objective", Choices{"point_to_point", "point_to_plane", "gicp"});
    a("normal_radius", normal_radius, "ICP (frame_to_frame, pose_graph): radius of the point-to-plane normals (m)",
      Range{0.0005, 0.1});
    a("fitness_threshold", fitness_threshold,
      "ICP (frame_to_frame, pose_graph): least share of a frame's points matched after ICP, else not matched", Range{0.0, 1.0});
    a("max_correction_m", max_correction_m,
      "ICP (frame_to_frame, pose_graph): largest ICP correction of the reported motion (m), else discarded", Range{0.0, 1.0});
    a("max_correction_deg", max_correction_deg,
      "ICP (frame_to_frame, pose_graph): largest ICP correction of the reported turn (deg), else discarded", Range{0.0, 180.0});
    a("new_scan_distance_m", new_scan_distance_m,
      "ICP (frame_to_frame, pose_graph): a reported camera move from the last used frame beyond which "
      "a new scan starts at the reported pose (m)",
      Range{0.0, 100.0});
    a("loop_closure_window", loop_closure_window,
      "pose_graph: most earlier kept frames of its scan a kept frame is also aligned to, the nearest "
      "within loop_closure_distance_m (loop closures)",
      Range{0, 1000});
    a("loop_closure_distance_m", loop_closure_distance_m,
      "pose_graph: farthest camera distance of a loop-closure pair (m)", Range{0.0, 10.0});
    a("edge_sigma_m", edge_sigma_m, "pose_graph: translation standard deviation of an ICP edge (m)",
      Range{1e-5, 1.0});
    a("edge_sigma_deg", edge_sigma_deg, "pose_graph: rotation standard deviation of an ICP edge (deg)",
      Range{1e-4, 90.0});
    a("pose_graph", pose_graph, "pose_graph: the optimiser");
  }
  void Validate() const;
};

// What became of a frame.
enum class FrameUse {
  kUsed,        // fused at its registered pose
  kNoDepth,     // nothing to back-project
  kNotMatched,  // registration found no alignment (not fused)
  kDiscarded,   // the alignment was rejected (not fused)
  kNotKeyframe, // registered, but only keyframes are fused (pipeline.frames keyframes)
};
std::string_view FrameUseName(FrameUse u);  // "used", "no_depth", "not_matched", "discarded", "not_keyframe"

struct Registration {
  std::vector<Pose> X_WC;     // per frame, the pose the pipeline uses
  std::vector<FrameUse> use;  // per frame
};

// Back-projects frame k in its camera frame, as the pipeline does before
// fusing it; registration methods that align clouds call it.
using CameraCloudOf = std::function<CameraCloud(size_t k)>;

Registration RegisterFrames(const SensorStream& stream, const CameraCloudOf& cloud_of,
                            const RegistrationParams& params);

}  // namespace pb::pipeline
