// Depth error models of real RGB-D sensors (REFERENCE.md section 2), applied
// to a rendered frame: exact depth in, what the sensor would report out.
//
// Models:
//  - ideal: the rendered depth unchanged.
//  - stereo (RealSense D4xx): Gaussian noise on the disparity d = f B / z with
//    standard deviation `subpixel_px`, so that the depth error has the RMS of
//    the Intel tuning guide, z^2 s / (f B), as its standard deviation;
//    disparity quantisation; occlusion holes; thin-structure dropout; edge
//    speckle; min-Z from the camera's min_depth.
//  - tof (L515): noise on the range along the ray, sigma(r) = tof_sigma_m +
//    tof_sigma_per_m * r (a line through the datasheet's ~5 mm at 1 m and
//    ~14 mm at 9 m); flying pixels at depth discontinuities, placed between
//    the foreground and the background range; min range.
//  - kinect_nguyen (Kinect v1, Nguyen, Izadi, Lovell 2012): lateral noise
//    sigma_L = 0.8 + 0.035 theta / (pi/2 - theta) px (theta the incidence
//    angle from the depth image's normals) as a resampling shift; axial noise
//    sigma_z = 0.0012 + 0.0019 (z - 0.4)^2 m; disparity quantisation (1/8 px);
//    projector shadows; dot-pattern dropout of thin parts.
//
// Occlusion side. The depth image is that of the reference (left) imager at
// the optical origin; the second imager (or projector) sits at +x, `baseline_m`
// to the right. A background point is lost when the ray from +x to it passes
// through a nearer object; that happens for background seen just to the LEFT
// (smaller u) of a foreground object's left edge, in a band f B (1/z_fg -
// 1/z_bg) px wide. The image's left columns with u < d are not seen by the
// second imager either (the RealSense "left invalid band").
//
// Every draw comes from the Rng passed to Apply: same seed, same image.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/config.h"
#include "core/image.h"
#include "core/rng.h"
#include "sim/renderer.h"

namespace pb::sim {

struct DepthNoiseParams {
  std::string model = "ideal";       // ideal | stereo | tof | kinect_nguyen
  double baseline_m = 0.05;          // stereo/kinect: second imager or projector at +x (m)
  double subpixel_px = 0.08;         // stereo: disparity noise std s (px); 0.05 good texture, 0.08 typical
  double disparity_step_px = 1.0 / 32.0;  // stereo/kinect: disparity quantisation (px); 0 = none
  int correlation_px = 0;            // radius of the window correlating neighbouring pixels' noise; 0 = independent
  double noise_scale = 1.0;          // multiplies every random noise std (sweeps of noise level)
  bool occlusion_holes = true;       // stereo/kinect: no depth where the second imager/projector cannot see
  bool thin_dropout = true;          // stereo/kinect/tof: thin organs lose depth
  double thin_full_px = 1.0;         // an organ this wide (px) or narrower always drops out
  double thin_none_px = 4.0;         // an organ this wide (px) or wider never does
  double thin_patch_px = 8.0;        // size of the coherent dropout patches along an organ (px)
  double edge_jump = 0.03;           // relative depth jump between neighbours that marks an edge
  double edge_hole_prob = 0.2;       // stereo/kinect: chance that an edge pixel has no depth
  double edge_noise_px = 0.3;        // stereo: extra disparity noise std on edge pixels (px)
  double tof_sigma_m = 0.0039;       // tof: range noise std at zero range (m)
  double tof_sigma_per_m = 0.001125; // tof: growth of the range noise std per metre of range
  double flying_pixel_prob = 0.5;    // tof: chance that an edge pixel mixes foreground and background
  double depth_unit_m = 0.0;         // output quantisation of depth (m); 0 = none

  template <class A>
  void Visit(A& a) {
    a("model", model, "depth error model", Choices{"ideal", "stereo", "tof", "kinect_nguyen"});
    a("baseline_m", baseline_m, "stereo baseline / projector offset along +x (m)", Range{0.001, 1.0});
    a("subpixel_px", subpixel_px, "stereo disparity noise std, the RMS formula's s (px)", Range{0.0, 2.0});
    a("disparity_step_px", disparity_step_px, "disparity quantisation (px), 0 = none", Range{0.0, 1.0});
    a("correlation_px", correlation_px, "radius correlating neighbouring pixels' noise (px)", Range{0, 16});
    a("noise_scale", noise_scale, "multiplier of every noise std", Range{0.0, 100.0});
    a("occlusion_holes", occlusion_holes, "holes where the second imager/projector is occluded");
    a("thin_dropout", thin_dropout, "thin organs lose their depth");
    a("thin_full_px", thin_full_px, "width (px) at or below which an organ always drops out", Range{0.0, 50.0});
    a("thin_none_px", thin_none_px, "width (px) at or above which an organ never drops out", Range{0.0, 100.0});
    a("thin_patch_px", thin_patch_px, "size of coherent dropout patches (px)", Range{1.0, 200.0});
    a("edge_jump", edge_jump, "relative depth jump that marks an edge", Range{0.001, 10.0});
    a("edge_hole_prob", edge_hole_prob, "chance an edge pixel has no depth", Range{0.0, 1.0});
    a("edge_noise_px", edge_noise_px, "extra disparity noise std on edge pixels (px)", Range{0.0, 10.0});
    a("tof_sigma_m", tof_sigma_m, "ToF range noise std at zero range (m)", Range{0.0, 1.0});
    a("tof_sigma_per_m", tof_sigma_per_m, "ToF range noise std growth per metre", Range{0.0, 1.0});
    a("flying_pixel_prob", flying_pixel_prob, "chance a ToF edge pixel is a flying pixel", Range{0.0, 1.0});
    a("depth_unit_m", depth_unit_m, "output depth quantisation (m), 0 = none", Range{0.0, 0.1});
  }
  // Cross-field checks, InputError naming the fields.
  void Validate() const;
};

// Applies one DepthNoiseParams to frames of one camera. Holds scratch
// buffers, so it allocates once and not per frame or pixel; one instance per
// thread.
class DepthNoiseModel {
 public:
  DepthNoiseModel(const DepthNoiseParams& params, const CameraIntrinsics& camera);

  // Writes the sensed depth of `truth` (its depth, semantic and instance
  // images) into `depth`, drawing from `rng`. `depth` must not alias
  // truth.depth.
  void Apply(const RenderedFrame& truth, Rng& rng, DepthImage* depth);

  const DepthNoiseParams& params() const { return params_; }

 private:
  void FillNoise(Rng& rng);
  void MarkEdges(const DepthImage& z);
  void Stereo(const DepthImage& z, Rng& rng, DepthImage& out);
  void TimeOfFlight(const DepthImage& z, Rng& rng, DepthImage& out);
  void Kinect(const DepthImage& z, Rng& rng, DepthImage& out);
  void OcclusionHoles(const DepthImage& z, DepthImage& out) const;
  void ThinDropout(const RenderedFrame& truth, Rng& rng, DepthImage& out);
  void Finish(DepthImage& out) const;

  DepthNoiseParams params_;
  CameraIntrinsics camera_;
  int model_ = 0;
  // Scratch, sized to the image once.
  std::vector<float> noise_;     // unit normal per pixel (correlated if asked)
  std::vector<float> blur_;      // box-filter scratch
  std::vector<float> inv_h_;     // 1 / sqrt(horizontal window size) per column
  std::vector<float> ray_x_, ray_y_;  // camera ray (x, y, 1) per column and row
  std::vector<float> other_z_;   // depth across the strongest edge, 0 = not an edge
  std::vector<uint32_t> key_;    // organ and class of each pixel, 0 = a miss
  std::vector<uint16_t> run_h_, run_v_;  // run lengths of one organ through each pixel
  std::vector<float> lattice_;   // coarse Gaussian lattice of the dropout field
  std::array<float, 1024> lateral_px_{};  // kinect: lateral sigma (px) by cos(incidence)
};

}  // namespace pb::sim
