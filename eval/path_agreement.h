// The pepper paper's table 1 measure on an experiment's scan variants: per
// camera start position, how far the pruning point found on the mixed path
// lies from the points found on the other paths of that start position
// (the paper's "average difference"), next to each path's distance to the
// true lowest-petiole cut, which the paper could not measure.
//
// The paper's average difference is the sum of the three distances from the
// mix path's point to the up, left and right paths' points divided by four:
// the mean over all four paths, the mix path's own zero distance included
// (its table 1 gives 4.19, 6.15, 4.01 mm; the mean over the three other
// paths would be 5.59, 8.21, 5.35). PaperAverageDifferenceMm reproduces it
// from the table's coordinates.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "eval/experiment.h"

namespace pb::eval {

// One row of the pepper paper's table 1: pruning points (mm, in the frame
// of the camera at its stop) per path, and the average difference (mm).
struct PaperTable1Row {
  int start_position = 0;
  std::map<std::string, Vec3> point_mm;  // "up", "left", "right", "mix"
  double average_difference_mm = 0.0;
};
const std::vector<PaperTable1Row>& PaperTable1();

// The average difference of the paper: sum of |mix - other| over the other
// paths, divided by their number plus one.
double PaperAverageDifferenceMm(const Vec3& mix, const std::vector<Vec3>& others);

struct PathAgreementRow {
  int start_position = 0;
  int plants = 0;  // plants whose mix path and at least one other path found a point
  double average_difference_mm = 0.0;  // mean over those plants
  double mean_to_others_mm = 0.0;      // the same as a mean over the other paths only
  // Per path ("up", "left", "right", "mix"): plants run, points found,
  // points within the headline gate of the true lowest cut, and the mean
  // distance of the found point to the true lowest cut (mm).
  std::map<std::string, int> runs, found, identified;
  std::map<std::string, double> truth_error_mm;
};

// Rows per start position of the variants whose trajectory is pepper_up,
// _left, _right or _mix; empty when no variant runs pepper_mix.
std::vector<PathAgreementRow> PathAgreement(const ExperimentConfig& config, const ExperimentResult& result);

// The report section (markdown) of those rows next to the paper's; empty
// when there are no rows.
std::string PathAgreementSection(const ExperimentConfig& config, const ExperimentResult& result);

}  // namespace pb::eval
