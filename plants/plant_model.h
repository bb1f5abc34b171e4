// A grown plant: its true organ graph with geometry, pruning regions and
// ground-truth cuts, as written to plant.json (DESIGN.md section 4).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/file_io.h"
#include "core/geometry.h"
#include "plants/agronomy/plant_graph.h"
#include "plants/surface_mesh.h"

namespace pb::plants {

// Bud geometry relative to a count node's swelling radius: the scene draws
// it, the generator keeps canes clear of it.
inline constexpr double kBudRadiusScale = 0.45;
inline constexpr double kBudOffsetScale = 0.9;  // centre offset; the bud pokes out of the node
// A basal bud is a sphere of radius Organ::radius centred this many radii
// off the cane axis toward bud_direction.
inline constexpr double kBasalBudOffsetScale = 1.6;

struct Organ {
  int id = -1;  // index into PlantModel::organs
  SemanticClass cls = SemanticClass::kInvalid;
  int parent = -1;
  double attach_s = 0.0;  // arc length along the parent's skeleton (m)
  // Woody/tubular organs: axis from base to tip with radius, [x, y, z, r].
  std::vector<Eigen::Vector4d> skeleton;
  // Nodes (and other point-like organs): centre, swelling radius, bud.
  Vec3 position = Vec3::Zero();
  double radius = 0.0;
  Vec3 bud_direction = Vec3::Zero();
  int rank = 0;  // nodes: count node number from the base (1 = first), 0 for a basal bud
  // Wood and bud attributes (grapevine); written to plant.json when set.
  int wood_age = 0;     // years: 1 one-year-old cane, 2 two-year-old wood, ...; 0 unset
  bool dry = false;     // dead wood
  bool broken = false;  // a cane snapped along its length
  bool wound = false;   // the organ ends in an old pruning wound
  bool basal = false;   // nodes: a basal bud below the count nodes
  // nodes: "up", "down" or "side" (agronomy::ClassifyBud); pepper fruit-class
  // organs: "flower" for a flower bud (a sphere); empty if unset
  std::string bud;
  // Leaf blades and fruit: their surface; `position` is then the centre and
  // `radius` half the organ's width (fruit) or length (leaf).
  SurfaceMesh mesh;
};

// A pot with soil, standing on the ground: a frustum with a rim, the soil
// surface `soil_depth` below the rim.
struct Pot {
  Vec3 base = Vec3::Zero();  // centre of the pot's bottom
  double top_diameter = 0.0;     // m, outside at the rim
  double bottom_diameter = 0.0;  // m
  double height = 0.0;           // m
  double soil_depth = 0.0;       // m below the rim
  double wall = 0.006;           // m, wall thickness at the rim
};

// A trellis wire, straight along the row (x) at (y, z).
struct Wire {
  std::string name;  // "cordon", "catch_1_front", ...
  double y = 0.0, z = 0.0;
  double diameter = 0.0025;
};

// The vine's trellis and its place in the row: the scene draws the wires
// along the whole row and posts between vines, and places neighbours.
struct Trellis {
  double vine_spacing = 0.0;  // m between vines along the row
  double row_spacing = 0.0;   // m between rows
  std::vector<Wire> wires;
  double post_diameter = 0.0;  // m
  double post_height = 0.0;    // m above the ground
  int vines_per_post = 1;      // a post after every this many vines
  double pot_diameter = 0.0;   // m; 0: the vine grows in the ground
  double pot_height = 0.0;     // m
};

// x of the posts within [x_lo, x_hi] for a vine at x = 0: one after every
// vines_per_post vines, the first half a vine spacing to its +x side.
std::vector<double> PostPositions(const Trellis& trellis, double x_lo, double x_hi);

struct PlantModel {
  std::string species;  // "grapevine" | "pepper"
  uint64_t seed = 0;
  Json params = Json::object();  // fully resolved generator (and rule) parameters
  std::vector<Organ> organs;
  std::vector<agronomy::GraphRegion> regions;
  std::vector<agronomy::Cut> cuts;
  std::optional<Trellis> trellis;  // none for plants without one (pots, hand-made tests)
  std::optional<Pot> pot;          // a potted plant's own pot (pepper); vines in pots keep it in the trellis
};

// The plant moved by `offset` (organs and their meshes, regions, cuts, trellis wires, pot).
PlantModel Translated(const PlantModel& plant, const Vec3& offset);

// The true plant graph: axes and radii from the skeletons, cane diameters by
// agronomy::MeanBasalDiameter over `thickness_span`.
agronomy::PlantGraph ToPlantGraph(const PlantModel& plant, double thickness_span);

Json PlantToJson(const PlantModel& plant);
// InputError naming `where` and the field on a malformed document.
PlantModel PlantFromJson(const Json& j, const std::string& where);
PlantModel ReadPlantJson(const std::filesystem::path& path);

// Surface samples coloured by class (ASCII PLY), and a triangulated surface
// (OBJ, one group per organ). Both written atomically.
void WritePlantPly(const std::filesystem::path& path, const PlantModel& plant);
void WritePlantObj(const std::filesystem::path& path, const PlantModel& plant);

}  // namespace pb::plants
