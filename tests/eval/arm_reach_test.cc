// The arm's metrics in scoring (issue 12): absent without an arm, and
// cut_executed_rate counting a true cut only when its matched proposed cut
// is reachable and inside the true valid interval.
#include "eval/arm_reach.h"

#include <gtest/gtest.h>

#include "eval/metric_table.h"
#include "tests/eval/cane_plant.h"

namespace pb::eval {
namespace {

// A cane with two true cuts, each valid over +-5 mm.
plants::PlantModel TwoCutCane() { return testing::VerticalCane({0.03, 0.07}); }

sim::CutReach Verdict(bool reachable, const std::string& reason = "") {
  sim::CutReach r;
  r.reachable = reachable;
  r.reason = reachable ? "" : reason;
  r.samples = 4;
  r.successes = reachable ? 2 : 0;
  r.index = r.successes / 4.0;
  return r;
}

TEST(ArmMetrics, AbsentWithoutAnArm) {
  const EvalParams params;
  const Metrics m = ComputeMetrics(ScoreCuts(TwoCutCane(), {}, params), params);
  for (const MetricDef& def : MetricTable())
    if (def.present == &HasArm) {
      EXPECT_EQ(m.count(def.name), 0u) << def.name;
    }
}

TEST(ArmMetrics, ExecutedNeedsAReachableProposalInsideTheInterval) {
  const plants::PlantModel truth = TwoCutCane();
  std::vector<agronomy::Cut> pred(3);
  pred[0].position = {0, 0, 0.032};  // matches cut 0, inside its interval, reachable
  pred[1].position = {0, 0, 0.071};  // matches cut 1, inside, but unreachable
  pred[2].position = {0.4, 0, 0.0};  // matches nothing
  EpisodeReach reach;
  reach.truth = {Verdict(true), Verdict(false, "collision_wire")};
  reach.pred = {Verdict(true), Verdict(false, "out_of_reach"), Verdict(true)};
  const EvalParams params;
  Tally t = ScoreCuts(truth, pred, params);
  t.Add(ScoreReach(truth, pred, reach, params));
  const Metrics m = ComputeMetrics(t, params);
  EXPECT_DOUBLE_EQ(m.at("truth_reachable_rate"), 0.5);
  EXPECT_DOUBLE_EQ(m.at("truth_reach_index_mean"), 0.25);
  EXPECT_DOUBLE_EQ(m.at("proposed_reachable_rate"), 2.0 / 3);
  EXPECT_DOUBLE_EQ(m.at("cut_executed_rate"), 0.5);

  // The reasons table counts every cut once per set.
  int truth_total = 0, pred_total = 0;
  for (const ReasonCount& r : ReachReasons(t)) {
    truth_total += r.truth;
    pred_total += r.pred;
    if (r.reason == "collision_wire") {
      EXPECT_EQ(r.truth, 1);
    }
    if (r.reason == "out_of_reach") {
      EXPECT_EQ(r.pred, 1);
    }
  }
  EXPECT_EQ(truth_total, 2);
  EXPECT_EQ(pred_total, 3);
}

TEST(ArmMetrics, AProposalOutsideTheIntervalIsNotExecuted) {
  const plants::PlantModel truth = TwoCutCane();
  std::vector<agronomy::Cut> pred(1);
  pred[0].position = {0, 0, 0.038};  // 8 mm along: matched at 10 mm, outside +-5 mm
  EpisodeReach reach;
  reach.truth = {Verdict(true), Verdict(true)};
  reach.pred = {Verdict(true)};
  const EvalParams params;
  const Metrics m = ComputeMetrics(ScoreReach(truth, pred, reach, params), params);
  EXPECT_DOUBLE_EQ(m.at("cut_executed_rate"), 0.0);
}

}  // namespace
}  // namespace pb::eval
