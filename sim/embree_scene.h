// The scene in Embree's BVH, built once per renderer: tubes as round linear
// curves, spheres as points, meshes as one triangle geometry, and the
// labels and shapes of every primitive for the renderer's other stages.
// Embree's headers stay in embree_scene.cc and renderer.cc.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/geometry.h"
#include "sim/scene.h"

struct RTCRayHit16;  // embree3/rtcore_ray.h

namespace pb::sim::render {

enum class Shape : uint8_t { kTube, kSphere, kMesh };

// Labels of every primitive of one Embree geometry, indexed by primID, and
// for tubes and spheres their shape: segment ends (a, b) and larger radius,
// or centre (a) and radius. Thin tests and wood grain use them.
struct PrimitiveSet {
  Shape shape = Shape::kMesh;
  std::vector<uint8_t> cls;
  std::vector<uint16_t> instance;
  std::vector<Vec3f> a, b;
  std::vector<float> radius;
  std::vector<float> inv_length2;  // tubes: 1 / |b - a|^2, 0 for a zero-length segment
};

class EmbreeScene {
 public:
  explicit EmbreeScene(const Scene& scene);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // By geomID.
  const std::vector<PrimitiveSet>& geometries() const { return geometries_; }

  // Intersects the lanes of `packet` whose `valid` entry is -1, as coherent
  // rays; `valid` is 16 ints, 64-byte aligned.
  void Intersect16(const int* valid, RTCRayHit16& packet) const;

 private:
  struct Embree;  // the device and the scene
  std::unique_ptr<Embree> embree_;
  std::vector<PrimitiveSet> geometries_;
};

}  // namespace pb::sim::render
