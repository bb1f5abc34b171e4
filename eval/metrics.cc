#include "eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/polyline.h"
#include "eval/matching.h"

namespace pb::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Whether `p` lies on the organ within [s0, s1] and within the branch
// surface plus `tolerance`.
bool InsideValidInterval(const plants::Organ& organ, const agronomy::Cut& cut, const Vec3& p,
                         double tolerance) {
  if (organ.skeleton.size() < 2) return false;
  std::vector<Vec3> pts;
  std::vector<double> radius;
  for (const auto& q : organ.skeleton) {
    pts.emplace_back(q.head<3>());
    radius.push_back(q.w());
  }
  const Polyline axis(std::move(pts));
  double dist = 0;
  const double s = axis.Project(p, &dist);
  return s >= cut.valid_s0 && s <= cut.valid_s1 && dist <= axis.Interpolate(radius, s) + tolerance;
}

double Ratio(double num, double den, double if_empty) { return den > 0 ? num / den : if_empty; }

}  // namespace

std::string GateSuffix(double gate_mm) { return FormatNumber(gate_mm) + "mm"; }

void EvalParams::Validate() const {
  if (gates_mm.empty()) throw InputError("gates_mm: needs at least one gate");
  if (std::find(gates_mm.begin(), gates_mm.end(), headline_gate_mm) == gates_mm.end())
    throw InputError("headline_gate_mm (" + FormatNumber(headline_gate_mm) +
                     ") must be one of gates_mm");
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double pos = q * double(values.size() - 1);
  const size_t lo = size_t(std::floor(pos));
  const size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (pos - double(lo)) * (values[hi] - values[lo]);
}

CutScore ScoreCuts(const plants::PlantModel& truth, const std::vector<agronomy::Cut>& pred,
                   const EvalParams& params) {
  CutScore score;
  score.truth_cuts = int(truth.cuts.size());
  score.pred_cuts = int(pred.size());
  const double max_gate_mm = *std::max_element(params.gates_mm.begin(), params.gates_mm.end());
  for (double gate_mm : params.gates_mm) {
    const CutMatching m = MatchCuts(truth.cuts, pred, gate_mm * 1e-3);
    score.tp_at_gate_mm[gate_mm] = int(m.matches.size());
    if (gate_mm == max_gate_mm) {
      for (const auto& x : m.matches) {
        score.error_mm.push_back(x.distance * 1e3);
        score.along_mm.push_back(x.along * 1e3);
        score.perpendicular_mm.push_back(x.perpendicular * 1e3);
      }
    }
    if (gate_mm == params.headline_gate_mm) {
      score.headline_matches = int(m.matches.size());
      for (const auto& x : m.matches) {
        const auto& t = truth.cuts[x.truth];
        const auto& p = pred[x.pred];
        score.type_correct += t.type == p.type;
        if (t.organ >= 0 && t.organ < int(truth.organs.size()) &&
            InsideValidInterval(truth.organs[t.organ], t, p.position,
                                params.interval_tolerance_mm * 1e-3))
          ++score.in_interval;
        score.lowest_found += t.lowest;
      }
    }
  }
  // The lowest petiole: the truth flags at most one cut, the pipeline too.
  const auto true_lowest = std::find_if(truth.cuts.begin(), truth.cuts.end(),
                                        [](const agronomy::Cut& c) { return c.lowest; });
  if (true_lowest != truth.cuts.end()) {
    score.lowest_truth = 1;
    score.lowest_found = std::min(score.lowest_found, 1);
    const auto pred_lowest =
        std::find_if(pred.begin(), pred.end(), [](const agronomy::Cut& c) { return c.lowest; });
    if (pred_lowest != pred.end()) {
      const double d_mm = (pred_lowest->position - true_lowest->position).norm() * 1e3;
      score.lowest_error_mm.push_back(d_mm);
      score.lowest_identified = d_mm <= params.headline_gate_mm;
    }
  }
  return score;
}

CutScore Combine(const std::vector<CutScore>& scores) {
  CutScore total;
  for (const auto& s : scores) {
    total.truth_cuts += s.truth_cuts;
    total.pred_cuts += s.pred_cuts;
    for (const auto& [g, n] : s.tp_at_gate_mm) total.tp_at_gate_mm[g] += n;
    total.error_mm.insert(total.error_mm.end(), s.error_mm.begin(), s.error_mm.end());
    total.along_mm.insert(total.along_mm.end(), s.along_mm.begin(), s.along_mm.end());
    total.perpendicular_mm.insert(total.perpendicular_mm.end(), s.perpendicular_mm.begin(),
                                  s.perpendicular_mm.end());
    total.headline_matches += s.headline_matches;
    total.type_correct += s.type_correct;
    total.in_interval += s.in_interval;
    total.lowest_truth += s.lowest_truth;
    total.lowest_found += s.lowest_found;
    total.lowest_identified += s.lowest_identified;
    total.lowest_error_mm.insert(total.lowest_error_mm.end(), s.lowest_error_mm.begin(),
                                 s.lowest_error_mm.end());
  }
  return total;
}

Metrics ComputeMetrics(const CutScore& s, const EvalParams& params) {
  Metrics m;
  // With no proposals precision is 0 unless there was nothing to find.
  const double empty_precision = s.truth_cuts == 0 ? 1.0 : 0.0;
  for (const auto& [gate_mm, tp] : s.tp_at_gate_mm) {
    const double p = Ratio(tp, s.pred_cuts, empty_precision);
    const double r = Ratio(tp, s.truth_cuts, 1.0);
    const double f1 = p + r > 0 ? 2 * p * r / (p + r) : 0.0;
    const std::string suffix = GateSuffix(gate_mm);
    m["cut_precision_" + suffix] = p;
    m["cut_recall_" + suffix] = r;
    m["cut_f1_" + suffix] = f1;
    if (gate_mm == params.headline_gate_mm) {
      m["cut_precision"] = p;
      m["cut_recall"] = r;
      m["cut_f1"] = f1;
    }
  }
  m["cut_error_mm_median"] = Quantile(s.error_mm, 0.5);
  m["cut_error_mm_p95"] = Quantile(s.error_mm, 0.95);
  m["cut_error_along_mm_median"] = Quantile(s.along_mm, 0.5);
  m["cut_error_perp_mm_median"] = Quantile(s.perpendicular_mm, 0.5);
  m["cut_type_accuracy"] = Ratio(s.type_correct, s.headline_matches, kNaN);
  m["cut_in_interval_rate"] = Ratio(s.in_interval, s.headline_matches, kNaN);
  m["truth_cuts"] = s.truth_cuts;
  m["proposed_cuts"] = s.pred_cuts;
  // Only where the truth has a lowest petiole, so grapevine summaries keep their keys.
  if (s.lowest_truth > 0) {
    m["lowest_cut_found_rate"] = Ratio(s.lowest_found, s.lowest_truth, kNaN);
    m["lowest_cut_identified_rate"] = Ratio(s.lowest_identified, s.lowest_truth, kNaN);
    m["lowest_cut_error_mm_median"] = Quantile(s.lowest_error_mm, 0.5);
  }
  return m;
}

std::vector<std::pair<std::string, std::string>> MetricDefinitions(const EvalParams& params) {
  const std::string g = FormatNumber(params.headline_gate_mm) + " mm";
  const std::string gmax =
      FormatNumber(*std::max_element(params.gates_mm.begin(), params.gates_mm.end())) + " mm";
  return {
      {"cut_precision", "matched proposed cuts / proposed cuts, one-to-one Hungarian matching gated at " + g},
      {"cut_recall", "matched true cuts / true cuts at the " + g + " gate"},
      {"cut_f1", "2 P R / (P + R) at the " + g + " gate"},
      {"cut_precision_<G>mm, cut_recall_<G>mm, cut_f1_<G>mm", "the same at each gate G"},
      {"cut_error_mm_median", "median distance (mm) between matched true and proposed cut points, gate " + gmax},
      {"cut_error_mm_p95", "95th percentile of that distance (mm)"},
      {"cut_error_along_mm_median", "median error component along the true branch axis (mm)"},
      {"cut_error_perp_mm_median", "median error component perpendicular to the branch axis (mm)"},
      {"cut_type_accuracy", "share of pairs matched at " + g + " whose cut types agree"},
      {"cut_in_interval_rate",
       "share of pairs matched at " + g + " whose proposed point lies on the true organ inside its valid interval (within " +
           FormatNumber(params.interval_tolerance_mm) + " mm of the surface)"},
      {"truth_cuts", "number of ground-truth cuts"},
      {"proposed_cuts", "number of proposed cuts"},
      {"lowest_cut_found_rate",
       "pepper: share of episodes whose true lowest-petiole cut is matched by a proposed cut at " + g},
      {"lowest_cut_identified_rate",
       "pepper: share of episodes whose proposed lowest-petiole cut lies within " + g + " of the true one"},
      {"lowest_cut_error_mm_median",
       "pepper: median distance (mm) from the proposed to the true lowest-petiole cut, where both exist"},
  };
}

bool HigherIsBetter(const std::string& metric) {
  return metric.find("_mm_") == std::string::npos && metric.rfind("cut_error", 0) != 0;
}

}  // namespace pb::eval
