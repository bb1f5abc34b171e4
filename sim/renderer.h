// Embree ray-casting renderer: depth, semantic and instance images and a
// shaded RGB image for a pinhole camera. Embree stays inside renderer.cc.
#pragma once

#include <memory>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/image.h"
#include "sim/scene.h"

namespace pb::sim {

struct RenderedFrame {
  DepthImage depth;        // z along the optical axis (m), 0 = no hit or out of range
  LabelImage semantic;     // true class ids
  InstanceImage instance;  // true organ id + 1
  RgbImage rgb;            // shaded colour
};

class EmbreeRenderer {
 public:
  explicit EmbreeRenderer(const Scene& scene);
  ~EmbreeRenderer();
  EmbreeRenderer(const EmbreeRenderer&) = delete;
  EmbreeRenderer& operator=(const EmbreeRenderer&) = delete;

  // Renders the view of camera X_WC. The ray of pixel (u, v) passes through
  // camera.Ray(u, v), so depth back-projects by the TUM convention.
  RenderedFrame Render(const Pose& X_WC, const CameraIntrinsics& camera) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pb::sim
