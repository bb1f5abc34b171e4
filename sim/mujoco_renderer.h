// MuJoCo 2.2.2 renderer, headless through OSMesa: the independent cross-check
// of the Embree renderer (and a second RGB source). The scene becomes
// generated MJCF; MuJoCo, OpenGL and OSMesa stay inside mujoco_renderer.cc.
#pragma once

#include <memory>
#include <string>

#include "core/camera.h"
#include "core/geometry.h"
#include "sim/renderer.h"
#include "sim/scene.h"

namespace pb::sim {

// How scene primitives become MuJoCo geoms (one geom per primitive piece, so
// that segmentation ids map back to a class and an instance):
// - tubes become capsules. MuJoCo has no round cone: a run of nearly
//   collinear segments with nearly equal radii becomes one capsule of the
//   mid-range radius, and a segment that tapers by more than max_radius_step
//   is cut into pieces with linearly interpolated radii (the union of such
//   capsules converges to the swept sphere Embree renders; at most 256
//   pieces per segment). The surface moves by about
//   max_axis_error + max(max_radius_step, taper / 256) / 2;
// - a sphere is a sphere geom, a mesh a mesh asset (no convex hull: flat
//   meshes such as the ground have none).
// MuJoCo tessellates every capsule and sphere alike (numslices around the
// axis, numstacks pole to pole), and a facet lies up to r (1 - cos(pi / n))
// inside the true surface: 1.4 mm on a 40 mm trellis post with 12 slices.
// So the slices follow the thickest tube or sphere and the stacks the
// thickest sphere (capsule end caps are exempt: stacks also subdivide every
// capsule's side, which would multiply the cost).
struct MujocoRendererParams {
  double max_axis_error = 5e-5;   // m, farthest a skeleton point may lie off its capsule's axis
  double max_radius_step = 1e-4;  // m, largest radius spread within one capsule
  double max_facet_sag = 5e-4;    // m, deepest a facet may lie inside the surface
  int min_slices = 12;            // fewest facets around capsules and spheres
  int min_stacks = 6;             // fewest facets pole to pole (even)

  template <class A>
  void Visit(A& a) {
    a("max_axis_error", max_axis_error, "farthest a skeleton point may lie off its capsule's axis (m)",
      Range{0.0, 0.01});
    a("max_radius_step", max_radius_step, "largest radius spread within one capsule (m)", Range{1e-6, 0.01});
    a("max_facet_sag", max_facet_sag, "deepest a facet may lie inside the surface (m)", Range{1e-6, 0.01});
    a("min_slices", min_slices, "fewest facets around capsules and spheres", Range{3, 128});
    a("min_stacks", min_stacks, "fewest facets pole to pole (even)", Range{2, 64});
  }
  // Throws InputError naming the field.
  void Validate() const;
};

class MujocoRenderer {
 public:
  // Images have the size and projection of `camera`. MuJoCo has a single
  // field of view (fx must equal fy: InputError otherwise); an off-centre
  // principal point is honoured by shifting the frustum.
  MujocoRenderer(const Scene& scene, const CameraIntrinsics& camera,
                 const MujocoRendererParams& params = {});
  ~MujocoRenderer();
  MujocoRenderer(const MujocoRenderer&) = delete;
  MujocoRenderer& operator=(const MujocoRenderer&) = delete;

  // Renders the view of camera X_WC: depth (optical z) and labels from an
  // id-colour segmentation pass, RGB from a lit pass (the albedos, sun and
  // mean sky light of sim/appearance.h; the plain sky where nothing is hit),
  // comparable with the Embree renderer's RGB without texture. Not
  // thread-safe: one OpenGL context per renderer, made current on the
  // calling thread for each render.
  RenderedFrame Render(const Pose& X_WC);
  // The same into `frame`, reusing its buffers.
  void Render(const Pose& X_WC, RenderedFrame* frame);

  int num_geoms() const;   // MuJoCo geoms made from the scene
  int num_slices() const;  // tessellation chosen for the scene
  int num_stacks() const;
  const std::string& mjcf() const;  // the generated model, for inspection

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pb::sim
