// VINUM's table 4 (grapevine-winter-pruning-2d-3d, sec. 4.3): "point cloud
// reconstruction data usage, per pruning region": images captured, not
// matched (ICP fitness below the gate while building the pose graph),
// discarded (transform beyond the threshold), used, and the merged cloud's
// points, as mean and SD over its 24 regions.
//
// Ours per region: a waypoint trajectory (vinum_scan15, region_arc) with
// one target per region scans each region with the same number of
// consecutive frames, so an episode's frames split into equal runs, one per
// target, and each run is one region's row (else the episode is one row).
// The pipeline fuses one cloud per episode, so a region's points are the
// episode's fused points over its targets (a share, not a cloud of its own).
//
// The samples go into the episode's tally, the metrics
// region_<key>_mean / _sd (metric_table.cc) read them, and report.md puts
// them beside the paper's numbers. Both only where WantsVinumTable4: the
// vinum preset, or the paper's scan (trajectory vinum_scan15) with any
// stack, so the other experiments' outputs do not change.
#pragma once

#include <string>
#include <vector>

#include "eval/experiment.h"
#include "eval/metrics.h"

namespace pb::eval {

// Tally sample keys, one sample per region.
inline constexpr char kRegionFramesCaptured[] = "region_frames_captured";
inline constexpr char kRegionFramesNotMatched[] = "region_frames_not_matched";
inline constexpr char kRegionFramesDiscarded[] = "region_frames_discarded";
inline constexpr char kRegionFramesUsed[] = "region_frames_used";
inline constexpr char kRegionFusedPoints[] = "region_fused_points";

// A row of the paper's table 4 and the sample key of ours.
struct VinumTable4Row {
  const char* label;  // the paper's row heading
  const char* key;    // our tally sample key
  double paper_mean;
  double paper_sd;
};
const std::vector<VinumTable4Row>& VinumTable4();

bool WantsVinumTable4(const ExperimentConfig& config);

// The per-region samples of one episode's pipeline result, for `targets`
// trajectory targets (<= 0: the episode is one region).
Tally RegionUseTally(const pipeline::PipelineResult& result, int targets);

// Sample mean and standard deviation (n - 1); NaN for too few samples.
double SampleMean(const std::vector<double>& v);
double SampleSd(const std::vector<double>& v);

// The report.md section: our mean and SD per region next to the paper's.
std::string VinumTable4Markdown(const ExperimentConfig& config, const ExperimentResult& result);

}  // namespace pb::eval
