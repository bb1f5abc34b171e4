// The renderer behind datasets and experiments, chosen by `renderer.engine`:
// - embree (default): ray casting with sub-pixel samples at thin structures
//   and textured RGB (sim/renderer.h);
// - mujoco: MuJoCo 2.2.2 through OSMesa (sim/mujoco_renderer.h), the
//   independent cross-check: one sample per pixel, so canes under a pixel
//   wide break up; flat albedo RGB; 1.7-2.6 times slower per frame
//   (bench_mujoco).
// Both write the same RenderedFrame, so every sensor model and the pipeline
// run unchanged on either.
#pragma once

#include <memory>
#include <string>

#include "core/camera.h"
#include "core/config.h"
#include "core/geometry.h"
#include "sim/mujoco_renderer.h"
#include "sim/renderer.h"
#include "sim/scene.h"

namespace pb::sim {

struct RendererParams {
  std::string engine = "embree";  // embree | mujoco
  EmbreeRendererParams embree;    // keys at this level: supersample, thin_px, texture
  MujocoRendererParams mujoco;

  template <class A>
  void Visit(A& a) {
    a("engine", engine, "embree (supersampled labels, textured RGB) or mujoco (MuJoCo/OSMesa cross-check)",
      Choices{"embree", "mujoco"});
    embree.Visit(a);
    a("mujoco", mujoco, "MuJoCo tessellation (engine: mujoco)");
  }
  // Throws InputError naming the field.
  void Validate() const;
};

class SceneRenderer {
 public:
  // MuJoCo needs square pixels (fx = fy): InputError otherwise.
  SceneRenderer(const Scene& scene, const CameraIntrinsics& camera, const RendererParams& params);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // The view of camera X_WC, into `frame` (buffers reused). Not thread-safe
  // with the mujoco engine.
  void Render(const Pose& X_WC, RenderedFrame* frame);
  RenderedFrame Render(const Pose& X_WC);
  const CameraIntrinsics& camera() const { return camera_; }

 private:
  CameraIntrinsics camera_;
  std::unique_ptr<EmbreeRenderer> embree_;
  std::unique_ptr<MujocoRenderer> mujoco_;
};

}  // namespace pb::sim
