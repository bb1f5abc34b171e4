#include "sim/trajectory.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace pb::sim {
namespace {

double Radians(double deg) { return deg * std::numbers::pi / 180.0; }

}  // namespace

void TrajectoryParams::Validate() const {
  auto fail = [](const std::string& message) { throw InputError(message); };
  if (type != "region_arc") fail("type '" + type + "' is unknown; valid: region_arc");
  std::ostringstream os;
  if (!(distance > 0.0)) {
    os << "distance (" << distance << ") must be positive";
    fail(os.str());
  }
  if (views_per_region < 1) {
    os << "views_per_region (" << views_per_region << ") must be at least 1";
    fail(os.str());
  }
  if (!(frame_rate > 0.0)) {
    os << "frame_rate (" << frame_rate << ") must be positive";
    fail(os.str());
  }
  if (!(arc_deg >= 0.0 && arc_deg <= 180.0)) {
    os << "arc_deg (" << arc_deg << ") must be in [0, 180] to stay on the robot side";
    fail(os.str());
  }
  // LookAt with up = +z degenerates when the camera passes over the target.
  const double steepest = std::abs(elevation_deg) + 0.5 * elevation_sweep_deg;
  if (!(steepest < 89.0)) {
    os << "|elevation_deg| + elevation_sweep_deg / 2 (" << std::abs(elevation_deg) << " + "
       << 0.5 * elevation_sweep_deg << ") must be below 89";
    fail(os.str());
  }
}

std::vector<TimedPose> MakeTrajectory(const TrajectoryParams& params,
                                      const std::vector<Vec3>& targets) {
  params.Validate();
  const int n = params.views_per_region;
  const double dt = 1.0 / params.frame_rate;
  std::vector<TimedPose> poses;
  poses.reserve(targets.size() * size_t(n));
  for (const Vec3& p : targets) {
    const Vec3 q = p + Vec3(0.0, 0.0, params.target_height);
    for (int i = 0; i < n; ++i) {
      // f runs 0..1 along the arc; a single view sits at its middle (+y).
      const double f = n > 1 ? double(i) / (n - 1) - 0.5 : 0.0;
      const double azimuth = Radians(params.arc_deg * f);  // from +y toward +x
      const double elevation = Radians(params.elevation_deg + params.elevation_sweep_deg * f);
      const Vec3 dir(std::sin(azimuth) * std::cos(elevation),
                     std::cos(azimuth) * std::cos(elevation), std::sin(elevation));
      TimedPose pose;
      // Indexing by the global frame number keeps time continuous across
      // targets and free of accumulated rounding.
      pose.t = double(poses.size()) * dt;
      pose.X_WC = LookAt(q + params.distance * dir, q, Vec3::UnitZ());
      poses.push_back(pose);
    }
  }
  return poses;
}

}  // namespace pb::sim
