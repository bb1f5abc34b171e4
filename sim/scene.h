// A renderable scene: primitives tagged with their semantic class and the
// instance id (true organ id + 1, 0 for non-plant objects).
#pragma once

#include <cstdint>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "plants/plant_model.h"
#include "sim/secondary_labels.h"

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
  // The target's true secondary labels by instance id (wounds, dry wood,
  // buds); empty for a scene without a target plant.
  SecondaryTruth secondary;
};

struct SceneParams {
  bool ground = true;        // a ground plane at z = 0
  double ground_size = 6.0;  // m, side of the square ground
  bool trellis = true;       // the plant's wires along the row, its posts and pot
  double row_length = 3.0;   // m of row drawn (wires), centred on the target, at least over the neighbours
  // Other vines around the target. Vines beside it in its row carry cuts of
  // their own within the cameras' range, which scoring against the target's
  // truth counts as false; so the default puts neighbours only in the rows
  // behind and in front (beyond the pipeline's depth range).
  int neighbours_in_row = 0;   // vines on each side of the target in its row
  int neighbour_rows = 1;      // rows on each side of the target's row
  int neighbour_row_vines = 1;  // vines on each side of the centre of each neighbour row

  template <class A>
  void Visit(A& a) {
    a("ground", ground, "add a ground plane at z = 0");
    a("ground_size", ground_size, "side of the square ground (m)", Range{0.5, 100.0});
    a("trellis", trellis, "add the plant's trellis: wires, posts, pot");
    a("row_length", row_length, "length of the row's wires (m)", Range{0.1, 100.0});
    a("neighbours_in_row", neighbours_in_row, "neighbouring vines on each side in the row", Range{0, 10});
    a("neighbour_rows", neighbour_rows, "neighbouring rows on each side", Range{0, 5});
    a("neighbour_row_vines", neighbour_row_vines, "vines on each side of the centre of a neighbouring row",
      Range{0, 10});
  }
};

// A neighbouring plant, already moved to its place (plants::Translated).
using Neighbours = std::vector<plants::PlantModel>;

// Where the neighbours stand: the vine spacing along the row (x) and the row
// spacing across it (y) of the target's trellis, row by row from -y, then
// along each row from -x; the target's own place is left out. None when the
// target has no trellis.
std::vector<Vec3> NeighbourOffsets(const SceneParams& params, const plants::PlantModel& target);

// Turns plants into primitives and adds the trellis and the ground: tubular
// organs become tubes, count nodes a sphere plus a bud sphere, basal buds a
// small sphere labelled as their cane (too small for a network to call a
// node). The target's primitives carry instance organ id + 1, the
// neighbours' 0. The trellis of the target runs along the whole row (and the
// neighbour rows): its wires, posts between vines, a pot per potted vine.
// The ground is centred on the target's footprint. Scene::secondary is the
// target's MakeSecondaryTruth.
Scene AssembleScene(const SceneParams& params, const plants::PlantModel& plant,
                    const Neighbours& neighbours = {});

}  // namespace pb::sim
