// A renderable scene: primitives tagged with their semantic class and the
// instance id (true organ id + 1, 0 for non-plant objects).
#pragma once

#include <cstdint>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "plants/plant_model.h"

namespace pb::sim {

// A chain of round cone segments through [x, y, z, radius] points.
struct Tube {
  std::vector<Eigen::Vector4f> points;
  uint8_t cls = 0;
  uint16_t instance = 0;
};

struct Sphere {
  Vec3f center = Vec3f::Zero();
  float radius = 0.0f;
  uint8_t cls = 0;
  uint16_t instance = 0;
};

struct Mesh {
  std::vector<Vec3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  uint8_t cls = 0;
  uint16_t instance = 0;
};

struct Scene {
  std::vector<Tube> tubes;
  std::vector<Sphere> spheres;
  std::vector<Mesh> meshes;
};

struct SceneParams {
  bool ground = true;             // a ground plane at z = 0
  double ground_size = 6.0;       // m, side of the square ground
  bool cordon_wire = true;        // a trellis wire just under the cordon arms
  double wire_diameter = 0.0025;  // m
  double wire_length = 3.0;       // m, centred on the vine

  template <class A>
  void Visit(A& a) {
    a("ground", ground, "add a ground plane at z = 0");
    a("ground_size", ground_size, "side of the square ground (m)", Range{0.5, 100.0});
    a("cordon_wire", cordon_wire, "add the cordon wire under the cordon arms");
    a("wire_diameter", wire_diameter, "wire diameter (m)", Range{0.0005, 0.01});
    a("wire_length", wire_length, "wire length (m)", Range{0.1, 50.0});
  }
};

// Turns a plant into primitives and adds the trellis and the ground: tubular
// organs become tubes, nodes a sphere plus a bud sphere (instance organ id + 1);
// the cordon wire runs along x under the lowest near-horizontal stretch of the
// cordon arms; wire and ground are centred on the plant's footprint.
Scene AssembleScene(const SceneParams& params, const plants::PlantModel& plant);

}  // namespace pb::sim
