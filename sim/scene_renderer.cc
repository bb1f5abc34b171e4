#include "sim/scene_renderer.h"

#include "core/error.h"

namespace pb::sim {

void RendererParams::Validate() const {
  if (engine != "embree" && engine != "mujoco")
    throw InputError("renderer.engine = '" + engine + "': must be embree or mujoco");
  embree.Validate();
  mujoco.Validate();
}

SceneRenderer::SceneRenderer(const Scene& scene, const CameraIntrinsics& camera, const RendererParams& params)
    : camera_(camera) {
  params.Validate();
  if (params.engine == "mujoco") {
    mujoco_ = std::make_unique<MujocoRenderer>(scene, camera, params.mujoco);
  } else {
    embree_ = std::make_unique<EmbreeRenderer>(scene, params.embree);
  }
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::Render(const Pose& X_WC, RenderedFrame* frame) {
  if (mujoco_) {
    mujoco_->Render(X_WC, frame);
  } else {
    embree_->Render(X_WC, camera_, frame);
  }
}

RenderedFrame SceneRenderer::Render(const Pose& X_WC) {
  RenderedFrame frame;
  Render(X_WC, &frame);
  return frame;
}

}  // namespace pb::sim
