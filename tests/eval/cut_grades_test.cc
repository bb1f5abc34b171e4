#include "eval/cut_grades.h"

#include <gtest/gtest.h>

#include "core/config.h"
#include "plants/grapevine.h"

namespace pb::eval {
namespace {

using agronomy::Cut;
using agronomy::CutType;

plants::PlantModel CaneVine(uint64_t seed) {
  plants::GrapevineParams p;
  p.ApplyPreset("field_cane_pruned");
  return plants::GrowGrapevine(p, {}, seed);
}

Vec3 AxisPoint(const plants::Organ& o, double s) {
  std::vector<Vec3> pts;
  for (const auto& q : o.skeleton) pts.emplace_back(q.head<3>());
  return Polyline(std::move(pts)).PointAt(s);
}

Cut CutAt(const plants::Organ& o, double s, CutType type) {
  Cut c;
  c.type = type;
  c.position = AxisPoint(o, s);
  return c;
}

// A kept one-year cane: no true cut on it (a fruiting cane).
int FruitingCane(const plants::PlantModel& vine) {
  for (const plants::Organ& o : vine.organs) {
    if (o.cls != SemanticClass::kCane) continue;
    bool cut = false;
    for (const Cut& c : vine.cuts) cut |= c.organ == o.id;
    // Its parent must not be cut below it either.
    bool removed = false;
    for (const Cut& c : vine.cuts) removed |= c.organ == o.parent && c.valid_s0 <= o.attach_s;
    if (!cut && !removed) return o.id;
  }
  return -1;
}

const Cut* FirstOfType(const plants::PlantModel& vine, CutType type) {
  for (const Cut& c : vine.cuts)
    if (c.type == type) return &c;
  return nullptr;
}

TEST(CutGrades, TheTruthsOwnCutsAreAllGoodAndAgreeOnTheScenario) {
  for (uint64_t seed : {1, 2, 3}) {
    const plants::PlantModel vine = CaneVine(seed);
    ASSERT_TRUE(IsGentlePruning(vine.cuts));
    const std::vector<CutGrade> grades = GradeCuts(vine, vine.cuts, {});
    // (A cut at the end of its interval stays inside it: matching.cc's slack.)
    for (size_t i = 0; i < grades.size(); ++i)
      EXPECT_EQ(grades[i], CutGrade::kGood) << "seed " << seed << ": " << vine.cuts[i].rule;
    const Tally t = GradeTally(vine, vine.cuts, {});
    EXPECT_EQ(t.Count("scenario_agree"), 1.0);
    EXPECT_EQ(t.Count("grade_good"), double(vine.cuts.size()));
  }
}

TEST(CutGrades, EachGradeByItsRule) {
  const plants::PlantModel vine = CaneVine(1);
  const int fruiting = FruitingCane(vine);
  ASSERT_GE(fruiting, 0);
  const Cut* remove = FirstOfType(vine, CutType::kRemoveOneYear);
  const Cut* spur = FirstOfType(vine, CutType::kFutureSpur);
  ASSERT_NE(remove, nullptr);
  ASSERT_NE(spur, nullptr);
  const plants::Organ& removed_cane = vine.organs[size_t(remove->organ)];
  const plants::Organ& spur_cane = vine.organs[size_t(spur->organ)];
  const plants::Organ& trunk = vine.organs[0];
  ASSERT_EQ(trunk.cls, SemanticClass::kTrunk);

  std::vector<Cut> pred = {
      // good: the true removal itself, type and place right
      *remove,
      // neutral: the same cane cut 10 cm out, wood the truth removes anyway
      CutAt(removed_cane, remove->valid_s1 + 0.1, CutType::kRemoveOneYear),
      // fatal: the middle of the fruiting cane
      CutAt(vine.organs[size_t(fruiting)], 0.3, CutType::kRemoveOneYear),
      // fatal: the future spur below its cut, its buds lost
      CutAt(spur_cane, 0.5 * spur->valid_s0, CutType::kFutureSpur),
      // fatal: the trunk, which carries every kept cane
      CutAt(trunk, 0.2, CutType::kRemoveTwoYear),
      // poor: nowhere near the plant
      CutAt(trunk, 0.2, CutType::kRemoveDry),
  };
  pred.back().position += Vec3(0, 0.5, 0);
  // The right place with the wrong type is not good: the removal's place
  // graded as a future-spur cut takes only wood the truth removes.
  pred.push_back(*remove);
  pred.back().type = CutType::kFutureSpur;
  const std::vector<CutGrade> g = GradeCuts(vine, pred, {});
  ASSERT_EQ(g.size(), pred.size());
  EXPECT_EQ(g[0], CutGrade::kGood);
  EXPECT_EQ(g[1], CutGrade::kNeutral);
  EXPECT_EQ(g[2], CutGrade::kFatal);
  EXPECT_EQ(g[3], CutGrade::kFatal);
  EXPECT_EQ(g[4], CutGrade::kFatal);
  EXPECT_EQ(g[5], CutGrade::kPoor);
  EXPECT_EQ(g[6], CutGrade::kNeutral);
}

TEST(CutGrades, ScenarioIsTheRulesFirstPartAndSharesAreMetrics) {
  Cut a;
  a.rule = "scenario 2: one fruiting cane; other one-year cane, cut after its basal bud at eps distance";
  EXPECT_EQ(ScenarioOf({a}), "scenario 2");
  a.rule = "no fruiting cane candidate; dry wood, cut at its base without distance";
  EXPECT_EQ(ScenarioOf({a}), "no fruiting cane candidate");
  EXPECT_EQ(ScenarioOf({}), "none");

  const plants::PlantModel vine = CaneVine(2);
  std::vector<Cut> pred = vine.cuts;
  pred.resize(pred.size() / 2);
  const Metrics m = ComputeMetrics(GradeTally(vine, pred, {}), {});
  EXPECT_DOUBLE_EQ(m.at("grade_good_share"), 1.0);
  EXPECT_DOUBLE_EQ(m.at("grade_fatal_share"), 0.0);
  EXPECT_DOUBLE_EQ(m.at("scenario_agreement"), 1.0);
  EXPECT_NE(CutGradesMarkdown(m).find("| ours | 100 % | 0 % | 0 % | 0 % |"), std::string::npos);
  // A spur-pruned truth has no grades at all.
  plants::GrapevineParams spur;
  spur.ApplyPreset("field_spur_cordon");
  const plants::PlantModel cordon = plants::GrowGrapevine(spur, {}, 1);
  EXPECT_FALSE(IsGentlePruning(cordon.cuts));
  EXPECT_EQ(ComputeMetrics(GradeTally(cordon, cordon.cuts, {}), {}).count("grade_good_share"), 0u);
}

}  // namespace
}  // namespace pb::eval
