#include "eval/vinum_table4.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace pb::eval {

const std::vector<VinumTable4Row>& VinumTable4() {
  // Table 4 of grapevine-winter-pruning-2d-3d, as printed (mean, SD).
  static const std::vector<VinumTable4Row> rows = {
      {"Captured", kRegionFramesCaptured, 61.6, 7.18},
      {"Not matched", kRegionFramesNotMatched, 12.75, 11.90},
      {"Discarded", kRegionFramesDiscarded, 11.2, 7.18},
      {"Used", kRegionFramesUsed, 37.6, 12.83},
      {"Merged point cloud size", kRegionFusedPoints, 40724.76, 8860.66},
  };
  return rows;
}

bool WantsVinumTable4(const ExperimentConfig& config) {
  return config.pipeline.preset == "vinum" || config.episode.trajectory.type == "vinum_scan15";
}

Tally RegionUseTally(const pipeline::PipelineResult& result, int targets) {
  using pipeline::FrameUse;
  const size_t n = result.frame_use.size();
  const size_t runs = targets > 0 && n % size_t(targets) == 0 ? size_t(targets) : 1;
  const size_t run = n / runs;
  Tally t;
  for (size_t r = 0; r < runs; ++r) {
    double not_matched = 0, discarded = 0, used = 0;
    for (size_t k = r * run; k < (r + 1) * run; ++k) {
      not_matched += result.frame_use[k] == FrameUse::kNotMatched;
      discarded += result.frame_use[k] == FrameUse::kDiscarded;
      used += result.frame_use[k] == FrameUse::kUsed;
    }
    t.samples[kRegionFramesCaptured].push_back(double(run));
    t.samples[kRegionFramesNotMatched].push_back(not_matched);
    t.samples[kRegionFramesDiscarded].push_back(discarded);
    t.samples[kRegionFramesUsed].push_back(used);
    t.samples[kRegionFusedPoints].push_back(double(result.cloud.size()) / double(runs));
  }
  return t;
}

double SampleMean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (double x : v) sum += x;
  return sum / double(v.size());
}

double SampleSd(const std::vector<double>& v) {
  if (v.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const double mean = SampleMean(v);
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / double(v.size() - 1));
}

namespace {

std::string MeanSd(double mean, double sd, int digits) {
  char buf[96];
  if (std::isnan(mean)) return "n/a";
  if (std::isnan(sd))
    std::snprintf(buf, sizeof(buf), "%.*f", digits, mean);
  else
    std::snprintf(buf, sizeof(buf), "%.*f ± %.*f", digits, mean, digits, sd);
  return buf;
}

}  // namespace

std::string VinumTable4Markdown(const ExperimentConfig& config, const ExperimentResult& result) {
  Tally total;
  for (const EpisodeResult& e : result.episodes) total.Add(e.tally);
  const size_t regions = total.Samples(kRegionFramesCaptured).size();
  std::ostringstream os;
  os << "\n## VINUM table 4: point cloud reconstruction data usage, per pruning region\n\n"
     << "Mean ± SD over " << regions << " scanned regions (trajectory `" << config.episode.trajectory.type
     << "`, registration `" << config.pipeline.registration.method
     << "`) next to the paper's 24 regions. Not matched: ICP fitness below "
     << config.pipeline.registration.fitness_threshold
     << "; discarded: ICP correction beyond the thresholds. Our fused cloud is one per episode: a region's "
        "points are its episode's fused points over the regions scanned.\n\n"
     << "| | this run | VINUM (paper) |\n|---|---|---|\n";
  for (const VinumTable4Row& row : VinumTable4()) {
    const std::vector<double>& v = total.Samples(row.key);
    const int digits = row.key == kRegionFusedPoints ? 0 : 1;
    os << "| " << row.label << " | " << MeanSd(SampleMean(v), SampleSd(v), digits) << " | "
       << MeanSd(row.paper_mean, row.paper_sd, 2) << " |\n";
  }
  return os.str();
}

}  // namespace pb::eval
