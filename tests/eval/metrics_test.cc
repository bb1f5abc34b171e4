#include "eval/metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "eval/compare.h"
#include "eval/metric_table.h"
#include "tests/eval/cane_plant.h"

namespace pb::eval {
namespace {

// Cuts at 10, 30, 50 and 70 mm; the first a base-bud cut.
plants::PlantModel OneCanePlant() {
  plants::PlantModel p = testing::VerticalCane({0.01, 0.03, 0.05, 0.07});
  p.cuts[0].type = agronomy::CutType::kBaseBud;
  return p;
}

TEST(Metrics, PrecisionRecallErrorsAndTypes) {
  const plants::PlantModel truth = OneCanePlant();
  std::vector<agronomy::Cut> pred;
  auto add = [&](Vec3 p, agronomy::CutType t) {
    agronomy::Cut c;
    c.position = p;
    c.type = t;
    pred.push_back(c);
  };
  add({0, 0.001, 0.010}, agronomy::CutType::kBaseBud);  // 1 mm off, in interval
  add({0, 0, 0.037}, agronomy::CutType::kBaseBud);      // 7 mm along, wrong type, outside interval
  add({0, 0, 0.085}, agronomy::CutType::kSpur);         // 15 mm off: only at 20 mm
  add({0.5, 0, 0}, agronomy::CutType::kSpur);           // false positive
  const EvalParams params;
  const Metrics m = ComputeMetrics(ScoreCuts(truth, pred, params), params);
  EXPECT_DOUBLE_EQ(m.at("cut_precision_5mm"), 1.0 / 4);
  EXPECT_DOUBLE_EQ(m.at("cut_recall_10mm"), 2.0 / 4);
  EXPECT_DOUBLE_EQ(m.at("cut_precision"), 2.0 / 4);
  EXPECT_DOUBLE_EQ(m.at("cut_recall_20mm"), 3.0 / 4);
  EXPECT_DOUBLE_EQ(m.at("cut_f1"), 0.5);
  EXPECT_NEAR(m.at("cut_error_mm_median"), 7.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.at("cut_type_accuracy"), 0.5);
  EXPECT_DOUBLE_EQ(m.at("cut_in_interval_rate"), 0.5);
  EXPECT_EQ(m.at("truth_cuts"), 4);
}

TEST(Metrics, NoProposals) {
  const EvalParams params;
  const Metrics m = ComputeMetrics(ScoreCuts(OneCanePlant(), {}, params), params);
  EXPECT_EQ(m.at("cut_precision"), 0.0);
  EXPECT_EQ(m.at("cut_recall"), 0.0);
  EXPECT_TRUE(std::isnan(m.at("cut_error_mm_median")));
}

TEST(Metrics, QuantileInterpolates) {
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4, 5}, 0.95), 4.8);
}

Json Summary(double recall, double err) {
  Json j;
  j["schema"] = "prunebench.summary/1";
  j["metrics"]["cut_recall"] = recall;
  j["metrics"]["cut_error_mm_median"] = err;
  j["metrics"]["truth_cuts"] = 10;
  return j;
}

TEST(Compare, RegressionsByDirectionAndTolerance) {
  const Tolerances tol;  // rates 0.005 abs, errors 5 % rel
  EXPECT_FALSE(CompareSummaries(Summary(0.95, 3.0), Summary(0.947, 3.1), tol, "a", "b").regressed());
  const Comparison c = CompareSummaries(Summary(0.95, 3.0), Summary(0.90, 3.5), tol, "a", "b");
  EXPECT_TRUE(c.regressed());
  int regressed = 0;
  for (const auto& x : c.changes) regressed += x.verdict == "regressed";
  EXPECT_EQ(regressed, 2);
  EXPECT_NE(FormatComparison(c).find("cut_recall"), std::string::npos);
  // Better numbers never regress.
  EXPECT_FALSE(CompareSummaries(Summary(0.9, 3.0), Summary(1.0, 1.0), tol, "a", "b").regressed());
}

TEST(Compare, MissingMetricRegresses) {
  Json cur = Summary(0.95, 3.0);
  cur["metrics"].erase("cut_recall");
  EXPECT_TRUE(CompareSummaries(Summary(0.95, 3.0), cur, Tolerances{}, "a", "b").regressed());
}

// The direction comes from the metric table, not from the name: a share of
// unused frames has no "_mm" and is still worse when it grows.
TEST(Compare, DirectionComesFromTheMetricTable) {
  const MetricDef* def = FindMetric("frames_unused_rate");
  ASSERT_NE(def, nullptr);
  ASSERT_EQ(def->better, Better::kLower);
  ASSERT_EQ(def->name.find("_mm"), std::string::npos);
  auto summary = [](double unused) {
    Json j;
    j["schema"] = "prunebench.summary/1";
    j["metrics"]["frames_unused_rate"] = unused;
    return j;
  };
  Tolerances tol;
  tol.errors = {0.01, 0.0};
  const Comparison worse = CompareSummaries(summary(0.10), summary(0.30), tol, "a", "b");
  ASSERT_EQ(worse.changes.size(), 1u);
  EXPECT_EQ(worse.changes[0].verdict, "regressed");
  EXPECT_DOUBLE_EQ(worse.changes[0].allowed, 0.01) << "lower-is-better metrics take the errors tolerance";
  EXPECT_EQ(CompareSummaries(summary(0.10), summary(0.0), tol, "a", "b").changes[0].verdict, "improved");
  EXPECT_EQ(CompareSummaries(summary(0.10), summary(0.105), tol, "a", "b").changes[0].verdict, "ok");
}

TEST(MetricTable, ResolvesGateFamiliesAndEveryComputedMetric) {
  EXPECT_EQ(FindMetric("cut_f1_5mm")->name, "cut_f1_<G>mm");
  EXPECT_EQ(FindMetric("cut_recall_2.5mm")->name, "cut_recall_<G>mm");
  EXPECT_EQ(FindMetric("cut_f1_mm"), nullptr);
  EXPECT_EQ(FindMetric("cut_f1_xmm"), nullptr);
  EXPECT_EQ(FindMetric("no_such_metric"), nullptr);
  EXPECT_EQ(FindMetric("truth_cuts")->better, Better::kNeither);
  // Every metric ComputeMetrics makes has an entry, so compare and the
  // report know its direction and digits.
  EvalParams params;
  params.gates_mm = {2.5, 10.0};
  const Metrics m = ComputeMetrics(ScoreCuts(OneCanePlant(), {}, params), params);
  for (const auto& [name, v] : m) EXPECT_NE(FindMetric(name), nullptr) << name;
  EXPECT_TRUE(m.count("cut_precision_2.5mm"));
  EXPECT_FALSE(m.count("frames_unused_rate")) << "no frames were scored";
}

TEST(Compare, RejectsNonSummary) {
  EXPECT_THROW(CompareSummaries(Json::object(), Summary(1, 1), Tolerances{}, "a", "b"), InputError);
}

}  // namespace
}  // namespace pb::eval
