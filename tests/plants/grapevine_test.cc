// The procedural grapevine over 200 seeds of each preset: determinism,
// structure, the botanical ranges of REFERENCE.md section 4, geometry (no
// cane through another organ's core, gaps between canes, wires), the
// realism the pipeline has to cope with, and the ground-truth cuts of both
// rule sets with every branch occurring.
#include "plants/grapevine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "core/error.h"
#include "organ_axis.h"

namespace pb::plants {
namespace {

constexpr int kSeeds = 200;
constexpr double kPi = 3.14159265358979323846;

using testing::Axis;
using testing::Radii;

// Count nodes (basal buds excluded, unless `basal`) of a cane by arc length.
std::vector<const Organ*> NodesOf(const PlantModel& plant, int cane, bool basal = false) {
  std::vector<const Organ*> nodes;
  for (const auto& o : plant.organs)
    if (o.cls == SemanticClass::kNode && o.parent == cane && o.basal == basal) nodes.push_back(&o);
  std::sort(nodes.begin(), nodes.end(), [](auto* a, auto* b) { return a->attach_s < b->attach_s; });
  return nodes;
}

GrapevineParams Preset(const std::string& name) {
  GrapevineParams p;
  p.ApplyPreset(name);
  return p;
}

bool IsSpurCordon(const GrapevineParams& p) { return p.training == "spur_cordon"; }

// The first vertex of `cane` after the one where it is `margin` clear of
// the core of `parent`; nullopt if it never leaves it.
std::optional<size_t> PastExit(const Organ& cane, const Organ& parent, double margin) {
  const Polyline axis = Axis(parent);
  const auto r = Radii(parent);
  for (size_t i = 0; i < cane.skeleton.size(); ++i) {
    double dist = 0;
    const double s = axis.Project(cane.skeleton[i].head<3>(), &dist);
    if (dist >= cane.skeleton[i][3] + axis.Interpolate(r, s) + margin) return i + 1;
  }
  return std::nullopt;
}

// The 200 vines of each preset, grown once.
class Vines : public ::testing::TestWithParam<std::string> {
 protected:
  static const std::vector<PlantModel>& Grown(const std::string& preset) {
    static std::map<std::string, std::vector<PlantModel>> cache;
    auto& v = cache[preset];
    if (v.empty())
      for (int seed = 1; seed <= kSeeds; ++seed)
        v.push_back(GrowGrapevine(Preset(preset), {}, uint64_t(seed)));
    return v;
  }
  const std::vector<PlantModel>& plants() const { return Grown(GetParam()); }
  GrapevineParams params() const { return Preset(GetParam()); }
  const agronomy::PruningRules rules_{};
};

INSTANTIATE_TEST_SUITE_P(Presets, Vines,
                         ::testing::Values("none", "vinum_potted", "field_spur_cordon", "field_cane_pruned"));

TEST_P(Vines, SameSeedGivesIdenticalPlantJsonAndSeedsDiffer) {
  std::set<std::string> distinct;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const std::string dump = DumpJson(PlantToJson(plants()[size_t(seed - 1)]));
    if (seed <= 40) {
      EXPECT_EQ(DumpJson(PlantToJson(GrowGrapevine(params(), rules_, uint64_t(seed)))), dump)
          << "seed " << seed;
    }
    distinct.insert(dump);
  }
  EXPECT_EQ(distinct.size(), size_t(kSeeds));
}

TEST_P(Vines, PlantJsonRoundTripsByteIdentically) {
  for (const auto& plant : plants()) {
    const std::string dump = DumpJson(PlantToJson(plant));
    const PlantModel back = PlantFromJson(ParseJson(dump, "mem"), "mem");
    ASSERT_EQ(DumpJson(PlantToJson(back)), dump) << "seed " << plant.seed;
  }
}

TEST_P(Vines, ParamsAreRecordedAndGrowTheSameVineAgain) {
  const PlantModel& plant = plants()[0];
  const Json& recorded = plant.params;
  const auto gp = FromJson<GrapevineParams>(recorded["grapevine"], "plant.json params.grapevine");
  const auto rules = FromJson<agronomy::PruningRules>(recorded["rules"], "plant.json params.rules");
  EXPECT_EQ(ToJson(gp), ToJson(params()));
  EXPECT_EQ(gp.preset, GetParam());
  EXPECT_EQ(DumpJson(PlantToJson(GrowGrapevine(gp, rules, plant.seed))), DumpJson(PlantToJson(plant)));
}

TEST_P(Vines, OrgansFormTheVineStructureWithWoodAges) {
  const bool spur = IsSpurCordon(params());
  for (const auto& plant : plants()) {
    ASSERT_TRUE(plant.trellis.has_value());
    for (size_t i = 0; i < plant.organs.size(); ++i) {
      const Organ& o = plant.organs[i];
      ASSERT_EQ(o.id, int(i));
      if (o.parent < 0) {
        EXPECT_EQ(o.cls, SemanticClass::kTrunk);
        EXPECT_EQ(i, 0u);
        continue;
      }
      ASSERT_LT(o.parent, o.id) << "parents come first";
      const Organ& parent = plant.organs[size_t(o.parent)];
      std::set<SemanticClass> allowed;
      switch (o.cls) {
        case SemanticClass::kCordon:
          allowed = {SemanticClass::kTrunk};
          break;
        case SemanticClass::kArm:
          allowed = {spur ? SemanticClass::kCordon : SemanticClass::kTrunk};
          break;
        case SemanticClass::kSpur:
          allowed =
              spur ? std::set{SemanticClass::kCordon, SemanticClass::kArm} : std::set{SemanticClass::kTrunk};
          break;
        case SemanticClass::kCane:
          allowed =
              spur ? std::set{SemanticClass::kSpur} : std::set{SemanticClass::kSpur, SemanticClass::kTrunk};
          break;
        case SemanticClass::kNode:
          allowed = {SemanticClass::kCane};
          break;
        default:
          ADD_FAILURE() << "unexpected class " << ClassName(o.cls);
      }
      EXPECT_TRUE(allowed.count(parent.cls)) << ClassName(o.cls) << " on " << ClassName(parent.cls);
      // Every organ starts on its parent's axis at its attach_s.
      const Vec3 start = o.skeleton.empty() ? o.position : Vec3(o.skeleton[0].head<3>());
      EXPECT_LT((Axis(parent).PointAt(o.attach_s) - start).norm(), 1e-9) << ClassName(o.cls);
      // Wood ages: canes one year, spurs (and old fruiting canes) two, arms three or more.
      if (o.cls == SemanticClass::kCane) {
        EXPECT_EQ(o.wood_age, 1);
      }
      if (o.cls == SemanticClass::kSpur) {
        EXPECT_EQ(o.wood_age, 2);
      }
      if (o.cls == SemanticClass::kArm) {
        EXPECT_GE(o.wood_age, 3);
      }
      if (o.cls == SemanticClass::kCordon || o.cls == SemanticClass::kTrunk) {
        EXPECT_GE(o.wood_age, 4);
      }
    }
    EXPECT_NEAR(plant.organs[0].skeleton.back().z(), params().trunk_height, 1e-9);
  }
}

TEST_P(Vines, CordonArmsAndSpursFollowTheRanges) {
  const GrapevineParams p = params();
  if (!IsSpurCordon(p)) GTEST_SKIP() << "no cordon";
  std::map<int, int> per_arm, per_vine;
  int arms = 0, spurs = 0;
  for (const auto& plant : plants()) {
    std::map<int, std::vector<double>> by_cordon;
    int cordons = 0, vine_spurs = 0;
    for (const auto& o : plant.organs) {
      if (o.cls == SemanticClass::kCordon) {
        ++cordons;
        // The horizontal part lies on the cordon wire, along the row, within the bay.
        const auto& tip = o.skeleton.back();
        EXPECT_NEAR(std::abs(tip.x()), p.cordon_arm_length + 0.8 * (p.cordon_height - p.trunk_height), 0.01);
        EXPECT_NEAR(tip.z(), p.cordon_height, 0.02);
      }
      if (o.cls == SemanticClass::kArm) ++arms;
      if (o.cls != SemanticClass::kSpur) continue;
      ++spurs;
      ++vine_spurs;
      int c = o.parent;
      while (plant.organs[size_t(c)].cls != SemanticClass::kCordon) c = plant.organs[size_t(c)].parent;
      const Organ& first = plant.organs[size_t(o.parent)];
      by_cordon[c].push_back(first.cls == SemanticClass::kArm ? first.attach_s : o.attach_s);
      EXPECT_GT(Axis(o).TangentAt(0).z(), std::cos(10.5 * kPi / 180)) << "spurs rise roughly vertically";
    }
    EXPECT_EQ(cordons, 2);
    ++per_vine[vine_spurs];
    for (auto& [arm, s] : by_cordon) {
      std::sort(s.begin(), s.end());
      ++per_arm[int(s.size())];
      for (size_t k = 1; k < s.size(); ++k) EXPECT_GE(s[k] - s[k - 1], p.spur_spacing_min - 1e-12);
    }
  }
  if (p.spurs_total > 0) {
    EXPECT_EQ(per_vine[p.spurs_total], kSeeds) << "spurs_total spurs on every vine";
  } else {
    for (int n = p.spurs_per_arm_min; n <= p.spurs_per_arm_max; ++n)
      EXPECT_GT(per_arm[n], 0) << n << " spurs per arm never occurred";
  }
  if (p.arm_probability > 0) {
    EXPECT_GT(arms, 0) << "no spur on a three-year arm";
  }
  std::printf("[ stats    ] %s: %.2f spurs per vine, %.1f %% on three-year arms\n", GetParam().c_str(),
              double(spurs) / kSeeds, 100.0 * arms / spurs);
}

TEST_P(Vines, RegionsHoldOneToThreeCanesFromTheBase) {
  const GrapevineParams p = params();
  if (!IsSpurCordon(p)) GTEST_SKIP() << "cane_pruned regions are the vine's sides";
  std::map<size_t, int> canes_per_region;
  for (const auto& plant : plants()) {
    ASSERT_FALSE(plant.regions.empty());
    std::set<int> region_spurs;
    for (size_t i = 0; i < plant.regions.size(); ++i) {
      const auto& region = plant.regions[i];
      EXPECT_EQ(region.id, int(i));
      const Organ& spur = plant.organs[size_t(region.base_organ)];
      EXPECT_EQ(spur.cls, SemanticClass::kSpur);
      EXPECT_TRUE(region_spurs.insert(region.base_organ).second) << "spur in two regions";
      EXPECT_LT((region.anchor - Vec3(spur.skeleton[0].head<3>())).norm(), 1e-12);
      ++canes_per_region[region.canes.size()];
      ASSERT_GE(region.canes.size(), 1u);
      ASSERT_LE(region.canes.size(), 3u);
      for (size_t k = 0; k < region.canes.size(); ++k) {
        const Organ& cane = plant.organs[size_t(region.canes[k])];
        EXPECT_EQ(cane.parent, region.base_organ);
        // The basal cane first: nearest the cordon.
        if (k > 0) {
          EXPECT_GT(cane.attach_s, plant.organs[size_t(region.canes[k - 1])].attach_s);
        }
        EXPECT_GE(int(NodesOf(plant, cane.id).size()), rules_.spur.spur_nodes + 2);
      }
    }
  }
  for (size_t n = 1; n <= 3; ++n)
    EXPECT_GT(canes_per_region[n], 0) << n << " canes per region never occurred";
  std::printf("[ stats    ] %s: regions with 1/2/3 canes: %d / %d / %d\n", GetParam().c_str(),
              canes_per_region[1], canes_per_region[2], canes_per_region[3]);
}

TEST_P(Vines, NodesFollowTheBotanicalRanges) {
  const GrapevineParams p = params();
  std::map<int, std::pair<double, int>> by_index;  // internode number -> (sum, count)
  double internode_sum = 0, length_sum = 0;
  int internodes = 0, canes = 0, nodes_total = 0, basal_total = 0, most = 0;
  std::map<std::string, int> buds;
  for (const auto& plant : plants())
    for (const auto& cane : plant.organs) {
      if (cane.cls != SemanticClass::kCane) continue;
      const Polyline axis = Axis(cane);
      const auto radii = Radii(cane);
      const auto nodes = NodesOf(plant, cane.id);
      const auto basal = NodesOf(plant, cane.id, true);
      ASSERT_FALSE(nodes.empty());
      const auto exit = PastExit(cane, plant.organs[size_t(cane.parent)], 0.002);
      ASSERT_TRUE(exit.has_value());
      const double exit_s = axis.arc_lengths()[std::min(*exit, cane.skeleton.size() - 1)];
      for (const Organ* b : basal) {
        EXPECT_EQ(b->rank, 0);
        EXPECT_LT(b->attach_s, nodes.front()->attach_s) << "basal buds sit below the count nodes";
      }
      for (size_t m = 0; m < nodes.size(); ++m) {
        const Organ& n = *nodes[m];
        EXPECT_EQ(n.rank, int(m) + 1) << "count nodes numbered from the base";
        EXPECT_LT((n.position - axis.PointAt(n.attach_s)).norm(), 1e-9);
        EXPECT_NEAR(n.radius, p.node_swelling * axis.Interpolate(radii, n.attach_s), 1e-12);
        EXPECT_NEAR(n.bud_direction.norm(), 1.0, 1e-9);
        // The bud points away from the cane, not along it.
        EXPECT_LT(std::abs(n.bud_direction.dot(axis.TangentAt(n.attach_s))), 0.5);
        EXPECT_EQ(n.bud, agronomy::BudOrientationName(agronomy::ClassifyBud(
                             n.bud_direction, axis.TangentAt(n.attach_s), rules_.cane.bud_vertical_deg)));
        ++buds[n.bud];
        // The first internode starts where the cane leaves its parent's wood.
        const double gap = n.attach_s - (m == 0 ? exit_s : nodes[m - 1]->attach_s);
        EXPECT_LE(gap, p.internode_max + 1e-12);
        EXPECT_GE(gap, p.first_internode_scale * p.internode_min - 1e-12);
        by_index[int(std::min<size_t>(m, 4))].first += gap;
        ++by_index[int(std::min<size_t>(m, 4))].second;
        internode_sum += gap;
        ++internodes;
      }
      // Buds alternate sides (where the cane runs on rather than kinks).
      for (size_t m = 1; m < nodes.size(); ++m) {
        if (axis.TangentAt(nodes[m]->attach_s).dot(axis.TangentAt(nodes[m - 1]->attach_s)) < 0.9) continue;
        EXPECT_LT(nodes[m]->bud_direction.dot(nodes[m - 1]->bud_direction), 0.5);
      }
      EXPECT_LE(axis.length(), p.cane_length_max + 0.05);
      length_sum += axis.length();
      nodes_total += int(nodes.size());
      basal_total += int(basal.size());
      most = std::max(most, int(nodes.size()));
      ++canes;
    }
  const double mean = internode_sum / internodes;
  EXPECT_GE(mean, 0.04);
  EXPECT_LE(mean, 0.08);
  // Shorter near the base.
  auto m = [&](int k) { return by_index[k].first / by_index[k].second; };
  EXPECT_LT(m(0), m(1));
  EXPECT_LT(m(1), m(4));
  EXPECT_GT(basal_total, 0);
  for (const char* b : {"up", "side"}) EXPECT_GT(buds[b], 0) << "no bud points " << b;
  if (!IsSpurCordon(p)) {
    EXPECT_GT(buds["down"], 0) << "no bud points down";
  }
  std::printf(
      "[ stats    ] %s: %d canes, mean length %.2f m, %.1f count nodes per cane (most %d), %.2f basal buds; "
      "internode mean %.1f mm, by number 1/2/3/4/5+: %.1f %.1f %.1f %.1f %.1f mm; buds up/side/down "
      "%d/%d/%d\n",
      GetParam().c_str(), canes, length_sum / canes, double(nodes_total) / canes, most,
      double(basal_total) / canes, 1e3 * mean, 1e3 * m(0), 1e3 * m(1), 1e3 * m(2), 1e3 * m(3), 1e3 * m(4),
      buds["up"], buds["side"], buds["down"]);
}

TEST_P(Vines, DiametersTaperAndCanesFallOnBothSidesOfTheThreshold) {
  const GrapevineParams p = params();
  int thin = 0, thick = 0;
  double lo = 1, hi = 0;
  std::map<SemanticClass, std::pair<double, int>> wood;  // basal diameter sums
  for (const auto& plant : plants()) {
    const auto graph = ToPlantGraph(plant, rules_.thickness_span);
    for (const auto& o : graph.organs) {
      if (o.axis.empty()) continue;
      // Wood tapers; the trunk flares at its foot (and may carry a knobby head).
      EXPECT_GE(o.radius.front(),
                o.cls == SemanticClass::kTrunk ? o.radius[o.radius.size() / 2] : o.radius.back())
          << ClassName(o.cls) << " tapers";
      wood[o.cls].first += 2 * o.radius[std::min<size_t>(o.radius.size() - 1, 8)];
      ++wood[o.cls].second;
      if (o.cls != SemanticClass::kCane) continue;
      const double d = o.diameter;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
      EXPECT_GE(d, p.cane_diameter_min - 1e-9);
      EXPECT_LE(d, p.cane_diameter_max + 1e-9);
      EXPECT_GE(std::abs(d - rules_.spur.thickness_threshold), p.threshold_clearance - 1e-9) << d;
      (d < rules_.spur.thickness_threshold ? thin : thick)++;
    }
  }
  EXPECT_GE(thin, 0.2 * (thin + thick));
  EXPECT_GE(thick, 0.2 * (thin + thick));
  std::string stats;
  for (const auto& [cls, sum] : wood) {
    char part[64];
    std::snprintf(part, sizeof(part), " %s %.1f", std::string(ClassName(cls)).c_str(), 1e3 * sum.first / sum.second);
    stats += part;
  }
  std::printf(
      "[ stats    ] %s: canes < 7 mm: %d, >= 7 mm: %d (%.1f %% thin); basal diameter %.2f..%.2f mm; "
      "mean diameter near the base (mm):%s\n",
      GetParam().c_str(), thin, thick, 100.0 * thin / (thin + thick), lo * 1e3, hi * 1e3, stats.c_str());
}

// A cane's core never passes through another organ's core, a wire's core,
// and keeps `gap` of air (buds included: radius x `bud`) to every other cane.
// Near its attachment, inside the wood it grows from, it may merge with that
// wood and with its sibling canes; once out it never touches them again.
void ExpectNoCaneCollisions(const PlantModel& plant, double gap, double bud) {
  constexpr double kExitMargin = 0.003;
  const size_t n = plant.organs.size();
  std::vector<Eigen::AlignedBox3d> boxes(n);  // outer surface bounds
  for (const auto& o : plant.organs) {
    if (o.skeleton.empty()) continue;
    for (const auto& q : o.skeleton) boxes[size_t(o.id)].extend(Vec3(q.head<3>()));
    const auto r = Radii(o);
    const double rmax = *std::max_element(r.begin(), r.end()) * bud + gap;
    boxes[size_t(o.id)].min().array() -= rmax;
    boxes[size_t(o.id)].max().array() += rmax;
  }
  for (const auto& cane : plant.organs) {
    if (cane.cls != SemanticClass::kCane) continue;
    const Organ& parent = plant.organs[size_t(cane.parent)];
    const auto exit = PastExit(cane, parent, kExitMargin);
    ASSERT_TRUE(exit.has_value()) << "seed " << plant.seed << ": cane " << cane.id
                                  << " never leaves its parent";
    // Out within the builder's 5 cm (at a 2 mm margin; this test asks 3 mm).
    EXPECT_LE(Axis(cane).arc_lengths()[std::min(*exit, cane.skeleton.size() - 1)], 0.065);
    // Wires: never through their core.
    for (const Wire& w : plant.trellis->wires)
      for (const auto& q : cane.skeleton)
        ASSERT_GE(std::hypot(q.y() - w.y, q.z() - w.z), q[3] + 0.5 * w.diameter)
            << "seed " << plant.seed << ": cane " << cane.id << " through wire " << w.name;
    for (const auto& other : plant.organs) {
      if (other.skeleton.empty() || other.id == cane.id) continue;
      if (!boxes[size_t(other.id)].intersects(boxes[size_t(cane.id)])) continue;
      const bool is_parent = other.id == cane.parent;
      const bool grandparent = other.id == parent.parent;
      const bool sibling = other.parent == cane.parent;
      const bool both_canes = other.cls == SemanticClass::kCane;
      // Against a sibling only the parts outside the parent count.
      size_t from = 0;
      if (sibling) {
        // A stub that never leaves the parent's zone is all inside it.
        const auto other_exit = PastExit(other, parent, kExitMargin);
        if (!other_exit) continue;
        from = std::min(*other_exit, other.skeleton.size() - 2);
      }
      std::vector<Vec3> pts;
      std::vector<double> rs;
      for (size_t k = from; k < other.skeleton.size(); ++k) {
        pts.push_back(other.skeleton[k].head<3>());
        rs.push_back(other.skeleton[k][3]);
      }
      const Polyline other_axis(std::move(pts));
      // Canes keep the pipeline's gap to each other and to wood they do not grow from.
      const bool keep_gap = !is_parent && !grandparent && (both_canes || !sibling);
      for (size_t i = (is_parent || sibling) ? *exit : 0; i < cane.skeleton.size(); ++i) {
        const Vec3 q = cane.skeleton[i].head<3>();
        if (boxes[size_t(other.id)].exteriorDistance(q) > cane.skeleton[i][3] * bud) continue;
        double dist = 0;
        const double s = other_axis.Project(q, &dist);
        const double ro = other_axis.Interpolate(rs, s);
        ASSERT_GE(dist, cane.skeleton[i][3] + ro)
            << "seed " << plant.seed << ": cane " << cane.id << " vertex " << i << " passes through "
            << ClassName(other.cls) << " " << other.id;
        if (keep_gap) {
          ASSERT_GE(dist, (cane.skeleton[i][3] + ro) * (both_canes ? bud : 1.0) + gap - 1e-6)
              << "seed " << plant.seed << ": cane " << cane.id << " vertex " << i << " touches "
              << ClassName(other.cls) << " " << other.id;
        }
      }
    }
  }
}

TEST_P(Vines, NoCanePassesThroughAnotherOrganOrWire) {
  const GrapevineParams p = params();
  const double bud = p.node_swelling * (kBudOffsetScale + kBudRadiusScale);
  for (const auto& plant : plants()) {
    ExpectNoCaneCollisions(plant, p.cane_gap, bud);
    if (HasFatalFailure()) return;
  }
}

// 2D segment intersection in the x-z plane (the front view).
bool CrossInFront(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  auto cross = [](double ux, double uz, double vx, double vz) { return ux * vz - uz * vx; };
  const double d1 = cross(b.x() - a.x(), b.z() - a.z(), c.x() - a.x(), c.z() - a.z());
  const double d2 = cross(b.x() - a.x(), b.z() - a.z(), d.x() - a.x(), d.z() - a.z());
  const double d3 = cross(d.x() - c.x(), d.z() - c.z(), a.x() - c.x(), a.z() - c.z());
  const double d4 = cross(d.x() - c.x(), d.z() - c.z(), b.x() - c.x(), b.z() - c.z());
  return d1 * d2 < 0 && d3 * d4 < 0;
}

TEST_P(Vines, CanesLeanOnAndPassOutsideWiresCrossEachOtherAndArchOver) {
  const GrapevineParams p = params();
  int leaning = 0, outside = 0, crossing = 0, drooping = 0, canes = 0, vines_with_crossing = 0;
  for (const auto& plant : plants()) {
    std::vector<const Organ*> list;
    for (const auto& o : plant.organs)
      if (o.cls == SemanticClass::kCane) list.push_back(&o);
    canes += int(list.size());
    for (const Organ* c : list) {
      bool lean = false, out = false;
      for (const Wire& w : plant.trellis->wires) {
        if (w.name.rfind("catch", 0) != 0) continue;
        for (const auto& q : c->skeleton) {
          const double d = std::hypot(q.y() - w.y, q.z() - w.z) - q[3] - 0.5 * w.diameter;
          lean |= d < 0.002;
          out |= std::abs(q.z() - w.z) < 0.005 && std::abs(q.y()) > std::abs(w.y) + 0.5 * w.diameter;
        }
      }
      leaning += lean;
      outside += out;
      double top = 0;
      for (const auto& q : c->skeleton) top = std::max(top, q.z());
      drooping += c->skeleton.back().z() < top - 0.03;
    }
    if (plant.seed > 20) continue;  // crossings: the first 20 vines
    int here = 0;
    for (size_t i = 0; i < list.size(); ++i)
      for (size_t j = i + 1; j < list.size(); ++j) {
        bool cross = false;
        const auto& a = list[i]->skeleton;
        const auto& b = list[j]->skeleton;
        for (size_t u = 0; u + 1 < a.size() && !cross; u += 2)
          for (size_t v = 0; v + 1 < b.size() && !cross; v += 2)
            cross = CrossInFront(a[u].head<3>(), a[std::min(u + 2, a.size() - 1)].head<3>(), b[v].head<3>(),
                                 b[std::min(v + 2, b.size() - 1)].head<3>());
        here += cross;
      }
    crossing += here;
    vines_with_crossing += here > 0;
  }
  EXPECT_GT(leaning, 0);
  EXPECT_GT(outside, 0);
  EXPECT_GT(crossing, 0);
  // Canes that reach well above the top wire arch over.
  if (p.cane_length_max > p.catch_wire_heights.back() + 0.45) {
    EXPECT_GT(drooping, 0);
  }
  std::printf(
      "[ stats    ] %s: of %d canes %.1f %% lean on a catch wire, %.1f %% pass outside one, %.1f %% arch "
      "over; %d crossing pairs in the front view in %d of the first 20 vines\n",
      GetParam().c_str(), canes, 100.0 * leaning / canes, 100.0 * outside / canes, 100.0 * drooping / canes,
      crossing, vines_with_crossing);
}

TEST_P(Vines, CutsLieOnTheirOrganAxesInsideTheirIntervals) {
  const bool spur = IsSpurCordon(params());
  int without_cuts = 0;
  for (const auto& plant : plants()) {
    // A cane-pruned vine may need none (one cane, kept as its fruiting cane).
    without_cuts += plant.cuts.empty();
    if (spur) {
      ASSERT_FALSE(plant.cuts.empty()) << "seed " << plant.seed;
    }
    const auto graph = ToPlantGraph(plant, rules_.thickness_span);
    for (size_t i = 0; i < plant.cuts.size(); ++i) {
      const auto& cut = plant.cuts[i];
      EXPECT_EQ(cut.id, int(i));
      ASSERT_GE(cut.organ, 0);
      const Organ& organ = plant.organs[size_t(cut.organ)];
      const Polyline axis = Axis(organ);
      double dist = 0;
      axis.Project(cut.position, &dist);
      EXPECT_LT(dist, 1e-6);
      EXPECT_LT((axis.PointAt(cut.s) - cut.position).norm(), 1e-9);
      EXPECT_LT((axis.TangentAt(cut.s) - cut.axis).norm(), 1e-9);
      EXPECT_NEAR(cut.diameter, 2 * axis.Interpolate(Radii(organ), cut.s), 1e-9);
      EXPECT_LT(cut.valid_s0, cut.valid_s1) << cut.rule;
      EXPECT_GE(cut.s, cut.valid_s0);
      EXPECT_LE(cut.s, cut.valid_s1);
      EXPECT_GE(cut.valid_s0, 0.0);
      EXPECT_LE(cut.valid_s1, axis.length());
      ASSERT_GE(cut.region, 0);
      ASSERT_LT(cut.region, int(plant.regions.size()));
      const auto& region = plant.regions[size_t(cut.region)];
      const auto nodes = NodesOf(plant, cut.organ);
      auto no_node_inside = [&] {
        for (const Organ* node : nodes)
          EXPECT_FALSE(node->attach_s > cut.valid_s0 && node->attach_s < cut.valid_s1);
      };
      using agronomy::CutType;
      switch (cut.type) {
        case CutType::kRemoval:
          EXPECT_EQ(cut.organ, region.base_organ);
          break;
        case CutType::kBaseBud:
        case CutType::kSpur:
        case CutType::kReplacement: {
          EXPECT_NE(std::find(region.canes.begin(), region.canes.end(), cut.organ), region.canes.end());
          no_node_inside();
          const bool thin = graph.organ(cut.organ).diameter < rules_.spur.thickness_threshold;
          EXPECT_EQ(thin, cut.type == CutType::kBaseBud);
          // Above the kept count nodes.
          const int keep = thin ? rules_.spur.base_bud_nodes : rules_.spur.spur_nodes;
          EXPECT_GT(cut.valid_s0, nodes[size_t(keep) - 1]->attach_s);
          EXPECT_LT(cut.valid_s1, nodes[size_t(keep)]->attach_s);
          break;
        }
        case CutType::kFutureSpur:
          EXPECT_EQ(organ.cls, SemanticClass::kCane);
          no_node_inside();
          EXPECT_GT(cut.valid_s0, nodes[1]->attach_s) << "at least two nodes kept";
          break;
        case CutType::kRemoveOneYear:
          EXPECT_EQ(organ.cls, SemanticClass::kCane);
          EXPECT_LT(cut.valid_s1, nodes[0]->attach_s) << "below the first count node";
          break;
        case CutType::kRemoveTwoYear:
          EXPECT_EQ(organ.wood_age, 2);
          break;
        case CutType::kRemoveDry:
          EXPECT_TRUE(organ.dry);
          break;
        default:
          ADD_FAILURE() << "cut type " << agronomy::CutTypeName(cut.type);
      }
      EXPECT_EQ(spur, cut.type == CutType::kRemoval || cut.type == CutType::kBaseBud ||
                          cut.type == CutType::kSpur || cut.type == CutType::kReplacement);
    }
    // The truth is what the rules say on the true graph.
    const std::vector<agronomy::Cut> again =
        spur ? agronomy::PruneSpurRegions(graph, rules_.spur) : agronomy::PruneCanes(graph, rules_.cane);
    ASSERT_EQ(agronomy::CutsToJson(again), agronomy::CutsToJson(plant.cuts)) << "seed " << plant.seed;
  }
  EXPECT_LE(without_cuts, kSeeds / 20);
}

TEST_P(Vines, EveryBranchOfTheRulesOccurs) {
  std::map<std::string, int> seen;
  if (IsSpurCordon(params())) {
    const std::string thin = "< 7 mm", thick = ">= 7 mm";
    const std::string bb = ": base-bud cut", spur = ": spur cut", rest = ": remove the rest of the region";
    const std::string then = "; then ";
    const std::string two_thin = "2 canes, lowest " + thin + bb, three_thin = "3 canes, lowest " + thin + bb;
    const std::set<std::string> expected = {
        "1 cane, " + thin + bb,
        "1 cane, " + thick + spur,
        two_thin,
        two_thin + then + "1 cane, " + thin + bb,
        two_thin + then + "1 cane, " + thick + spur,
        "2 canes, lowest " + thick + spur,
        "2 canes, lowest " + thick + rest,
        "3 canes, lowest " + thick + ": replacement cut",
        "3 canes, lowest " + thick + rest,
        three_thin,
        three_thin + then + "2 canes, lowest " + thick + spur,
        three_thin + then + "2 canes, lowest " + thick + rest,
        three_thin + then + two_thin,
        three_thin + then + two_thin + then + "1 cane, " + thin + bb,
        three_thin + then + two_thin + then + "1 cane, " + thick + spur,
    };
    for (const auto& plant : plants())
      for (const auto& cut : plant.cuts) ++seen[cut.rule];
    for (const auto& rule : expected) EXPECT_GT(seen[rule], 0) << "never produced: " << rule;
    for (const auto& [rule, n] : seen) EXPECT_TRUE(expected.count(rule)) << "unexpected rule: " << rule;
    int least = 1 << 30;
    for (const auto& rule : expected) least = std::min(least, seen[rule]);
    std::printf("[ stats    ] %s: %zu flowchart branches, rarest produced %d times\n", GetParam().c_str(),
                expected.size(), least);
    return;
  }
  // Gentle pruning: each scenario and each table-1 action.
  const std::set<std::string> scenarios = {
      "scenario 1: a fruiting cane and a future spur per side",
      "scenario 2: two fruiting canes from one side",
      "scenario 2: one fruiting cane",
      "scenario 3: one-sided vine, two fruiting canes and two future spurs",
      "scenario 3: one-sided vine, one fruiting cane and two future spurs",
      "scenario 3: one-sided vine, one fruiting cane and one future spur",
  };
  const std::set<std::string> actions = {
      "future spur, side A: cut after the 2nd suitable node, middle of the edge",
      "future spur, side B: cut after the 2nd suitable node, middle of the edge",
      "future spur (scenario 4: ranked first for both roles)",
      "future spur (scenario 4: the branch ranked first for both roles stays the fruiting cane)",
      "other one-year cane, cut after its basal bud at eps distance",
      "other one-year cane without a basal bud, cut at eps distance",
      "two-year-old wood, cut at (min_d + max_d) / 2 past its source",
      "two-year-old wood above a kept cane, cut at (min_d + max_d) / 2 past it",
      "dry wood, cut at its base without distance",
  };
  std::map<std::string, int> seen_scenario, seen_action;
  for (const auto& plant : plants())
    for (const auto& cut : plant.cuts) {
      const size_t split = cut.rule.find("; ");
      ASSERT_NE(split, std::string::npos) << cut.rule;
      ++seen_scenario[cut.rule.substr(0, split)];
      const std::string action = cut.rule.substr(split + 2);
      bool known = false;
      for (const auto& a : actions)
        if (action.rfind(a, 0) == 0 ||
            (a.rfind("future spur (", 0) == 0 && action.find(a.substr(12)) != std::string::npos)) {
          ++seen_action[a];
          known = true;
        }
      EXPECT_TRUE(known) << "unexpected action: " << action;
    }
  for (const auto& s : scenarios) EXPECT_GT(seen_scenario[s], 0) << "never occurred: " << s;
  for (const auto& a : actions) EXPECT_GT(seen_action[a], 0) << "never produced: " << a;
  std::string stats;
  for (const auto& [s, n] : seen_scenario) stats += "\n             " + std::to_string(n) + "  " + s;
  for (const auto& [a, n] : seen_action) stats += "\n             " + std::to_string(n) + "  " + a;
  std::printf("[ stats    ] %s: cuts by scenario and action:%s\n", GetParam().c_str(), stats.c_str());
}

TEST_P(Vines, CanePrunedVinesHaveTheirOldWoodDryBrokenAndWounds) {
  if (IsSpurCordon(params())) GTEST_SKIP() << "spur_cordon";
  int dry = 0, broken = 0, wounds = 0, old_canes = 0, one_sided = 0, water = 0;
  for (const auto& plant : plants()) {
    bool sides[2] = {false, false};
    for (const auto& o : plant.organs) {
      dry += o.dry;
      broken += o.broken;
      wounds += o.wound && o.cls == SemanticClass::kArm;
      old_canes += o.cls == SemanticClass::kSpur && Axis(o).length() > 0.2;
      water += o.cls == SemanticClass::kCane && o.parent == 0;
      if (o.cls != SemanticClass::kNode && o.parent >= 0) sides[Axis(o).PointAt(0.1).x() > 0] = true;
    }
    one_sided += !(sides[0] && sides[1]);
    EXPECT_GE(plant.regions.size(), 1u);
    EXPECT_LE(plant.regions.size(), 2u);
  }
  EXPECT_GT(dry, 0);
  EXPECT_GT(broken, 0);
  EXPECT_GT(wounds, 0);
  EXPECT_GT(one_sided, 0);
  EXPECT_GT(water, 0);
  std::printf(
      "[ stats    ] %s: per vine %.2f old fruiting canes, %.2f dry, %.2f broken, %.2f wounds, %.2f water "
      "shoots; %d one-sided vines\n",
      GetParam().c_str(), old_canes / double(kSeeds), dry / double(kSeeds), broken / double(kSeeds),
      wounds / double(kSeeds), water / double(kSeeds), one_sided);
}

// Crowded vines (many spurs, long leaning bendy canes) run out of room: canes
// get shortened or dropped, never grown through each other.
TEST(GrapevineCrowded, CanesAreShortenedOrDroppedInsteadOfOverlapping) {
  GrapevineParams p;
  p.spurs_per_arm_min = p.spurs_per_arm_max = 12;
  p.spur_spacing_min = 0.035;
  p.canes_per_region_weights = {0, 0, 1};
  p.cane_length_min = 1.0;
  p.cane_length_max = 1.4;
  p.cane_lean_max_deg = 60;
  p.cane_curvature = 2.0;
  const agronomy::PruningRules rules;
  int dropped = 0, shortened = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const PlantModel plant = GrowGrapevine(p, rules, seed);
    ExpectNoCaneCollisions(plant, p.cane_gap, p.node_swelling * (kBudOffsetScale + kBudRadiusScale));
    for (const auto& r : plant.regions) dropped += 3 - int(r.canes.size());
    dropped += 3 * (24 - int(plant.regions.size()));
    for (const auto& o : plant.organs) {
      if (o.cls != SemanticClass::kCane) continue;
      shortened += Axis(o).length() < p.cane_length_min - 1e-9;
      EXPECT_GE(int(NodesOf(plant, o.id).size()), rules.spur.spur_nodes + 2);
    }
    EXPECT_EQ(
        agronomy::CutsToJson(agronomy::PruneSpurRegions(ToPlantGraph(plant, rules.thickness_span), rules.spur)),
        agronomy::CutsToJson(plant.cuts));
  }
  EXPECT_GT(dropped, 0);
  EXPECT_GT(shortened, 0);
}

std::string ConfigError(const std::vector<std::string>& overrides) {
  try {
    LoadConfig<GrapevineParams>("", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

TEST(GrapevineParams, InvalidValuesNameTheParameter) {
  auto expect = [](const std::vector<std::string>& overrides, const std::string& part) {
    const std::string msg = ConfigError(overrides);
    EXPECT_NE(msg.find(part), std::string::npos) << "overrides " << overrides.back() << ": " << msg;
  };
  expect({"cane_length_min=0.9"}, "cane_length_min (0.9) must not exceed cane_length_max (0.7)");
  expect({"internode_min=0.1"}, "internode_min");
  expect({"cane_diameter_max=0.005"}, "cane_diameter_min");
  expect({"spurs_per_arm_min=6"}, "spurs_per_arm_min (6)");
  expect({"cordon_height=0.7"}, "cordon_height (0.7) must exceed trunk_height");
  expect({"canes_per_region_weights=[1, 2]"}, "canes_per_region_weights");
  expect({"canes_per_region_weights=[0, 0, 0]"}, "positive sum");
  expect({"spurs_per_arm_max=12"}, "spurs_per_arm_max (12)");
  expect({"old_cane_length_min=0.9"}, "old_cane_length_min (0.9) must not exceed old_cane_length_max");
  expect({"catch_wire_heights=[0.6, 0.3]"}, "catch_wire_heights must increase");
  expect({"cordon_arm_length=0.7"}, "cordon_arm_length (0.7) reaches");
  expect({"training=guyot"}, "training");
  // Negative lengths: the range check names the key.
  expect({"cane_length_min=-0.1"}, "cane_length_min");
  expect({"spur_length=-0.05"}, "spur_length");
  expect({"preset=huge"}, "preset = 'huge': unknown preset, expected one of: none, vinum_potted");
  EXPECT_EQ(ConfigError({"cane_length_min=0.4"}), "<no InputError>");

  // Validate() itself, for callers that fill the struct in code.
  GrapevineParams p;
  p.spur_length = -0.05;
  try {
    p.Validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "spur_length (-0.05) must be positive");
  }
  GrapevineParams q;
  q.cane_diameter_min = 0.0066;
  q.cane_diameter_max = 0.0072;  // inside the band around 7 mm
  EXPECT_THROW(GrowGrapevine(q, {}, 1), InputError);
  GrapevineParams r;
  EXPECT_THROW(r.ApplyPreset("field"), InputError);
}

TEST(GrapevineParams, PresetsSetTheirFieldsAndKeysOverrideThem) {
  const GrapevineParams p = LoadConfig<GrapevineParams>("", {"preset=vinum_potted", "cane_length_max=1.0"});
  EXPECT_EQ(p.preset, "vinum_potted");
  EXPECT_DOUBLE_EQ(p.vine_spacing, 0.9);
  EXPECT_EQ(p.spurs_total, 5);
  EXPECT_DOUBLE_EQ(p.cane_length_max, 1.0);
  EXPECT_EQ(LoadConfig<GrapevineParams>("", {"preset=field_cane_pruned"}).training, "cane_pruned");
  // Every preset grows valid vines; the resolved form reads back the same.
  for (const auto& name : GrapevinePresets()) {
    const GrapevineParams q = Preset(name);
    EXPECT_NO_THROW(q.Validate()) << name;
    EXPECT_EQ(ToJson(FromJson<GrapevineParams>(ToJson(q), name)), ToJson(q)) << name;
  }
  // vinum_potted: the grapevine paper's five 2-node spurs, 0.9 m apart, in pots.
  const PlantModel vine = GrowGrapevine(Preset("vinum_potted"), {}, 1);
  EXPECT_DOUBLE_EQ(vine.trellis->vine_spacing, 0.9);
  EXPECT_GT(vine.trellis->pot_diameter, 0.0);
  EXPECT_EQ(vine.regions.size(), 5u);
}

TEST(GrapevineParams, OtherParametersStillGrowValidPlants) {
  GrapevineParams p;
  p.spurs_per_arm_min = 8;
  p.spurs_per_arm_max = 8;
  p.vine_spacing = 2.0;
  p.cordon_arm_length = 0.7;
  p.canes_per_region_weights = {0, 0, 1};
  p.cane_length_min = p.cane_length_max = 0.9;
  p.cane_lean_max_deg = 40;
  p.arm_probability = 0.0;
  agronomy::PruningRules rules;
  rules.spur.spur_nodes = 4;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const PlantModel plant = GrowGrapevine(p, rules, seed);
    ASSERT_EQ(plant.regions.size(), 16u);
    int canes = 0;
    for (const auto& o : plant.organs) {
      if (o.cls != SemanticClass::kCane) continue;
      ++canes;
      EXPECT_GE(int(NodesOf(plant, o.id).size()), 6);
    }
    EXPECT_GE(canes, 40);
  }
}

}  // namespace
}  // namespace pb::plants
