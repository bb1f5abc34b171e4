// Gentle pruning (Vid2Cuts sec. IV-E) on hand-built vines: the ranking,
// scenarios 1-4 and the table-1 cut placements.
#include "plants/agronomy/cane_pruning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/error.h"

namespace pb::agronomy {
namespace {

const Vec3 kSide(0, 1, 0);  // a bud pointing across the row: sideways on any cane in the x-z plane

// A hand-built cane-pruned vine: the trunk's top (the head) at (0, 0, 0.7).
class Vine {
 public:
  Vine() { trunk = Tube(SemanticClass::kTrunk, -1, 0.0, {Vec3(0, 0, 0), Vec3(0, 0, 0.7)}, 0.025, 5); }

  int Tube(SemanticClass cls, int parent, double attach_s, std::vector<Vec3> pts, double radius, int age) {
    GraphOrgan o;
    o.id = int(g.organs.size());
    o.cls = cls;
    o.parent = parent;
    o.attach_s = attach_s;
    o.axis = Polyline(std::move(pts));
    o.radius.assign(o.axis.points().size(), radius);
    o.diameter = 2 * radius;
    o.wood_age = age;
    g.organs.push_back(o);
    return o.id;
  }

  // Last year's fruiting cane toward `side` (-1: A, +1: B): up to the wire
  // at 0.8 m, then 0.5 m along it.
  int OldCane(double side) {
    return Tube(SemanticClass::kSpur, trunk, 0.7,
                {Vec3(0, 0, 0.7), Vec3(side * 0.1, 0, 0.8), Vec3(side * 0.6, 0, 0.8)}, 0.006, 2);
  }

  // A one-year cane from `parent` at `attach_s`, leaning `lean_deg` toward
  // +x, of `length`, with count nodes every 6 cm from 4 cm (buds from
  // `buds`, sideways past its end) and a basal bud at 1.2 cm if `basal`.
  int Cane(int parent, double attach_s, double length, int nodes, bool basal = true,
           std::vector<Vec3> buds = {}, double lean_deg = 0, double diameter = 0.009) {
    const Vec3 base = g.organs[size_t(parent)].axis.PointAt(attach_s);
    const double a = lean_deg * M_PI / 180;
    const Vec3 dir(std::sin(a), 0, std::cos(a));
    const int id =
        Tube(SemanticClass::kCane, parent, attach_s, {base, base + length * dir}, 0.5 * diameter, 1);
    if (basal) Node(id, 0.012, kSide, true);
    for (int k = 0; k < nodes; ++k)
      Node(id, 0.04 + 0.06 * k, size_t(k) < buds.size() ? buds[size_t(k)] : kSide);
    return id;
  }

  void Node(int cane, double s, const Vec3& bud, bool basal = false) {
    GraphOrgan n;
    n.id = int(g.organs.size());
    n.cls = SemanticClass::kNode;
    n.parent = cane;
    n.attach_s = s;
    n.position = g.organs[size_t(cane)].axis.PointAt(s);
    n.bud_direction = bud;
    n.basal = basal;
    g.organs.push_back(n);
  }

  std::vector<Cut> Prune(const CanePruningParams& p = {}) {
    g.LinkChildren();
    return PruneCanes(g, p);
  }

  PlantGraph g;
  int trunk = -1;
};

std::map<int, const Cut*> ByOrgan(const std::vector<Cut>& cuts) {
  std::map<int, const Cut*> m;
  for (const Cut& c : cuts) m[c.organ] = &c;
  return m;
}

std::string Scenario(const Cut& c) { return c.rule.substr(0, c.rule.find("; ")); }

TEST(CanePruning, BudsPointUpDownOrSidewaysAcrossTheirBranch) {
  const Vec3 vertical(0, 0, 1), leaning = Vec3(1, 0, 1).normalized();
  EXPECT_EQ(ClassifyBud(Vec3(1, 0, 0.25), vertical, 30), BudOrientation::kSide);
  EXPECT_EQ(ClassifyBud(Vec3(-1, 0, 1), leaning, 30), BudOrientation::kUp);
  EXPECT_EQ(ClassifyBud(Vec3(1, 0, -1), leaning, 30), BudOrientation::kDown);
  EXPECT_EQ(ClassifyBud(kSide, leaning, 30), BudOrientation::kSide);
  EXPECT_EQ(ClassifyBud(Vec3::Zero(), leaning, 30), BudOrientation::kUnknown);
  EXPECT_EQ(BudOrientationName(BudOrientation::kDown), "down");
}

// Scenario 1 with every table-1 placement: on each side a long cane as the
// fruiting cane, a short one near the head as the future spur, last year's
// cane cut above the kept cane, an unchosen cane below it removed above its
// basal bud, a dry stub removed flush.
TEST(CanePruning, ScenarioOneKeepsAFruitingCaneAndCutsAFutureSpurPerSide) {
  Vine v;
  const int old_a = v.OldCane(-1), old_b = v.OldCane(1);
  const int spur_a =
      v.Tube(SemanticClass::kSpur, v.trunk, 0.7, {Vec3(0, 0, 0.7), Vec3(-0.02, 0, 0.74)}, 0.005, 2);
  const int fs_a = v.Cane(spur_a, 0.04, 0.3, 4);
  const int other_a = v.Cane(old_a, 0.16, 0.35, 5);
  const int fc_a = v.Cane(old_a, 0.25, 0.9, 12);
  const int beyond_a = v.Cane(old_a, 0.4, 0.9, 12);
  const int fs_b = v.Cane(old_b, 0.16, 0.3, 4);
  const int fc_b = v.Cane(old_b, 0.3, 0.9, 12);
  const int dry =
      v.Tube(SemanticClass::kSpur, v.trunk, 0.68, {Vec3(0, 0, 0.68), Vec3(0.05, 0.05, 0.72)}, 0.004, 2);
  v.g.organs[size_t(dry)].dry = true;
  const std::vector<Cut> cuts = v.Prune();
  const auto by = ByOrgan(cuts);
  for (const Cut& c : cuts)
    EXPECT_EQ(Scenario(c), "scenario 1: a fruiting cane and a future spur per side") << c.rule;
  // Fruiting canes stay whole; what grows beyond a kept cane goes with its wood.
  EXPECT_FALSE(by.count(fc_a));
  EXPECT_FALSE(by.count(fc_b));
  EXPECT_FALSE(by.count(beyond_a));
  // Future spurs: after the 2nd suitable node (all buds sideways: nodes 1, 2), mid-edge.
  for (int fs : {fs_a, fs_b}) {
    ASSERT_TRUE(by.count(fs));
    EXPECT_EQ(by.at(fs)->type, CutType::kFutureSpur);
    EXPECT_NEAR(by.at(fs)->s, 0.5 * (0.10 + 0.16), 1e-9);
    EXPECT_NEAR(by.at(fs)->valid_s0, 0.10 + 0.15 * 0.06, 1e-9);
    EXPECT_NEAR(by.at(fs)->valid_s1, 0.16 - 0.15 * 0.06, 1e-9);
  }
  EXPECT_EQ(by.at(fs_a)->region, 0);
  EXPECT_EQ(by.at(fs_b)->region, 1);
  // Other one-year cane: eps above its basal bud.
  ASSERT_TRUE(by.count(other_a));
  EXPECT_EQ(by.at(other_a)->type, CutType::kRemoveOneYear);
  EXPECT_NEAR(by.at(other_a)->s, 0.012 + 0.005, 1e-9);
  // Two-year-old wood above the kept cane: (min_d + max_d) / 2 past it,
  // min_d its thickness, max_d up to the next branch.
  ASSERT_TRUE(by.count(old_a));
  EXPECT_EQ(by.at(old_a)->type, CutType::kRemoveTwoYear);
  EXPECT_NEAR(by.at(old_a)->s, 0.25 + 0.5 * (0.012 + 0.15), 1e-9);
  EXPECT_GE(by.at(old_a)->valid_s0, 0.25 + 0.012 - 1e-9);
  EXPECT_LE(by.at(old_a)->valid_s1, 0.40);
  ASSERT_TRUE(by.count(old_b));
  EXPECT_NEAR(by.at(old_b)->s, 0.3 + 0.5 * (0.012 + (v.g.organs[size_t(old_b)].axis.length() - 0.3)), 1e-9);
  // The old spur carrying the future spur: too short above it to cut.
  EXPECT_FALSE(by.count(spur_a));
  // Dry wood: at its base, where it leaves the trunk, without distance.
  ASSERT_TRUE(by.count(dry));
  EXPECT_EQ(by.at(dry)->type, CutType::kRemoveDry);
  const double d_axis = std::hypot(by.at(dry)->position.x(), by.at(dry)->position.y());
  EXPECT_GE(d_axis, 0.025 - 1e-9);
  EXPECT_LT(d_axis, 0.03);
  EXPECT_EQ(cuts.size(), 6u);
  for (size_t i = 0; i < cuts.size(); ++i) {
    EXPECT_EQ(cuts[i].id, int(i));
    EXPECT_LE(cuts[i].valid_s0, cuts[i].s);
    EXPECT_LE(cuts[i].s, cuts[i].valid_s1);
  }
}

TEST(CanePruning, FutureSpurEdgeFollowsTheBudDirections) {
  Vine v;
  const int old_a = v.OldCane(-1), old_b = v.OldCane(1);
  const Vec3 up = Vec3(-1, 0, 1).normalized(), down = Vec3(1, 0, -1).normalized();
  v.Cane(old_a, 0.3, 0.9, 12);
  v.Cane(old_b, 0.3, 0.9, 12);
  // Node 1 points up (no source), nodes 2 sideways and 3 up: the pair is
  // (2, 3), the cut after node 3.
  const int late = v.Cane(old_a, 0.15, 0.4, 5, true, {up, kSide, up, down}, 45);
  // Node 2 points down after node 1: no pair before (3, 4) ... but node 4
  // is the last, so no edge after it within future_spur_max_node = 4.
  const int none = v.Cane(old_b, 0.15, 0.4, 4, true, {kSide, down, down, kSide}, 45);
  const auto cuts = v.Prune();
  const auto by = ByOrgan(cuts);
  ASSERT_TRUE(by.count(late));
  EXPECT_EQ(by.at(late)->type, CutType::kFutureSpur);
  EXPECT_NEAR(by.at(late)->s, 0.5 * (0.16 + 0.22), 1e-9);
  ASSERT_TRUE(by.count(none));
  EXPECT_EQ(by.at(none)->type, CutType::kRemoveOneYear);
  for (const auto& r : RankCanes(v.g, {}))
    if (r.organ == none) { EXPECT_FALSE(r.future_spur_ok); }
}

TEST(CanePruning, ScenarioTwoTakesBothFruitingCanesFromTheSideThatHasThem) {
  Vine v;
  const int old_a = v.OldCane(-1), old_b = v.OldCane(1);
  const int fc1 = v.Cane(old_a, 0.2, 0.9, 12), fc2 = v.Cane(old_a, 0.3, 0.8, 11);
  v.Cane(old_a, 0.12, 0.3, 4);
  const int short_b = v.Cane(old_b, 0.15, 0.3, 4);  // side B: no fruiting candidate
  const auto cuts = v.Prune();
  const auto by = ByOrgan(cuts);
  for (const Cut& c : cuts) EXPECT_EQ(Scenario(c), "scenario 2: two fruiting canes from one side");
  EXPECT_FALSE(by.count(fc1));
  EXPECT_FALSE(by.count(fc2));
  EXPECT_EQ(by.at(short_b)->type, CutType::kFutureSpur);

  Vine w;  // the same with a single fruiting candidate on side A
  const int oa = w.OldCane(-1), ob = w.OldCane(1);
  w.Cane(oa, 0.2, 0.9, 12);
  w.Cane(oa, 0.12, 0.3, 4);
  w.Cane(ob, 0.15, 0.3, 4);
  for (const Cut& c : w.Prune()) EXPECT_EQ(Scenario(c), "scenario 2: one fruiting cane");
}

TEST(CanePruning, ScenarioThreeOnOneSidedVines) {
  // Enough candidates: two future spurs, then scenario 2 adds a second fruiting cane.
  Vine v;
  const int old_a = v.OldCane(-1);
  v.Cane(old_a, 0.2, 0.9, 12);
  v.Cane(old_a, 0.3, 0.8, 11);
  v.Cane(old_a, 0.12, 0.3, 4);
  v.Cane(old_a, 0.15, 0.3, 4);
  const auto cuts = v.Prune();
  int spurs = 0;
  for (const Cut& c : cuts) {
    EXPECT_EQ(Scenario(c), "scenario 3: one-sided vine, two fruiting canes and two future spurs");
    spurs += c.type == CutType::kFutureSpur;
  }
  EXPECT_EQ(spurs, 2);
  // Three candidates, one of them a fruiting candidate.
  Vine w;
  const int ow = w.OldCane(-1);
  w.Cane(ow, 0.2, 0.9, 12);
  w.Cane(ow, 0.12, 0.3, 4);
  w.Cane(ow, 0.15, 0.3, 4);
  for (const Cut& c : w.Prune())
    EXPECT_EQ(Scenario(c), "scenario 3: one-sided vine, one fruiting cane and two future spurs");
  // Few candidates: one fruiting cane and one future spur.
  Vine u;
  const int ou = u.OldCane(-1);
  u.Cane(ou, 0.2, 0.9, 12);
  u.Cane(ou, 0.12, 0.3, 4);
  const auto few = u.Prune();
  ASSERT_FALSE(few.empty());
  for (const Cut& c : few)
    EXPECT_EQ(Scenario(c), "scenario 3: one-sided vine, one fruiting cane and one future spur");
}

// Scenario 4: the branch ranked first for both roles goes where its subset
// score is higher; the next-best branch takes the other role.
TEST(CanePruning, ScenarioFourSettlesABranchRankedFirstForBothRoles) {
  // A long cane near the head: it stays the fruiting cane.
  Vine v;
  const int old_a = v.OldCane(-1), old_b = v.OldCane(1);
  const int both = v.Cane(old_a, 0.1, 1.1, 16);
  const int next = v.Cane(old_a, 0.2, 0.3, 4);
  v.Cane(old_b, 0.3, 0.9, 12);
  v.Cane(old_b, 0.15, 0.3, 4);
  auto by = ByOrgan(v.Prune());
  EXPECT_FALSE(by.count(both));
  ASSERT_TRUE(by.count(next));
  EXPECT_NE(
      by.at(next)->rule.find("scenario 4: the branch ranked first for both roles stays the fruiting cane"),
      std::string::npos)
      << by.at(next)->rule;
  // Just long enough to fruit but right at the head: it becomes the future spur.
  Vine w;
  const int oa = w.OldCane(-1), ob = w.OldCane(1);
  const int near = w.Cane(oa, 0.02, 0.5, 8);
  const int later = w.Cane(oa, 0.3, 0.5, 8);
  w.Cane(ob, 0.3, 0.9, 12);
  w.Cane(ob, 0.15, 0.3, 4);
  by = ByOrgan(w.Prune());
  ASSERT_TRUE(by.count(near));
  EXPECT_EQ(by.at(near)->type, CutType::kFutureSpur);
  EXPECT_NE(by.at(near)->rule.find("scenario 4: ranked first for both roles"), std::string::npos);
  EXPECT_FALSE(by.count(later));
}

TEST(CanePruning, RankingRewardsAndPenalises) {
  Vine v;
  const int old_a = v.OldCane(-1);
  const int good = v.Cane(old_a, 0.1, 0.9, 12);
  const int broken = v.Cane(old_a, 0.2, 0.9, 12);
  const int far = v.Cane(old_a, 0.45, 0.9, 12);
  const int thin = v.Cane(old_a, 0.3, 0.9, 12, true, {}, 0, 0.005);
  const int dry = v.Cane(old_a, 0.35, 0.9, 12);
  v.g.organs[size_t(broken)].broken = true;
  v.g.organs[size_t(dry)].dry = true;
  v.g.LinkChildren();
  std::map<int, CaneRank> r;
  for (const CaneRank& c : RankCanes(v.g, {})) r[c.organ] = c;
  EXPECT_FALSE(r.count(dry)) << "dry wood is not ranked";
  EXPECT_GT(r[good].score, r[broken].score);
  EXPECT_GT(r[good].score, r[far].score);
  EXPECT_GT(r[good].score, r[thin].score);
  EXPECT_TRUE(r[good].fruiting_ok);
  EXPECT_FALSE(r[broken].fruiting_ok);
  EXPECT_TRUE(r[broken].future_spur_ok);
  EXPECT_FALSE(r[far].future_spur_ok);
  // Best first.
  const auto ranks = RankCanes(v.g, {});
  EXPECT_EQ(ranks.front().organ, good);
}

TEST(CanePruning, SidesAreRegionsOfTheirCanes) {
  Vine v;
  const int old_a = v.OldCane(-1);
  const int c1 = v.Cane(old_a, 0.3, 0.9, 12), c2 = v.Cane(old_a, 0.15, 0.5, 8);
  v.g.LinkChildren();
  const auto sides = CaneSides(v.g);
  ASSERT_EQ(sides.size(), 1u);
  EXPECT_EQ(sides[0].base_organ, v.trunk);
  EXPECT_EQ(sides[0].canes, (std::vector<int>{c2, c1}));  // nearest the head first
}

TEST(CanePruning, ParamsValidateNamingTheField) {
  CanePruningParams p;
  p.thickness_min = 0.02;
  try {
    p.Validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("thickness_min (0.02) must not exceed thickness_max"),
              std::string::npos);
  }
  CanePruningParams q;
  q.future_spur_max_node = 1;
  EXPECT_THROW(q.Validate(), InputError);
  EXPECT_THROW(LoadConfig<CanePruningParams>("", {"eps_distance=-1"}), InputError);
}

}  // namespace
}  // namespace pb::agronomy
