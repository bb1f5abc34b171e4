#include "plants/vine_builder.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "plants/agronomy/spur_pruning.h"

namespace pb::plants::vine {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNodeTipMargin = 0.01;   // m; no node this close to a cane tip
constexpr double kMaxExitLength = 0.05;   // m; a cane must leave its parent's core within this
constexpr int kDirectionAttempts = 8;     // cane direction draws before shortening
constexpr size_t kChunk = 8;              // segments per collision-index chunk
constexpr double kBayMargin = 0.02;       // m kept clear of the posts at the bay ends
constexpr double kDroopAboveWire = 0.05;  // m above the top catch wire where canes hang free

// `dir` pulled back into the cone of half-angle `max_lean` around +z.
Vec3 ClampLean(const Vec3& dir, double max_lean) {
  if (std::acos(std::clamp(dir.z(), -1.0, 1.0)) <= max_lean) return dir;
  const double h = std::hypot(dir.x(), dir.y());
  if (h < 1e-12) return Vec3::UnitZ();
  return FromAngles(max_lean, std::atan2(dir.y(), dir.x()));
}

// Cane axes have evenly spaced vertices, about kStep apart.
int CaneSegments(double length) { return std::max(2, int(std::ceil(length / kStep))); }

// Cane radii at the vertices of a cane axis, tapering linearly by `taper`,
// scaled so that the mean diameter over the rules' basal span equals
// `diameter`. They depend on arc length only, so a straight axis serves.
std::vector<double> CaneRadii(double length, double taper, double diameter, double span) {
  const int n = CaneSegments(length);
  std::vector<Vec3> straight;
  for (int i = 0; i <= n; ++i) straight.push_back(Vec3(0, 0, length * i / n));
  agronomy::GraphOrgan g;
  g.axis = Polyline(std::move(straight));
  for (double s : g.axis.arc_lengths()) g.radius.push_back(1.0 - taper * s / length);
  const double scale = diameter / agronomy::MeanBasalDiameter(g, span);
  for (double& r : g.radius) r *= scale;
  return g.radius;
}

// Piecewise-linear offsets through (s, value) anchors, constant past the last.
double Interpolate(const std::vector<std::pair<double, double>>& anchors, double s) {
  if (anchors.empty()) return 0.0;
  if (s <= anchors.front().first) return anchors.front().second;
  for (size_t k = 1; k < anchors.size(); ++k)
    if (s <= anchors[k].first) {
      const auto& [s0, v0] = anchors[k - 1];
      const auto& [s1, v1] = anchors[k];
      return s1 > s0 ? v0 + (v1 - v0) * (s - s0) / (s1 - s0) : v1;
    }
  return anchors.back().second;
}

}  // namespace

Vec3 FromAngles(double lean, double azimuth) {
  return {std::sin(lean) * std::cos(azimuth), std::sin(lean) * std::sin(azimuth), std::cos(lean)};
}

std::vector<Vec3> Resample(const std::vector<Vec3>& dense, double step) {
  const Polyline line(dense);
  const int n = std::max(1, int(std::ceil(line.length() / step)));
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

void WrapAroundWire(std::vector<Vec3>& p, const std::vector<double>& r, const Wire& wire) {
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d off(p[i].y() - wire.y, p[i].z() - wire.z);
    const double need = r[i] + 0.5 * wire.diameter;
    if (off.norm() >= need) continue;
    // Straight below the wire counts as below: push down, as wood under it.
    const Eigen::Vector2d dir =
        off.norm() > 1e-9 ? Eigen::Vector2d(off.normalized()) : Eigen::Vector2d(0, -1);
    p[i].y() = wire.y + need * dir.x();
    p[i].z() = wire.z + need * dir.y();
  }
}

// --- TubeIndex --------------------------------------------------------------

void TubeIndex::Add(TubeKind kind, int organ, int parent, int grandparent, size_t exit, std::vector<Vec3> p,
                    std::vector<double> r) {
  tubes_.push_back({kind, organ, parent, grandparent, exit, std::move(p), std::move(r)});
  for (const Chunk& c : MakeChunks(tubes_.back(), tubes_.size() - 1)) chunks_.push_back(c);
}

const TubeIndex::Tube& TubeIndex::Find(int organ) const {
  for (const Tube& t : tubes_)
    if (t.organ == organ) return t;
  PB_CHECK(false, "organ " + std::to_string(organ) + " is not in the collision index");
  return tubes_.front();
}

std::vector<TubeIndex::Chunk> TubeIndex::MakeChunks(const Tube& t, size_t index) const {
  std::vector<Chunk> out;
  const double f = Outer(t.kind);
  for (size_t b = 0; b + 1 < t.p.size(); b += kChunk) {
    const size_t e = std::min(b + kChunk, t.p.size() - 1);
    Vec3 lo = t.p[b], hi = t.p[b];
    double rmax = 0;
    for (size_t i = b; i <= e; ++i) {
      lo = lo.cwiseMin(t.p[i]);
      hi = hi.cwiseMax(t.p[i]);
      rmax = std::max(rmax, f * t.r[i]);
    }
    out.push_back({index, b, e, lo - Vec3::Constant(rmax), hi + Vec3::Constant(rmax)});
  }
  return out;
}

std::optional<size_t> TubeIndex::FirstHit(TubeKind kind, const std::vector<Vec3>& p,
                                          const std::vector<double>& r, int parent, int grandparent,
                                          size_t exit) const {
  const Tube cand{kind, -1, parent, grandparent, exit, p, r};
  for (const Chunk& cc : MakeChunks(cand, 0)) {
    std::optional<size_t> hit;
    for (const Chunk& ic : chunks_) {
      const Tube& t = tubes_[ic.tube];
      const bool is_parent = t.organ == parent;
      const bool related = is_parent || (grandparent >= 0 && t.organ == grandparent);
      const bool sibling = t.kind != TubeKind::kWire && t.parent == parent;
      if ((is_parent || sibling) && cc.end <= exit) continue;
      if (sibling && ic.end <= t.exit) continue;
      // The air this pair needs, and whether buds count.
      double gap = kClearance, fc = 1.0, ft = 1.0;
      if (t.kind == TubeKind::kWire || kind == TubeKind::kWire) {
        gap = kWireClearance;
      } else if (!related && (kind == TubeKind::kCane || t.kind == TubeKind::kCane)) {
        gap = cane_gap_;
        fc = Outer(kind);
        ft = Outer(t.kind);
      }
      if ((cc.lo.array() > ic.hi.array() + gap).any() || (ic.lo.array() > cc.hi.array() + gap).any())
        continue;
      for (size_t i = std::max(cc.begin, is_parent || sibling ? exit : 0); i < cc.end; ++i) {
        if (hit && i >= *hit) break;
        const double ri = fc * std::max(r[i], r[i + 1]);
        for (size_t j = std::max(ic.begin, sibling ? t.exit : 0); j < ic.end; ++j) {
          const double rj = ft * std::max(t.r[j], t.r[j + 1]);
          if (SegmentDistance(p[i], p[i + 1], t.p[j], t.p[j + 1]) < ri + rj + gap) {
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

// --- VineBuilder ------------------------------------------------------------

VineBuilder::VineBuilder(const GrapevineParams& params, double thickness_span, double bud_vertical_deg,
                         PlantModel* plant)
    : gp_(params),
      thickness_span_(thickness_span),
      bud_vertical_deg_(bud_vertical_deg),
      plant_(plant),
      index_(params.cane_gap, std::max(1.0, params.node_swelling * (kBudOffsetScale + kBudRadiusScale))) {}

void VineBuilder::SetTrellis(const Trellis& trellis, double x0) {
  const double half = 0.5 * trellis.vine_spacing;
  for (size_t k = 0; k < trellis.wires.size(); ++k) {
    const Wire& w = trellis.wires[k];
    // Wires run past the bay so that nothing of this vine misses them.
    index_.Add(TubeKind::kWire, -2 - int(k), -100, -1, 0,
               {Vec3(x0 - half - 0.5, w.y, w.z), Vec3(x0 + half + 0.5, w.y, w.z)},
               {0.5 * w.diameter, 0.5 * w.diameter});
    if (w.name.rfind("catch", 0) == 0) catch_wires_.push_back(w);
  }
  std::stable_sort(catch_wires_.begin(), catch_wires_.end(),
                   [](const Wire& a, const Wire& b) { return a.z < b.z; });
  const double bay = half - 0.5 * trellis.post_diameter - kBayMargin;
  bay_lo_ = x0 - bay;
  bay_hi_ = x0 + bay;
  if (!catch_wires_.empty()) {
    droop_z_ = catch_wires_.back().z + kDroopAboveWire;
  } else if (!trellis.wires.empty()) {
    droop_z_ = trellis.wires.front().z + 0.6;
  }
}

int VineBuilder::Grandparent(int parent) const {
  return parent >= 0 ? plant_->organs[size_t(parent)].parent : -1;
}

int VineBuilder::AddWood(SemanticClass cls, int parent, double attach_s, const std::vector<Vec3>& p,
                         const std::vector<double>& r, int wood_age, size_t exit) {
  Organ o;
  o.id = int(plant_->organs.size());
  o.cls = cls;
  o.parent = parent;
  o.attach_s = attach_s;
  o.skeleton = ToSkeleton(p, r);
  o.wood_age = wood_age;
  plant_->organs.push_back(std::move(o));
  const int id = plant_->organs.back().id;
  index_.Add(TubeKind::kWood, id, parent, Grandparent(parent), exit, p, r);
  return id;
}

bool VineBuilder::WoodFits(const std::vector<Vec3>& p, const std::vector<double>& r, int parent,
                           size_t exit) const {
  return !index_.FirstHit(TubeKind::kWood, p, r, parent, Grandparent(parent), exit).has_value();
}

std::optional<size_t> VineBuilder::ExitIndex(const std::vector<Vec3>& p, const std::vector<double>& r,
                                             int parent, double margin) const {
  const Polyline axis(index_.Points(parent));
  const std::vector<double>& pr = index_.Radii(parent);
  for (size_t i = 0; i < p.size() && i * kStep <= kMaxExitLength + 1e-9; ++i) {
    double dist = 0;
    const double s = axis.Project(p[i], &dist);
    if (dist >= r[i] + axis.Interpolate(pr, s) + margin) return i;
  }
  return std::nullopt;
}

double VineBuilder::CaneBaseRadius(const CaneSpec& spec) const {
  return CaneRadii(spec.length, gp_.cane_taper, spec.diameter, thickness_span_).front();
}

double VineBuilder::CaneBaseRadiusBound() const {
  return 0.5 * gp_.cane_diameter_max / (1.0 - 0.5 * gp_.cane_taper);
}

// The cane axis: leaves `base` along its exit direction, turns upright over
// gravitropic_turn toward a growth direction that bends randomly within the
// lean cone; above the top wire it arches over (tip droop); a broken cane
// hangs down from its break. It stays inside the vine's bay. Attempt
// `attempt` (0 first) straightens the cane and turns its exit away from the
// preferred azimuth by up to 30 degrees per attempt, so a blocked side gets
// avoided.
std::vector<Vec3> VineBuilder::CaneAxis(const Vec3& base, double length, const CaneSpec& spec, double clear,
                                        int attempt, Rng& rng) const {
  const double scale = 1.0 - double(attempt) / (kDirectionAttempts - 1);
  const double lean_max = spec.lean_max_deg * kDeg;
  const double exit_angle = rng.Uniform(spec.exit_min_deg, spec.exit_max_deg) * kDeg;
  const double azimuth = spec.azimuth + rng.Uniform(-1, 1) * std::min(90.0, 30.0 * attempt) * kDeg;
  const double exit_hold = clear / std::max(0.2, std::sin(exit_angle)) + 0.003;
  Vec3 g = FromAngles(lean_max * scale * rng.Uniform(), azimuth + rng.Uniform(-60, 60) * kDeg);
  const double bend = gp_.cane_curvature * scale * rng.Uniform(0.3, 1.0);
  const double bend_phase = rng.Uniform(0, 2 * std::numbers::pi);
  const double bend_twist = rng.Uniform(-5.0, 5.0);
  const double kink_s = spec.broken ? length - rng.Uniform(0.04, 0.09) : 1e9;

  const int n = CaneSegments(length);
  const double ds = length / n;
  std::vector<Vec3> p{base};
  p.reserve(size_t(n) + 1);
  Vec3 d = FromAngles(exit_angle, azimuth);
  double s_free = -1;  // where the cane rose above the wires and hangs free
  for (int i = 1; i <= n; ++i) {
    const double s = i * ds;
    if (s > kink_s) {
      // The snapped piece hangs down from the break.
      d = (0.35 * d - Vec3::UnitZ()).normalized();
    } else if (s_free >= 0 || p.back().z() > droop_z_) {
      if (s_free < 0) s_free = s;
      // Elastic droop: the bending grows with the free length carried.
      const Vec3 axis = d.cross(-Vec3::UnitZ());
      if (axis.norm() > 1e-9) d = Eigen::AngleAxisd(gp_.tip_droop * (s - s_free) * ds, axis.normalized()) * d;
    } else {
      const Vec3 u = g.cross(Vec3::UnitZ()).norm() > 1e-9 ? Vec3(g.cross(Vec3::UnitZ()).normalized())
                                                          : AnyPerpendicular(g);
      const Vec3 v = g.cross(u);
      const double beta = bend_phase + bend_twist * s;
      g = ClampLean((g + bend * ds * (std::cos(beta) * u + std::sin(beta) * v)).normalized(), lean_max);
      if (s > exit_hold) d = (d + std::min(1.0, ds / gp_.gravitropic_turn) * (g - d)).normalized();
    }
    // Stay inside the bay: a cane reaching its end is tied up along it.
    const double x = p.back().x() + ds * d.x();
    if ((x < bay_lo_ && d.x() < 0) || (x > bay_hi_ && d.x() > 0)) {
      d.x() = 0;
      d = d.norm() > 1e-9 ? Vec3(d.normalized()) : Vec3::UnitZ();
      g.x() = 0;
      g = g.norm() > 1e-9 ? Vec3(g.normalized()) : Vec3::UnitZ();
    }
    p.push_back(p.back() + ds * d);
  }
  return p;
}

// Catch wires hold the canes between each pair: where a cane would pass
// through a wire or outside it, it is moved sideways to lean on the wire,
// unless it is drawn to pass outside it; the shift ramps in along the cane
// and holds above.
void VineBuilder::ApplyCatchWires(std::vector<Vec3>& p, const std::vector<double>& r, Rng& rng) const {
  if (catch_wires_.empty()) return;
  const Polyline line(p);
  const auto& s = line.arc_lengths();
  std::vector<std::pair<double, double>> anchors{{0.0, 0.0}};
  for (const Wire& w : catch_wires_) {
    const bool outside = rng.Bernoulli(gp_.wire_outside_probability);
    // The first upward crossing of the wire's height.
    size_t i = 0;
    while (i + 1 < p.size() && !(p[i].z() <= w.z && p[i + 1].z() > w.z)) ++i;
    if (i + 1 >= p.size()) continue;
    const double t = (w.z - p[i].z()) / (p[i + 1].z() - p[i].z());
    const double sh = s[i] + t * (s[i + 1] - s[i]);
    if (sh <= anchors.back().first) continue;
    const double shift = Interpolate(anchors, sh);
    const double y = p[i].y() + t * (p[i + 1].y() - p[i].y()) + shift;
    // Only the wire on the cane's side of the row matters.
    if ((y >= 0) != (w.y >= 0)) continue;
    const double side = w.y >= 0 ? 1.0 : -1.0;
    const double reach = 0.5 * w.diameter + line.Interpolate(r, sh) + kWireContact;
    const double beyond = side * (y - w.y);  // > 0: outside the wire
    double target = y;
    if (std::abs(y - w.y) < reach || (outside && beyond < 0 && -beyond < reach + 0.03)) {
      target = w.y + side * (outside ? reach : -reach);
    } else if (beyond > 0 && !outside) {
      target = w.y - side * reach;
    }
    if (target != y) anchors.push_back({sh, shift + target - y});
  }
  if (anchors.size() == 1) return;
  for (size_t k = 0; k < p.size(); ++k) p[k].y() += Interpolate(anchors, s[k]);
}

// Directions are drawn until the cane clears everything grown so far; after
// kDirectionAttempts (the last ones nearly vertical and straight) the
// attempt that got farthest is kept, shortened before the obstacle. Count
// nodes sit at `internodes` (cumulative, m) past where the cane leaves its
// parent's wood; an attempt that leaves fewer than min_nodes of them on the
// cane fails; nullopt when every attempt does.
std::optional<VineBuilder::Grown> VineBuilder::Place(const CaneSpec& spec, double length,
                                                     const std::vector<double>& internodes, Rng& rng) const {
  const Polyline parent(index_.Points(spec.parent));
  const std::vector<double>& parent_r = index_.Radii(spec.parent);
  const Vec3 base = parent.PointAt(spec.attach_s);
  const std::vector<double> r = CaneRadii(length, gp_.cane_taper, spec.diameter, thickness_span_);
  const double clear = parent.Interpolate(parent_r, spec.attach_s) + r[0] + kClearance;
  const int grandparent = Grandparent(spec.parent);
  // The count nodes on an axis of `n` vertices leaving the parent at vertex `exit`.
  auto nodes_on = [&](const std::vector<Vec3>& p, size_t exit) {
    const Polyline line(p);
    const double from = line.arc_lengths()[std::min(exit, p.size() - 1)];
    std::vector<double> at;
    for (double d : internodes)
      if (from + d <= line.length() - kNodeTipMargin) at.push_back(from + d);
    return at;
  };
  Grown best;
  size_t best_reach = 0;
  // Radii for an axis, scaled so the cane keeps its drawn thickness on it
  // (the wires and shortening change its arc lengths a little).
  auto thickness = [&](const std::vector<Vec3>& p, std::vector<double> radii) {
    agronomy::GraphOrgan g;
    g.axis = Polyline(p);
    g.radius = radii;
    const double scale = spec.diameter / agronomy::MeanBasalDiameter(g, thickness_span_);
    for (double& x : radii) x *= scale;
    return radii;
  };
  for (int attempt = 0; attempt < kDirectionAttempts; ++attempt) {
    std::vector<Vec3> p = CaneAxis(base, length, spec, clear, attempt, rng);
    ApplyCatchWires(p, r, rng);
    const std::vector<double> ra = thickness(p, r);
    const auto clear_vertex = ExitIndex(p, ra, spec.parent);
    if (!clear_vertex) continue;
    // The segment starting at the first clear vertex still grazes the parent.
    const size_t exit = *clear_vertex + 1;
    const auto hit = index_.FirstHit(TubeKind::kCane, p, ra, spec.parent, grandparent, exit);
    if (!hit) {
      std::vector<double> at = nodes_on(p, exit);
      if (int(at.size()) < spec.min_nodes) continue;
      return Grown{std::move(p), ra, exit, std::move(at)};
    }
    if (*hit > best_reach) {
      best_reach = *hit;
      best = {std::move(p), ra, exit, {}};
    }
  }
  // Shorten: keep the vertices before the obstacle, minus a little air, with
  // the radii rescaled so that the cane keeps its thickness.
  const size_t keep = best_reach > 2 ? best_reach - 2 : 0;
  if (keep <= best.exit) return std::nullopt;
  best.p.resize(keep + 1);
  best.r.resize(keep + 1);
  best.r = thickness(best.p, best.r);
  // The kept base is the thick part of the taper, so the scale is at most 1:
  // the thinner cane stays clear.
  best.nodes = nodes_on(best.p, best.exit);
  if (int(best.nodes.size()) < spec.min_nodes) return std::nullopt;
  return best;
}

std::optional<int> VineBuilder::AddCane(const CaneSpec& spec, Rng& rng) {
  // Count nodes from where the cane leaves its parent; internodes start at
  // first_internode_scale of their drawn length and each next one halves the
  // shortfall. A cane gets long enough for min_nodes of them.
  const Polyline parent(index_.Points(spec.parent));
  const double exit_estimate =
      parent.Interpolate(index_.Radii(spec.parent), spec.attach_s) + CaneBaseRadiusBound();
  double length = spec.length;
  std::vector<double> internodes;
  double at = 0, shortfall = 1.0 - gp_.first_internode_scale;
  for (;;) {
    at += rng.Uniform(gp_.internode_min, gp_.internode_max) * (1.0 - shortfall);
    shortfall *= 0.5;
    if (exit_estimate + at > length - kNodeTipMargin) {
      if (int(internodes.size()) >= spec.min_nodes) break;
      length = exit_estimate + at + kNodeTipMargin;
    }
    internodes.push_back(at);
  }
  auto grown = Place(spec, length, internodes, rng);
  if (!grown) return std::nullopt;
  Organ o;
  o.id = int(plant_->organs.size());
  o.cls = SemanticClass::kCane;
  o.parent = spec.parent;
  o.attach_s = spec.attach_s;
  o.skeleton = ToSkeleton(grown->p, grown->r);
  o.wood_age = 1;
  o.dry = spec.dry;
  o.broken = spec.broken;
  plant_->organs.push_back(std::move(o));
  const int id = plant_->organs.back().id;
  index_.Add(TubeKind::kCane, id, spec.parent, Grandparent(spec.parent), grown->exit, grown->p, grown->r);
  AddNodes(id, *grown, spec, rng);
  return id;
}

// Basal buds just above where the cane leaves its parent, then the count
// nodes. Buds of count nodes alternate sides (distichous) in a plane whose
// angle about the cane is drawn per cane, with some scatter, pointing a
// little along the cane; so on a leaning cane some point up and some down.
void VineBuilder::AddNodes(int cane, const Grown& g, const CaneSpec& spec, Rng& rng) {
  const Polyline axis(g.p);
  const double exit_s = axis.arc_lengths()[std::min(g.exit, g.p.size() - 1)];
  auto add = [&](double s, double radius, const Vec3& bud, const Vec3& t, int rank, bool basal) {
    Organ node;
    node.id = int(plant_->organs.size());
    node.cls = SemanticClass::kNode;
    node.parent = cane;
    node.attach_s = s;
    node.position = axis.PointAt(s);
    node.radius = radius;
    node.bud_direction = bud;
    node.rank = rank;
    node.basal = basal;
    node.bud = std::string(agronomy::BudOrientationName(agronomy::ClassifyBud(bud, t, bud_vertical_deg_)));
    plant_->organs.push_back(std::move(node));
  };
  const int basal = rng.UniformInt(0, gp_.basal_buds_max);
  for (int k = 0; k < basal; ++k) {
    const double s = exit_s + 0.001 + 0.003 * k + rng.Uniform(0.0, 0.002);
    if (g.nodes.empty() || s > g.nodes.front() - 0.008) break;
    const Vec3 t = axis.TangentAt(s);
    const Vec3 out = Eigen::AngleAxisd(rng.Uniform(0, 2 * std::numbers::pi), t) * AnyPerpendicular(t);
    add(s, 0.5 * axis.Interpolate(g.r, s), (out + 0.3 * t).normalized(), t, 0, true);
  }
  const double plane = rng.Uniform(0, std::numbers::pi);
  const double first_side = rng.Bernoulli(0.5) ? 1.0 : -1.0;
  // The distichous plane, carried along the cane (parallel transport) so it
  // stays put where the cane bends.
  Vec3 side(-std::sin(spec.azimuth), std::cos(spec.azimuth), 0.0);
  bool started = false;
  for (size_t m = 0; m < g.nodes.size(); ++m) {
    const double s = g.nodes[m];
    const Vec3 t = axis.TangentAt(s);
    Vec3 carried = side - side.dot(t) * t;
    carried = carried.norm() > 1e-6 ? Vec3(carried.normalized()) : AnyPerpendicular(t);
    if (!started) carried = Eigen::AngleAxisd(plane, t) * carried;
    started = true;
    side = carried;
    const Vec3 scattered = Eigen::AngleAxisd(rng.Uniform(-0.35, 0.35), t) * side;
    const double sign = m % 2 == 0 ? first_side : -first_side;
    add(s, gp_.node_swelling * axis.Interpolate(g.r, s), (sign * scattered + 0.25 * t).normalized(), t,
        int(m) + 1, false);
  }
}

}  // namespace pb::plants::vine
