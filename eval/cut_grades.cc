#include "eval/cut_grades.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/classes.h"
#include "eval/matching.h"
#include "plants/organ_axis.h"

namespace pb::eval {
namespace {

using agronomy::Cut;
using agronomy::CutType;

bool IsWood(const plants::Organ& o) { return o.cls != SemanticClass::kNode && o.skeleton.size() >= 2; }

// Where a cut lies on the truth: the wood organ whose surface is nearest,
// and the arc length along it; organ -1 when no surface is within `gate`.
struct OnOrgan {
  int organ = -1;
  double s = 0.0;
};

OnOrgan Locate(const plants::PlantModel& truth, const Vec3& p, double gate) {
  OnOrgan best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const plants::Organ& o : truth.organs) {
    if (!IsWood(o)) continue;
    const plants::OrganProjection at = plants::ProjectOntoOrgan(o, p);
    const double d = std::max(0.0, at.distance - at.radius);
    if (d < best_d) best_d = d, best = {o.id, at.s};
  }
  return best_d <= gate ? best : OnOrgan{};
}

// What the truth does to the vine, per organ: the arc length from which it
// removes the organ (infinity: kept whole), and the arc length below which
// cutting loses a chosen cane (0: nothing chosen depends on it).
class TruthOutcome {
 public:
  explicit TruthOutcome(const plants::PlantModel& truth) : t_(truth) {
    const size_t n = truth.organs.size();
    removed_from_.assign(n, std::numeric_limits<double>::infinity());
    protect_below_.assign(n, 0.0);
    for (const Cut& c : truth.cuts)
      if (c.organ >= 0 && size_t(c.organ) < n)
        removed_from_[size_t(c.organ)] = std::min(removed_from_[size_t(c.organ)], c.valid_s0);
    // The chosen canes: a future spur is kept up to its cut, a one-year cane
    // that no true cut removes is a fruiting cane, kept whole.
    for (const plants::Organ& o : truth.organs) {
      if (o.cls != SemanticClass::kCane || !IsWood(o) || Removed(o.id, 0.0)) continue;
      bool cut = false, future_spur = false;
      double keep = Length(o);
      for (const Cut& c : truth.cuts)
        if (c.organ == o.id) {
          cut = true;
          if (c.type == CutType::kFutureSpur) future_spur = true, keep = std::min(keep, c.valid_s0);
        }
      if (!cut || future_spur) Protect(o.id, keep);
    }
  }

  // Whether the truth removes organ `id` at arc length s.
  bool Removed(int id, double s) const {
    for (int o = id; o >= 0;) {
      if (s >= removed_from_[size_t(o)]) return true;
      s = t_.organs[size_t(o)].attach_s;
      o = t_.organs[size_t(o)].parent;
    }
    return false;
  }

  bool LosesChosenCane(int id, double s) const { return s < protect_below_[size_t(id)]; }

 private:
  static double Length(const plants::Organ& o) {
    double len = 0;
    for (size_t i = 1; i < o.skeleton.size(); ++i)
      len += (o.skeleton[i].head<3>() - o.skeleton[i - 1].head<3>()).norm();
    return len;
  }
  // Cutting `id` below `keep` loses the chosen cane, so does cutting its
  // ancestors below where the chain to it branches off.
  void Protect(int id, double keep) {
    for (int o = id; o >= 0;) {
      protect_below_[size_t(o)] = std::max(protect_below_[size_t(o)], keep);
      keep = t_.organs[size_t(o)].attach_s;
      o = t_.organs[size_t(o)].parent;
    }
  }

  const plants::PlantModel& t_;
  std::vector<double> removed_from_, protect_below_;
};

}  // namespace

std::string_view CutGradeName(CutGrade g) {
  switch (g) {
    case CutGrade::kGood:
      return "good";
    case CutGrade::kNeutral:
      return "neutral";
    case CutGrade::kPoor:
      return "poor";
    default:
      return "fatal";
  }
}

bool IsGentlePruning(const std::vector<Cut>& truth_cuts) {
  return std::any_of(truth_cuts.begin(), truth_cuts.end(), [](const Cut& c) {
    return c.type == CutType::kFutureSpur || c.type == CutType::kRemoveOneYear ||
           c.type == CutType::kRemoveTwoYear || c.type == CutType::kRemoveDry;
  });
}

std::vector<CutGrade> GradeCuts(const plants::PlantModel& truth, const std::vector<Cut>& pred,
                                const EvalParams& params) {
  const double gate = params.headline_gate_mm * 1e-3;
  const CutMatching matching = MatchCuts(truth.cuts, pred, gate);
  std::vector<int> match_of(pred.size(), -1);
  for (const CutMatch& m : matching.matches) match_of[size_t(m.pred)] = m.truth;
  const TruthOutcome outcome(truth);
  std::vector<CutGrade> grades;
  grades.reserve(pred.size());
  for (size_t i = 0; i < pred.size(); ++i) {
    if (match_of[i] >= 0) {
      const Cut& tc = truth.cuts[size_t(match_of[i])];
      if (tc.type == pred[i].type && tc.organ >= 0 && size_t(tc.organ) < truth.organs.size() &&
          InsideValidInterval(truth.organs[size_t(tc.organ)], tc, pred[i].position,
                              params.interval_tolerance_mm * 1e-3)) {
        grades.push_back(CutGrade::kGood);
        continue;
      }
    }
    const OnOrgan on = Locate(truth, pred[i].position, gate);
    if (on.organ < 0) {
      grades.push_back(CutGrade::kPoor);
    } else if (outcome.Removed(on.organ, on.s)) {
      grades.push_back(CutGrade::kNeutral);
    } else if (outcome.LosesChosenCane(on.organ, on.s)) {
      grades.push_back(CutGrade::kFatal);
    } else {
      grades.push_back(CutGrade::kPoor);
    }
  }
  return grades;
}

std::string ScenarioOf(const std::vector<Cut>& cuts) {
  if (cuts.empty()) return "none";
  const std::string& rule = cuts.front().rule;
  const std::string head = rule.substr(0, rule.find(';'));
  if (head.rfind("scenario", 0) == 0) return head.substr(0, head.find(':'));
  return head;
}

Tally GradeTally(const plants::PlantModel& truth, const std::vector<Cut>& pred, const EvalParams& params) {
  Tally t;
  if (!IsGentlePruning(truth.cuts)) return t;
  auto& n = t.counts;
  n["gentle_episodes"] = 1;
  n["scenario_agree"] = ScenarioOf(truth.cuts) == ScenarioOf(pred);
  n["graded_cuts"] = double(pred.size());
  for (CutGrade g : {CutGrade::kGood, CutGrade::kNeutral, CutGrade::kPoor, CutGrade::kFatal})
    n["grade_" + std::string(CutGradeName(g))] = 0;
  for (CutGrade g : GradeCuts(truth, pred, params)) ++n["grade_" + std::string(CutGradeName(g))];
  return t;
}

const std::vector<PaperGrades>& Vid2CutsPaperGrades() {
  static const std::vector<PaperGrades> rows = {
      {"Vid2Cuts outdoor", {45.6, 15.9, 16.4, 20.1}},
      {"Vid2Cuts lab (79 vines)", {53.5, 19.0, 12.7, 14.9}},
  };
  return rows;
}

std::string CutGradesMarkdown(const Metrics& metrics) {
  const auto share = [&](CutGrade g) {
    const auto it = metrics.find("grade_" + std::string(CutGradeName(g)) + "_share");
    return it == metrics.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
  };
  if (!metrics.count("grade_good_share")) return "";
  std::ostringstream os;
  os << "\n## Grades of the gentle-pruning cuts (Vid2Cuts sec. VI)\n\n"
        "Each proposed cut graded against the gentle-pruning truth (README \"Grades of gentle-pruning "
        "cuts\"); the paper's experts graded four suggestions per plant.\n\n"
        "| | good | neutral | poor | fatal |\n|---|---|---|---|---|\n| ours |";
  for (CutGrade g : {CutGrade::kGood, CutGrade::kNeutral, CutGrade::kPoor, CutGrade::kFatal}) {
    const double v = share(g);
    os << " " << (v == v ? FormatNumber(std::round(v * 1000) / 10) + " %" : std::string("-")) << " |";
  }
  os << "\n";
  for (const PaperGrades& row : Vid2CutsPaperGrades()) {
    os << "| " << row.setting << " |";
    for (double v : row.share) os << " " << FormatNumber(v) << " % |";
    os << "\n";
  }
  const auto agree = metrics.find("scenario_agreement");
  if (agree != metrics.end() && agree->second == agree->second)
    os << "\nScenario agreement with the truth: " << FormatNumber(std::round(agree->second * 1000) / 1000)
       << " of the vines.\n";
  return os.str();
}

}  // namespace pb::eval
