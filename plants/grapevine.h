// Procedural dormant grapevine, spur-pruned bilateral cordon: a trunk, two
// cordon arms along the row, spurs along the arms, 1-3 canes per spur with
// nodes, and the ground-truth cuts of the spur-pruning rules.
#pragma once

#include <cstdint>

#include "core/config.h"
#include "plants/agronomy/spur_pruning.h"
#include "plants/plant_model.h"

namespace pb::plants {

struct GrapevineParams {
  double trunk_height = 0.75;        // m; the trunk top, where the cordon arms start
  double trunk_diameter = 0.05;      // m
  double cordon_height = 0.95;       // m; height of the horizontal cordon arms
  double cordon_arm_length = 0.45;   // m; length of each of the two arms
  double cordon_diameter = 0.038;    // m, at the head; tapers to 70 % at the arm end
  int spurs_per_arm_min = 3;
  int spurs_per_arm_max = 5;
  double spur_spacing_min = 0.076;   // m; distance between spurs along an arm
  double spur_length = 0.05;         // m
  double spur_diameter = 0.0115;     // m
  // Share of regions with 1, 2 and 3 canes (normalised).
  std::vector<double> canes_per_region_weights = {0.25, 0.4, 0.35};
  double cane_spacing_on_spur = 0.018;  // m between cane attachments along the spur
  double cane_length_min = 0.30;     // m
  double cane_length_max = 0.60;     // m
  double cane_diameter_min = 0.0055; // m (mean over the basal span)
  double cane_diameter_max = 0.0100; // m
  double cane_taper = 0.35;          // fractional diameter loss from base to tip
  double internode_min = 0.045;      // m
  double internode_max = 0.075;      // m
  double first_internode_scale = 0.6;  // first internode relative to the others (shorter near the base)
  double node_swelling = 1.3;        // node radius relative to the cane radius
  double cane_lean_max_deg = 25.0;   // max lean of a cane from vertical
  double cane_curvature = 0.4;       // rad/m of random bending
  // A band (m) around the rules' thickness threshold that cane diameters
  // avoid, so the first generator's truth is unambiguous; 0 disables it.
  double threshold_clearance = 0.0006;

  template <class A>
  void Visit(A& a) {
    a("trunk_height", trunk_height, "height of the trunk top (m)", Range{0.2, 2.0});
    a("trunk_diameter", trunk_diameter, "trunk diameter (m)", Range{0.01, 0.2});
    a("cordon_height", cordon_height, "height of the cordon arms (m)", Range{0.3, 2.0});
    a("cordon_arm_length", cordon_arm_length, "length of each cordon arm (m)", Range{0.1, 1.5});
    a("cordon_diameter", cordon_diameter, "cordon diameter at the head (m)", Range{0.01, 0.1});
    a("spurs_per_arm_min", spurs_per_arm_min, "fewest spurs per cordon arm", Range{1, 20});
    a("spurs_per_arm_max", spurs_per_arm_max, "most spurs per cordon arm", Range{1, 20});
    a("spur_spacing_min", spur_spacing_min, "least distance between spurs (m)", Range{0.03, 0.5});
    a("spur_length", spur_length, "spur length (m)", Range{0.01, 0.2});
    a("spur_diameter", spur_diameter, "spur diameter (m)", Range{0.004, 0.05});
    a("canes_per_region_weights", canes_per_region_weights,
      "relative frequency of regions with 1, 2 and 3 canes", Range{0.0, 1000.0});
    a("cane_spacing_on_spur", cane_spacing_on_spur,
      "distance between cane attachments along the spur (m)", Range{0.005, 0.1});
    a("cane_length_min", cane_length_min, "shortest cane (m)", Range{0.05, 3.0});
    a("cane_length_max", cane_length_max, "longest cane (m)", Range{0.05, 3.0});
    a("cane_diameter_min", cane_diameter_min, "thinnest cane, basal mean (m)", Range{0.002, 0.03});
    a("cane_diameter_max", cane_diameter_max, "thickest cane, basal mean (m)", Range{0.002, 0.03});
    a("cane_taper", cane_taper, "fractional diameter loss from cane base to tip", Range{0.0, 0.9});
    a("internode_min", internode_min, "shortest internode (m)", Range{0.01, 0.2});
    a("internode_max", internode_max, "longest internode (m)", Range{0.01, 0.2});
    a("first_internode_scale", first_internode_scale,
      "first internode length relative to the others", Range{0.2, 1.5});
    a("node_swelling", node_swelling, "node radius relative to the cane radius", Range{1.0, 2.5});
    a("cane_lean_max_deg", cane_lean_max_deg, "largest cane lean from vertical (deg)", Range{0.0, 80.0});
    a("cane_curvature", cane_curvature, "random cane bending (rad/m)", Range{0.0, 5.0});
    a("threshold_clearance", threshold_clearance,
      "band (m) around the thickness threshold that cane diameters avoid", Range{0.0, 0.005});
  }
  void Validate() const;
};

// Grows one vine from `seed` and adds its ground-truth cuts by `rules`.
// plant.params records both parameter sets.
PlantModel GrowGrapevine(const GrapevineParams& params, const agronomy::SpurPruningParams& rules,
                         uint64_t seed);

}  // namespace pb::plants
