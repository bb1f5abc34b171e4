#include "plants/grapevine.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "plants/vine_builder.h"

namespace pb::plants {
namespace {

using agronomy::GraphRegion;
using vine::CaneSpec;
using vine::FromAngles;
using vine::kClearance;
using vine::kStep;
using vine::Resample;
using vine::VineBuilder;
using vine::WrapAroundWire;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSpurEndMargin = 0.025;  // m kept free of spurs at each end of an arm
constexpr double kBayMargin = 0.02;       // m between the vine's wood and the bay end (posts)
constexpr double kTrunkWireGap = 0.008;   // m between the cordon wire and the trunk head beside it
constexpr double kHeadReach = 0.1;        // m along the row before an old cane lies on the fruiting wire
constexpr double kKnobLength = 0.012;     // m over which a spur's head knob thins to the spur
constexpr int kWoodAttempts = 6;          // placements tried for a piece of old wood
constexpr int kOldAge = 5;                // years of trunk and cordon wood
// A spur is this much thicker than the thickest cane base on it: a cane that
// engulfed its spur would split the spur's surface in two.
constexpr double kSpurOverCane = 1.2;

// --- parameters --------------------------------------------------------------

void RequirePositive(const char* name, double v) {
  if (!(std::isfinite(v) && v > 0))
    throw InputError(std::string(name) + " (" + FormatDouble(v) + ") must be positive");
}

void RequireProbability(const char* name, double v) {
  if (!(v >= 0 && v <= 1))
    throw InputError(std::string(name) + " (" + FormatDouble(v) + ") must be in [0, 1]");
}

void RequireOrdered(const char* lo_name, double lo, const char* hi_name, double hi) {
  if (lo > hi)
    throw InputError(std::string(lo_name) + " (" + FormatDouble(lo) + ") must not exceed " + hi_name + " (" +
                     FormatDouble(hi) + ")");
}

void RequireOrdered(const char* lo_name, int lo, const char* hi_name, int hi) {
  if (lo > hi)
    throw InputError(std::string(lo_name) + " (" + std::to_string(lo) + ") must not exceed " + hi_name +
                     " (" + std::to_string(hi) + ")");
}

// Half the room along the row a vine's wood may use: its bay between posts.
double BayHalf(const GrapevineParams& gp) {
  return 0.5 * gp.vine_spacing - 0.5 * gp.post_diameter - kBayMargin;
}

// x extent of the head bend of a cordon arm, from the trunk top to cordon height.
double HeadBendReach(const GrapevineParams& gp) {
  return std::max(0.05, 0.8 * (gp.cordon_height - gp.trunk_height));
}

}  // namespace

const std::vector<std::string>& GrapevinePresets() {
  static const std::vector<std::string> names{"none", "vinum_potted", "field_spur_cordon",
                                              "field_cane_pruned"};
  return names;
}

void GrapevineParams::ApplyPreset(const std::string& name) {
  GrapevineParams p;
  if (name == "vinum_potted") {
    // The grapevine paper's potted vines: 0.9 m apart, five 2-node spurs.
    p.vine_spacing = 0.9;
    p.pot_diameter = 0.4;
    p.pot_height = 0.4;
    p.vines_per_post = 2;
    p.trunk_height = 0.75;
    p.cordon_height = 0.92;
    p.cordon_arm_length = 0.24;
    p.spurs_total = 5;
    p.spurs_per_arm_min = 2;
    p.spurs_per_arm_max = 3;
    p.catch_wire_heights = {0.3, 0.55};
    p.catch_wire_spread = 0.08;
    p.arm_probability = 0.15;
    p.canes_per_region_weights = {0.2, 0.45, 0.35};
    p.cane_length_min = 0.35;
    p.cane_length_max = 0.9;
  } else if (name == "field_spur_cordon") {
    // A VSP spur-pruned cordon in the field.
    p.vine_spacing = 1.8;
    p.row_spacing = 2.4;
    p.trunk_height = 0.8;
    p.cordon_height = 1.0;
    p.cordon_arm_length = 0.66;
    p.spurs_per_arm_min = 4;
    p.spurs_per_arm_max = 7;
    p.spur_spacing_min = 0.085;
    p.spur_head_diameter = 0.022;
    p.arm_probability = 0.3;
    p.canes_per_region_weights = {0.2, 0.45, 0.35};
    p.catch_wire_heights = {0.3, 0.6};
    p.cane_length_min = 0.4;
    p.cane_length_max = 1.2;
    p.cane_diameter_max = 0.012;
    p.cane_lean_max_deg = 30;
    p.threshold_clearance = 0.0;
  } else if (name == "field_cane_pruned") {
    // A cane-pruned (Guyot) vine as in the Vid2Cuts vineyards.
    p.training = "cane_pruned";
    p.vine_spacing = 1.2;
    p.row_spacing = 2.0;
    p.trunk_height = 0.65;
    p.cordon_height = 0.82;
    p.old_cane_length_min = 0.25;
    p.old_cane_length_max = 0.42;
    p.catch_wire_heights = {0.3, 0.6};
    p.cane_length_min = 0.2;
    p.cane_length_max = 1.2;
    p.cane_diameter_max = 0.012;
    p.cane_lean_max_deg = 35;
    p.threshold_clearance = 0.0;
  } else if (name != "none") {
    std::string list;
    for (const auto& n : GrapevinePresets()) list += (list.empty() ? "" : ", ") + n;
    throw InputError("unknown preset, expected one of: " + list);
  }
  p.preset = name;
  *this = p;
}

void GrapevineParams::Validate() const {
  const auto& presets = GrapevinePresets();
  if (std::find(presets.begin(), presets.end(), preset) == presets.end())
    throw InputError("preset = '" + preset + "': unknown preset");
  if (training != "spur_cordon" && training != "cane_pruned")
    throw InputError("training = '" + training + "': expected spur_cordon or cane_pruned");
  RequirePositive("vine_spacing", vine_spacing);
  RequirePositive("row_spacing", row_spacing);
  RequirePositive("wire_diameter", wire_diameter);
  for (size_t k = 0; k < catch_wire_heights.size(); ++k) {
    RequirePositive("catch_wire_heights", catch_wire_heights[k]);
    if (k > 0 && !(catch_wire_heights[k] > catch_wire_heights[k - 1]))
      throw InputError("catch_wire_heights must increase, got " + FormatDouble(catch_wire_heights[k - 1]) +
                       " then " + FormatDouble(catch_wire_heights[k]));
  }
  RequirePositive("catch_wire_spread", catch_wire_spread);
  RequirePositive("post_diameter", post_diameter);
  RequirePositive("post_height", post_height);
  if (vines_per_post < 1)
    throw InputError("vines_per_post (" + std::to_string(vines_per_post) + ") must be at least 1");
  if (pot_diameter < 0 || pot_height < 0)
    throw InputError("pot_diameter and pot_height must not be negative");
  if (!(pot_height < trunk_height))
    throw InputError("pot_height (" + FormatDouble(pot_height) + ") must be below trunk_height (" +
                     FormatDouble(trunk_height) + ")");
  RequirePositive("trunk_height", trunk_height);
  RequirePositive("trunk_diameter", trunk_diameter);
  RequirePositive("cordon_height", cordon_height);
  if (!(cordon_height > trunk_height + 0.05))
    throw InputError("cordon_height (" + FormatDouble(cordon_height) + ") must exceed trunk_height (" +
                     FormatDouble(trunk_height) + ") by at least 0.05 m");
  const double top_wire = cordon_height + (catch_wire_heights.empty() ? 0.0 : catch_wire_heights.back());
  if (!(post_height > top_wire))
    throw InputError("post_height (" + FormatDouble(post_height) + ") must exceed the top wire (" +
                     FormatDouble(top_wire) + " m)");
  RequirePositive("cordon_arm_length", cordon_arm_length);
  RequirePositive("cordon_diameter", cordon_diameter);
  if (spurs_per_arm_min < 1)
    throw InputError("spurs_per_arm_min (" + std::to_string(spurs_per_arm_min) + ") must be at least 1");
  RequireOrdered("spurs_per_arm_min", spurs_per_arm_min, "spurs_per_arm_max", spurs_per_arm_max);
  if (spurs_total < 0)
    throw InputError("spurs_total (" + std::to_string(spurs_total) + ") must not be negative");
  RequirePositive("spur_spacing_min", spur_spacing_min);
  const double usable = cordon_arm_length - 2 * kSpurEndMargin;
  const int most = spurs_total > 0 ? (spurs_total + 1) / 2 : spurs_per_arm_max;
  if ((most - 1) * spur_spacing_min > usable)
    throw InputError(std::string(spurs_total > 0 ? "spurs_total" : "spurs_per_arm_max") + " (" +
                     std::to_string(spurs_total > 0 ? spurs_total : spurs_per_arm_max) + ") needs " +
                     std::to_string(most) + " spurs on an arm at spur_spacing_min (" +
                     FormatDouble(spur_spacing_min) + "): " + FormatDouble((most - 1) * spur_spacing_min) +
                     " m of arm, but cordon_arm_length (" + FormatDouble(cordon_arm_length) + ") leaves " +
                     FormatDouble(usable) + " m");
  RequirePositive("spur_length", spur_length);
  RequirePositive("spur_diameter", spur_diameter);
  RequireOrdered("spur_diameter", spur_diameter, "spur_head_diameter", spur_head_diameter);
  RequireProbability("arm_probability", arm_probability);
  RequirePositive("arm_length_min", arm_length_min);
  RequireOrdered("arm_length_min", arm_length_min, "arm_length_max", arm_length_max);
  RequirePositive("arm_diameter", arm_diameter);
  if (canes_per_region_weights.size() != 3)
    throw InputError("canes_per_region_weights must list 3 weights (1, 2 and 3 canes), got " +
                     std::to_string(canes_per_region_weights.size()));
  double total = 0;
  for (double w : canes_per_region_weights) {
    if (!(std::isfinite(w) && w >= 0))
      throw InputError("canes_per_region_weights: weight " + FormatDouble(w) + " must be finite and >= 0");
    total += w;
  }
  if (!(total > 0)) throw InputError("canes_per_region_weights must have a positive sum");
  RequirePositive("cane_spacing_on_spur", cane_spacing_on_spur);
  RequirePositive("old_cane_length_min", old_cane_length_min);
  RequireOrdered("old_cane_length_min", old_cane_length_min, "old_cane_length_max", old_cane_length_max);
  RequirePositive("old_cane_diameter", old_cane_diameter);
  RequireProbability("old_cane_probability", old_cane_probability);
  RequireProbability("old_spur_probability", old_spur_probability);
  RequireProbability("one_sided_probability", one_sided_probability);
  RequirePositive("shoot_spacing_min", shoot_spacing_min);
  RequireOrdered("shoot_spacing_min", shoot_spacing_min, "shoot_spacing_max", shoot_spacing_max);
  RequireProbability("water_shoot_probability", water_shoot_probability);
  RequireProbability("dry_probability", dry_probability);
  RequireProbability("broken_probability", broken_probability);
  if (wounds_min < 0)
    throw InputError("wounds_min (" + std::to_string(wounds_min) + ") must not be negative");
  RequireOrdered("wounds_min", wounds_min, "wounds_max", wounds_max);
  RequirePositive("cane_length_min", cane_length_min);
  RequirePositive("cane_length_max", cane_length_max);
  RequireOrdered("cane_length_min", cane_length_min, "cane_length_max", cane_length_max);
  RequirePositive("cane_diameter_min", cane_diameter_min);
  RequirePositive("cane_diameter_max", cane_diameter_max);
  RequireOrdered("cane_diameter_min", cane_diameter_min, "cane_diameter_max", cane_diameter_max);
  if (!(cane_taper >= 0 && cane_taper < 1))
    throw InputError("cane_taper (" + FormatDouble(cane_taper) + ") must be in [0, 1)");
  RequirePositive("internode_min", internode_min);
  RequirePositive("internode_max", internode_max);
  RequireOrdered("internode_min", internode_min, "internode_max", internode_max);
  RequirePositive("first_internode_scale", first_internode_scale);
  if (basal_buds_max < 0)
    throw InputError("basal_buds_max (" + std::to_string(basal_buds_max) + ") must not be negative");
  if (!(node_swelling >= 1))
    throw InputError("node_swelling (" + FormatDouble(node_swelling) + ") must be at least 1");
  if (!(cane_lean_max_deg >= 0 && cane_lean_max_deg < 90))
    throw InputError("cane_lean_max_deg (" + FormatDouble(cane_lean_max_deg) + ") must be in [0, 90)");
  if (!(cane_curvature >= 0))
    throw InputError("cane_curvature (" + FormatDouble(cane_curvature) + ") must not be negative");
  RequirePositive("gravitropic_turn", gravitropic_turn);
  if (!(tip_droop >= 0)) throw InputError("tip_droop (" + FormatDouble(tip_droop) + ") must not be negative");
  RequireProbability("wire_outside_probability", wire_outside_probability);
  if (!(cane_gap >= 0)) throw InputError("cane_gap (" + FormatDouble(cane_gap) + ") must not be negative");
  if (!(threshold_clearance >= 0))
    throw InputError("threshold_clearance (" + FormatDouble(threshold_clearance) + ") must not be negative");
  // The wood stays in its bay, clear of the posts between vines.
  const bool spur = training == "spur_cordon";
  const double reach = spur ? HeadBendReach(*this) + cordon_arm_length : kHeadReach + old_cane_length_max;
  if (reach > BayHalf(*this))
    throw InputError(std::string(spur ? "cordon_arm_length (" + FormatDouble(cordon_arm_length)
                                      : "old_cane_length_max (" + FormatDouble(old_cane_length_max)) +
                     ") reaches " + FormatDouble(reach) + " m from the trunk, beyond the " +
                     FormatDouble(BayHalf(*this)) + " m that vine_spacing (" + FormatDouble(vine_spacing) +
                     ") leaves between the posts");
}

namespace {

// --- shared pieces -----------------------------------------------------------

// The allowed cane diameters: [min, max] minus the band around the
// threshold, drawn below it with thin_cane_share.
struct DiameterRange {
  double lo1, len1, lo2, len2, thin_share;
  double Draw(Rng& rng) const {
    const bool thin = len2 <= 0 || (len1 > 0 && rng.Uniform() < thin_share);
    return thin ? lo1 + rng.Uniform(0.0, len1) : lo2 + rng.Uniform(0.0, len2);
  }
};

DiameterRange MakeDiameterRange(const GrapevineParams& gp, double threshold) {
  const double band_lo = threshold - gp.threshold_clearance, band_hi = threshold + gp.threshold_clearance;
  DiameterRange d;
  d.thin_share = gp.thin_cane_share;
  d.lo1 = gp.cane_diameter_min;
  d.len1 = std::max(0.0, std::min(gp.cane_diameter_max, band_lo) - gp.cane_diameter_min);
  d.lo2 = std::max(gp.cane_diameter_min, band_hi);
  d.len2 = std::max(0.0, gp.cane_diameter_max - d.lo2);
  if (d.len1 + d.len2 <= 0) {
    throw InputError("cane_diameter_min (" + FormatDouble(gp.cane_diameter_min) + ") .. cane_diameter_max (" +
                     FormatDouble(gp.cane_diameter_max) + ") lies inside the threshold_clearance band [" +
                     FormatDouble(band_lo) + ", " + FormatDouble(band_hi) +
                     "] around rules.spur.thickness_threshold; widen the range or lower threshold_clearance");
  }
  return d;
}

// A cane's diameter and length: thicker canes tend to be longer.
void DrawCane(const GrapevineParams& gp, const DiameterRange& diameters, Rng& rng, CaneSpec* spec) {
  spec->diameter = diameters.Draw(rng);
  const double span = gp.cane_diameter_max - gp.cane_diameter_min;
  const double u = span > 0 ? (spec->diameter - gp.cane_diameter_min) / span : 0.5;
  spec->length = gp.cane_length_min + (gp.cane_length_max - gp.cane_length_min) *
                                          std::clamp(0.5 * u + 0.5 * rng.Uniform(), 0.0, 1.0);
}

// The row's wires: the cordon (fruiting) wire under the cordon arms or old
// canes, which rest on it, and the catch-wire pairs above it.
Trellis MakeTrellis(const GrapevineParams& gp) {
  Trellis t;
  t.vine_spacing = gp.vine_spacing;
  t.row_spacing = gp.row_spacing;
  t.post_diameter = gp.post_diameter;
  t.post_height = gp.post_height;
  t.vines_per_post = gp.vines_per_post;
  t.pot_diameter = gp.pot_diameter;
  t.pot_height = gp.pot_height;
  const bool spur = gp.training == "spur_cordon";
  const double lying_r = 0.5 * (spur ? gp.cordon_diameter : 1.1 * gp.old_cane_diameter);
  const double wire_z = gp.cordon_height - lying_r - 0.5 * gp.wire_diameter;
  t.wires.push_back({spur ? "cordon" : "fruiting", 0.0, wire_z, gp.wire_diameter});
  for (size_t k = 0; k < gp.catch_wire_heights.size(); ++k) {
    const std::string n = "catch_" + std::to_string(k + 1);
    t.wires.push_back(
        {n + "_front", gp.catch_wire_spread, wire_z + gp.catch_wire_heights[k], gp.wire_diameter});
    t.wires.push_back(
        {n + "_back", -gp.catch_wire_spread, wire_z + gp.catch_wire_heights[k], gp.wire_diameter});
  }
  return t;
}

// The trunk beside the wire plane (behind it, -y), so that the wood it
// carries can climb past the wire to lie on it; a slight bow, a flared foot
// and, for cane_pruned, a knobby head.
int GrowTrunk(const GrapevineParams& gp, const Trellis& trellis, VineBuilder& b, Rng& rng) {
  const double lying_r = 0.5 * std::max(gp.cordon_diameter, 1.1 * gp.old_cane_diameter);
  const double y0 = -(lying_r + 0.5 * gp.wire_diameter + kTrunkWireGap);
  const double z0 = trellis.pot_diameter > 0 ? 0.9 * trellis.pot_height : 0.0;
  const double ax = rng.Uniform(-0.015, 0.015), ay = rng.Uniform(-0.015, 0.015);
  const double wave = rng.Uniform(0, 2 * std::numbers::pi);
  std::vector<Vec3> dense;
  for (int i = 0; i <= 200; ++i) {
    const double u = i / 200.0;
    const double bow = std::sin(std::numbers::pi * u);
    const double wiggle = 0.004 * std::sin(3 * std::numbers::pi * u + wave) * bow;
    dense.emplace_back(ax * bow + wiggle, y0 + ay * bow - wiggle, z0 + (gp.trunk_height - z0) * u);
  }
  const std::vector<Vec3> p = Resample(dense);
  const bool head = gp.training == "cane_pruned";
  std::vector<double> r;
  for (const Vec3& q : p) {
    const double u = (q.z() - z0) / (gp.trunk_height - z0);
    double radius = 0.5 * gp.trunk_diameter * (1.08 - 0.16 * u);
    if (head) radius *= 1.0 + 0.3 * std::clamp((q.z() - (gp.trunk_height - 0.06)) / 0.06, 0.0, 1.0);
    r.push_back(radius);
  }
  return b.AddWood(SemanticClass::kTrunk, -1, 0.0, p, r, kOldAge);
}

// A short piece of wood from `parent` at `attach_s` along `dir`, with radius
// `radius` and, over its base, a knob of radius `knob` that thins over
// kKnobLength past `knob_s`.
void StraightWood(const Vec3& base, const Vec3& dir, double length, double radius, double knob, double knob_s,
                  std::vector<Vec3>* p, std::vector<double>* r) {
  const int steps = std::max(2, int(std::ceil(length / kStep)));
  p->clear();
  r->clear();
  for (int i = 0; i <= steps; ++i) {
    const double s = length * i / steps;
    p->push_back(base + dir * s);
    const double k = std::clamp(1.0 - (s - knob_s) / kKnobLength, 0.0, 1.0);
    r->push_back(radius * (1.0 - 0.1 * s / length) + (knob - radius) * k);
  }
}

int DrawCaneCount(const std::vector<double>& w, Rng& rng) {
  const double total = w[0] + w[1] + w[2];
  double u = rng.Uniform(0.0, total);
  for (int k = 0; k < 3; ++k) {
    if (u < w[size_t(k)]) return k + 1;
    u -= w[size_t(k)];
  }
  return w[2] > 0 ? 3 : (w[1] > 0 ? 2 : 1);
}

// --- spur_cordon -------------------------------------------------------------

struct Arm {
  std::vector<Vec3> p;
  std::vector<double> r;
  double horizontal_s = 0;  // arc length where the horizontal part begins
};

// One cordon arm toward `side` (+1: +x, -1: -x): the head bends from the
// trunk top up past the cordon wire and onto it, then the arm lies on the
// wire along the row with small humps and waviness, tapering to 70 %.
Arm GrowArm(const GrapevineParams& gp, const Vec3& top, double side, const Wire& wire, Rng& rng) {
  const double rise = gp.cordon_height - gp.trunk_height;
  const double reach = HeadBendReach(gp);
  const Vec3 p0 = top, p3(top.x() + side * reach, 0.0, gp.cordon_height);
  const Vec3 p1 = p0 + Vec3(0, 0, 0.55 * rise), p2 = p3 - Vec3(side * 0.55 * reach, 0, 0);
  std::vector<Vec3> dense;
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0, m = 1 - t;
    dense.push_back(m * m * m * p0 + 3 * m * m * t * p1 + 3 * m * t * t * p2 + t * t * t * p3);
  }
  const double head_length = Polyline(dense).length();
  const double total = head_length + gp.cordon_arm_length;
  const double r0 = 0.5 * gp.cordon_diameter;
  const double hump = rng.Uniform(0.0, 0.008), hump_phase = rng.Uniform(0, std::numbers::pi);
  const double wave_amp = rng.Uniform(0.0, 0.006), wave_phase = rng.Uniform(0, 2 * std::numbers::pi);
  const double freq = rng.Uniform(1.0, 2.5);
  for (int i = 1; i <= 200; ++i) {
    const double u = i / 200.0;
    const double fade = std::sin(std::numbers::pi * u);
    const double y = wave_amp * std::sin(2 * std::numbers::pi * freq * u + wave_phase) * fade;
    // Resting on the wire: the axis sits one (tapering) radius above it.
    const double r = r0 * (1.0 - 0.3 * (head_length + gp.cordon_arm_length * u) / total);
    const double up = hump * std::pow(std::sin(std::numbers::pi * freq * u + hump_phase), 2) * fade;
    dense.emplace_back(p3.x() + side * gp.cordon_arm_length * u, y, gp.cordon_height - (r0 - r) + up);
  }
  Arm arm;
  arm.p = Resample(dense);
  const Polyline line(arm.p);
  arm.horizontal_s = head_length;
  for (double s : line.arc_lengths()) arm.r.push_back(r0 * (1.0 - 0.3 * s / line.length()));
  WrapAroundWire(arm.p, arm.r, wire);
  return arm;
}

// Spur positions (arc length on the arm) at least spur_spacing_min apart.
std::vector<double> SpurPositions(const GrapevineParams& gp, int n, double s_lo, double s_hi, Rng& rng) {
  const double span = std::max(0.0, s_hi - s_lo);
  n = std::min(n, 1 + int(span / gp.spur_spacing_min));
  const double slack = span - (n - 1) * gp.spur_spacing_min;
  std::vector<double> u(static_cast<size_t>(n));
  for (double& x : u) x = rng.Uniform(0.0, slack);
  std::sort(u.begin(), u.end());
  for (int i = 0; i < n; ++i) u[size_t(i)] += s_lo + i * gp.spur_spacing_min;
  return u;
}

void GrowSpurCordon(const GrapevineParams& gp, const agronomy::PruningRules& rules,
                    const Trellis& trellis, VineBuilder& b, PlantModel& plant, Rng& rng) {
  const DiameterRange diameters = MakeDiameterRange(gp, rules.spur.thickness_threshold);
  const int min_nodes = rules.spur.spur_nodes + 2;
  Rng trunk_rng = rng.Fork("trunk");
  const int trunk = GrowTrunk(gp, trellis, b, trunk_rng);
  const Polyline trunk_axis = b.Axis(trunk);

  struct SpurSite {
    int arm;
    double s;
    Rng rng;
  };
  std::vector<SpurSite> sites;
  std::vector<int> arm_ids;
  std::vector<Arm> arms;
  Rng count_rng = rng.Fork("spur-count");
  int per_arm[2] = {count_rng.UniformInt(gp.spurs_per_arm_min, gp.spurs_per_arm_max),
                    count_rng.UniformInt(gp.spurs_per_arm_min, gp.spurs_per_arm_max)};
  if (gp.spurs_total > 0) {
    const int first = count_rng.Bernoulli(0.5) ? gp.spurs_total / 2 : (gp.spurs_total + 1) / 2;
    per_arm[0] = first;
    per_arm[1] = gp.spurs_total - first;
  }
  for (const double side : {1.0, -1.0}) {
    Rng arm_rng = rng.Fork(side > 0 ? "arm+x" : "arm-x");
    arms.push_back(GrowArm(gp, trunk_axis.points().back(), side, trellis.wires.front(), arm_rng));
    const Arm& arm = arms.back();
    arm_ids.push_back(b.AddWood(SemanticClass::kCordon, trunk, trunk_axis.length(), arm.p, arm.r, kOldAge));
    const double s_lo = arm.horizontal_s + kSpurEndMargin;
    const double s_hi = arm.horizontal_s + gp.cordon_arm_length - kSpurEndMargin;
    for (double s : SpurPositions(gp, per_arm[side > 0 ? 0 : 1], s_lo, s_hi, arm_rng))
      sites.push_back({int(arms.size()) - 1, s, arm_rng.Fork("spur")});
  }

  // Spurs rise from the top of the cordon, some on a three-year arm. Their
  // canes are drawn first, because the spur must be long enough to carry
  // them clear of the wood below.
  struct SpurPlan {
    int spur;
    std::vector<CaneSpec> canes;
  };
  std::vector<SpurPlan> plans;
  const double base_radius_bound = b.CaneBaseRadiusBound();
  for (SpurSite& site : sites) {
    Rng& srng = site.rng;
    int base_organ = arm_ids[size_t(site.arm)];
    double base_s = site.s;
    const Polyline cordon = b.Axis(base_organ);
    double base_r = cordon.Interpolate(b.Radii(base_organ), base_s);
    Vec3 base = cordon.PointAt(base_s);
    if (srng.Bernoulli(gp.arm_probability)) {
      // An older arm: three-year wood the spur grew from, leaning off the cordon.
      const Vec3 dir = FromAngles(srng.Uniform(10, 35) * kDeg, srng.Uniform(0, 2 * std::numbers::pi));
      const double length = base_r + srng.Uniform(gp.arm_length_min, gp.arm_length_max);
      const double radius = 0.5 * gp.arm_diameter * srng.Uniform(0.9, 1.1);
      std::vector<Vec3> p;
      std::vector<double> r;
      StraightWood(base, dir, length, radius, radius, 0.0, &p, &r);
      const auto exit = b.ExitIndex(p, r, base_organ);
      if (exit && b.WoodFits(p, r, base_organ, *exit + 1)) {
        base_organ = b.AddWood(SemanticClass::kArm, base_organ, base_s, p, r, 3, *exit + 1);
        base_s = Polyline(p).length();
        base = p.back();
        base_r = r.back();
      }
    }
    SpurPlan plan;
    const int n = DrawCaneCount(gp.canes_per_region_weights, srng);
    // The lowest cane starts just clear of the wood the spur grows from.
    const double first = base_r + base_radius_bound + kClearance + srng.Uniform(0.001, 0.004);
    // Canes alternate sides along the row; a third one points across it.
    const double azimuth = (srng.Bernoulli(0.5) ? 0.0 : std::numbers::pi) + srng.Normal(0, 25 * kDeg);
    for (int k = 0; k < n; ++k) {
      CaneSpec c;
      c.attach_s = first + k * gp.cane_spacing_on_spur;
      const double side = k == 2 ? (srng.Bernoulli(0.5) ? 0.5 : -0.5) : double(k);
      c.azimuth = azimuth + side * std::numbers::pi;
      c.min_nodes = min_nodes;
      c.lean_max_deg = gp.cane_lean_max_deg;
      DrawCane(gp, diameters, srng, &c);
      plan.canes.push_back(c);
    }
    const double visible =
        std::max(gp.spur_length * srng.Uniform(0.9, 1.1), plan.canes.back().attach_s - base_r + 0.006);
    const Vec3 dir = FromAngles(srng.Uniform(0, 10) * kDeg, srng.Uniform(0, 2 * std::numbers::pi));
    double radius = 0.5 * gp.spur_diameter * srng.Uniform(0.9, 1.1);
    for (const CaneSpec& c : plan.canes) radius = std::max(radius, kSpurOverCane * b.CaneBaseRadius(c));
    std::vector<Vec3> p;
    std::vector<double> r;
    StraightWood(base, dir, base_r + visible, radius, std::max(radius, 0.5 * gp.spur_head_diameter), base_r,
                 &p, &r);
    const auto exit = b.ExitIndex(p, r, base_organ);
    if (!exit || !b.WoodFits(p, r, base_organ, *exit + 1)) continue;  // no room: no region here
    plan.spur = b.AddWood(SemanticClass::kSpur, base_organ, base_s, p, r, 2, *exit + 1);
    for (CaneSpec& c : plan.canes) c.parent = plan.spur;
    plans.push_back(std::move(plan));
  }

  // Canes with their nodes, region by region.
  for (size_t i = 0; i < plans.size(); ++i) {
    Rng crng = rng.Fork("canes-" + std::to_string(i));
    GraphRegion region;
    region.base_organ = plans[i].spur;
    region.anchor = b.Axis(plans[i].spur).points().front();
    for (const CaneSpec& c : plans[i].canes)
      if (auto id = b.AddCane(c, crng)) region.canes.push_back(*id);
    if (region.canes.empty()) continue;  // no room for any: the spur stays without a region
    region.id = int(plant.regions.size());
    plant.regions.push_back(std::move(region));
  }
  plant.cuts = agronomy::Prune(ToPlantGraph(plant, rules.thickness_span), rules, agronomy::RuleSet::kSpur);
}

// --- cane_pruned -------------------------------------------------------------

// Last year's fruiting cane on side `side`: from the head up past the
// fruiting wire, then tied along it, tapering; its end is last year's cut.
int GrowOldCane(const GrapevineParams& gp, const Wire& wire, int trunk, const Polyline& trunk_axis,
                double side, VineBuilder& b, Rng& rng) {
  const Vec3 head = trunk_axis.points().back();
  const double r0 = 0.55 * gp.old_cane_diameter, r1 = 0.4 * gp.old_cane_diameter;
  const double along = rng.Uniform(gp.old_cane_length_min, gp.old_cane_length_max);
  const double z_rest = wire.z + 0.5 * wire.diameter;
  const Vec3 p3(head.x() + side * kHeadReach, 0.0, z_rest + r0);
  const Vec3 p0 = head, p1 = head + Vec3(side * 0.02, 0, 0.6 * (p3.z() - head.z())),
             p2 = p3 - Vec3(side * 0.05, 0, 0);
  std::vector<Vec3> dense;
  for (int i = 0; i <= 60; ++i) {
    const double t = i / 60.0, m = 1 - t;
    dense.push_back(m * m * m * p0 + 3 * m * m * t * p1 + 3 * m * t * t * p2 + t * t * t * p3);
  }
  const double head_length = Polyline(dense).length();
  const double wave = rng.Uniform(0.0, 0.004), phase = rng.Uniform(0, 2 * std::numbers::pi);
  for (int i = 1; i <= 100; ++i) {
    const double u = i / 100.0;
    const double r = r0 + (r1 - r0) * (head_length + along * u) / (head_length + along);
    dense.emplace_back(p3.x() + side * along * u,
                       wave * std::sin(6 * u + phase) * std::sin(std::numbers::pi * u), z_rest + r);
  }
  std::vector<Vec3> p = Resample(dense);
  const Polyline line(p);
  std::vector<double> r;
  for (double s : line.arc_lengths()) r.push_back(r0 + (r1 - r0) * s / line.length());
  WrapAroundWire(p, r, wire);
  const auto exit = b.ExitIndex(p, r, trunk);
  const int id = b.AddWood(SemanticClass::kSpur, trunk, trunk_axis.length(), p, r, 2, exit ? *exit + 1 : 0);
  return id;
}

// A short piece of wood from the head, tried at a few directions around
// `azimuth` (rad; spread `spread` rad); nullopt when none fits.
std::optional<int> GrowHeadWood(SemanticClass cls, int age, int trunk, const Polyline& trunk_axis,
                                const std::vector<double>& trunk_r, double attach_s, double azimuth,
                                double spread, double lean_min_deg, double lean_max_deg, double visible,
                                double radius, double knob, VineBuilder& b, Rng& rng) {
  const Vec3 base = trunk_axis.PointAt(attach_s);
  const double base_r = trunk_axis.Interpolate(trunk_r, attach_s);
  for (int attempt = 0; attempt < kWoodAttempts; ++attempt) {
    const Vec3 dir =
        FromAngles(rng.Uniform(lean_min_deg, lean_max_deg) * kDeg, azimuth + rng.Uniform(-1, 1) * spread);
    std::vector<Vec3> p;
    std::vector<double> r;
    StraightWood(base, dir, base_r + visible, radius, knob, base_r, &p, &r);
    const auto exit = b.ExitIndex(p, r, trunk);
    if (!exit || !b.WoodFits(p, r, trunk, *exit + 1)) continue;
    return b.AddWood(cls, trunk, attach_s, p, r, age, *exit + 1);
  }
  return std::nullopt;
}

void GrowCanePruned(const GrapevineParams& gp, const agronomy::PruningRules& rules,
                    const Trellis& trellis, VineBuilder& b,
                    PlantModel& plant, Rng& rng) {
  const DiameterRange diameters = MakeDiameterRange(gp, rules.spur.thickness_threshold);
  constexpr int kMinNodes = 3;  // a future spur needs three
  Rng trunk_rng = rng.Fork("trunk");
  const int trunk = GrowTrunk(gp, trellis, b, trunk_rng);
  const Polyline trunk_axis = b.Axis(trunk);
  const std::vector<double> trunk_r = b.Radii(trunk);
  const double top_s = trunk_axis.length();
  const double base_radius_bound = b.CaneBaseRadiusBound();

  Rng shape = rng.Fork("shape");
  // A one-sided vine (scenario 3 of the rules) has no wood on side `missing`.
  const int missing = shape.Bernoulli(gp.one_sided_probability) ? (shape.Bernoulli(0.5) ? 0 : 1) : -1;
  std::vector<CaneSpec> canes;
  auto cane_flags = [&](CaneSpec& c, Rng& r) {
    c.dry = r.Bernoulli(gp.dry_probability);
    c.broken = !c.dry && r.Bernoulli(gp.broken_probability);
    DrawCane(gp, diameters, r, &c);
    if (c.dry)
      c.diameter =
          std::min(c.diameter, gp.cane_diameter_min + 0.3 * (gp.cane_diameter_max - gp.cane_diameter_min));
    if (c.broken) c.length *= r.Uniform(0.25, 0.6);
    c.min_nodes = kMinNodes;
  };
  for (int side_index : {0, 1}) {
    if (side_index == missing) continue;
    const double side = side_index == 0 ? -1.0 : 1.0;
    const double toward = side > 0 ? 0.0 : std::numbers::pi;
    Rng srng = rng.Fork(side > 0 ? "side+x" : "side-x");
    // Last year's fruiting cane, with this year's canes along it.
    if (srng.Bernoulli(gp.old_cane_probability)) {
      const int old = GrowOldCane(gp, trellis.wires.front(), trunk, trunk_axis, side, b, srng);
      Organ& o = plant.organs[size_t(old)];
      o.wound = true;
      o.dry = srng.Bernoulli(0.5 * gp.dry_probability);
      if (!o.dry) {
        const Polyline axis = b.Axis(old);
        // Canes grew from its nodes along the wire, past the head bend.
        double s = 0;
        while (s < axis.length() &&
               std::abs(axis.PointAt(s).x() - trunk_axis.points().back().x()) < kHeadReach)
          s += kStep;
        for (s += srng.Uniform(0.01, 0.05); s < axis.length() - 0.02;
             s += srng.Uniform(gp.shoot_spacing_min, gp.shoot_spacing_max)) {
          CaneSpec c;
          c.parent = old;
          c.attach_s = s;
          c.azimuth = (srng.Bernoulli(0.5) ? 0.0 : std::numbers::pi) + srng.Normal(0, 30 * kDeg);
          c.exit_min_deg = 10;
          c.exit_max_deg = 35;
          c.lean_max_deg = gp.cane_lean_max_deg;
          cane_flags(c, srng);
          // A shoot is thinner than the old cane it grew on, which rests on the wire.
          c.diameter = std::min(c.diameter, 1.8 * (axis.Interpolate(b.Radii(old), s) - 0.0005));
          canes.push_back(c);
        }
      }
    }
    // Last year's spur near the head, with one or two canes.
    if (srng.Bernoulli(gp.old_spur_probability)) {
      const int n = srng.Bernoulli(0.6) ? 2 : 1;
      const double top_r = trunk_r.back();
      const double first = top_r + base_radius_bound + kClearance + srng.Uniform(0.002, 0.006);
      const double visible = first - top_r + (n - 1) * gp.cane_spacing_on_spur + srng.Uniform(0.012, 0.025);
      const double azimuth = toward + srng.Uniform(-50, 50) * kDeg;
      std::vector<CaneSpec> on_spur;
      for (int k = 0; k < n; ++k) {
        CaneSpec c;
        c.attach_s = first + k * gp.cane_spacing_on_spur;
        c.azimuth = azimuth + (k == 0 ? 0.0 : std::numbers::pi + srng.Uniform(-40, 40) * kDeg);
        c.exit_min_deg = 25;
        c.exit_max_deg = 50;
        c.lean_max_deg = gp.cane_lean_max_deg;
        cane_flags(c, srng);
        on_spur.push_back(c);
      }
      double radius = 0.5 * gp.spur_diameter * srng.Uniform(0.9, 1.1);
      for (const CaneSpec& c : on_spur) radius = std::max(radius, kSpurOverCane * b.CaneBaseRadius(c));
      if (auto spur =
              GrowHeadWood(SemanticClass::kSpur, 2, trunk, trunk_axis, trunk_r, top_s, azimuth, 30 * kDeg, 20,
                           45, visible, radius, std::max(radius, 0.5 * gp.spur_head_diameter), b, srng)) {
        plant.organs[size_t(*spur)].wound = true;
        for (CaneSpec& c : on_spur) {
          c.parent = *spur;
          canes.push_back(c);
        }
      }
    }
    // A dead stub of two-year wood.
    if (srng.Bernoulli(gp.dry_probability)) {
      const double radius = 0.5 * gp.spur_diameter * srng.Uniform(0.7, 1.0);
      if (auto stub = GrowHeadWood(SemanticClass::kSpur, 2, trunk, trunk_axis, trunk_r,
                                   top_s - srng.Uniform(0.0, 0.04), toward, 60 * kDeg, 30, 70,
                                   srng.Uniform(0.03, 0.1), radius, radius, b, srng))
        plant.organs[size_t(*stub)].dry = true;
    }
  }
  // Old cut wounds on the head: stubs of older wood, cut flat.
  Rng wound_rng = rng.Fork("wounds");
  for (int k = wound_rng.UniformInt(gp.wounds_min, gp.wounds_max); k > 0; --k) {
    const double radius = wound_rng.Uniform(0.006, 0.011);
    if (auto stub = GrowHeadWood(SemanticClass::kArm, 4, trunk, trunk_axis, trunk_r,
                                 top_s - wound_rng.Uniform(0.005, 0.08),
                                 wound_rng.Uniform(0, 2 * std::numbers::pi), std::numbers::pi, 45, 85,
                                 wound_rng.Uniform(0.008, 0.025), radius, radius, b, wound_rng))
      plant.organs[size_t(*stub)].wound = true;
  }
  // A water shoot: a cane straight from the head, toward a side with wood.
  Rng water_rng = rng.Fork("water-shoot");
  if (water_rng.Bernoulli(gp.water_shoot_probability)) {
    const int side_index = missing >= 0 ? 1 - missing : (water_rng.Bernoulli(0.5) ? 0 : 1);
    CaneSpec c;
    c.parent = trunk;
    c.attach_s = top_s - water_rng.Uniform(0.08, 0.25);
    c.azimuth = (side_index == 0 ? std::numbers::pi : 0.0) + water_rng.Uniform(-60, 60) * kDeg;
    c.exit_min_deg = 60;
    c.exit_max_deg = 80;
    c.lean_max_deg = gp.cane_lean_max_deg + 10;
    cane_flags(c, water_rng);
    canes.push_back(c);
  }

  Rng crng = rng.Fork("canes");
  for (const CaneSpec& c : canes) b.AddCane(c, crng);  // no room: one cane fewer
  agronomy::PlantGraph graph = ToPlantGraph(plant, rules.thickness_span);
  plant.regions = agronomy::CaneSides(graph);
  graph.regions = plant.regions;
  plant.cuts = agronomy::Prune(graph, rules, agronomy::RuleSet::kCane);
}

}  // namespace

PlantModel GrowGrapevine(const GrapevineParams& params, const agronomy::PruningRules& rules,
                         uint64_t seed) {
  params.Validate();
  rules.Validate();
  PlantModel plant;
  plant.species = "grapevine";
  plant.seed = seed;
  plant.params =
      Json{{"grapevine", ToJson(params)}, {"rules", ToJson(rules)}};
  plant.trellis = MakeTrellis(params);
  const bool spur = params.training == "spur_cordon";
  VineBuilder builder(params, rules.thickness_span, rules.cane.bud_vertical_deg, &plant);
  builder.SetTrellis(*plant.trellis, 0.0);
  Rng rng = Rng::Stream(seed, 0, "grapevine");
  if (spur) {
    GrowSpurCordon(params, rules, *plant.trellis, builder, plant, rng);
  } else {
    GrowCanePruned(params, rules, *plant.trellis, builder, plant, rng);
  }
  return plant;
}

}  // namespace pb::plants
