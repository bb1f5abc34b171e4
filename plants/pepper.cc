#include "plants/pepper.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "core/error.h"
#include "core/polyline.h"
#include "core/rng.h"
#include "plants/vine_builder.h"

namespace pb::plants {
namespace {

using vine::FromAngles;
using vine::Resample;
using vine::ToSkeleton;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kStemStep = 0.005;      // m between stem skeleton vertices
constexpr double kPetioleStep = 0.0025;  // m between petiole skeleton vertices
constexpr double kGrowStep = 0.002;      // m of the dense curves before resampling
constexpr double kLeafClearance = 0.001;   // m of air between a blade and any stem
constexpr double kFruitClearance = 0.002;  // m of air between a fruit and the stems
constexpr double kPetioleClearance = 0.001;  // m between a petiole and stems other than its own
constexpr int kLeafAttempts = 10;
constexpr int kFruitAttempts = 8;
constexpr int kMidribSamples = 12, kAcross = 7;  // leaf mesh grid
constexpr int kFruitRings = 10, kFruitAround = 16;

double Lerp(double a, double b, double t) { return a + (b - a) * t; }

void RequirePositive(const char* name, double v) {
  if (!(std::isfinite(v) && v > 0))
    throw InputError(std::string(name) + " (" + FormatDouble(v) + ") must be positive");
}

template <class T>
void RequireOrdered(const char* lo_name, T lo, const char* hi_name, T hi) {
  if (!(lo <= hi))
    throw InputError(std::string(lo_name) + " (" + FormatNumber(lo) + ") must not exceed " + hi_name + " (" +
                     FormatNumber(hi) + ")");
}

// Unit horizontal vector at `azimuth` (rad from +x), made perpendicular to `t`.
Vec3 Radial(double azimuth, const Vec3& t) {
  Vec3 h(std::cos(azimuth), std::sin(azimuth), 0.0);
  h -= h.dot(t) * t;
  return h.norm() > 1e-9 ? Vec3(h.normalized()) : AnyPerpendicular(t);
}

// A curve from `start` leaving along `dir`, `length` long, bending at
// random (`bend`, rad/m, smoothed over a few centimetres) and turning toward
// vertical at `upright` (rad/m per rad of lean), resampled at `step`.
std::vector<Vec3> GrowCurve(const Vec3& start, Vec3 dir, double length, double bend, double upright,
                            double step, Rng& rng) {
  const int n = std::max(2, int(std::ceil(length / kGrowStep)));
  const double ds = length / n;
  std::vector<Vec3> p{start};
  Vec3 x = start, drift = Vec3::Zero();
  dir.normalize();
  for (int i = 0; i < n; ++i) {
    Vec3 noise(rng.Normal(), rng.Normal(), rng.Normal());
    drift = 0.9 * drift + 0.1 * bend * noise;
    Vec3 up = Vec3::UnitZ() - dir.z() * dir;
    Vec3 turn = drift + upright * up;
    turn -= turn.dot(dir) * dir;
    dir = (dir + turn * ds).normalized();
    x += dir * ds;
    p.push_back(x);
  }
  return Resample(p, step);
}

std::vector<double> TaperedRadii(const std::vector<Vec3>& p, double r0, double r1) {
  const Polyline line(p);
  std::vector<double> r;
  r.reserve(p.size());
  const double len = std::max(line.length(), 1e-9);
  for (double s : line.arc_lengths()) r.push_back(Lerp(r0, r1, s / len));
  return r;
}

struct Box {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -Vec3::Constant(std::numeric_limits<double>::infinity());
  void Add(const Vec3& p, double pad) {
    lo = lo.cwiseMin(p - Vec3::Constant(pad));
    hi = hi.cwiseMax(p + Vec3::Constant(pad));
  }
  bool Overlaps(const Box& o, double margin) const {
    return (lo.array() - margin <= o.hi.array()).all() && (o.lo.array() - margin <= hi.array()).all();
  }
};

Box SkeletonBox(const std::vector<Eigen::Vector4d>& sk) {
  Box b;
  for (const auto& q : sk) b.Add(q.head<3>(), q[3]);
  return b;
}

Box MeshBox(const SurfaceMesh& m) {
  Box b;
  for (const Vec3& v : m.vertices) b.Add(v, 0.0);
  return b;
}

// Least surface clearance between two tubes (distance of the axes minus both radii).
double TubeClearance(const std::vector<Eigen::Vector4d>& a, const std::vector<Eigen::Vector4d>& b) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < a.size(); ++i)
    for (size_t k = 0; k + 1 < b.size(); ++k) {
      const double d = SegmentDistance(a[i].head<3>(), a[i + 1].head<3>(), b[k].head<3>(), b[k + 1].head<3>()) -
                       std::max(a[i][3], a[i + 1][3]) - std::max(b[k][3], b[k + 1][3]);
      best = std::min(best, d);
    }
  return best;
}

// An ovate-lanceolate blade from its base `base`, heading along `heading`
// (its horizontal part sets the azimuth, its elevation the start pitch): a
// curved midrib that drops by `droop` and curls sideways by `curl`, the
// half width t^0.55 (1 - t)^0.9 (widest at 38 % of the length) scaled to
// aspect x length, the halves folded up by `fold`, twisted about the midrib
// by up to `twist` at the tip. Degenerate triangles at the base and the tip
// are left out.
SurfaceMesh LeafMesh(const Vec3& base, const Vec3& heading, double length, double aspect, double droop,
                     double fold, double twist, double curl) {
  const double yaw0 = std::atan2(heading.y(), heading.x());
  const double pitch0 = std::clamp(std::asin(std::clamp(heading.normalized().z(), -1.0, 1.0)), -35 * kDeg, 40 * kDeg);
  const double gmax = std::pow(0.55 / 1.45, 0.55) * std::pow(0.9 / 1.45, 0.9);
  SurfaceMesh m;
  Vec3 c = base;
  const double step = length / (kMidribSamples - 1);
  for (int i = 0; i < kMidribSamples; ++i) {
    const double t = double(i) / (kMidribSamples - 1);
    const double pitch = pitch0 - droop * std::pow(t, 1.4);
    const double yaw = yaw0 + curl * t;
    const Vec3 tangent(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
    if (i > 0) {
      const double tm = (i - 0.5) / (kMidribSamples - 1);
      const double pm = pitch0 - droop * std::pow(tm, 1.4), ym = yaw0 + curl * tm;
      c += step * Vec3(std::cos(pm) * std::cos(ym), std::cos(pm) * std::sin(ym), std::sin(pm));
    }
    Vec3 side = Vec3::UnitZ().cross(tangent);
    side = side.norm() > 1e-9 ? Vec3(side.normalized()) : AnyPerpendicular(tangent);
    const Eigen::AngleAxisd roll(twist * t, tangent);
    side = roll * side;
    const Vec3 normal = tangent.cross(side).normalized();
    const double half = 0.5 * aspect * length * std::pow(t, 0.55) * std::pow(1.0 - t, 0.9) / gmax;
    for (int j = 0; j < kAcross; ++j) {
      const double v = -1.0 + 2.0 * j / (kAcross - 1);
      m.vertices.push_back(c + half * v * std::cos(fold) * side + half * std::abs(v) * std::sin(fold) * normal);
    }
  }
  auto id = [](int i, int j) { return i * kAcross + j; };
  for (int i = 0; i + 1 < kMidribSamples; ++i)
    for (int j = 0; j + 1 < kAcross; ++j) {
      const Eigen::Vector3i t1(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      const Eigen::Vector3i t2(id(i, j), id(i + 1, j + 1), id(i, j + 1));
      for (const auto& t : {t1, t2}) {
        const Vec3 &a = m.vertices[size_t(t[0])], &b = m.vertices[size_t(t[1])], &cc = m.vertices[size_t(t[2])];
        if ((b - a).cross(cc - a).norm() > 1e-12) m.triangles.push_back(t);
      }
    }
  return m;
}

// A blocky bell hanging from `top` along `axis`: rings whose radius rises
// from a shoulder around the peduncle to `width`/2, narrows a little toward
// the blossom end and closes over it, with `lobes` shallow lobes.
SurfaceMesh BellMesh(const Vec3& top, const Vec3& axis, double length, double width, int lobes, double phase) {
  const Vec3 a = axis.normalized();
  const Vec3 e1 = AnyPerpendicular(a), e2 = a.cross(e1);
  auto profile = [](double v) {
    if (v < 0.2) return 0.35 + 0.65 * std::sin(0.5 * std::numbers::pi * v / 0.2);
    if (v <= 0.85) return 1.0 - 0.15 * (v - 0.2) / 0.65;
    const double w = (v - 0.85) / 0.15;
    return 0.85 * std::sqrt(std::max(0.0, 1.0 - w * w));
  };
  SurfaceMesh m;
  m.vertices.push_back(top + 0.05 * length * a);  // the stalk end sits in a dimple
  for (int i = 0; i < kFruitRings; ++i) {
    const double v = double(i) / kFruitRings;
    for (int k = 0; k < kFruitAround; ++k) {
      const double u = 2 * std::numbers::pi * k / kFruitAround;
      const double r = 0.5 * width * profile(v) * (1.0 + 0.07 * std::cos(lobes * (u + phase)));
      m.vertices.push_back(top + v * length * a + r * (std::cos(u) * e1 + std::sin(u) * e2));
    }
  }
  m.vertices.push_back(top + length * a);
  auto ring = [](int i, int k) { return 1 + i * kFruitAround + (k % kFruitAround); };
  const int bottom = int(m.vertices.size()) - 1;
  for (int k = 0; k < kFruitAround; ++k) {
    m.triangles.emplace_back(0, ring(0, k + 1), ring(0, k));
    for (int i = 0; i + 1 < kFruitRings; ++i) {
      m.triangles.emplace_back(ring(i, k), ring(i, k + 1), ring(i + 1, k + 1));
      m.triangles.emplace_back(ring(i, k), ring(i + 1, k + 1), ring(i + 1, k));
    }
    m.triangles.emplace_back(ring(kFruitRings - 1, k), ring(kFruitRings - 1, k + 1), bottom);
  }
  return m;
}

// A leaf site: where on which stem, and toward which azimuth.
struct Node {
  int stem = -1;
  double s = 0.0;
  double azimuth = 0.0;
};

// A fork: the stem that ends there, its children's azimuths and its level
// (0: the top of the main stem).
struct ForkSite {
  int stem = -1;
  int level = 0;
  std::vector<double> child_azimuths;
};

class PepperGrower {
 public:
  PepperGrower(const PepperParams& pp, double stage, PlantModel* plant)
      : pp_(pp), stage_(stage), plant_(plant) {
    height_ = Lerp(pp.height_young, pp.height_mature, stage);
    soil_z_ = pp.pot_height - pp.soil_depth;
    levels_ = 1 + int(std::lround(stage * (pp.fork_levels_max - 1)));
  }

  void Grow(Rng& rng) {
    Rng stem_rng = rng.Fork("stems");
    GrowMainStem(stem_rng);
    Rng fruit_rng = rng.Fork("fruit");
    for (const ForkSite& f : forks_) AddFlowerOrFruit(f, fruit_rng);
    Rng leaf_rng = rng.Fork("leaves");
    for (const Node& n : nodes_) AddLeaf(n, leaf_rng);
  }

  int dropped_leaves() const { return dropped_; }

 private:
  int AddOrgan(Organ o) {
    o.id = int(plant_->organs.size());
    plant_->organs.push_back(std::move(o));
    return plant_->organs.back().id;
  }

  int AddStem(int parent, double attach_s, const std::vector<Vec3>& p, const std::vector<double>& r) {
    Organ o;
    o.cls = SemanticClass::kStem;
    o.parent = parent;
    o.attach_s = attach_s;
    o.skeleton = ToSkeleton(p, r);
    const int id = AddOrgan(std::move(o));
    stems_.push_back(id);
    stem_boxes_.push_back(SkeletonBox(plant_->organs[size_t(id)].skeleton));
    return id;
  }

  Polyline Axis(int organ) const {
    std::vector<Vec3> p;
    for (const auto& q : plant_->organs[size_t(organ)].skeleton) p.push_back(q.head<3>());
    return Polyline(std::move(p));
  }

  void GrowMainStem(Rng& rng) {
    const int leaves = rng.UniformInt(pp_.main_leaves_min, pp_.main_leaves_max);
    const double internode = Lerp(pp_.internode_young, pp_.internode_mature, stage_);
    std::vector<double> node_s;
    double s = pp_.hypocotyl * (0.5 + 0.5 * stage_) + 0.005;  // from 5 mm inside the soil
    for (int k = 0; k < leaves; ++k) {
      node_s.push_back(s);
      s += internode * rng.Uniform(0.8, 1.2);
    }
    double length = node_s.back() + 0.5 * internode;
    // The first fork stays in the lower three quarters of the plant.
    const double cap = 0.75 * height_;
    if (length > cap) {
      for (double& x : node_s) x *= cap / length;
      length = cap;
    }
    const Vec3 base(0.0, 0.0, soil_z_ - 0.005);
    const Vec3 dir = FromAngles(rng.Uniform(0.0, pp_.stem_lean_deg) * kDeg, rng.Uniform(0, 2 * std::numbers::pi));
    const std::vector<Vec3> p = GrowCurve(base, dir, length, 0.6, 0.4, kStemStep, rng);
    const double r0 = 0.5 * Lerp(pp_.stem_diameter_young, pp_.stem_diameter_mature, stage_) * rng.Uniform(0.9, 1.1);
    const double r_tip = 0.5 * pp_.stem_diameter_tip;
    const double r1 = std::clamp(0.72 * r0, r_tip, 0.5 * pp_.stem_diameter_mature);
    const int stem = AddStem(-1, 0.0, p, TaperedRadii(p, std::clamp(r0, r_tip, 0.5 * pp_.stem_diameter_mature), r1));
    double azimuth = rng.Uniform(0, 2 * std::numbers::pi);
    for (double ns : node_s) {
      nodes_.push_back({stem, ns, azimuth + rng.Uniform(-1, 1) * pp_.phyllotaxy_jitter_deg * kDeg});
      azimuth += pp_.phyllotaxy_deg * kDeg;
    }
    GrowFork(stem, 0, rng.UniformInt(pp_.fork_branches_min, pp_.fork_branches_max), r1, rng);
  }

  // Branches of the fork at the tip of `parent`, and their forks above.
  void GrowFork(int parent, int level, int n, double parent_tip_r, Rng& rng) {
    const Polyline axis = Axis(parent);
    const Vec3 top = axis.points().back();
    const Vec3 t = axis.TangentAt(axis.length());
    const double r_tip = 0.5 * pp_.stem_diameter_tip;
    const double budget = soil_z_ + height_ - top.z();  // height left for the levels above
    const double rise = std::max(0.04, budget / (levels_ - level));
    ForkSite fork{parent, level, {}};
    const double az0 = rng.Uniform(0, 2 * std::numbers::pi);
    for (int k = 0; k < n; ++k) {
      const double az = az0 + 2 * std::numbers::pi * k / n + rng.Uniform(-0.3, 0.3) / n;
      fork.child_azimuths.push_back(az);
      const double angle = pp_.branch_angle_deg * rng.Uniform(0.8, 1.2) * kDeg;
      const Vec3 dir = std::cos(angle) * t + std::sin(angle) * Radial(az, t);
      const double length = rise / std::max(0.5, dir.z()) * rng.Uniform(0.85, 1.15);
      const std::vector<Vec3> p = GrowCurve(top, dir, length, 0.8, 0.5, kStemStep, rng);
      const double r0 = std::max(r_tip, parent_tip_r / std::sqrt(double(n)) * 1.05);
      const double r1 = std::max(r_tip, 0.8 * r0);
      const int stem = AddStem(parent, axis.length(), p, TaperedRadii(p, r0, r1));
      const int leaves = rng.UniformInt(pp_.branch_leaves_min, pp_.branch_leaves_max);
      const double len = Polyline(p).length();
      double azimuth = az + rng.Uniform(-0.5, 0.5);
      for (int i = 0; i < leaves; ++i) {
        // The first leaf close above the fork, the last near the tip.
        const double s = leaves == 1 ? std::max(0.012, 0.2 * len)
                                     : Lerp(std::max(0.012, 0.12 * len), 0.92 * len, double(i) / (leaves - 1));
        nodes_.push_back({stem, s, azimuth + rng.Uniform(-1, 1) * pp_.phyllotaxy_jitter_deg * kDeg});
        azimuth += pp_.phyllotaxy_deg * kDeg;
      }
      if (level + 1 < levels_) GrowFork(stem, level + 1, 2, r1, rng);
    }
    forks_.push_back(std::move(fork));
  }

  // Clearance of `mesh` from every stem but `except`.
  bool MeshClear(const SurfaceMesh& mesh, double clearance, int except) const {
    const Box box = MeshBox(mesh);
    for (size_t i = 0; i < stems_.size(); ++i) {
      if (stems_[i] == except || !box.Overlaps(stem_boxes_[i], clearance)) continue;
      if (MeshTubeClearance(mesh, plant_->organs[size_t(stems_[i])].skeleton) < clearance) return false;
    }
    return true;
  }

  // Whether the mesh stays out of the pot and off the ground: over the pot
  // it keeps above the rim, beside it (hanging over the rim) above the ground.
  bool AbovePot(const SurfaceMesh& mesh) const {
    const double rim = 0.5 * pp_.pot_top_diameter + 0.003;
    for (const Vec3& v : mesh.vertices) {
      if (v.z() < 0.01) return false;
      if (v.head<2>().norm() < rim && v.z() < pp_.pot_height + 0.003) return false;
    }
    return true;
  }

  bool TubeClear(const std::vector<Eigen::Vector4d>& sk, double clearance, int except) const {
    const Box box = SkeletonBox(sk);
    for (size_t i = 0; i < stems_.size(); ++i) {
      if (stems_[i] == except || !box.Overlaps(stem_boxes_[i], clearance)) continue;
      if (TubeClearance(sk, plant_->organs[size_t(stems_[i])].skeleton) < clearance) return false;
    }
    return true;
  }

  // A flower bud in the fork, or on plants past fruit_stage below the top
  // level a fruit on its peduncle, hanging into the widest gap between the
  // branches; a fruit that finds no room becomes a flower.
  void AddFlowerOrFruit(const ForkSite& fork, Rng& rng) {
    const Polyline axis = Axis(fork.stem);
    const Vec3 top = axis.points().back();
    const double r_stem = plant_->organs[size_t(fork.stem)].skeleton.back()[3];
    // The widest gap between the branch azimuths.
    std::vector<double> az = fork.child_azimuths;
    for (double& a : az) a = std::remainder(a, 2 * std::numbers::pi);
    std::sort(az.begin(), az.end());
    double gap_az = rng.Uniform(0, 2 * std::numbers::pi), widest = 0;
    for (size_t k = 0; k < az.size(); ++k) {
      const double next = k + 1 < az.size() ? az[k + 1] : az[0] + 2 * std::numbers::pi;
      if (next - az[k] > widest) {
        widest = next - az[k];
        gap_az = 0.5 * (az[k] + next);
      }
    }
    const bool fruiting = stage_ >= pp_.fruit_stage && fork.level < levels_ - 1 && rng.Bernoulli(pp_.fruit_probability);
    if (fruiting) {
      const double length = std::clamp(rng.Uniform(pp_.fruit_length_min, pp_.fruit_length_max) * (1.0 - 0.12 * fork.level),
                                       pp_.fruit_length_min, pp_.fruit_length_max);
      const double width = pp_.fruit_width_ratio * length;
      const int lobes = rng.Bernoulli(0.5) ? 3 : 4;
      const double phase = rng.Uniform(0, 2 * std::numbers::pi), tilt = rng.Uniform(10, 30) * kDeg;
      const double ped_length = rng.Uniform(0.035, 0.05) + 0.5 * width;
      const double ped_r = std::max(0.5 * pp_.stem_diameter_tip, 0.0028 * rng.Uniform(0.9, 1.1));
      for (int attempt = 0; attempt < kFruitAttempts; ++attempt) {
        const double a = gap_az + ((attempt % 2) ? 1 : -1) * ((attempt + 1) / 2) * 35 * kDeg;
        const Vec3 out(std::cos(a), std::sin(a), 0.0);
        // The peduncle leaves the fork outward and a little up, then arches down.
        std::vector<Vec3> dense{top};
        Vec3 x = top;
        const int n = std::max(4, int(std::ceil(ped_length / kGrowStep)));
        for (int i = 0; i < n; ++i) {
          const double u = (i + 0.5) / n;
          const double el = Lerp(20 * kDeg, -75 * kDeg, std::pow(u, 1.3));
          x += ped_length / n * (std::cos(el) * out + std::sin(el) * Vec3::UnitZ());
          dense.push_back(x);
        }
        const std::vector<Vec3> p = Resample(dense, kStemStep);
        // Tested from where it has left the fork: there it starts inside the
        // stem and beside the branches' bases.
        size_t exit = 0;
        while (exit + 2 < p.size() && (p[exit] - top).norm() < r_stem + ped_r + 0.004) ++exit;
        const std::vector<Vec3> outside(p.begin() + long(exit), p.end());
        const std::vector<Eigen::Vector4d> ped = ToSkeleton(outside, std::vector<double>(outside.size(), ped_r));
        const Vec3 fruit_axis = FromAngles(std::numbers::pi - tilt, a);
        SurfaceMesh mesh = BellMesh(p.back(), fruit_axis, length, width, lobes, phase);
        if (!TubeClear(ped, kPetioleClearance, fork.stem) || !MeshClear(mesh, kFruitClearance, -1) ||
            !AbovePot(mesh))
          continue;
        const Vec3 centre = p.back() + 0.5 * length * fruit_axis;
        bool apart = true;
        for (const auto& [c, r] : fruits_) apart = apart && (c - centre).norm() > r + 0.5 * width;
        if (!apart) continue;
        const int peduncle = AddStem(fork.stem, axis.length(), p, std::vector<double>(p.size(), ped_r));
        Organ fruit;
        fruit.cls = SemanticClass::kFruit;
        fruit.parent = peduncle;
        fruit.attach_s = Polyline(p).length();
        fruit.position = centre;
        fruit.radius = 0.5 * width;
        fruit.mesh = std::move(mesh);
        AddOrgan(std::move(fruit));
        fruits_.emplace_back(centre, 0.5 * width);
        return;
      }
    }
    Organ flower;
    flower.cls = SemanticClass::kFruit;
    flower.bud = "flower";
    flower.parent = fork.stem;
    flower.attach_s = axis.length();
    flower.radius = 0.5 * pp_.flower_diameter;
    const Vec3 out(std::cos(gap_az), std::sin(gap_az), 0.0);
    flower.position = top + (r_stem + flower.radius + 0.001) * out + 0.5 * flower.radius * Vec3::UnitZ();
    AddOrgan(std::move(flower));
  }

  // The petiole and blade of one node; turned, then lifted, until the blade
  // clears every stem and the petiole every other stem, else left out.
  void AddLeaf(const Node& node, Rng& rng) {
    const Polyline axis = Axis(node.stem);
    const Organ& stem = plant_->organs[size_t(node.stem)];
    std::vector<double> stem_r;
    for (const auto& q : stem.skeleton) stem_r.push_back(q[3]);
    const Vec3 base = axis.PointAt(node.s), t = axis.TangentAt(node.s);
    const double r_stem = axis.Interpolate(stem_r, node.s);
    const double rel = std::clamp((base.z() - soil_z_) / height_, 0.0, 1.0);  // 0 at the soil, 1 at the top
    const double petiole_length = std::clamp(Lerp(pp_.petiole_length_max, pp_.petiole_length_min, rel) * rng.Uniform(0.9, 1.1),
                                             pp_.petiole_length_min, pp_.petiole_length_max);
    const double leaf_length =
        std::clamp(Lerp(pp_.leaf_length_max, pp_.leaf_length_min, rel) * rng.Uniform(0.9, 1.1) * (0.8 + 0.2 * stage_),
                   pp_.leaf_length_min, pp_.leaf_length_max);
    const double r0 = std::min(0.5 * pp_.petiole_diameter * rng.Uniform(0.9, 1.1) * (0.85 + 0.3 * (1 - rel)), 0.85 * r_stem);
    const double elevation = pp_.petiole_elevation_deg * rng.Uniform(0.8, 1.2) * kDeg;
    const double petiole_droop = pp_.petiole_droop_deg * rng.Uniform(0.7, 1.3) * kDeg;
    const double droop = pp_.leaf_droop_deg * rng.Uniform(0.8, 1.2) * (1.0 + 0.5 * (1.0 - rel)) * kDeg;
    const double fold = pp_.leaf_fold_deg * rng.Uniform(0.6, 1.2) * kDeg;
    const double twist = pp_.leaf_twist_deg * rng.Uniform(-1, 1) * kDeg;
    const double curl = pp_.leaf_curl * rng.Uniform(-1, 1);
    for (int attempt = 0; attempt < kLeafAttempts; ++attempt) {
      const double turn = ((attempt % 2) ? 1 : -1) * ((attempt + 1) / 2) * 15 * kDeg;
      const double lift = attempt >= 6 ? (attempt - 5) * 12 * kDeg : 0.0;
      const double az = node.azimuth + (attempt < 6 ? turn : 0.0);
      const Vec3 h = Radial(az, t);
      const Vec3 d0 = (std::cos(elevation + lift) * h + std::sin(elevation + lift) * t).normalized();
      const double el_end = std::asin(std::clamp(d0.z(), -1.0, 1.0)) - petiole_droop;
      const Vec3 h_world = Vec3(h.x(), h.y(), 0.0).norm() > 1e-9 ? Vec3(Vec3(h.x(), h.y(), 0.0).normalized()) : h;
      const Vec3 d1 = std::cos(el_end) * h_world + std::sin(el_end) * Vec3::UnitZ();
      std::vector<Vec3> dense{base};
      Vec3 x = base;
      const int n = std::max(4, int(std::ceil(petiole_length / kGrowStep)));
      for (int i = 0; i < n; ++i) {
        const double w = std::pow((i + 0.5) / n, 1.3);
        x += petiole_length / n * ((1 - w) * d0 + w * d1).normalized();
        dense.push_back(x);
      }
      const std::vector<Vec3> p = Resample(dense, kPetioleStep);
      const std::vector<Eigen::Vector4d> sk = ToSkeleton(p, TaperedRadii(p, r0, 0.6 * r0));
      if (!TubeClear(sk, kPetioleClearance, node.stem)) continue;
      const Vec3 heading = (p.back() - p[p.size() - 2]).normalized();
      SurfaceMesh blade = LeafMesh(p.back(), heading, leaf_length, pp_.leaf_aspect, std::max(0.0, droop - lift), fold,
                                   twist, curl);
      if (!MeshClear(blade, kLeafClearance, -1) || !AbovePot(blade)) continue;
      Organ petiole;
      petiole.cls = SemanticClass::kPetiole;
      petiole.parent = node.stem;
      petiole.attach_s = node.s;
      petiole.skeleton = sk;
      const int pid = AddOrgan(std::move(petiole));
      Organ leaf;
      leaf.cls = SemanticClass::kLeaf;
      leaf.parent = pid;
      leaf.attach_s = Polyline(p).length();
      leaf.position = blade.vertices[size_t((kMidribSamples / 3) * kAcross + kAcross / 2)];
      leaf.radius = 0.5 * leaf_length;
      leaf.mesh = std::move(blade);
      AddOrgan(std::move(leaf));
      return;
    }
    ++dropped_;
  }

  const PepperParams& pp_;
  const double stage_;
  PlantModel* plant_;
  double height_ = 0, soil_z_ = 0;
  int levels_ = 1;
  std::vector<Node> nodes_;
  std::vector<ForkSite> forks_;
  std::vector<int> stems_;
  std::vector<Box> stem_boxes_;
  std::vector<std::pair<Vec3, double>> fruits_;  // centre, half width
  int dropped_ = 0;
};

}  // namespace

const std::vector<std::string>& PepperPresets() {
  static const std::vector<std::string> names{"none", "lab_potted", "greenhouse"};
  return names;
}

void PepperParams::ApplyPreset(const std::string& name) {
  PepperParams p;
  if (name == "lab_potted") {
    // The pepper paper's potted plants on the lab floor, seen from ~0.4 m:
    // young to middle-aged, flowering, hardly any fruit.
    p.growth_stage = 0.3;
    p.growth_stage_spread = 0.1;
    p.fruit_stage = 0.6;
    p.pot_top_diameter = 0.2;
    p.pot_bottom_diameter = 0.15;
    p.pot_height = 0.18;
  } else if (name == "greenhouse") {
    // A grown greenhouse plant in a large pot: three fork levels, fruit.
    p.growth_stage = 0.85;
    p.growth_stage_spread = 0.15;
    p.fruit_stage = 0.5;
    p.fruit_probability = 0.8;
    p.pot_top_diameter = 0.3;
    p.pot_bottom_diameter = 0.24;
    p.pot_height = 0.25;
    p.soil_depth = 0.03;
  } else if (name != "none") {
    std::string list;
    for (const auto& n : PepperPresets()) list += (list.empty() ? "" : ", ") + n;
    throw InputError("unknown preset, expected one of: " + list);
  }
  p.preset = name;
  *this = p;
}

void PepperParams::Validate() const {
  const auto& presets = PepperPresets();
  if (std::find(presets.begin(), presets.end(), preset) == presets.end())
    throw InputError("preset = '" + preset + "': unknown preset");
  RequirePositive("height_young", height_young);
  RequireOrdered("height_young", height_young, "height_mature", height_mature);
  RequireOrdered("main_leaves_min", main_leaves_min, "main_leaves_max", main_leaves_max);
  RequireOrdered("fork_branches_min", fork_branches_min, "fork_branches_max", fork_branches_max);
  RequireOrdered("branch_leaves_min", branch_leaves_min, "branch_leaves_max", branch_leaves_max);
  RequireOrdered("internode_young", internode_young, "internode_mature", internode_mature);
  RequireOrdered("stem_diameter_tip", stem_diameter_tip, "stem_diameter_young", stem_diameter_young);
  RequireOrdered("stem_diameter_young", stem_diameter_young, "stem_diameter_mature", stem_diameter_mature);
  RequireOrdered("petiole_length_min", petiole_length_min, "petiole_length_max", petiole_length_max);
  RequireOrdered("leaf_length_min", leaf_length_min, "leaf_length_max", leaf_length_max);
  RequireOrdered("fruit_length_min", fruit_length_min, "fruit_length_max", fruit_length_max);
  RequireOrdered("pot_bottom_diameter", pot_bottom_diameter, "pot_top_diameter", pot_top_diameter);
  if (!(soil_depth < pot_height))
    throw InputError("soil_depth (" + FormatDouble(soil_depth) + ") must be below pot_height (" +
                     FormatDouble(pot_height) + ")");
  if (petiole_diameter > stem_diameter_mature)
    throw InputError("petiole_diameter (" + FormatDouble(petiole_diameter) + ") must not exceed stem_diameter_mature (" +
                     FormatDouble(stem_diameter_mature) + ")");
}

PlantModel GrowPepper(const PepperParams& params, const agronomy::PruningRules& rules, uint64_t seed) {
  params.Validate();
  rules.Validate();
  Rng rng = Rng::Stream(seed, 0, "pepper");
  const double stage =
      std::clamp(params.growth_stage + rng.Uniform(-1.0, 1.0) * params.growth_stage_spread, 0.0, 1.0);
  PlantModel plant;
  plant.species = "pepper";
  plant.seed = seed;
  Pot pot;
  pot.top_diameter = params.pot_top_diameter;
  pot.bottom_diameter = params.pot_bottom_diameter;
  pot.height = params.pot_height;
  pot.soil_depth = params.soil_depth;
  plant.pot = pot;
  PepperGrower grower(params, stage, &plant);
  grower.Grow(rng);
  plant.params = Json{{"pepper", ToJson(params)},
                      {"rules", ToJson(rules)},
                      {"drawn", Json{{"growth_stage", stage}, {"dropped_leaves", grower.dropped_leaves()}}}};
  plant.cuts = agronomy::Prune(ToPlantGraph(plant, rules.thickness_span), rules, agronomy::RuleSet::kDeleafing);
  return plant;
}

}  // namespace pb::plants
