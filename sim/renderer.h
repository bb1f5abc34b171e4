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
  // Labels and colour show the nearest surface on the ray even where its
  // depth is out of the sensor's range (as a real RGB image would).
  LabelImage semantic;     // true class ids, background where the ray hits nothing
  InstanceImage instance;  // true organ id + 1, 0 for non-plant objects and misses
  RgbImage rgb;            // Lambert-shaded albedo under a fixed sun; sky colour for misses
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
  // The same into `frame`, reusing its buffers: for callers that render many
  // views and keep none (fresh 3 MB images cost page faults every frame).
  void Render(const Pose& X_WC, const CameraIntrinsics& camera, RenderedFrame* frame) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pb::sim
