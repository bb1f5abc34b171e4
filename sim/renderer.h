// Embree ray-casting renderer: depth, semantic and instance images and a
// shaded, textured RGB image for a pinhole camera. Embree stays inside
// renderer.cc and embree_scene.cc.
//
// Sampling. One ray through each pixel centre gives the pixel's depth,
// labels and colour. A tube or sphere whose image is narrower than
// `thin_px` (a cane, petiole or wire a pixel wide or less, a distant bud)
// can pass between centre rays and would break into dashes. So each frame
// projects every such primitive and marks the pixels its image can reach
// (no structure is too thin to be found that way); a marked pixel whose
// centre ray misses every thin structure is also sampled by the other 8
// points of a 3 x 3 grid at -1/3, 0, +1/3 px (over the image, a 1/3 px
// lattice: anything wider than 1/3 px is hit wherever it crosses one of its
// rows or columns).
// - Labels: such a pixel keeps its centre ray's surface unless a thin
//   structure (class and instance) holds the share of it that the pixel
//   holding most of the structure always has: half of min(1, w) of the
//   footprint for a tube w px wide (2 of the 9 samples under 2/3 px, 3
//   under 1 px, 5 beyond), a quarter of min(1, its area) for a sphere. Then
//   the thin structure with the most samples (ties: the nearer) takes the
//   pixel. So a thin organ keeps a connected label along its length, about
//   one pixel wide (or about its own width beyond a pixel), instead of
//   dashes or the background behind it; a bud is not lost. A pixel whose
//   centre ray hits a thin structure keeps it.
// - Depth comes from the same surface: from the thin structure's sample
//   nearest the pixel centre (then the nearest in depth), as the depth of
//   the point on the centre ray closest to that hit. Back-projecting (u, v)
//   then lands on the organ up to the sample's offset across the ray, at
//   most sqrt(2)/3 px (0.45 mm at 0.45 m with a 640 px, 69 deg camera);
//   never a thin organ's label at the background's depth.
// - Colour is the mean of the 9 samples, as a camera integrates the pixel:
//   thin structures fade with their coverage instead of aliasing.
// Everywhere else, including the edges of wide surfaces, the centre ray
// decides; for a straight edge that is the surface covering the larger share
// of the pixel.
//
// Shading. Colour is albedo times the light of a sun and of a sky
// hemisphere (bluish from above, brownish bounce from the ground), without
// shadows. With `texture`, albedo is a procedural pattern per class: bark
// strips and grain stretched along the axis of woody tubes, leaf mottle and
// veins, soil and grass on the ground, speckle and rings on pots; rays that
// hit nothing see a sky with clouds, a band of distant rows at the horizon
// and the ground plane beyond the scene's ground, fading into haze (smooth
// parts interpolated from a coarse grid of directions). The pattern is a
// function of the world point only (and of the tube's axis), so a surface
// point has the same colour from every view and the same scene gives
// byte-identical images; detail finer than about a pixel fades out (as
// optics blur it) instead of aliasing into view-dependent sparkle.
#pragma once

#include <memory>

#include "core/camera.h"
#include "core/config.h"
#include "core/geometry.h"
#include "core/image.h"
#include "sim/scene.h"

namespace pb::sim {

struct RenderedFrame {
  DepthImage depth;        // z along the optical axis (m), 0 = no hit or out of range
  // Labels and colour show the nearest surface on the ray even where its
  // depth is out of the sensor's range (as a real RGB image would).
  LabelImage semantic;     // true class ids, background where the ray hits nothing
  InstanceImage instance;  // true organ id + 1, 0 for non-plant objects and misses
  RgbImage rgb;            // textured albedo under sun and sky; sky, far rows and ground for misses

  // w x h of nothing seen: no depth, background, no instance, black.
  void Reset(int w, int h);
};

// How the Embree renderer samples and shades (see the top of this file).
struct EmbreeRendererParams {
  bool supersample = true;  // 3 x 3 sub-pixel rays where thin tubes and spheres are
  double thin_px = 2.0;     // image diameter (px) under which a tube or sphere is thin
  bool texture = true;      // procedural texture; false: flat per-class albedo

  template <class A>
  void Visit(A& a) {
    a("supersample", supersample, "supersample labels and colour where thin tubes and spheres are");
    a("thin_px", thin_px, "image diameter (px) under which a tube or sphere is thin", Range{0.5, 16.0});
    a("texture", texture, "procedural texture in RGB (false: flat per-class albedo)");
  }
  // Throws InputError naming the field.
  void Validate() const;
};

class EmbreeRenderer {
 public:
  explicit EmbreeRenderer(const Scene& scene, const EmbreeRendererParams& params = {});
  ~EmbreeRenderer();
  EmbreeRenderer(const EmbreeRenderer&) = delete;
  EmbreeRenderer& operator=(const EmbreeRenderer&) = delete;

  // Renders the view of camera X_WC. The ray of pixel (u, v) passes through
  // camera.Ray(u, v), so depth back-projects by the TUM convention.
  RenderedFrame Render(const Pose& X_WC, const CameraIntrinsics& camera) const;
  // The same into `frame`, reusing its buffers: for callers that render many
  // views and keep none (fresh 3 MB images cost page faults every frame).
  void Render(const Pose& X_WC, const CameraIntrinsics& camera, RenderedFrame* frame) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pb::sim
