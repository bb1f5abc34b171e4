#include "eval/path_agreement.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace pb::eval {
namespace {

const char* const kPaths[] = {"up", "left", "right", "mix"};

// "pepper_up" -> "up"; "" for other trajectories.
std::string PathOf(const std::string& type) {
  for (const char* p : kPaths)
    if (type == std::string("pepper_") + p) return p;
  return "";
}

std::string Mm(double v, int digits = 2) {
  if (std::isnan(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

}  // namespace

const std::vector<PaperTable1Row>& PaperTable1() {
  // Pepper paper (pepper-pruning-points-3d), table 1: "The 3D coordinate
  // value of pruning points was detected from twelve camera moving paths",
  // mm, camera at (0, 0, 0), about 400 mm from the pruning point.
  static const std::vector<PaperTable1Row> rows = {
      {1, {{"up", {15, -49, 400}}, {"left", {12, -45, 401}}, {"right", {22, -47, 393}}, {"mix", {16, -48, 401}}}, 4.19},
      {2, {{"up", {-17, -75, 388}}, {"left", {-17, -76, 391}}, {"right", {-23, -75, 388}}, {"mix", {-15, -80, 394}}},
       6.15},
      {3, {{"up", {50, -53, 374}}, {"left", {46, -54, 374}}, {"right", {50, -46, 372}}, {"mix", {46, -51, 376}}}, 4.01},
  };
  return rows;
}

double PaperAverageDifferenceMm(const Vec3& mix, const std::vector<Vec3>& others) {
  double sum = 0.0;
  for (const Vec3& p : others) sum += (p - mix).norm();
  return sum / double(others.size() + 1);
}

std::vector<PathAgreementRow> PathAgreement(const ExperimentConfig& config, const ExperimentResult& result) {
  bool has_mix = false;
  for (const Variant& v : config.variant_configs) has_mix |= PathOf(v.episode.trajectory.type) == "mix";
  if (!has_mix) return {};
  // (start position, episode) -> path -> the run's episode result.
  std::map<int, std::map<int, std::map<std::string, const EpisodeResult*>>> runs;
  for (const EpisodeResult& e : result.episodes) {
    if (e.variant < 0) continue;
    const sim::TrajectoryParams& t = config.variant_configs[e.variant].episode.trajectory;
    const std::string path = PathOf(t.type);
    if (!path.empty()) runs[t.start_position][e.index][path] = &e;
  }
  std::vector<PathAgreementRow> rows;
  for (const auto& [start, plants] : runs) {
    PathAgreementRow row;
    row.start_position = start;
    std::map<std::string, double> error_sum;
    double diff_sum = 0.0, others_sum = 0.0;
    for (const auto& [index, paths] : plants) {
      for (const auto& [path, e] : paths) {
        ++row.runs[path];
        if (!e->pred_lowest) continue;
        ++row.found[path];
        if (!e->true_lowest) continue;
        const double error_mm = (*e->pred_lowest - *e->true_lowest).norm() * 1e3;
        error_sum[path] += error_mm;
        row.identified[path] += error_mm <= config.eval.headline_gate_mm;
      }
      const auto mix = paths.find("mix");
      if (mix == paths.end() || !mix->second->pred_lowest) continue;
      std::vector<Vec3> others;
      for (const auto& [path, e] : paths)
        if (path != "mix" && e->pred_lowest) others.push_back(*e->pred_lowest * 1e3);
      if (others.empty()) continue;
      const Vec3 m = *mix->second->pred_lowest * 1e3;
      const double d = PaperAverageDifferenceMm(m, others);
      diff_sum += d;
      others_sum += d * double(others.size() + 1) / double(others.size());
      ++row.plants;
    }
    row.average_difference_mm = row.plants ? diff_sum / row.plants : std::nan("");
    row.mean_to_others_mm = row.plants ? others_sum / row.plants : std::nan("");
    for (const char* p : kPaths)
      row.truth_error_mm[p] = row.found[p] ? error_sum[p] / row.found[p] : std::nan("");
    rows.push_back(row);
  }
  return rows;
}

std::string PathAgreementSection(const ExperimentConfig& config, const ExperimentResult& result) {
  const std::vector<PathAgreementRow> rows = PathAgreement(config, result);
  if (rows.empty()) return "";
  std::ostringstream os;
  os << "\n## Path agreement (pepper paper, table 1)\n\n"
     << "Per start position: the average difference between the pruning point found on the mix path and "
        "those found on the up, left and right paths of the same plant (the paper's definition: the sum of "
        "the three distances over four, the mix path's own zero included; `to others` divides by the paths "
        "compared instead), averaged over the plants; then per path the mean distance of its point to the "
        "true lowest-petiole cut, and within/found/run: plants where the path's point lies within "
     << FormatNumber(config.eval.headline_gate_mm)
     << " mm of it, where it proposed a lowest cut, and where it ran. The paper measured one real plant at about "
        "400 mm and had no ground truth.\n\n"
     << "| start | plants | average difference (mm) | paper (mm) | to others (mm) | "
        "up: truth error (mm), within/found/run | "
        "left | right | mix |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const PathAgreementRow& r : rows) {
    double paper = std::nan("");
    for (const PaperTable1Row& p : PaperTable1())
      if (p.start_position == r.start_position) paper = p.average_difference_mm;
    os << "| " << r.start_position << " | " << r.plants << " | " << Mm(r.average_difference_mm) << " | "
       << Mm(paper) << " | " << Mm(r.mean_to_others_mm);
    for (const char* p : kPaths) {
      auto count = [p](const std::map<std::string, int>& m) {
        const auto it = m.find(p);
        return it == m.end() ? 0 : it->second;
      };
      os << " | " << Mm(r.truth_error_mm.at(p)) << ", " << count(r.identified) << "/" << count(r.found) << "/"
         << count(r.runs);
    }
    os << " |\n";
  }
  return os.str();
}

}  // namespace pb::eval
