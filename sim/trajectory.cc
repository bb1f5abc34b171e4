#include "sim/trajectory.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "core/polyline.h"
#include "core/tum.h"

namespace pb::sim {
namespace {

// Correlation time of the hand-shake wobble: a hand drifts over a few tenths
// of a second, so frames at 30 Hz shake together while frames 1 s apart are
// almost independent.
constexpr double kShakeCorrelationTime_s = 0.3;

double Radians(double deg) { return deg * std::numbers::pi / 180.0; }

// Unit direction at `azimuth` from +y toward +x and `elevation` above the
// horizontal.
Vec3 Direction(double azimuth, double elevation) {
  return {std::sin(azimuth) * std::cos(elevation), std::cos(azimuth) * std::cos(elevation),
          std::sin(elevation)};
}

bool IsContinuous(const std::string& type) {
  return type.rfind("pepper_", 0) == 0 || type == "zigzag" || type == "orbit" || type == "row_sweep";
}

// Points along the polyline through `waypoints`, evenly spaced by at most
// `step` and including both ends.
std::vector<Vec3> SampleEvenly(const std::vector<Vec3>& waypoints, double step) {
  const Polyline path(waypoints);
  const double length = path.length();
  if (!(length > 0.0)) return {waypoints.front()};
  const int segments = std::max(1, int(std::ceil(length / step - 1e-9)));
  std::vector<Vec3> points;
  points.reserve(size_t(segments) + 1);
  for (int i = 0; i <= segments; ++i) points.push_back(path.PointAt(length * i / segments));
  return points;
}

// The pepper paper's handheld paths: straight legs in the start view's own
// image axes, each returning to the start, aimed at q all along.
void AppendPepper(const TrajectoryParams& p, const Vec3& q, double step, std::vector<Pose>* out) {
  const double azimuth = Radians(p.start_spread_deg * (p.start_position - 2));
  const Vec3 start = q + p.distance * Direction(azimuth, Radians(p.elevation_deg));
  const Pose X_start = LookAt(start, q);
  const Vec3 right = X_start.linear().col(0), up = -X_start.linear().col(1);
  const Vec3 leg_up = start + p.travel * up, leg_left = start - p.travel * right,
             leg_right = start + p.travel * right;
  std::vector<Vec3> waypoints;
  if (p.type == "pepper_up") waypoints = {start, leg_up, start};
  if (p.type == "pepper_left") waypoints = {start, leg_left, start};
  if (p.type == "pepper_right") waypoints = {start, leg_right, start};
  if (p.type == "pepper_mix") waypoints = {start, leg_up, start, leg_left, start, leg_right, start};
  for (const Vec3& eye : SampleEvenly(waypoints, step)) out->push_back(LookAt(eye, q));
}

// Grapevine paper fig. 9. Seen from the camera, "right" is world -x (the
// camera looks toward -y), so the scan's right side has negative azimuth.
void AppendVinumScan(const TrajectoryParams& p, const Vec3& q, std::vector<Pose>* out) {
  const double half_yaw = 0.5 * p.arc_deg, el = p.elevation_deg, half_pitch = 0.5 * p.elevation_sweep_deg;
  std::vector<Eigen::Vector2d> az_el;  // degrees
  az_el.emplace_back(0.0, el);                                  // 1: in front
  for (int j = 0; j < 6; ++j)                                   // 2..7: top row, right to left
    az_el.emplace_back(-half_yaw + p.arc_deg * j / 5.0, el + half_pitch);
  for (int j = 0; j < 6; ++j)                                   // 8..13: bottom row, left to right
    az_el.emplace_back(half_yaw - p.arc_deg * j / 5.0, el - half_pitch);
  az_el.push_back(az_el[1]);                                    // 14 = 2
  az_el.push_back(az_el[0]);                                    // 15 = 1
  auto pose = [&](const Eigen::Vector2d& ae) {
    return LookAt(q + p.distance * Direction(Radians(ae[0]), Radians(ae[1])), q);
  };
  for (size_t i = 0; i < az_el.size(); ++i) {
    out->push_back(pose(az_el[i]));
    if (i + 1 == az_el.size()) break;
    // Views taken while the arm moves on to the next pose, still on the sphere.
    for (int k = 1; k <= p.views_between; ++k) {
      const double f = double(k) / (p.views_between + 1);
      out->push_back(pose((1.0 - f) * az_el[i] + f * az_el[i + 1]));
    }
  }
}

void AppendOrbit(const TrajectoryParams& p, const Vec3& q, double step, std::vector<Pose>* out) {
  const double el = Radians(p.elevation_deg);
  const double circumference = 2.0 * std::numbers::pi * p.distance * std::cos(el);
  // The last view stops one step short of the start, which it would repeat.
  const int n = std::max(3, int(std::ceil(circumference / step - 1e-9)));
  for (int i = 0; i < n; ++i)
    out->push_back(LookAt(q + p.distance * Direction(2.0 * std::numbers::pi * i / n, el), q));
}

void AppendRegionArc(const TrajectoryParams& p, const Vec3& q, std::vector<Pose>* out) {
  const int n = p.views_per_region;
  for (int i = 0; i < n; ++i) {
    // f runs -0.5..0.5 along the arc; a single view sits at its middle (+y).
    const double f = n > 1 ? double(i) / (n - 1) - 0.5 : 0.0;
    const Vec3 dir = Direction(Radians(p.arc_deg * f),
                               Radians(p.elevation_deg + p.elevation_sweep_deg * f));
    out->push_back(LookAt(q + p.distance * dir, q));
  }
}

struct Bounds {
  Vec3 lo, hi, mean;
};

Bounds TargetBounds(const std::vector<Vec3>& points) {
  Bounds b{points.front(), points.front(), Vec3::Zero()};
  for (const Vec3& q : points) {
    b.lo = b.lo.cwiseMin(q);
    b.hi = b.hi.cwiseMax(q);
    b.mean += q;
  }
  b.mean /= double(points.size());
  return b;
}

// Vid2Cuts fig. 4: diagonal passes on a plane `distance` in front of the
// targets, descending; the camera looks straight at the plant, turning
// inward where the path reaches past the outermost targets.
void AppendZigzag(const TrajectoryParams& p, const std::vector<Vec3>& q, double step,
                  std::vector<Pose>* out) {
  const Bounds b = TargetBounds(q);
  const double m = p.sweep_margin;
  const double y_plant = b.mean.y(), y_eye = y_plant + p.distance;
  std::vector<Vec3> waypoints;
  for (int k = 0; k <= p.zigzag_rows; ++k) {
    const double x = k % 2 == 0 ? b.lo.x() - m : b.hi.x() + m;  // starts on the camera's right
    const double z = b.hi.z() + m - (b.hi.z() - b.lo.z() + 2.0 * m) * k / p.zigzag_rows;
    waypoints.emplace_back(x, y_eye, z);
  }
  for (const Vec3& eye : SampleEvenly(waypoints, step)) {
    const Vec3 look(std::clamp(eye.x(), b.lo.x(), b.hi.x()), y_plant,
                    std::clamp(eye.z(), b.lo.z(), b.hi.z()));
    out->push_back(LookAt(eye, look));
  }
}

// A camera fixed on a platform driving along +x past the targets.
void AppendRowSweep(const TrajectoryParams& p, const std::vector<Vec3>& q, double step,
                    std::vector<Pose>* out) {
  const Bounds b = TargetBounds(q);
  const Vec3 offset = p.distance * Direction(0.0, Radians(p.elevation_deg));
  const Vec3 centre(0.0, b.mean.y(), b.mean.z());
  const Pose X_mount = LookAt(centre + offset, centre);
  const std::vector<Vec3> waypoints = {centre + offset + Vec3(b.lo.x() - p.sweep_margin, 0, 0),
                                       centre + offset + Vec3(b.hi.x() + p.sweep_margin, 0, 0)};
  for (const Vec3& eye : SampleEvenly(waypoints, step)) {
    Pose X_WC = X_mount;
    X_WC.translation() = eye;
    out->push_back(X_WC);
  }
}

// Smooth wobble: a first-order autoregressive process per axis with the
// stationary standard deviations shake_m and shake_deg, in time.
void AddShake(const TrajectoryParams& p, Rng& rng, std::vector<TimedPose>* poses) {
  Eigen::Matrix<double, 6, 1> s;
  for (size_t k = 0; k < poses->size(); ++k) {
    if (k == 0) {
      for (int i = 0; i < 6; ++i) s[i] = rng.Normal();
    } else {
      const double dt = (*poses)[k].t - (*poses)[k - 1].t;
      const double rho = std::exp(-dt / kShakeCorrelationTime_s);
      const double fresh = std::sqrt(1.0 - rho * rho);
      for (int i = 0; i < 6; ++i) s[i] = rho * s[i] + fresh * rng.Normal();
    }
    Pose& X_WC = (*poses)[k].X_WC;
    X_WC.translation() += p.shake_m * s.head<3>();
    const Vec3 w = Radians(p.shake_deg) * s.tail<3>();  // camera frame
    if (w.norm() > 0.0)
      X_WC.linear() = X_WC.linear() * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  }
}

}  // namespace

const std::vector<std::string>& TrajectoryTypeNames() {
  static const std::vector<std::string> names = {
      "region_arc", "pepper_up", "pepper_left", "pepper_right", "pepper_mix",
      "vinum_scan15", "zigzag", "orbit", "row_sweep", "file"};
  return names;
}

void TrajectoryParams::Validate() const {
  auto fail = [](const std::string& message) { throw InputError(message); };
  const std::vector<std::string>& types = TrajectoryTypeNames();
  if (std::find(types.begin(), types.end(), type) == types.end()) {
    std::string list;
    for (const auto& t : types) list += (list.empty() ? "" : ", ") + t;
    fail("type '" + type + "' is unknown; valid: " + list);
  }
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
  if (!(speed > 0.0)) {
    os << "speed (" << speed << ") must be positive";
    fail(os.str());
  }
  if (!(arc_deg >= 0.0 && arc_deg <= 180.0)) {
    os << "arc_deg (" << arc_deg << ") must be in [0, 180] to stay on the robot side";
    fail(os.str());
  }
  if (start_position < 1 || start_position > 3) {
    os << "start_position (" << start_position << ") must be 1, 2 or 3";
    fail(os.str());
  }
  if (target_point.size() != 3) {
    os << "target_point has " << target_point.size() << " values; expected [x, y, z]";
    fail(os.str());
  }
  if (type == "file" && file.empty()) fail("type 'file' needs file (a TUM pose list)");
  // LookAt with up = +z degenerates when the camera passes over the target.
  const bool sweeps = type == "region_arc" || type == "vinum_scan15";
  const double steepest = std::abs(elevation_deg) + (sweeps ? 0.5 * elevation_sweep_deg : 0.0);
  if (!(steepest < 89.0)) {
    if (sweeps)
      os << "|elevation_deg| + elevation_sweep_deg / 2 (" << std::abs(elevation_deg) << " + "
         << 0.5 * elevation_sweep_deg << ") must be below 89";
    else
      os << "|elevation_deg| (" << std::abs(elevation_deg) << ") must be below 89";
    fail(os.str());
  }
}

std::vector<Vec3> TrajectoryTargets(const TrajectoryParams& params, const plants::PlantModel& plant) {
  if (params.type == "file") return {};
  auto missing = [&](const char* what, size_t count) {
    std::ostringstream os;
    os << "trajectory.target_id = " << params.target_id << ": the plant has " << count << " " << what;
    if (count > 0) os << " (ids 0.." << count - 1 << ")";
    throw InputError(os.str());
  };
  if (params.target == "regions") {
    std::vector<Vec3> anchors;
    for (const auto& region : plant.regions) anchors.push_back(region.anchor);
    return anchors;
  }
  if (params.target == "region") {
    if (size_t(params.target_id) >= plant.regions.size()) missing("pruning regions", plant.regions.size());
    return {plant.regions[size_t(params.target_id)].anchor};
  }
  if (params.target == "organ") {
    if (size_t(params.target_id) >= plant.organs.size()) missing("organs", plant.organs.size());
    const plants::Organ& organ = plant.organs[size_t(params.target_id)];
    if (organ.skeleton.empty()) return {organ.position};
    std::vector<Vec3> axis;
    for (const auto& q : organ.skeleton) axis.push_back(q.head<3>());
    if (axis.size() == 1) return {axis.front()};
    const Polyline line(axis);
    return {line.PointAt(0.5 * line.length())};
  }
  if (params.target == "plant") {
    std::vector<Vec3> points;
    for (const auto& organ : plant.organs) {
      if (organ.skeleton.empty()) points.push_back(organ.position);
      for (const auto& q : organ.skeleton) points.push_back(q.head<3>());
    }
    if (points.empty()) throw InputError("trajectory.target = plant: the plant has no organs");
    const Bounds b = TargetBounds(points);
    return {0.5 * (b.lo + b.hi)};
  }
  if (params.target == "point")
    return {Vec3(params.target_point.at(0), params.target_point.at(1), params.target_point.at(2))};
  throw InputError("trajectory.target '" + params.target +
                   "' is unknown; valid: regions, region, organ, plant, point");
}

std::vector<TimedPose> MakeTrajectory(const TrajectoryParams& params,
                                      const std::vector<Vec3>& targets, Rng& rng) {
  params.Validate();
  std::vector<TimedPose> poses;
  if (params.type == "file") {
    for (const StampedPose& p : ReadTumPoses(params.file)) poses.push_back({p.t, p.X_WC});
    if (poses.empty()) throw InputError(params.file + ": no poses (trajectory.file)");
  } else if (!targets.empty()) {
    std::vector<Vec3> q;
    for (const Vec3& p : targets) q.push_back(p + Vec3(0.0, 0.0, params.target_height));
    const double step = params.speed / params.frame_rate;  // m between frames
    std::vector<Pose> X;
    if (params.type == "zigzag") {
      AppendZigzag(params, q, step, &X);
    } else if (params.type == "row_sweep") {
      AppendRowSweep(params, q, step, &X);
    } else {
      for (const Vec3& target : q) {
        if (params.type == "region_arc") AppendRegionArc(params, target, &X);
        if (params.type == "vinum_scan15") AppendVinumScan(params, target, &X);
        if (params.type == "orbit") AppendOrbit(params, target, step, &X);
        if (params.type.rfind("pepper_", 0) == 0) AppendPepper(params, target, step, &X);
      }
    }
    PB_CHECK(!X.empty() || !IsContinuous(params.type), "a continuous path gave no poses");
    // Indexing by the global frame number keeps time continuous across
    // targets and free of accumulated rounding.
    const double dt = 1.0 / params.frame_rate;
    for (size_t k = 0; k < X.size(); ++k) poses.push_back({double(k) * dt, X[k]});
  }
  if (params.shake_m > 0.0 || params.shake_deg > 0.0) AddShake(params, rng, &poses);
  return poses;
}

std::vector<TimedPose> MakeTrajectory(const TrajectoryParams& params,
                                      const std::vector<Vec3>& targets) {
  if (params.shake_m > 0.0 || params.shake_deg > 0.0)
    throw InputError("shake_m / shake_deg: hand shake needs a random stream; this caller "
                     "renders without one, so set both to 0");
  Rng unused(0);
  return MakeTrajectory(params, targets, unused);
}

std::vector<TimedPose> MakeTrajectory(const TrajectoryParams& params,
                                      const plants::PlantModel& plant, Rng& rng) {
  return MakeTrajectory(params, TrajectoryTargets(params, plant), rng);
}

}  // namespace pb::sim
