// A grown plant: its true organ graph with geometry, pruning regions and
// ground-truth cuts, as written to plant.json (DESIGN.md section 4).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/file_io.h"
#include "core/geometry.h"
#include "plants/agronomy/plant_graph.h"

namespace pb::plants {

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
  int rank = 0;  // nodes: count node number from the base (1 = first)
};

struct PlantModel {
  std::string species;  // "grapevine" | "pepper"
  uint64_t seed = 0;
  Json params = Json::object();  // fully resolved generator (and rule) parameters
  std::vector<Organ> organs;
  std::vector<agronomy::GraphRegion> regions;
  std::vector<agronomy::Cut> cuts;
};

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
