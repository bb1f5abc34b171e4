// Regression comparison of two summary.json files with per-metric
// tolerances: what `prunebench compare` and the nightly job use.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/file_io.h"

namespace pb::eval {

struct Tolerance {
  double abs = 0.0;  // allowed worsening in the metric's unit
  double rel = 0.0;  // allowed worsening as a share of the baseline value

  template <class A>
  void Visit(A& a) {
    a("abs", abs, "allowed absolute worsening", Range{0.0, 1e9});
    a("rel", rel, "allowed worsening relative to the baseline", Range{0.0, 1e3});
  }
};

struct Tolerances {
  Tolerance rates{0.005, 0.0};   // metrics where higher is better (precision, recall, F1, accuracies)
  Tolerance errors{0.0, 0.05};   // metrics where lower is better (errors)
  std::map<std::string, Tolerance> metrics;  // per-metric overrides

  // YAML or JSON: {rates: {abs, rel}, errors: {abs, rel}, metrics: {name: {abs, rel}}}.
  static Tolerances Load(const std::string& path);
  Tolerance For(const std::string& metric) const;
};

struct MetricChange {
  std::string metric;
  double baseline = 0.0, current = 0.0;  // NaN when absent or null
  double allowed = 0.0;
  std::string verdict;  // "ok", "improved", "regressed", "missing"
};

struct Comparison {
  std::vector<MetricChange> changes;
  bool regressed() const;
};

// InputError when either document is not a prunebench summary. Each
// metric is judged in its direction from the metric table (metric_table.h);
// counts and names the table lacks are not judged. Only the "metrics"
// blocks are judged: a "reference" block (eval/reference.h) is the
// run's own yardstick, not a result to hold against a baseline.
Comparison CompareSummaries(const Json& baseline, const Json& current, const Tolerances& tol,
                            const std::string& baseline_name, const std::string& current_name);
std::string FormatComparison(const Comparison& c);

}  // namespace pb::eval
