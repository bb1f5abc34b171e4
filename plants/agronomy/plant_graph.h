// The plant graph the pruning rules operate on. Both the ground truth (from a
// PlantModel) and the pipeline's estimate (from a point cloud) fill it, so the
// same rules produce the true and the proposed cuts.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/classes.h"
#include "core/file_io.h"
#include "core/json_fields.h"
#include "core/geometry.h"
#include "core/polyline.h"

namespace pb::agronomy {

struct GraphOrgan {
  int id = -1;  // index into PlantGraph::organs
  SemanticClass cls = SemanticClass::kInvalid;
  int parent = -1;        // -1 for the root
  double attach_s = 0.0;  // arc length along the parent's axis where this organ starts (m)
  Polyline axis;          // skeleton from the base to the tip; empty for nodes
  std::vector<double> radius;  // radius at each axis vertex (m)
  double diameter = 0.0;  // thickness the rules compare with the threshold (m)
  Vec3 position = Vec3::Zero();  // nodes: centre of the node
  std::vector<int> children;     // child organ ids, ordered by attach_s
  // What the gentle-pruning rules read besides geometry. The true graph sets
  // them; an estimated graph keeps the defaults (unknown age, healthy wood,
  // no basal buds told apart, no bud directions).
  int wood_age = 0;       // years: 1 one-year-old cane, 2 two-year-old wood, ...; 0 unknown
  bool dry = false;       // dead wood
  bool broken = false;    // a cane snapped along its length
  bool basal = false;     // nodes: a basal bud, below the count nodes (not counted)
  Vec3 bud_direction = Vec3::Zero();  // nodes: unit direction of the bud, zero if unknown
};

struct GraphRegion {
  int id = -1;
  int base_organ = -1;     // the spur (or arm) the region's canes grow from
  std::vector<int> canes;  // cane organ ids, ordered from the base (basal cane first)
  Vec3 anchor = Vec3::Zero();
};

struct PlantGraph {
  std::vector<GraphOrgan> organs;
  std::vector<GraphRegion> regions;

  const GraphOrgan& organ(int id) const;
  // Children of `id` with class `cls`, ordered by attach_s.
  std::vector<int> ChildrenOfClass(int id, SemanticClass cls) const;
  // Fills every organ's `children` from the parents, ordered by attach_s.
  void LinkChildren();
};

enum class CutType {
  kBaseBud,      // cane shortened to its base bud(s)
  kSpur,         // basal cane shortened to N count nodes (a new spur)
  kReplacement,  // basal cane shortened to N nodes, replacing the old spur and arm
  kRemoval,      // the old spur/arm removed above the kept cane
  kPetiole,      // pepper leaf removal
  // Gentle pruning (Vid2Cuts table 1):
  kFutureSpur,     // one-year cane shortened after its 2nd suitable node
  kRemoveOneYear,  // other one-year cane removed just above its basal bud
  kRemoveTwoYear,  // two-year-old wood removed, stub between min and max distance
  kRemoveDry,      // dry wood removed flush, without distance
};

std::string_view CutTypeName(CutType t);
std::optional<CutType> CutTypeFromName(std::string_view name);

struct Cut {
  int id = -1;
  CutType type = CutType::kSpur;
  int organ = -1;   // organ id the cut lies on
  int region = -1;  // pruning region id, -1 if none
  Vec3 position = Vec3::Zero();  // canonical cut point on the organ axis
  Vec3 axis = Vec3::UnitZ();     // branch direction at the cut
  double diameter = 0.0;         // branch diameter at the cut (m)
  double s = 0.0;                // arc length of `position` along the organ
  double valid_s0 = 0.0, valid_s1 = 0.0;  // a cut anywhere in [s0, s1] is correct
  std::string rule;              // the rule that produced the cut
  int rank = 0;                  // pepper: rank of the petiole by height (1 = lowest)
  bool lowest = false;           // pepper: the lowest petiole's cut
};

// plant.json / cuts.json representation of a cut (DESIGN.md section 4).
Json CutToJson(const Cut& cut);
// `where` names the file and the array index for messages.
Cut CutFromJson(const Json& j, const std::string& where);
Json CutsToJson(const std::vector<Cut>& cuts);
std::vector<Cut> CutsFromJson(const Json& array, const std::string& where);


}  // namespace pb::agronomy
