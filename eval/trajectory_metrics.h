// Trajectory error of the poses the pipeline placed its frames with, against
// the true camera poses (the TUM RGB-D benchmark's measures), and the
// frame counts of VINUM's table 4. Only frames the pipeline fused count:
// a discarded frame's pose placed nothing.
#pragma once

#include <vector>

#include "core/geometry.h"
#include "eval/metrics.h"
#include "pipeline/registration.h"

namespace pb::eval {

// Tallies of one episode: per fused frame, the position error in the world
// frame as it is ("pose_error_mm") and after the rigid alignment of the
// used onto the true positions ("pose_aligned_error_mm"); per pair of
// consecutive fused frames, the error of the relative motion
// ("pose_rpe_mm", "pose_rpe_deg"); and the counts of frames given, not
// matched, discarded and used, and of fused points. No pose samples when
// the true poses are unknown or do not match the frames.
Tally ScorePoses(const std::vector<Pose>& X_WC_true, const std::vector<Pose>& X_WC_used,
                 const std::vector<pipeline::FrameUse>& use);

// The rigid transform (rotation and translation, no scale) that best maps
// `from` onto `to` in the least-squares sense (Horn / Umeyama); identity
// for fewer than 3 points or a degenerate set.
Pose RigidAlignment(const std::vector<Vec3>& from, const std::vector<Vec3>& to);

// Root mean square; NaN when empty.
double Rms(const std::vector<double>& values);

}  // namespace pb::eval
