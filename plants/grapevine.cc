#include "plants/grapevine.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "core/error.h"
#include "core/rng.h"

namespace pb::plants {
namespace {

using agronomy::GraphRegion;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kStep = 0.005;           // m between skeleton vertices
constexpr double kClearance = 0.002;      // m of air kept between the surfaces of two organs
constexpr double kSpurEndMargin = 0.025;  // m kept free of spurs at each end of an arm
constexpr double kNodeTipMargin = 0.01;   // m; no node this close to a cane tip
constexpr double kMaxExitLength = 0.05;   // m; a cane must leave its spur's core within this
constexpr int kDirectionAttempts = 8;     // cane direction draws before shortening
constexpr size_t kChunk = 8;              // segments per collision-index chunk

// --- small geometry --------------------------------------------------------

// Distance between segments [p0, p1] and [q0, q1] (closest points, clamped).
double SegmentDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a < 1e-18 && e < 1e-18) return r.norm();
  if (a < 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e < 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-18 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p0 + s * d1 - (q0 + t * d2)).norm();
}

// Unit vector with polar angle `lean` from +z and azimuth `azimuth`.
Vec3 FromAngles(double lean, double azimuth) {
  return {std::sin(lean) * std::cos(azimuth), std::sin(lean) * std::sin(azimuth), std::cos(lean)};
}

// `dir` pulled back into the cone of half-angle `max_lean` around +z.
Vec3 ClampLean(const Vec3& dir, double max_lean) {
  if (std::acos(std::clamp(dir.z(), -1.0, 1.0)) <= max_lean) return dir;
  const double h = std::hypot(dir.x(), dir.y());
  if (h < 1e-12) return Vec3::UnitZ();
  return FromAngles(max_lean, std::atan2(dir.y(), dir.x()));
}

// Resamples a dense curve at (about) kStep arc-length spacing, keeping both ends.
std::vector<Vec3> Resample(const std::vector<Vec3>& dense) {
  const Polyline line(dense);
  const int n = std::max(1, int(std::ceil(line.length() / kStep)));
  std::vector<Vec3> out;
  out.reserve(size_t(n) + 1);
  for (int i = 0; i <= n; ++i) out.push_back(line.PointAt(line.length() * i / n));
  return out;
}

std::vector<Eigen::Vector4d> ToSkeleton(const std::vector<Vec3>& p, const std::vector<double>& r) {
  std::vector<Eigen::Vector4d> sk;
  sk.reserve(p.size());
  for (size_t i = 0; i < p.size(); ++i) sk.emplace_back(p[i].x(), p[i].y(), p[i].z(), r[i]);
  return sk;
}

// --- collision index -------------------------------------------------------

// Tubular organs already grown, in chunks of kChunk segments with bounding
// boxes, so that a new cane is tested only against nearby segments. Each
// organ remembers its parent and `exit`, the first segment clear of the
// parent: the segments before it sit inside the wood they grow from, where
// sibling canes may merge.
class TubeIndex {
 public:
  void Add(int organ, int parent, size_t exit, std::vector<Vec3> p, std::vector<double> r) {
    const size_t t = tubes_.size();
    tubes_.push_back({organ, parent, exit, std::move(p), std::move(r)});
    for (const Chunk& c : MakeChunks(tubes_.back())) chunks_.push_back({t, c.begin, c.end, c.lo, c.hi});
  }

  // The first segment index of a candidate growing from `parent` whose core
  // comes within kClearance of an indexed organ, or nullopt when it is
  // clear. The candidate's segments before `exit` are not tested against the
  // parent nor against the parent's other children inside the parent.
  std::optional<size_t> FirstHit(const std::vector<Vec3>& p, const std::vector<double>& r, int parent,
                                 size_t exit) const {
    const Tube cand{-1, parent, exit, p, r};
    for (const Chunk& cc : MakeChunks(cand)) {
      std::optional<size_t> hit;
      for (const IndexedChunk& ic : chunks_) {
        const Tube& tube = tubes_[ic.tube];
        const bool is_parent = tube.organ == parent;
        const bool sibling = tube.parent == parent;
        if ((is_parent || sibling) && cc.end <= exit) continue;
        if (sibling && ic.end <= tube.exit) continue;
        if ((cc.lo.array() > ic.hi.array() + kClearance).any() ||
            (ic.lo.array() > cc.hi.array() + kClearance).any())
          continue;
        for (size_t i = std::max(cc.begin, is_parent || sibling ? exit : 0); i < cc.end; ++i) {
          if (hit && i >= *hit) break;
          const double ri = std::max(r[i], r[i + 1]);
          for (size_t j = std::max(ic.begin, sibling ? tube.exit : 0); j < ic.end; ++j) {
            const double rj = std::max(tube.r[j], tube.r[j + 1]);
            if (SegmentDistance(p[i], p[i + 1], tube.p[j], tube.p[j + 1]) < ri + rj + kClearance) {
              hit = i;
              break;
            }
          }
        }
      }
      if (hit) return hit;
    }
    return std::nullopt;
  }

  // Axis and radii of an indexed organ.
  const std::vector<Vec3>& Points(int organ) const { return Find(organ).p; }
  const std::vector<double>& Radii(int organ) const { return Find(organ).r; }

 private:
  struct Tube {
    int organ, parent;
    size_t exit;
    std::vector<Vec3> p;
    std::vector<double> r;
  };
  struct Chunk {
    size_t begin, end;  // segments [begin, end)
    Vec3 lo, hi;        // box of the chunk's surface
  };
  struct IndexedChunk {
    size_t tube, begin, end;
    Vec3 lo, hi;
  };

  const Tube& Find(int organ) const {
    for (const Tube& t : tubes_)
      if (t.organ == organ) return t;
    PB_CHECK(false, "organ " + std::to_string(organ) + " is not in the collision index");
    return tubes_.front();
  }

  static std::vector<Chunk> MakeChunks(const Tube& t) {
    std::vector<Chunk> out;
    for (size_t b = 0; b + 1 < t.p.size(); b += kChunk) {
      const size_t e = std::min(b + kChunk, t.p.size() - 1);
      Vec3 lo = t.p[b], hi = t.p[b];
      double rmax = 0;
      for (size_t i = b; i <= e; ++i) {
        lo = lo.cwiseMin(t.p[i]);
        hi = hi.cwiseMax(t.p[i]);
        rmax = std::max(rmax, t.r[i]);
      }
      out.push_back({b, e, lo - Vec3::Constant(rmax), hi + Vec3::Constant(rmax)});
    }
    return out;
  }

  std::vector<Tube> tubes_;
  std::vector<IndexedChunk> chunks_;
};

// --- trunk and cordon ------------------------------------------------------

struct Arm {
  std::vector<Vec3> p;
  std::vector<double> r;
  double horizontal_s = 0;  // arc length where the horizontal part begins
};

std::vector<Vec3> GrowTrunk(const GrapevineParams& gp, Rng& rng) {
  // A slight bow that vanishes at both ends, so the head sits above the root.
  const double ax = rng.Uniform(-0.015, 0.015), ay = rng.Uniform(-0.015, 0.015);
  const double wave = rng.Uniform(0, 2 * std::numbers::pi);
  std::vector<Vec3> dense;
  for (int i = 0; i <= 200; ++i) {
    const double u = i / 200.0;
    const double bow = std::sin(std::numbers::pi * u);
    const double wiggle = 0.004 * std::sin(3 * std::numbers::pi * u + wave) * bow;
    dense.emplace_back(ax * bow + wiggle, ay * bow - wiggle, gp.trunk_height * u);
  }
  return Resample(dense);
}

// One cordon arm toward `side` (+1: +x, -1: -x): the head bends from the
// trunk top up to cordon height, then the arm runs along the row with a small
// sag and waviness, tapering to 70 % of its diameter.
Arm GrowArm(const GrapevineParams& gp, const Vec3& top, double side, Rng& rng) {
  const double rise = gp.cordon_height - gp.trunk_height;
  const double reach = std::max(0.05, 0.8 * rise);  // x extent of the head bend
  const Vec3 p0 = top, p3(top.x() + side * reach, 0.0, gp.cordon_height);
  const Vec3 p1 = p0 + Vec3(0, 0, 0.55 * rise), p2 = p3 - Vec3(side * 0.55 * reach, 0, 0);
  std::vector<Vec3> dense;
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0, m = 1 - t;
    dense.push_back(m * m * m * p0 + 3 * m * m * t * p1 + 3 * m * t * t * p2 + t * t * t * p3);
  }
  const double head_length = Polyline(dense).length();
  const double sag = rng.Uniform(0.0, 0.015);
  const double wave_amp = rng.Uniform(0.0, 0.006), wave_phase = rng.Uniform(0, 2 * std::numbers::pi);
  const double wave_freq = rng.Uniform(1.0, 2.5);
  for (int i = 1; i <= 200; ++i) {
    const double u = i / 200.0;
    const double wave = wave_amp * std::sin(2 * std::numbers::pi * wave_freq * u + wave_phase) *
                        std::sin(std::numbers::pi * u);
    dense.emplace_back(p3.x() + side * gp.cordon_arm_length * u, wave,
                       gp.cordon_height - sag * std::sin(std::numbers::pi * u));
  }
  Arm arm;
  arm.p = Resample(dense);
  const Polyline line(arm.p);
  arm.horizontal_s = head_length;
  const double r0 = 0.5 * gp.cordon_diameter;
  for (double s : line.arc_lengths()) arm.r.push_back(r0 * (1.0 - 0.3 * s / line.length()));
  return arm;
}

// Spur positions (arc length on the arm) at least spur_spacing_min apart.
std::vector<double> SpurPositions(const GrapevineParams& gp, double s_lo, double s_hi, Rng& rng) {
  int n = rng.UniformInt(gp.spurs_per_arm_min, gp.spurs_per_arm_max);
  const double span = std::max(0.0, s_hi - s_lo);
  n = std::min(n, 1 + int(span / gp.spur_spacing_min));
  const double slack = span - (n - 1) * gp.spur_spacing_min;
  std::vector<double> u(static_cast<size_t>(n));
  for (double& x : u) x = rng.Uniform(0.0, slack);
  std::sort(u.begin(), u.end());
  for (int i = 0; i < n; ++i) u[size_t(i)] += s_lo + i * gp.spur_spacing_min;
  return u;
}

// --- canes -----------------------------------------------------------------

int DrawCaneCount(const std::vector<double>& w, Rng& rng) {
  const double total = w[0] + w[1] + w[2];
  double u = rng.Uniform(0.0, total);
  for (int k = 0; k < 3; ++k) {
    if (u < w[size_t(k)]) return k + 1;
    u -= w[size_t(k)];
  }
  return w[2] > 0 ? 3 : (w[1] > 0 ? 2 : 1);
}

// The allowed cane diameters: [min, max] minus the band around the threshold.
struct DiameterRange {
  double lo1, len1, lo2, len2;
  double Draw(Rng& rng) const {
    const double u = rng.Uniform(0.0, len1 + len2);
    return u < len1 ? lo1 + u : lo2 + (u - len1);
  }
};

DiameterRange MakeDiameterRange(const GrapevineParams& gp, double threshold) {
  const double band_lo = threshold - gp.threshold_clearance, band_hi = threshold + gp.threshold_clearance;
  DiameterRange d;
  d.lo1 = gp.cane_diameter_min;
  d.len1 = std::max(0.0, std::min(gp.cane_diameter_max, band_lo) - gp.cane_diameter_min);
  d.lo2 = std::max(gp.cane_diameter_min, band_hi);
  d.len2 = std::max(0.0, gp.cane_diameter_max - d.lo2);
  if (gp.threshold_clearance <= 0 || gp.cane_diameter_max <= band_lo || gp.cane_diameter_min >= band_hi) {
    // No band to avoid inside the range: the plain interval.
    d = {gp.cane_diameter_min, gp.cane_diameter_max - gp.cane_diameter_min, 0.0, 0.0};
  } else if (d.len1 + d.len2 <= 0) {
    throw InputError("cane_diameter_min (" + FormatDouble(gp.cane_diameter_min) + ") .. cane_diameter_max (" +
                     FormatDouble(gp.cane_diameter_max) + ") lies inside the threshold_clearance band [" +
                     FormatDouble(band_lo) + ", " + FormatDouble(band_hi) +
                     "] around rules.thickness_threshold; widen the range or lower threshold_clearance");
  }
  return d;
}

// Arc lengths of the nodes along a cane of `*length`, extending the cane when
// it would carry fewer than `min_nodes`.
std::vector<double> DrawNodes(const GrapevineParams& gp, int min_nodes, double* length, Rng& rng) {
  std::vector<double> s;
  double at = 0;
  for (int k = 1;; ++k) {
    at += rng.Uniform(gp.internode_min, gp.internode_max) * (k == 1 ? gp.first_internode_scale : 1.0);
    if (at > *length - kNodeTipMargin) {
      if (int(s.size()) >= min_nodes) break;
      *length = at + kNodeTipMargin;
    }
    s.push_back(at);
  }
  return s;
}

struct CaneDraw {
  Vec3 exit = Vec3::UnitZ();              // direction leaving the spur
  double exit_hold = 0;                   // m grown straight along `exit`, to get clear of the spur
  double exit_length = 0.03;              // m over which the cane then turns to its growth direction
  Vec3 growth = Vec3::UnitZ();            // initial growth direction (within the lean cone)
  double bend = 0;                        // rad/m of bending of the growth direction
  double bend_phase = 0, bend_twist = 0;  // rad, rad/m: the bending plane turns along the cane
};

// Cane axes have evenly spaced vertices, about kStep apart.
int CaneSegments(double length) { return std::max(2, int(std::ceil(length / kStep))); }

// `clear` is the distance (m) the cane axis must get from the spur axis.
// Attempt `attempt` (0 first) straightens the cane by `scale` in [0, 1] and
// turns its exit away from `azimuth` by up to 30 degrees per attempt, so that
// a blocked side gets avoided.
CaneDraw DrawCaneDirection(const GrapevineParams& gp, double azimuth, int attempt, double scale, double clear,
                           Rng& rng) {
  CaneDraw d;
  const double lean_max = gp.cane_lean_max_deg * kDeg;
  const double exit_angle = rng.Uniform(40, 60) * kDeg;
  azimuth += rng.Uniform(-1, 1) * std::min(90.0, 30.0 * attempt) * kDeg;
  d.exit = FromAngles(exit_angle, azimuth);
  d.exit_hold = clear / std::sin(exit_angle) + 0.003;
  d.exit_length = rng.Uniform(0.015, 0.03);
  d.growth = FromAngles(lean_max * scale * rng.Uniform(), azimuth + rng.Uniform(-60, 60) * kDeg);
  d.bend = gp.cane_curvature * scale * rng.Uniform(0.3, 1.0);
  d.bend_phase = rng.Uniform(0, 2 * std::numbers::pi);
  d.bend_twist = rng.Uniform(-5.0, 5.0);
  return d;
}

// The cane axis: leaves `base` along the exit direction, turns toward its
// growth direction, which bends slowly and stays within the lean cone.
std::vector<Vec3> CaneAxis(const Vec3& base, double length, const CaneDraw& draw, double lean_max) {
  const int n = CaneSegments(length);
  const double ds = length / n;
  std::vector<Vec3> p{base};
  p.reserve(size_t(n) + 1);
  Vec3 d = draw.exit, g = draw.growth;
  for (int i = 1; i <= n; ++i) {
    const double s = i * ds;
    const Vec3 u = g.cross(Vec3::UnitZ()).norm() > 1e-9 ? Vec3(g.cross(Vec3::UnitZ()).normalized())
                                                        : AnyPerpendicular(g);
    const Vec3 v = g.cross(u);
    const double beta = draw.bend_phase + draw.bend_twist * s;
    g = ClampLean((g + draw.bend * ds * (std::cos(beta) * u + std::sin(beta) * v)).normalized(), lean_max);
    if (s > draw.exit_hold) d = (d + std::min(1.0, ds / draw.exit_length) * (g - d)).normalized();
    p.push_back(p.back() + ds * d);
  }
  return p;
}

// Cane radii at the vertices of CaneAxis, tapering linearly by `taper`,
// scaled so that the mean diameter over the rules' basal span equals
// `diameter`. They depend on arc length only, so a straight axis serves.
std::vector<double> CaneRadii(double length, double taper, double diameter, double span) {
  const int n = CaneSegments(length);
  std::vector<Vec3> straight;
  for (int i = 0; i <= n; ++i) straight.push_back(Vec3(0, 0, length * i / n));
  agronomy::GraphOrgan g;
  g.axis = Polyline(std::move(straight));
  for (double s : g.axis.arc_lengths()) g.radius.push_back(1.0 - taper * s / length);
  const double scale = 0.5 * diameter / (0.5 * agronomy::MeanBasalDiameter(g, span));
  for (double& r : g.radius) r *= scale;
  return g.radius;
}

// First vertex of the cane clear of its parent's core, or nullopt when it
// does not get out within kMaxExitLength.
std::optional<size_t> ExitIndex(const std::vector<Vec3>& p, const std::vector<double>& r,
                                const Polyline& parent, const std::vector<double>& parent_r) {
  for (size_t i = 0; i < p.size() && i * kStep <= kMaxExitLength + 1e-9; ++i) {
    double dist = 0;
    const double s = parent.Project(p[i], &dist);
    if (dist >= r[i] + parent.Interpolate(parent_r, s) + kClearance) return i;
  }
  return std::nullopt;
}

struct GrownCane {
  std::vector<Vec3> p;
  std::vector<double> r;
  size_t exit = 0;            // first segment clear of the spur
  std::vector<double> nodes;  // arc lengths
};

// Draws directions until the cane clears every organ grown so far; after
// kDirectionAttempts (the last ones nearly vertical and straight) it keeps
// the attempt that got farthest and shortens it before the obstacle. Returns
// nullopt when even that leaves fewer than `min_nodes` nodes.
std::optional<GrownCane> GrowCane(const GrapevineParams& gp, const agronomy::SpurPruningParams& rules,
                                  const TubeIndex& index, int spur, const Vec3& base, double azimuth,
                                  double diameter, double length, std::vector<double> nodes, int min_nodes,
                                  Rng& rng) {
  const Polyline spur_axis(index.Points(spur));
  const std::vector<double>& spur_r = index.Radii(spur);
  const double lean_max = gp.cane_lean_max_deg * kDeg;
  GrownCane best;
  size_t best_reach = 0;
  // The radius profile does not depend on the direction: compute it once.
  const std::vector<double> r = CaneRadii(length, gp.cane_taper, diameter, rules.thickness_span);
  const double clear = spur_axis.Interpolate(spur_r, spur_axis.Project(base)) + r[0] + kClearance;
  for (int attempt = 0; attempt < kDirectionAttempts; ++attempt) {
    const double scale = 1.0 - double(attempt) / (kDirectionAttempts - 1);
    const CaneDraw draw = DrawCaneDirection(gp, azimuth, attempt, scale, clear, rng);
    std::vector<Vec3> p = CaneAxis(base, length, draw, lean_max);
    const auto clear_vertex = ExitIndex(p, r, spur_axis, spur_r);
    if (!clear_vertex) continue;
    // The segment starting at the first clear vertex still grazes the spur.
    const size_t exit = *clear_vertex + 1;
    const auto hit = index.FirstHit(p, r, spur, exit);
    if (!hit) return GrownCane{std::move(p), r, exit, std::move(nodes)};
    if (*hit > best_reach) {
      best_reach = *hit;
      best = {std::move(p), r, exit, {}};
    }
  }
  // Shorten: keep the vertices before the obstacle, minus a little air.
  const size_t keep = best_reach > 2 ? best_reach - 2 : 0;
  if (keep <= best.exit) return std::nullopt;
  best.p.resize(keep + 1);
  best.r.resize(keep + 1);
  const double new_length = Polyline(best.p).length();
  std::erase_if(nodes, [&](double s) { return s > new_length - kNodeTipMargin; });
  if (int(nodes.size()) < min_nodes) return std::nullopt;
  best.nodes = std::move(nodes);
  return best;
}

void RequirePositive(const char* name, double v) {
  if (!(std::isfinite(v) && v > 0))
    throw InputError(std::string(name) + " (" + FormatDouble(v) + ") must be positive");
}

void RequireOrdered(const char* lo_name, double lo, const char* hi_name, double hi) {
  if (lo > hi)
    throw InputError(std::string(lo_name) + " (" + FormatDouble(lo) + ") must not exceed " + hi_name + " (" +
                     FormatDouble(hi) + ")");
}

void RequireOrdered(const char* lo_name, int lo, const char* hi_name, int hi) {
  if (lo > hi)
    throw InputError(std::string(lo_name) + " (" + std::to_string(lo) + ") must not exceed " + hi_name +
                     " (" + std::to_string(hi) + ")");
}

}  // namespace

void GrapevineParams::Validate() const {
  RequirePositive("trunk_height", trunk_height);
  RequirePositive("trunk_diameter", trunk_diameter);
  RequirePositive("cordon_height", cordon_height);
  if (!(cordon_height > trunk_height))
    throw InputError("cordon_height (" + FormatDouble(cordon_height) + ") must exceed trunk_height (" +
                     FormatDouble(trunk_height) + ")");
  RequirePositive("cordon_arm_length", cordon_arm_length);
  RequirePositive("cordon_diameter", cordon_diameter);
  if (spurs_per_arm_min < 1)
    throw InputError("spurs_per_arm_min (" + std::to_string(spurs_per_arm_min) + ") must be at least 1");
  RequireOrdered("spurs_per_arm_min", spurs_per_arm_min, "spurs_per_arm_max", spurs_per_arm_max);
  RequirePositive("spur_spacing_min", spur_spacing_min);
  const double usable = cordon_arm_length - 2 * kSpurEndMargin;
  if ((spurs_per_arm_max - 1) * spur_spacing_min > usable)
    throw InputError("spurs_per_arm_max (" + std::to_string(spurs_per_arm_max) +
                     ") spurs at spur_spacing_min (" + FormatDouble(spur_spacing_min) + ") need " +
                     FormatDouble((spurs_per_arm_max - 1) * spur_spacing_min) +
                     " m of arm, but cordon_arm_length (" + FormatDouble(cordon_arm_length) + ") leaves " +
                     FormatDouble(usable) + " m");
  RequirePositive("spur_length", spur_length);
  RequirePositive("spur_diameter", spur_diameter);
  if (canes_per_region_weights.size() != 3)
    throw InputError("canes_per_region_weights must list 3 weights (1, 2 and 3 canes), got " +
                     std::to_string(canes_per_region_weights.size()));
  double total = 0;
  for (double w : canes_per_region_weights) {
    if (!(std::isfinite(w) && w >= 0))
      throw InputError("canes_per_region_weights: weight " + FormatDouble(w) + " must be finite and >= 0");
    total += w;
  }
  if (!(total > 0)) throw InputError("canes_per_region_weights must have a positive sum");
  RequirePositive("cane_spacing_on_spur", cane_spacing_on_spur);
  RequirePositive("cane_length_min", cane_length_min);
  RequirePositive("cane_length_max", cane_length_max);
  RequireOrdered("cane_length_min", cane_length_min, "cane_length_max", cane_length_max);
  RequirePositive("cane_diameter_min", cane_diameter_min);
  RequirePositive("cane_diameter_max", cane_diameter_max);
  RequireOrdered("cane_diameter_min", cane_diameter_min, "cane_diameter_max", cane_diameter_max);
  if (!(cane_taper >= 0 && cane_taper < 1))
    throw InputError("cane_taper (" + FormatDouble(cane_taper) + ") must be in [0, 1)");
  RequirePositive("internode_min", internode_min);
  RequirePositive("internode_max", internode_max);
  RequireOrdered("internode_min", internode_min, "internode_max", internode_max);
  RequirePositive("first_internode_scale", first_internode_scale);
  if (!(node_swelling >= 1))
    throw InputError("node_swelling (" + FormatDouble(node_swelling) + ") must be at least 1");
  if (!(cane_lean_max_deg >= 0 && cane_lean_max_deg < 90))
    throw InputError("cane_lean_max_deg (" + FormatDouble(cane_lean_max_deg) + ") must be in [0, 90)");
  if (!(cane_curvature >= 0))
    throw InputError("cane_curvature (" + FormatDouble(cane_curvature) + ") must not be negative");
  if (!(threshold_clearance >= 0))
    throw InputError("threshold_clearance (" + FormatDouble(threshold_clearance) + ") must not be negative");
}

PlantModel GrowGrapevine(const GrapevineParams& params, const agronomy::SpurPruningParams& rules,
                         uint64_t seed) {
  params.Validate();
  rules.Validate();
  const DiameterRange diameters = MakeDiameterRange(params, rules.thickness_threshold);
  const int min_nodes = rules.spur_nodes + 2;

  PlantModel plant;
  plant.species = "grapevine";
  plant.seed = seed;
  plant.params = Json{{"grapevine", ToJson(params)}, {"rules", ToJson(rules)}};

  Rng rng = Rng::Stream(seed, 0, "grapevine");
  TubeIndex index;
  auto add_tube = [&](SemanticClass cls, int parent, double attach_s, const std::vector<Vec3>& p,
                      const std::vector<double>& r, size_t exit = 0) {
    Organ o;
    o.id = int(plant.organs.size());
    o.cls = cls;
    o.parent = parent;
    o.attach_s = attach_s;
    o.skeleton = ToSkeleton(p, r);
    plant.organs.push_back(std::move(o));
    index.Add(plant.organs.back().id, parent, exit, p, r);
    return plant.organs.back().id;
  };

  // Trunk, then the two cordon arms from its top.
  Rng trunk_rng = rng.Fork("trunk");
  const std::vector<Vec3> trunk_p = GrowTrunk(params, trunk_rng);
  std::vector<double> trunk_r;
  for (const Vec3& q : trunk_p)  // a slight flare at the foot
    trunk_r.push_back(0.5 * params.trunk_diameter * (1.08 - 0.16 * q.z() / params.trunk_height));
  const int trunk = add_tube(SemanticClass::kTrunk, -1, 0.0, trunk_p, trunk_r);
  const double trunk_length = Polyline(trunk_p).length();

  struct SpurSite {
    int arm;
    double s;
    Rng rng;
  };
  std::vector<SpurSite> sites;
  std::vector<int> arm_ids;
  std::vector<Arm> arms;
  for (const double side : {1.0, -1.0}) {
    Rng arm_rng = rng.Fork(side > 0 ? "arm+x" : "arm-x");
    arms.push_back(GrowArm(params, trunk_p.back(), side, arm_rng));
    const Arm& arm = arms.back();
    arm_ids.push_back(add_tube(SemanticClass::kCordon, trunk, trunk_length, arm.p, arm.r));
    const double s_lo = arm.horizontal_s + kSpurEndMargin;
    const double s_hi = arm.horizontal_s + params.cordon_arm_length - kSpurEndMargin;
    for (double s : SpurPositions(params, s_lo, s_hi, arm_rng))
      sites.push_back({int(arms.size()) - 1, s, arm_rng.Fork("spur")});
  }

  // Spurs rise from the top of the cordon axis. Their canes are drawn first,
  // because the spur must be long enough to carry them above the cordon.
  struct SpurPlan {
    int spur;
    std::vector<double> cane_s, cane_diameter;
    double azimuth;
  };
  std::vector<SpurPlan> plans;
  // The thickest base a cane can get: the taper profile scaled to the
  // largest mean diameter with the whole cane inside the basal span.
  const double base_radius_bound = 0.5 * params.cane_diameter_max / (1.0 - 0.5 * params.cane_taper);
  for (SpurSite& site : sites) {
    const Arm& arm = arms[size_t(site.arm)];
    const Polyline arm_line(arm.p);
    const Vec3 base = arm_line.PointAt(site.s);
    const double cordon_r = arm_line.Interpolate(arm.r, site.s);
    SpurPlan plan;
    const int n = DrawCaneCount(params.canes_per_region_weights, site.rng);
    for (int k = 0; k < n; ++k) plan.cane_diameter.push_back(diameters.Draw(site.rng));
    // The lowest cane starts just clear of the cordon's surface.
    const double first = cordon_r + base_radius_bound + kClearance + site.rng.Uniform(0.001, 0.004);
    for (int k = 0; k < n; ++k) plan.cane_s.push_back(first + k * params.cane_spacing_on_spur);
    const double visible =
        std::max(params.spur_length * site.rng.Uniform(0.9, 1.1), plan.cane_s.back() - cordon_r + 0.006);
    const Vec3 dir = FromAngles(site.rng.Uniform(0, 10) * kDeg, site.rng.Uniform(0, 2 * std::numbers::pi));
    const double length = cordon_r + visible;
    const int steps = std::max(2, int(std::ceil(length / kStep)));
    std::vector<Vec3> p;
    std::vector<double> r;
    const double radius = 0.5 * params.spur_diameter * site.rng.Uniform(0.9, 1.1);
    for (int i = 0; i <= steps; ++i) {
      p.push_back(base + dir * (length * i / steps));
      r.push_back(radius * (1.0 - 0.1 * i / steps));
    }
    // Canes alternate sides along the row; a third one points across it.
    plan.azimuth = (site.rng.Bernoulli(0.5) ? 0.0 : std::numbers::pi) + site.rng.Normal(0, 25 * kDeg);
    plan.spur = add_tube(SemanticClass::kSpur, arm_ids[size_t(site.arm)], site.s, p, r);
    plans.push_back(std::move(plan));
  }

  // Canes with their nodes, region by region.
  for (size_t i = 0; i < plans.size(); ++i) {
    const SpurPlan& plan = plans[i];
    Rng& srng = sites[i].rng;
    const Polyline spur_axis(index.Points(plan.spur));
    GraphRegion region;
    region.base_organ = plan.spur;
    region.anchor = spur_axis.points().front();
    for (size_t k = 0; k < plan.cane_s.size(); ++k) {
      Rng crng = srng.Fork("cane");
      const double side = k == 2 ? (crng.Bernoulli(0.5) ? 0.5 : -0.5) : double(k);
      const double azimuth = plan.azimuth + side * std::numbers::pi;
      double length = crng.Uniform(params.cane_length_min, params.cane_length_max);
      std::vector<double> nodes = DrawNodes(params, min_nodes, &length, crng);
      const Vec3 base = spur_axis.PointAt(plan.cane_s[k]);
      auto cane = GrowCane(params, rules, index, plan.spur, base, azimuth, plan.cane_diameter[k], length,
                           std::move(nodes), min_nodes, crng);
      if (!cane) continue;  // no room for it: the region has one cane fewer
      const int cane_id =
          add_tube(SemanticClass::kCane, plan.spur, plan.cane_s[k], cane->p, cane->r, cane->exit);
      region.canes.push_back(cane_id);
      const Polyline axis(cane->p);
      for (size_t m = 0; m < cane->nodes.size(); ++m) {
        const double s = cane->nodes[m];
        const Vec3 t = axis.TangentAt(s);
        // Sides are taken across the cane's azimuth, a reference that stays
        // put when the cane is near vertical.
        const Vec3 across(-std::sin(azimuth), std::cos(azimuth), 0.0);
        const Vec3 off = across - across.dot(t) * t;
        const Vec3 side_dir = off.norm() > 1e-6 ? Vec3(off.normalized()) : AnyPerpendicular(t);
        // Buds alternate sides (distichous), with some scatter about the cane.
        const Eigen::AngleAxisd scatter(crng.Uniform(-0.35, 0.35), t);
        const Vec3 bud = ((m % 2 == 0 ? 1.0 : -1.0) * (scatter * side_dir) + 0.25 * t).normalized();
        Organ node;
        node.id = int(plant.organs.size());
        node.cls = SemanticClass::kNode;
        node.parent = cane_id;
        node.attach_s = s;
        node.position = axis.PointAt(s);
        node.radius = params.node_swelling * axis.Interpolate(cane->r, s);
        node.bud_direction = bud;
        node.rank = int(m) + 1;
        plant.organs.push_back(std::move(node));
      }
    }
    if (region.canes.empty()) continue;
    region.id = int(plant.regions.size());
    plant.regions.push_back(std::move(region));
  }

  plant.cuts = agronomy::PruneSpurRegions(ToPlantGraph(plant, rules.thickness_span), rules);
  return plant;
}

}  // namespace pb::plants
