// Procedural dormant grapevine in its trellis, with its ground-truth cuts.
// Two training systems, one generator:
//  - spur_cordon (the grapevine-winter-pruning paper): a trunk, a bilateral
//    cordon resting on the cordon wire, pruning regions along each arm (a
//    two-year spur, sometimes on an older three-year arm, with 1-3 canes);
//    truth by the spur-pruning rules (fig. 5).
//  - cane_pruned (the Vid2Cuts paper's gentle pruning): a head on the trunk,
//    on each side last year's fruiting cane along the fruiting wire and last
//    year's spur (two-year wood) carrying this year's canes, water shoots,
//    dry and broken wood, old cut wounds; truth by the gentle-pruning rules.
// Canes grow upward between catch-wire pairs (vertical shoot positioning),
// bend and curve, lean on or pass outside the wires, cross each other with a
// gap, and carry basal buds and count nodes with oriented buds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "plants/agronomy/pruning_rules.h"
#include "plants/plant_model.h"

namespace pb::plants {

struct GrapevineParams {
  std::string preset = "none";           // the named set the other fields started from
  std::string training = "spur_cordon";  // spur_cordon | cane_pruned

  // Row and trellis.
  double vine_spacing = 1.5;    // m between vines along the row
  double row_spacing = 2.2;     // m between rows
  double wire_diameter = 0.0025;  // m
  std::vector<double> catch_wire_heights = {0.35, 0.65};  // m above the cordon (fruiting) wire, one pair each
  double catch_wire_spread = 0.09;  // m from the row centre to each wire of a pair
  double post_diameter = 0.08;      // m
  double post_height = 1.8;         // m above the ground
  int vines_per_post = 3;           // a post after every this many vines
  double pot_diameter = 0.0;        // m; > 0: the vine grows in a pot (VINUM's potted vines)
  double pot_height = 0.0;          // m

  // Trunk; for cane_pruned its top is the head.
  double trunk_height = 0.75;    // m
  double trunk_diameter = 0.05;  // m

  // spur_cordon: the cordon arms and their pruning regions.
  // m; axis height of the cordon arms (cane_pruned: of the old canes on the fruiting wire)
  double cordon_height = 0.95;
  double cordon_arm_length = 0.45;  // m; horizontal length of each arm
  double cordon_diameter = 0.038;   // m at the head; tapers to 70 % at the arm end
  int spurs_per_arm_min = 3;
  int spurs_per_arm_max = 5;
  int spurs_total = 0;              // > 0: exactly this many spurs, split between the arms
  double spur_spacing_min = 0.076;  // m between spurs along an arm
  double spur_length = 0.05;        // m
  double spur_diameter = 0.0115;    // m
  double spur_head_diameter = 0.016;  // m; the swollen knob where the spur meets older wood
  double arm_probability = 0.2;     // share of spurs that sit on a three-year arm
  double arm_length_min = 0.04;     // m
  double arm_length_max = 0.09;     // m
  double arm_diameter = 0.0175;     // m
  std::vector<double> canes_per_region_weights = {0.25, 0.4, 0.35};  // regions with 1, 2, 3 canes
  double cane_spacing_on_spur = 0.018;  // m between cane attachments along the spur

  // cane_pruned: last year's wood on each side of the head.
  double old_cane_length_min = 0.3;   // m of last year's fruiting cane along the wire
  double old_cane_length_max = 0.5;   // m
  double old_cane_diameter = 0.012;   // m
  double old_cane_probability = 0.85;  // per side
  double old_spur_probability = 0.75;  // per side: last year's future spur near the head
  double one_sided_probability = 0.1;  // a vine with no wood at all on one side
  double shoot_spacing_min = 0.045;    // m between canes along an old cane
  double shoot_spacing_max = 0.085;    // m
  double water_shoot_probability = 0.35;  // a cane straight from the head
  double dry_probability = 0.08;       // per branch: dead wood
  double broken_probability = 0.06;    // per cane: snapped
  int wounds_min = 1;                  // old cut wounds on the head
  int wounds_max = 3;

  // Canes and nodes.
  double cane_length_min = 0.30;      // m
  double cane_length_max = 0.70;      // m
  double cane_diameter_min = 0.0055;  // m (mean over the rules' basal span)
  double cane_diameter_max = 0.0110;  // m
  double thin_cane_share = 0.3;       // share of canes thinner than the rules' thickness threshold
  double cane_taper = 0.35;           // fractional diameter loss from base to tip
  double internode_min = 0.045;       // m
  double internode_max = 0.075;       // m
  double first_internode_scale = 0.6;  // internode 1 relative to the others; the next ones close the gap
  int basal_buds_max = 2;             // basal buds below the count nodes (0..this)
  double node_swelling = 1.3;         // node radius relative to the cane radius
  double cane_lean_max_deg = 25.0;    // max lean from vertical where the wires hold the canes
  double cane_curvature = 0.4;        // rad/m of random bending
  double gravitropic_turn = 0.04;     // m over which a cane turns from its exit angle to upright
  double tip_droop = 20.0;            // rad/m^2: canes above the top wire arch over
  double wire_outside_probability = 0.15;  // a cane passes outside a catch wire instead of inside
  double cane_gap = 0.006;            // m of air between two canes' surfaces, buds included
  // A band (m) around the rules' thickness threshold that cane diameters
  // avoid, so the truth does not hinge on sub-millimetre thickness; 0 off.
  double threshold_clearance = 0.0006;

  template <class A>
  void Visit(A& a) {
    a("preset", preset, "named parameter set applied before the other keys",
      Choices{"none", "vinum_potted", "field_spur_cordon", "field_cane_pruned"});
    a("training", training, "training system", Choices{"spur_cordon", "cane_pruned"});
    a("vine_spacing", vine_spacing, "distance between vines along the row (m)", Range{0.5, 4.0});
    a("row_spacing", row_spacing, "distance between rows (m)", Range{0.8, 6.0});
    a("wire_diameter", wire_diameter, "trellis wire diameter (m)", Range{0.001, 0.006});
    a("catch_wire_heights", catch_wire_heights, "catch wire pairs, height above the cordon wire (m)",
      Range{0.05, 2.5});
    a("catch_wire_spread", catch_wire_spread, "distance of each catch wire from the row centre (m)",
      Range{0.02, 0.4});
    a("post_diameter", post_diameter, "trellis post diameter (m)", Range{0.02, 0.3});
    a("post_height", post_height, "trellis post height (m)", Range{0.3, 4.0});
    a("vines_per_post", vines_per_post, "vines between two posts", Range{1, 20});
    a("pot_diameter", pot_diameter, "pot diameter (m), 0 for a vine in the ground", Range{0.0, 1.0});
    a("pot_height", pot_height, "pot height (m)", Range{0.0, 1.0});
    a("trunk_height", trunk_height, "height of the trunk top (m)", Range{0.2, 2.0});
    a("trunk_diameter", trunk_diameter, "trunk diameter (m)", Range{0.01, 0.2});
    a("cordon_height", cordon_height, "height of the cordon arms / fruiting canes (m)", Range{0.3, 2.0});
    a("cordon_arm_length", cordon_arm_length, "length of each cordon arm (m)", Range{0.1, 1.5});
    a("cordon_diameter", cordon_diameter, "cordon diameter at the head (m)", Range{0.01, 0.1});
    a("spurs_per_arm_min", spurs_per_arm_min, "fewest spurs per cordon arm", Range{1, 20});
    a("spurs_per_arm_max", spurs_per_arm_max, "most spurs per cordon arm", Range{1, 20});
    a("spurs_total", spurs_total, "exact number of spurs per vine, 0 to draw per arm", Range{0, 40});
    a("spur_spacing_min", spur_spacing_min, "least distance between spurs (m)", Range{0.03, 0.5});
    a("spur_length", spur_length, "spur length (m)", Range{0.01, 0.2});
    a("spur_diameter", spur_diameter, "spur diameter (m)", Range{0.004, 0.05});
    a("spur_head_diameter", spur_head_diameter, "diameter of the knob at the spur base (m)",
      Range{0.004, 0.06});
    a("arm_probability", arm_probability, "share of spurs on a three-year arm", Range{0.0, 1.0});
    a("arm_length_min", arm_length_min, "shortest three-year arm (m)", Range{0.01, 0.5});
    a("arm_length_max", arm_length_max, "longest three-year arm (m)", Range{0.01, 0.5});
    a("arm_diameter", arm_diameter, "three-year arm diameter (m)", Range{0.005, 0.06});
    a("canes_per_region_weights", canes_per_region_weights,
      "relative frequency of regions with 1, 2 and 3 canes", Range{0.0, 1000.0});
    a("cane_spacing_on_spur", cane_spacing_on_spur,
      "distance between cane attachments along the spur (m)", Range{0.005, 0.1});
    a("old_cane_length_min", old_cane_length_min, "shortest old fruiting cane along the wire (m)",
      Range{0.05, 2.0});
    a("old_cane_length_max", old_cane_length_max, "longest old fruiting cane along the wire (m)",
      Range{0.05, 2.0});
    a("old_cane_diameter", old_cane_diameter, "old fruiting cane diameter (m)", Range{0.004, 0.05});
    a("old_cane_probability", old_cane_probability, "chance of last year's fruiting cane per side",
      Range{0.0, 1.0});
    a("old_spur_probability", old_spur_probability, "chance of last year's spur per side", Range{0.0, 1.0});
    a("one_sided_probability", one_sided_probability, "chance of a vine with wood on one side only",
      Range{0.0, 1.0});
    a("shoot_spacing_min", shoot_spacing_min, "least distance between canes on an old cane (m)",
      Range{0.02, 0.5});
    a("shoot_spacing_max", shoot_spacing_max, "largest distance between canes on an old cane (m)",
      Range{0.02, 0.5});
    a("water_shoot_probability", water_shoot_probability, "chance of a cane straight from the head",
      Range{0.0, 1.0});
    a("dry_probability", dry_probability, "chance of a branch being dry", Range{0.0, 1.0});
    a("broken_probability", broken_probability, "chance of a cane being broken", Range{0.0, 1.0});
    a("wounds_min", wounds_min, "fewest old cut wounds on the head", Range{0, 10});
    a("wounds_max", wounds_max, "most old cut wounds on the head", Range{0, 10});
    a("cane_length_min", cane_length_min, "shortest cane (m)", Range{0.05, 3.0});
    a("cane_length_max", cane_length_max, "longest cane (m)", Range{0.05, 3.0});
    a("cane_diameter_min", cane_diameter_min, "thinnest cane, basal mean (m)", Range{0.002, 0.03});
    a("cane_diameter_max", cane_diameter_max, "thickest cane, basal mean (m)", Range{0.002, 0.03});
    a("thin_cane_share", thin_cane_share, "share of canes thinner than rules.spur.thickness_threshold",
      Range{0.0, 1.0});
    a("cane_taper", cane_taper, "fractional diameter loss from cane base to tip", Range{0.0, 0.9});
    a("internode_min", internode_min, "shortest internode (m)", Range{0.01, 0.2});
    a("internode_max", internode_max, "longest internode (m)", Range{0.01, 0.2});
    a("first_internode_scale", first_internode_scale,
      "first internode length relative to the others", Range{0.2, 1.5});
    a("basal_buds_max", basal_buds_max, "most basal buds below the count nodes", Range{0, 4});
    a("node_swelling", node_swelling, "node radius relative to the cane radius", Range{1.0, 2.5});
    a("cane_lean_max_deg", cane_lean_max_deg, "largest cane lean from vertical (deg)", Range{0.0, 80.0});
    a("cane_curvature", cane_curvature, "random cane bending (rad/m)", Range{0.0, 5.0});
    a("gravitropic_turn", gravitropic_turn, "length over which a cane turns upright (m)",
      Range{0.005, 0.5});
    a("tip_droop", tip_droop, "droop of cane tips above the top wire (rad/m^2)", Range{0.0, 50.0});
    a("wire_outside_probability", wire_outside_probability,
      "chance that a cane passes outside a catch wire", Range{0.0, 1.0});
    a("cane_gap", cane_gap, "least air between two canes, buds included (m)", Range{0.0, 0.05});
    a("threshold_clearance", threshold_clearance,
      "band (m) around the thickness threshold that cane diameters avoid", Range{0.0, 0.005});
  }
  // Sets every field of the preset: "none" (the defaults), "vinum_potted",
  // "field_spur_cordon", "field_cane_pruned"; InputError for another name.
  void ApplyPreset(const std::string& name);
  void Validate() const;
};

// The preset names ApplyPreset accepts.
const std::vector<std::string>& GrapevinePresets();

// Grows one vine from `seed` and adds its ground-truth cuts: `rules.spur`
// for spur_cordon, `rules.cane` for cane_pruned. plant.params records the
// generator's and the rules' parameters.
PlantModel GrowGrapevine(const GrapevineParams& params, const agronomy::PruningRules& rules,
                         uint64_t seed);

}  // namespace pb::plants
