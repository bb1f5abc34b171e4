#include "eval/matching.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include <gtest/gtest.h>

#include "core/rng.h"

namespace pb::eval {
namespace {

double BruteForceMin(const std::vector<std::vector<double>>& c) {
  const int n = int(c.size()), m = int(c[0].size());
  std::vector<int> cols(m);
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double sum = 0;
    for (int i = 0; i < std::min(n, m); ++i) sum += n <= m ? c[i][cols[i]] : c[cols[i]][i];
    best = std::min(best, sum);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

TEST(SolveAssignment, OptimalOnRandomRectangularMatrices) {
  Rng rng(5);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = rng.UniformInt(1, 5), m = rng.UniformInt(n, 6);
    std::vector<std::vector<double>> c(n, std::vector<double>(m));
    for (auto& row : c)
      for (auto& x : row) x = rng.Uniform(0, 10);
    const auto a = SolveAssignment(c);
    double sum = 0;
    std::vector<int> used;
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(a[i], 0);
      sum += c[i][a[i]];
      used.push_back(a[i]);
    }
    std::sort(used.begin(), used.end());
    EXPECT_EQ(std::unique(used.begin(), used.end()), used.end());
    EXPECT_NEAR(sum, BruteForceMin(c), 1e-9);
  }
}

TEST(SolveAssignment, TallMatrix) {
  const std::vector<std::vector<double>> c = {{5}, {1}, {3}};
  const auto a = SolveAssignment(c);
  EXPECT_EQ(a[0], -1);
  EXPECT_EQ(a[1], 0);
  EXPECT_EQ(a[2], -1);
}

agronomy::Cut CutAt(double x, double y, double z) {
  agronomy::Cut c;
  c.position = {x, y, z};
  c.axis = Vec3::UnitZ();
  return c;
}

TEST(MatchCuts, GateAndOneToOne) {
  const std::vector<agronomy::Cut> truth = {CutAt(0, 0, 0), CutAt(0.1, 0, 0)};
  // The first proposal is near both... no: 4 mm from truth 0; the second is
  // 3 mm from truth 0 too, but truth 0 can take only one.
  const std::vector<agronomy::Cut> pred = {CutAt(0.004, 0, 0), CutAt(0, 0, 0.003), CutAt(0.1, 0, 0.015)};
  const CutMatching m = MatchCuts(truth, pred, 0.010);
  ASSERT_EQ(m.matches.size(), 1u);
  EXPECT_EQ(m.matches[0].truth, 0);
  EXPECT_EQ(m.matches[0].pred, 1);
  EXPECT_NEAR(m.matches[0].along, 0.003, 1e-12);
  EXPECT_NEAR(m.matches[0].perpendicular, 0.0, 1e-12);
  EXPECT_EQ(m.missed_truth, std::vector<int>{1});
  EXPECT_EQ(m.false_pred.size(), 2u);
  // A wider gate picks up the 15 mm pair.
  EXPECT_EQ(MatchCuts(truth, pred, 0.020).matches.size(), 2u);
}

TEST(MatchCuts, MaximisesPairsBeforeDistance) {
  // Greedy nearest-first would pair t0-p0 (1 mm) and leave t1 unmatched;
  // the optimum pairs t0-p1 and t1-p0 within the 10 mm gate.
  const std::vector<agronomy::Cut> truth = {CutAt(0, 0, 0), CutAt(0.009, 0, 0)};
  const std::vector<agronomy::Cut> pred = {CutAt(0.001, 0, 0), CutAt(-0.008, 0, 0)};
  EXPECT_EQ(MatchCuts(truth, pred, 0.010).matches.size(), 2u);
}

TEST(MatchCuts, Empty) {
  const std::vector<agronomy::Cut> truth = {CutAt(0, 0, 0)};
  const CutMatching m = MatchCuts(truth, {}, 0.01);
  EXPECT_TRUE(m.matches.empty());
  EXPECT_EQ(m.missed_truth.size(), 1u);
}

}  // namespace
}  // namespace pb::eval
