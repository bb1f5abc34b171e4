// Cut metrics of one episode and of a whole experiment. Every metric has a
// one-line definition in MetricDefinitions(), printed in report.md.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "plants/agronomy/plant_graph.h"
#include "plants/plant_model.h"

namespace pb::eval {

struct EvalParams {
  std::vector<double> gates_mm = {5.0, 10.0, 20.0};  // matching gates reported
  double headline_gate_mm = 10.0;  // the gate of cut_precision / cut_recall / cut_f1
  double interval_tolerance_mm = 2.0;  // radial slack of the valid-interval check

  template <class A>
  void Visit(A& a) {
    a("gates_mm", gates_mm, "cut matching gates (mm)", Range{0.1, 1000.0});
    a("headline_gate_mm", headline_gate_mm, "gate of the headline metrics (mm)", Range{0.1, 1000.0});
    a("interval_tolerance_mm", interval_tolerance_mm,
      "distance beyond the branch surface still inside a valid interval (mm)", Range{0.0, 100.0});
  }
  void Validate() const;
};

// Raw counts and errors of one episode; aggregation sums counts and pools errors.
struct CutScore {
  int truth_cuts = 0;
  int pred_cuts = 0;
  std::map<double, int> tp_at_gate_mm;  // gate (mm) -> matched pairs
  std::vector<double> error_mm;        // matches at the largest gate
  std::vector<double> along_mm, perpendicular_mm;
  int headline_matches = 0;  // matches at the headline gate
  int type_correct = 0;      // of those, same cut type
  int in_interval = 0;       // of those, proposed point inside the true valid interval
  // Pepper: the cut of the lowest petiole (the pepper paper's task), in
  // episodes whose truth flags one.
  int lowest_truth = 0;       // episodes with a true lowest cut
  int lowest_found = 0;       // ... matched by some proposed cut at the headline gate
  int lowest_identified = 0;  // ... whose proposed lowest cut lies within the headline gate of it
  std::vector<double> lowest_error_mm;  // distance from the proposed to the true lowest cut
};

// Scores proposed cuts against the plant's ground-truth cuts.
CutScore ScoreCuts(const plants::PlantModel& truth, const std::vector<agronomy::Cut>& pred,
                   const EvalParams& params);
// Sums counts and pools errors.
CutScore Combine(const std::vector<CutScore>& scores);

using Metrics = std::map<std::string, double>;  // NaN where undefined (JSON null)

// Named metrics (cut_precision, cut_recall, cut_f1, per-gate values,
// cut_error_mm_median, cut_error_mm_p95, ...).
Metrics ComputeMetrics(const CutScore& score, const EvalParams& params);

// One-line definition of each metric name ComputeMetrics produces.
std::vector<std::pair<std::string, std::string>> MetricDefinitions(const EvalParams& params);

// True when a larger value is better (rates); false for errors.
bool HigherIsBetter(const std::string& metric);

// Metric name suffix of a gate: 10 -> "10mm", 2.5 -> "2.5mm".
std::string GateSuffix(double gate_mm);

// Quantile q in [0,1] by linear interpolation; NaN when empty.
double Quantile(std::vector<double> values, double q);

}  // namespace pb::eval
