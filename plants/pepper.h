// Procedural sweet pepper (Capsicum annuum) in a pot, with the ground-truth
// petiole cuts of leaf pruning (REFERENCE.md section 4; the
// pepper-pruning-points paper).
//
// The plant: a main stem that tapers from the soil, 7-12 leaves at
// internodes of a few centimetres with a 137.5 deg phyllotaxy, then a flower
// in the fork where the stem splits into 2-4 branches; each branch carries a
// leaf or two and forks in two again, up to the height of the growth stage
// (young ~0.3 m, mature ~1.2 m). At every node a petiole of a few
// centimetres leaves the stem angled upward and curves over into an
// ovate-lanceolate leaf blade (a triangle mesh with midrib curvature, droop,
// fold and twist; lower leaves larger and drooping more). Forks carry flower
// buds, or, on plants past `fruit_stage`, blocky bell fruit on peduncles.
// Leaves overlap and hide petioles from some views. No leaf blade or fruit
// passes through a stem: a blade that would is turned, then lifted, and as
// a last resort the leaf is left out (as if it had dropped).
//
// Organs, parents first: stems (main stem, then branches; parent = the stem
// they fork from, peduncles = stems of the fruit), fruit and flower buds
// (class fruit; flower buds are spheres with bud "flower"), petioles (parent
// = their stem; skeleton starting on the stem axis) and leaves (parent =
// their petiole; a mesh). The cuts come from agronomy::DeleafPetioles on
// the true plant graph.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "plants/agronomy/pruning_rules.h"
#include "plants/plant_model.h"

namespace pb::plants {

struct PepperParams {
  std::string preset = "none";  // the named set the other fields started from

  // Growth stage and size.
  double growth_stage = 0.5;         // 0 young .. 1 mature
  double growth_stage_spread = 0.1;  // per plant, the stage varies by up to this much either way
  double height_young = 0.30;        // m from the soil to the top at stage 0
  double height_mature = 1.20;       // m at stage 1

  // Main stem and branches.
  int main_leaves_min = 7;       // leaves on the main stem below the first fork
  int main_leaves_max = 12;
  double hypocotyl = 0.04;       // m of bare stem from the soil to the first leaf at stage 1
  double internode_young = 0.018;  // m, main-stem internode at stage 0
  double internode_mature = 0.04;  // m at stage 1
  int fork_branches_min = 2;     // branches of the first fork
  int fork_branches_max = 4;
  int fork_levels_max = 3;       // fork levels at stage 1 (stage 0: one)
  int branch_leaves_min = 1;     // leaves per branch between two forks
  int branch_leaves_max = 3;
  double branch_angle_deg = 28;  // branches leave the fork at this angle from their parent
  double stem_diameter_young = 0.004;    // m at the soil, stage 0
  double stem_diameter_mature = 0.013;   // m at the soil, stage 1
  double stem_diameter_tip = 0.003;      // m, thinnest stem
  double stem_lean_deg = 6;      // random lean of the main stem from vertical

  // Petioles and leaves.
  double petiole_length_min = 0.03;    // m (upper leaves)
  double petiole_length_max = 0.08;    // m (lower leaves)
  double petiole_diameter = 0.003;     // m at the base
  double petiole_elevation_deg = 35;   // base direction above the plane perpendicular to the stem
  double petiole_droop_deg = 35;       // the petiole's direction drops this much to its tip
  double phyllotaxy_deg = 137.5;       // azimuth between successive leaves
  double phyllotaxy_jitter_deg = 12;
  double leaf_length_min = 0.08;       // m (upper leaves)
  double leaf_length_max = 0.15;       // m (lower leaves)
  double leaf_aspect = 0.45;           // blade width / length
  double leaf_droop_deg = 45;          // midrib drop from base to tip (lower leaves up to 1.5x)
  double leaf_fold_deg = 15;           // the blade halves rise by this angle from the midrib
  double leaf_twist_deg = 20;          // largest twist of the blade about its midrib
  double leaf_curl = 0.3;              // sideways midrib curvature (rad over the blade)

  // Flowers and fruit.
  double fruit_stage = 0.55;          // forks of plants past this stage carry fruit
  double fruit_probability = 0.7;     // a fork below the top level bears a fruit (else a flower)
  double fruit_length_min = 0.07;     // m
  double fruit_length_max = 0.14;     // m
  double fruit_width_ratio = 0.85;    // width / length of a bell
  double flower_diameter = 0.012;     // m, flower bud

  // Pot.
  double pot_top_diameter = 0.22;     // m
  double pot_bottom_diameter = 0.17;  // m
  double pot_height = 0.19;           // m
  double soil_depth = 0.02;           // m of the soil surface below the rim

  template <class A>
  void Visit(A& a) {
    a("preset", preset, "named parameter set applied before the other keys",
      Choices{"none", "lab_potted", "greenhouse"});
    a("growth_stage", growth_stage, "growth stage, 0 young to 1 mature", Range{0.0, 1.0});
    a("growth_stage_spread", growth_stage_spread, "per-plant variation of the growth stage (+-)",
      Range{0.0, 0.5});
    a("height_young", height_young, "plant height above the soil at stage 0 (m)", Range{0.1, 1.0});
    a("height_mature", height_mature, "plant height above the soil at stage 1 (m)", Range{0.3, 3.0});
    a("main_leaves_min", main_leaves_min, "fewest leaves on the main stem", Range{3, 20});
    a("main_leaves_max", main_leaves_max, "most leaves on the main stem", Range{3, 20});
    a("hypocotyl", hypocotyl, "bare stem below the first leaf at stage 1 (m)", Range{0.005, 0.2});
    a("internode_young", internode_young, "main-stem internode at stage 0 (m)", Range{0.005, 0.1});
    a("internode_mature", internode_mature, "main-stem internode at stage 1 (m)", Range{0.005, 0.1});
    a("fork_branches_min", fork_branches_min, "fewest branches of the first fork", Range{2, 4});
    a("fork_branches_max", fork_branches_max, "most branches of the first fork", Range{2, 4});
    a("fork_levels_max", fork_levels_max, "fork levels of a mature plant", Range{1, 5});
    a("branch_leaves_min", branch_leaves_min, "fewest leaves per branch between forks", Range{1, 4});
    a("branch_leaves_max", branch_leaves_max, "most leaves per branch between forks", Range{1, 4});
    a("branch_angle_deg", branch_angle_deg, "branch angle from the parent stem (deg)", Range{5.0, 70.0});
    a("stem_diameter_young", stem_diameter_young, "stem diameter at the soil, stage 0 (m)",
      Range{0.001, 0.03});
    a("stem_diameter_mature", stem_diameter_mature, "stem diameter at the soil, stage 1 (m)",
      Range{0.001, 0.03});
    a("stem_diameter_tip", stem_diameter_tip, "thinnest stem diameter (m)", Range{0.001, 0.03});
    a("stem_lean_deg", stem_lean_deg, "largest lean of the main stem from vertical (deg)", Range{0.0, 30.0});
    a("petiole_length_min", petiole_length_min, "petiole length of the top leaves (m)", Range{0.01, 0.2});
    a("petiole_length_max", petiole_length_max, "petiole length of the lowest leaves (m)", Range{0.01, 0.2});
    a("petiole_diameter", petiole_diameter, "petiole diameter at its base (m)", Range{0.001, 0.01});
    a("petiole_elevation_deg", petiole_elevation_deg,
      "petiole base direction above the plane perpendicular to the stem (deg)", Range{0.0, 60.0});
    a("petiole_droop_deg", petiole_droop_deg, "drop of the petiole direction to its tip (deg)",
      Range{0.0, 90.0});
    a("phyllotaxy_deg", phyllotaxy_deg, "azimuth between successive leaves (deg)", Range{0.0, 360.0});
    a("phyllotaxy_jitter_deg", phyllotaxy_jitter_deg, "random azimuth variation of a leaf (deg)",
      Range{0.0, 60.0});
    a("leaf_length_min", leaf_length_min, "blade length of the top leaves (m)", Range{0.02, 0.4});
    a("leaf_length_max", leaf_length_max, "blade length of the lowest leaves (m)", Range{0.02, 0.4});
    a("leaf_aspect", leaf_aspect, "blade width over length", Range{0.1, 1.0});
    a("leaf_droop_deg", leaf_droop_deg, "midrib drop from the blade base to its tip (deg)", Range{0.0, 90.0});
    a("leaf_fold_deg", leaf_fold_deg, "rise of the blade halves from the midrib (deg)", Range{0.0, 60.0});
    a("leaf_twist_deg", leaf_twist_deg, "largest twist of a blade about its midrib (deg)", Range{0.0, 90.0});
    a("leaf_curl", leaf_curl, "sideways curvature of the midrib (rad over the blade)", Range{0.0, 2.0});
    a("fruit_stage", fruit_stage, "growth stage from which forks bear fruit", Range{0.0, 1.0});
    a("fruit_probability", fruit_probability, "chance that a fork below the top bears a fruit",
      Range{0.0, 1.0});
    a("fruit_length_min", fruit_length_min, "shortest fruit (m)", Range{0.02, 0.3});
    a("fruit_length_max", fruit_length_max, "longest fruit (m)", Range{0.02, 0.3});
    a("fruit_width_ratio", fruit_width_ratio, "fruit width over length", Range{0.3, 1.5});
    a("flower_diameter", flower_diameter, "flower bud diameter (m)", Range{0.002, 0.05});
    a("pot_top_diameter", pot_top_diameter, "pot diameter at the rim (m)", Range{0.05, 1.0});
    a("pot_bottom_diameter", pot_bottom_diameter, "pot diameter at the bottom (m)", Range{0.05, 1.0});
    a("pot_height", pot_height, "pot height (m)", Range{0.05, 1.0});
    a("soil_depth", soil_depth, "soil surface below the rim (m)", Range{0.0, 0.2});
  }
  // Sets every field of the preset: "none" (the defaults), "lab_potted",
  // "greenhouse"; InputError for another name.
  void ApplyPreset(const std::string& name);
  void Validate() const;
};

// The preset names ApplyPreset accepts.
const std::vector<std::string>& PepperPresets();

// Grows one plant from `seed` and adds its ground-truth cuts by
// `rules.deleafing`. plant.params records the generator's and the rules'
// parameters and the growth stage drawn for this plant.
PlantModel GrowPepper(const PepperParams& params, const agronomy::PruningRules& rules, uint64_t seed);

}  // namespace pb::plants
