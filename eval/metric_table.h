// The metric table: one entry per metric with its name, unit, direction,
// definition and computation. ComputeMetrics, the report's definitions and
// columns, and `compare`'s judgement all read it; adding a metric is one
// entry here (plus the tallies it reads, metrics.h).
#pragma once

#include <string>
#include <vector>

#include "eval/metrics.h"

namespace pb::eval {

// Which way a metric improves. Counts describe the workload: reported,
// never judged.
enum class Better { kHigher, kLower, kNeither };

struct MetricDef {
  // The name; a per-gate family is written with "<G>" where the gate goes
  // ("cut_precision_<G>mm") and has one metric per gate of eval.gates_mm.
  std::string name;
  std::string unit;  // "1" for rates and shares, "mm", "count", ...
  Better better = Better::kHigher;
  // One line for report.md; gets the eval parameters and, for a family,
  // the gate (mm), else the headline gate.
  std::string (*definition)(const EvalParams& params, double gate_mm) = nullptr;
  // The value from the tallies (NaN where undefined).
  double (*value)(const Tally& tally, const EvalParams& params, double gate_mm) = nullptr;
  // Whether the tallies have this metric at all (e.g. the pepper metrics
  // only where the truth has a lowest petiole); null: always.
  bool (*present)(const Tally& tally) = nullptr;
  bool headline = false;  // in the terminal's and the report's headline table
  int csv_digits = -1;    // a column of episodes.csv with these decimals; -1: not a column

  bool per_gate() const;
  // Decimals in tables: counts whole, mm to 0.01, the rest to 0.001.
  int digits() const;
};

const std::vector<MetricDef>& MetricTable();

// The `present` test of the arm's metrics: tallies with reachability (an
// arm model other than none).
bool HasArm(const Tally& tally);
// The `present` test of VINUM's table 4 per region (eval/vinum_table4.h).
bool HasRegionUse(const Tally& tally);

// The entry of a metric name, resolving per-gate names ("cut_f1_5mm");
// nullptr when no entry has it.
const MetricDef* FindMetric(const std::string& name);

// Names and definitions in table order, families once with their pattern.
std::vector<std::pair<std::string, std::string>> MetricDefinitions(const EvalParams& params);

}  // namespace pb::eval
