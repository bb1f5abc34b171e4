// The procedural grapevine over 200 seeds: determinism, structure, geometry,
// the distributions the rules depend on, and the ground-truth cuts.
#include "plants/grapevine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "core/error.h"

namespace pb::plants {
namespace {

constexpr int kSeeds = 200;
constexpr double kPi = 3.14159265358979323846;

Polyline Axis(const Organ& o) {
  std::vector<Vec3> p;
  for (const auto& q : o.skeleton) p.push_back(q.head<3>());
  return Polyline(std::move(p));
}

std::vector<double> Radii(const Organ& o) {
  std::vector<double> r;
  for (const auto& q : o.skeleton) r.push_back(q[3]);
  return r;
}

std::vector<const Organ*> NodesOf(const PlantModel& plant, int cane) {
  std::vector<const Organ*> nodes;
  for (const auto& o : plant.organs)
    if (o.cls == SemanticClass::kNode && o.parent == cane) nodes.push_back(&o);
  std::sort(nodes.begin(), nodes.end(), [](auto* a, auto* b) { return a->attach_s < b->attach_s; });
  return nodes;
}

class GrapevineTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    plants_ = new std::vector<PlantModel>;
    for (int seed = 1; seed <= kSeeds; ++seed)
      plants_->push_back(GrowGrapevine(params_, rules_, uint64_t(seed)));
  }
  static void TearDownTestSuite() {
    delete plants_;
    plants_ = nullptr;
  }
  static const std::vector<PlantModel>& plants() { return *plants_; }

  static inline const GrapevineParams params_{};
  static inline const agronomy::SpurPruningParams rules_{};
  static inline std::vector<PlantModel>* plants_ = nullptr;
};

TEST_F(GrapevineTest, SameSeedGivesIdenticalPlantJsonAndSeedsDiffer) {
  std::set<std::string> distinct;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const std::string dump = DumpJson(PlantToJson(plants()[size_t(seed - 1)]));
    EXPECT_EQ(DumpJson(PlantToJson(GrowGrapevine(params_, rules_, uint64_t(seed)))), dump) << "seed " << seed;
    distinct.insert(dump);
  }
  EXPECT_EQ(distinct.size(), size_t(kSeeds));
}

TEST_F(GrapevineTest, PlantJsonRoundTripsByteIdentically) {
  for (const auto& plant : plants()) {
    const std::string dump = DumpJson(PlantToJson(plant));
    const PlantModel back = PlantFromJson(ParseJson(dump, "mem"), "mem");
    ASSERT_EQ(DumpJson(PlantToJson(back)), dump) << "seed " << plant.seed;
  }
}

TEST_F(GrapevineTest, ParamsAreRecordedAndReadBack) {
  const Json& params = plants()[0].params;
  ASSERT_TRUE(params.contains("grapevine"));
  ASSERT_TRUE(params.contains("rules"));
  const auto gp = FromJson<GrapevineParams>(params["grapevine"], "plant.json params.grapevine");
  const auto rules = FromJson<agronomy::SpurPruningParams>(params["rules"], "plant.json params.rules");
  EXPECT_EQ(ToJson(gp), ToJson(params_));
  EXPECT_EQ(ToJson(rules), ToJson(rules_));
}

TEST_F(GrapevineTest, OrgansFormTheVineStructure) {
  for (const auto& plant : plants()) {
    ASSERT_GE(plant.organs.size(), 3u);
    for (size_t i = 0; i < plant.organs.size(); ++i) {
      const Organ& o = plant.organs[i];
      ASSERT_EQ(o.id, int(i));
      if (o.parent < 0) {
        EXPECT_EQ(o.cls, SemanticClass::kTrunk);
        continue;
      }
      const Organ& parent = plant.organs[size_t(o.parent)];
      const SemanticClass want = o.cls == SemanticClass::kCordon ? SemanticClass::kTrunk
                                 : o.cls == SemanticClass::kSpur ? SemanticClass::kCordon
                                 : o.cls == SemanticClass::kCane ? SemanticClass::kSpur
                                                                 : SemanticClass::kCane;
      EXPECT_EQ(parent.cls, want) << ClassName(o.cls);
      // Every organ starts on its parent's axis at its attach_s.
      const Vec3 start = o.skeleton.empty() ? o.position : Vec3(o.skeleton[0].head<3>());
      EXPECT_LT((Axis(parent).PointAt(o.attach_s) - start).norm(), 1e-9) << ClassName(o.cls);
      if (o.cls == SemanticClass::kSpur) {
        // Rises from the top of the cordon, roughly vertically.
        const Vec3 dir = Axis(o).TangentAt(0);
        EXPECT_GT(dir.z(), std::cos(10.5 * kPi / 180));
      }
    }
    EXPECT_NEAR(plant.organs[0].skeleton.front().z(), 0.0, 1e-12);
    EXPECT_NEAR(plant.organs[0].skeleton.back().z(), params_.trunk_height, 1e-9);
    // Two cordon arms, one along +x and one along -x, at cordon height.
    int plus = 0, minus = 0;
    for (const auto& o : plant.organs) {
      if (o.cls != SemanticClass::kCordon) continue;
      const auto& tip = o.skeleton.back();
      (tip.x() > 0 ? plus : minus)++;
      EXPECT_NEAR(std::abs(tip.x()),
                  params_.cordon_arm_length + 0.8 * (params_.cordon_height - params_.trunk_height), 1e-6);
      EXPECT_NEAR(tip.z(), params_.cordon_height, 0.016);
    }
    EXPECT_EQ(plus, 1);
    EXPECT_EQ(minus, 1);
  }
}

TEST_F(GrapevineTest, SpursAreSpacedAlongEachArm) {
  std::map<int, int> spurs_per_arm_counts;
  for (const auto& plant : plants()) {
    std::map<int, std::vector<double>> by_arm;
    for (const auto& o : plant.organs)
      if (o.cls == SemanticClass::kSpur) by_arm[o.parent].push_back(o.attach_s);
    ASSERT_EQ(by_arm.size(), 2u);
    for (auto& [arm, s] : by_arm) {
      std::sort(s.begin(), s.end());
      ++spurs_per_arm_counts[int(s.size())];
      EXPECT_GE(int(s.size()), params_.spurs_per_arm_min);
      EXPECT_LE(int(s.size()), params_.spurs_per_arm_max);
      for (size_t k = 1; k < s.size(); ++k) EXPECT_GE(s[k] - s[k - 1], params_.spur_spacing_min - 1e-12);
    }
  }
  for (int n = params_.spurs_per_arm_min; n <= params_.spurs_per_arm_max; ++n)
    EXPECT_GT(spurs_per_arm_counts[n], 0) << n << " spurs per arm never occurred";
}

TEST_F(GrapevineTest, RegionsHoldOneToThreeCanesInOrderWithEnoughNodes) {
  std::map<size_t, int> canes_per_region;
  double internode_sum = 0, first_internode_sum = 0;
  int internodes = 0, first_internodes = 0, nodes_total = 0, canes = 0;
  for (const auto& plant : plants()) {
    ASSERT_FALSE(plant.regions.empty());
    std::set<int> region_spurs;
    for (size_t i = 0; i < plant.regions.size(); ++i) {
      const auto& region = plant.regions[i];
      EXPECT_EQ(region.id, int(i));
      ASSERT_GE(region.base_organ, 0);
      const Organ& spur = plant.organs[size_t(region.base_organ)];
      EXPECT_EQ(spur.cls, SemanticClass::kSpur);
      EXPECT_TRUE(region_spurs.insert(region.base_organ).second) << "spur in two regions";
      EXPECT_LT((region.anchor - Vec3(spur.skeleton[0].head<3>())).norm(), 1e-12);
      ++canes_per_region[region.canes.size()];
      ASSERT_GE(region.canes.size(), 1u);
      ASSERT_LE(region.canes.size(), 3u);
      for (size_t k = 0; k < region.canes.size(); ++k) {
        const Organ& cane = plant.organs[size_t(region.canes[k])];
        EXPECT_EQ(cane.cls, SemanticClass::kCane);
        EXPECT_EQ(cane.parent, region.base_organ);
        if (k > 0) {
          const double gap = cane.attach_s - plant.organs[size_t(region.canes[k - 1])].attach_s;
          EXPECT_NEAR(gap, params_.cane_spacing_on_spur, 1e-12);
        }
        const auto nodes = NodesOf(plant, cane.id);
        EXPECT_GE(int(nodes.size()), rules_.spur_nodes + 2);
        const Polyline axis = Axis(cane);
        const auto radii = Radii(cane);
        for (size_t m = 0; m < nodes.size(); ++m) {
          EXPECT_EQ(nodes[m]->rank, int(m) + 1);
          EXPECT_LT((nodes[m]->position - axis.PointAt(nodes[m]->attach_s)).norm(), 1e-9);
          EXPECT_NEAR(nodes[m]->radius, params_.node_swelling * axis.Interpolate(radii, nodes[m]->attach_s),
                      1e-12);
          EXPECT_NEAR(nodes[m]->bud_direction.norm(), 1.0, 1e-9);
          // Perpendicular-ish: the bud points away from the cane, not along it.
          EXPECT_LT(std::abs(nodes[m]->bud_direction.dot(axis.TangentAt(nodes[m]->attach_s))), 0.5);
          const double gap = nodes[m]->attach_s - (m == 0 ? 0.0 : nodes[m - 1]->attach_s);
          const double scale = m == 0 ? params_.first_internode_scale : 1.0;
          EXPECT_GE(gap, scale * params_.internode_min - 1e-12);
          EXPECT_LE(gap, scale * params_.internode_max + 1e-12);
          if (m == 0) {
            first_internode_sum += gap;
            ++first_internodes;
          } else {
            internode_sum += gap;
            ++internodes;
          }
        }
        // Buds alternate sides.
        for (size_t m = 1; m < nodes.size(); ++m)
          EXPECT_LT(nodes[m]->bud_direction.dot(nodes[m - 1]->bud_direction), 0.5);
        EXPECT_LE(axis.length(), params_.cane_length_max + 1e-9);
        nodes_total += int(nodes.size());
        ++canes;
      }
    }
  }
  for (size_t n = 1; n <= 3; ++n)
    EXPECT_GT(canes_per_region[n], 0) << n << " canes per region never occurred";
  std::printf("[ stats    ] regions with 1/2/3 canes: %d / %d / %d; %d canes, %.2f nodes per cane\n",
              canes_per_region[1], canes_per_region[2], canes_per_region[3], canes,
              double(nodes_total) / canes);
  std::printf("[ stats    ] internode mean %.2f mm (%d), first internode mean %.2f mm (%d)\n",
              1e3 * internode_sum / internodes, internodes, 1e3 * first_internode_sum / first_internodes,
              first_internodes);
}

TEST_F(GrapevineTest, CaneThicknessFallsOnBothSidesOfTheThresholdOutsideTheBand) {
  int thin = 0, thick = 0;
  double lo = 1, hi = 0;
  for (const auto& plant : plants()) {
    const auto graph = ToPlantGraph(plant, rules_.thickness_span);
    for (const auto& o : graph.organs) {
      if (o.cls != SemanticClass::kCane) continue;
      const double d = o.diameter;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
      EXPECT_GE(d, params_.cane_diameter_min - 1e-12);
      EXPECT_LE(d, params_.cane_diameter_max + 1e-12);
      EXPECT_GE(std::abs(d - rules_.thickness_threshold), params_.threshold_clearance - 1e-12) << d;
      (d < rules_.thickness_threshold ? thin : thick)++;
      // Tapering: thicker at the base than at the tip.
      EXPECT_GT(o.radius.front(), o.radius.back());
    }
  }
  EXPECT_GT(thin, 0);
  EXPECT_GT(thick, 0);
  std::printf("[ stats    ] canes < 7 mm: %d, >= 7 mm: %d (%.1f %% thin); basal diameter %.2f..%.2f mm\n",
              thin, thick, 100.0 * thin / (thin + thick), lo * 1e3, hi * 1e3);
}

TEST_F(GrapevineTest, CanesLeanWithinTheLimitAfterLeavingTheSpur) {
  const double limit = params_.cane_lean_max_deg * kPi / 180;
  double worst = 0;
  for (const auto& plant : plants())
    for (const auto& o : plant.organs) {
      if (o.cls != SemanticClass::kCane) continue;
      const Polyline axis = Axis(o);
      const auto& s = axis.arc_lengths();
      for (size_t i = 0; i + 1 < s.size(); ++i) {
        if (s[i] < 0.12) continue;  // the basal exit bend leaves the spur steeper
        const Vec3 t = axis.TangentAt(0.5 * (s[i] + s[i + 1]));
        worst = std::max(worst, std::acos(std::clamp(t.z(), -1.0, 1.0)));
      }
    }
  EXPECT_LE(worst, limit + 3 * kPi / 180);
}

// The first vertex of `cane` after the one where it is `margin` clear of the
// core of the spur it grows from; nullopt if it never leaves it.
std::optional<size_t> PastExit(const Organ& cane, const Polyline& spur, const std::vector<double>& spur_r,
                               double margin) {
  for (size_t i = 0; i < cane.skeleton.size(); ++i) {
    double dist = 0;
    const double s = spur.Project(cane.skeleton[i].head<3>(), &dist);
    if (dist >= cane.skeleton[i][3] + spur.Interpolate(spur_r, s) + margin) return i + 1;
  }
  return std::nullopt;
}

// A cane's core (its axis with radius) never passes through another organ's
// core. Near its attachment, inside the spur it grows from, it may merge with
// the spur and with its sibling canes; once out it never touches them again.
void ExpectNoCaneCollisions(const PlantModel& plant) {
  constexpr double kExitMargin = 0.003;
  std::vector<Polyline> axes(plant.organs.size());
  std::vector<std::vector<double>> radii(plant.organs.size());
  std::vector<Eigen::AlignedBox3d> boxes(plant.organs.size());  // surface bounds
  for (const auto& o : plant.organs) {
    if (o.skeleton.empty()) continue;
    axes[size_t(o.id)] = Axis(o);
    radii[size_t(o.id)] = Radii(o);
    for (const auto& q : o.skeleton) boxes[size_t(o.id)].extend(Vec3(q.head<3>()));
    const double rmax = *std::max_element(radii[size_t(o.id)].begin(), radii[size_t(o.id)].end());
    boxes[size_t(o.id)].min().array() -= rmax;
    boxes[size_t(o.id)].max().array() += rmax;
  }
  for (const auto& cane : plant.organs) {
    if (cane.cls != SemanticClass::kCane) continue;
    const size_t spur = size_t(cane.parent);
    const auto exit = PastExit(cane, axes[spur], radii[spur], kExitMargin);
    ASSERT_TRUE(exit.has_value()) << "seed " << plant.seed << ": cane " << cane.id
                                  << " never leaves its spur";
    EXPECT_LE(axes[size_t(cane.id)].arc_lengths()[std::min(*exit, cane.skeleton.size() - 1)], 0.06);
    for (const auto& other : plant.organs) {
      if (other.skeleton.empty() || other.id == cane.id) continue;
      if (!boxes[size_t(other.id)].intersects(boxes[size_t(cane.id)])) continue;
      const bool parent = other.id == cane.parent;
      const bool sibling = other.parent == cane.parent;
      // Against a sibling only the parts outside the spur count.
      size_t from = 0;
      if (sibling) {
        const auto other_exit = PastExit(other, axes[spur], radii[spur], kExitMargin);
        ASSERT_TRUE(other_exit.has_value());
        from = std::min(*other_exit, other.skeleton.size() - 2);
      }
      std::vector<Vec3> pts;
      std::vector<double> rs;
      for (size_t k = from; k < other.skeleton.size(); ++k) {
        pts.push_back(other.skeleton[k].head<3>());
        rs.push_back(other.skeleton[k][3]);
      }
      const Polyline other_axis(std::move(pts));
      for (size_t i = (parent || sibling) ? *exit : 0; i < cane.skeleton.size(); ++i) {
        // Farther than its own radius from the other's bounds: clear.
        if (boxes[size_t(other.id)].exteriorDistance(Vec3(cane.skeleton[i].head<3>())) > cane.skeleton[i][3])
          continue;
        double dist = 0;
        const double s = other_axis.Project(cane.skeleton[i].head<3>(), &dist);
        ASSERT_GE(dist, cane.skeleton[i][3] + other_axis.Interpolate(rs, s))
            << "seed " << plant.seed << ": cane " << cane.id << " vertex " << i << " passes through "
            << ClassName(other.cls) << " " << other.id;
      }
    }
  }
}

TEST_F(GrapevineTest, NoCanePassesThroughAnotherOrgan) {
  for (const auto& plant : plants()) {
    ExpectNoCaneCollisions(plant);
    if (HasFatalFailure()) return;
  }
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
  const agronomy::SpurPruningParams rules;
  int dropped = 0, shortened = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const PlantModel plant = GrowGrapevine(p, rules, seed);
    ExpectNoCaneCollisions(plant);
    EXPECT_EQ(plant.regions.size(), 24u);
    for (const auto& r : plant.regions) dropped += 3 - int(r.canes.size());
    for (const auto& o : plant.organs) {
      if (o.cls != SemanticClass::kCane) continue;
      shortened += Axis(o).length() < p.cane_length_min - 1e-9;
      EXPECT_GE(int(NodesOf(plant, o.id).size()), rules.spur_nodes + 2);
    }
    // The truth stays consistent with the rules on what did grow.
    EXPECT_EQ(
        agronomy::CutsToJson(agronomy::PruneSpurRegions(ToPlantGraph(plant, rules.thickness_span), rules)),
        agronomy::CutsToJson(plant.cuts));
  }
  EXPECT_GT(dropped, 0);
  EXPECT_GT(shortened, 0);
}

TEST_F(GrapevineTest, CutsLieOnTheirOrgansInsideTheirIntervals) {
  for (const auto& plant : plants()) {
    ASSERT_FALSE(plant.cuts.empty());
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
      EXPECT_LT(cut.valid_s0, cut.valid_s1);
      EXPECT_GE(cut.s, cut.valid_s0);
      EXPECT_LE(cut.s, cut.valid_s1);
      EXPECT_GE(cut.valid_s0, 0.0);
      EXPECT_LE(cut.valid_s1, axis.length());
      EXPECT_GT(cut.diameter, 0.0);
      ASSERT_GE(cut.region, 0);
      const auto& region = plant.regions[size_t(cut.region)];
      if (cut.type == agronomy::CutType::kRemoval) {
        EXPECT_EQ(cut.organ, region.base_organ);
        continue;
      }
      EXPECT_EQ(organ.cls, SemanticClass::kCane);
      EXPECT_NE(std::find(region.canes.begin(), region.canes.end(), cut.organ), region.canes.end());
      // The interval lies inside one internode: no node in it.
      for (const Organ* node : NodesOf(plant, cut.organ))
        EXPECT_FALSE(node->attach_s > cut.valid_s0 && node->attach_s < cut.valid_s1);
      // Thin canes get base-bud cuts, thick ones keep spur_nodes.
      const bool thin = graph.organ(cut.organ).diameter < rules_.thickness_threshold;
      EXPECT_EQ(thin, cut.type == agronomy::CutType::kBaseBud);
    }
  }
}

TEST_F(GrapevineTest, EveryFlowchartBranchOccurs) {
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
  std::map<std::string, int> seen;
  for (const auto& plant : plants())
    for (const auto& cut : plant.cuts) ++seen[cut.rule];
  for (const auto& rule : expected) EXPECT_GT(seen[rule], 0) << "never produced: " << rule;
  for (const auto& [rule, n] : seen) EXPECT_TRUE(expected.count(rule)) << "unexpected rule: " << rule;
  int least = 1 << 30;
  for (const auto& rule : expected) least = std::min(least, seen[rule]);
  std::printf("[ stats    ] %zu flowchart branches, rarest produced %d times\n", expected.size(), least);
}

std::string ConfigError(const std::vector<std::string>& overrides) {
  try {
    LoadConfig<GrapevineParams>("", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

TEST(GrapevineParams, InvalidValuesNameTheField) {
  EXPECT_NE(ConfigError({"cane_length_min=0.9"})
                .find("cane_length_min (0.9) must not exceed cane_length_max (0.6)"),
            std::string::npos)
      << ConfigError({"cane_length_min=0.9"});
  EXPECT_NE(ConfigError({"internode_min=0.1"}).find("internode_min"), std::string::npos);
  EXPECT_NE(ConfigError({"cane_diameter_max=0.005"}).find("cane_diameter_min"), std::string::npos);
  EXPECT_NE(ConfigError({"spurs_per_arm_min=6"}).find("spurs_per_arm_min (6)"), std::string::npos);
  EXPECT_NE(ConfigError({"cordon_height=0.7"}).find("cordon_height (0.7) must exceed trunk_height"),
            std::string::npos);
  EXPECT_NE(ConfigError({"canes_per_region_weights=[1, 2]"}).find("canes_per_region_weights"),
            std::string::npos);
  EXPECT_NE(ConfigError({"canes_per_region_weights=[0, 0, 0]"}).find("positive sum"), std::string::npos);
  EXPECT_NE(ConfigError({"spurs_per_arm_max=12"}).find("spurs_per_arm_max (12)"), std::string::npos);
  // Negative lengths: the range check names the key.
  EXPECT_NE(ConfigError({"cane_length_min=-0.1"}).find("cane_length_min"), std::string::npos);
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
}

TEST(GrapevineParams, OtherParametersStillGrowValidPlants) {
  GrapevineParams p;
  p.spurs_per_arm_min = 8;
  p.spurs_per_arm_max = 8;
  p.cordon_arm_length = 0.7;
  p.canes_per_region_weights = {0, 0, 1};
  p.cane_length_min = p.cane_length_max = 0.9;
  p.cane_lean_max_deg = 40;
  agronomy::SpurPruningParams rules;
  rules.spur_nodes = 4;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const PlantModel plant = GrowGrapevine(p, rules, seed);
    ASSERT_EQ(plant.regions.size(), 16u);
    for (const auto& r : plant.regions) EXPECT_EQ(r.canes.size(), 3u);
    for (const auto& o : plant.organs) {
      if (o.cls != SemanticClass::kCane) continue;
      EXPECT_GE(int(NodesOf(plant, o.id).size()), 6);
    }
  }
}

}  // namespace
}  // namespace pb::plants
