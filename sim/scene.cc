#include "sim/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "core/classes.h"
#include "core/error.h"

namespace pb::sim {
namespace {

constexpr int kPotSides = 24;
constexpr double kWirePiece = 0.5;  // m, longest segment of a trellis wire

bool IsTubular(SemanticClass c) {
  switch (c) {
    case SemanticClass::kTrunk:
    case SemanticClass::kCordon:
    case SemanticClass::kArm:
    case SemanticClass::kSpur:
    case SemanticClass::kCane:
    case SemanticClass::kStem:
    case SemanticClass::kPetiole:
      return true;
    default:
      return false;
  }
}

uint16_t InstanceOf(int organ_id) {
  PB_CHECK(organ_id >= 0 && organ_id < 65535,
           "organ id " + std::to_string(organ_id) + " does not fit a 16-bit instance id");
  return uint16_t(organ_id + 1);
}

// Centre of the plant's footprint in x and y (the ground is centred on it).
Eigen::Vector2d FootprintCentre(const plants::PlantModel& plant) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  auto add = [&](const Vec3& p) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  };
  for (const auto& organ : plant.organs) {
    for (const auto& s : organ.skeleton) add(s.head<3>());
    if (organ.skeleton.empty() && organ.radius > 0.0) add(organ.position);
  }
  if (!(lo.x() <= hi.x())) return Eigen::Vector2d::Zero();
  return 0.5 * (lo + hi);
}

// The organs of one plant; `target` plants label instances, others 0.
void AddPlant(const plants::PlantModel& plant, bool target, Scene* scene) {
  for (const auto& organ : plant.organs) {
    if (IsTubular(organ.cls) && organ.skeleton.size() >= 2) {
      Tube tube;
      tube.points.reserve(organ.skeleton.size());
      for (const auto& s : organ.skeleton) tube.points.push_back(s.cast<float>());
      tube.cls = ToId(organ.cls);
      tube.instance = target ? InstanceOf(organ.id) : 0;
      scene->tubes.push_back(std::move(tube));
    } else if (organ.cls == SemanticClass::kNode && organ.radius > 0.0) {
      const Vec3 dir =
          organ.bud_direction.norm() > 1e-9 ? Vec3(organ.bud_direction.normalized()) : Vec3::Zero();
      if (organ.basal) {
        Sphere bud;
        bud.center = (organ.position + plants::kBasalBudOffsetScale * organ.radius * dir).cast<float>();
        bud.radius = float(organ.radius);
        bud.cls = ToId(SemanticClass::kCane);
        bud.instance = target && organ.parent >= 0 ? InstanceOf(organ.parent) : 0;
        scene->spheres.push_back(bud);
        continue;
      }
      Sphere node;
      node.center = organ.position.cast<float>();
      node.radius = float(organ.radius);
      node.cls = ToId(SemanticClass::kNode);
      node.instance = target ? InstanceOf(organ.id) : 0;
      scene->spheres.push_back(node);
      if (dir.norm() > 0) {
        Sphere bud = node;
        bud.center = (organ.position + plants::kBudOffsetScale * organ.radius * dir).cast<float>();
        bud.radius = float(plants::kBudRadiusScale * organ.radius);
        scene->spheres.push_back(bud);
      }
    } else if (!organ.mesh.empty()) {
      // Leaf blades and fruit.
      Mesh m;
      m.vertices.reserve(organ.mesh.vertices.size());
      for (const Vec3& v : organ.mesh.vertices) m.vertices.push_back(v.cast<float>());
      m.triangles = organ.mesh.triangles;
      m.cls = ToId(organ.cls);
      m.instance = target ? InstanceOf(organ.id) : 0;
      scene->meshes.push_back(std::move(m));
    } else if (organ.cls != SemanticClass::kNode && organ.radius > 0.0) {
      // Other point organs: pepper flower buds.
      Sphere s;
      s.center = organ.position.cast<float>();
      s.radius = float(organ.radius);
      s.cls = ToId(organ.cls);
      s.instance = target ? InstanceOf(organ.id) : 0;
      scene->spheres.push_back(s);
    }
  }
}

// A plant pot with soil: the outer wall (a frustum) and its bottom, a rim
// of the wall's thickness, the inner wall, and the soil surface (class
// ground) `soil_depth` below the rim.
void AddPot(const plants::Pot& pot, Scene* scene) {
  Mesh m;
  m.cls = ToId(SemanticClass::kPot);
  const double r_top = 0.5 * pot.top_diameter, r_bottom = 0.5 * pot.bottom_diameter;
  const double r_in = std::max(0.5 * r_top, r_top - pot.wall);
  const double soil_z = pot.height - pot.soil_depth;
  // Radius of the inner wall at height z (parallel to the outer wall).
  auto inner = [&](double z) { return r_in - (r_top - r_bottom) * (pot.height - z) / pot.height; };
  const double rings[4][2] = {{r_bottom, 0.0}, {r_top, pot.height}, {r_in, pot.height}, {inner(soil_z), soil_z}};
  for (const auto& ring : rings)
    for (int k = 0; k < kPotSides; ++k) {
      const double a = 2 * std::numbers::pi * k / kPotSides;
      m.vertices.push_back((pot.base + Vec3(ring[0] * std::cos(a), ring[0] * std::sin(a), ring[1])).cast<float>());
    }
  const int bottom = int(m.vertices.size());
  m.vertices.push_back(pot.base.cast<float>());
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < kPotSides; ++k) {
      const int k1 = (k + 1) % kPotSides, a = r * kPotSides, b = (r + 1) * kPotSides;
      m.triangles.emplace_back(a + k, a + k1, b + k1);
      m.triangles.emplace_back(a + k, b + k1, b + k);
    }
  for (int k = 0; k < kPotSides; ++k) m.triangles.emplace_back(bottom, (k + 1) % kPotSides, k);
  scene->meshes.push_back(std::move(m));

  Mesh soil;
  soil.cls = ToId(SemanticClass::kGround);
  const double r_soil = inner(soil_z);
  soil.vertices.push_back((pot.base + Vec3(0, 0, soil_z)).cast<float>());
  for (int k = 0; k < kPotSides; ++k) {
    const double a = 2 * std::numbers::pi * k / kPotSides;
    soil.vertices.push_back((pot.base + Vec3(r_soil * std::cos(a), r_soil * std::sin(a), soil_z)).cast<float>());
  }
  for (int k = 0; k < kPotSides; ++k) soil.triangles.emplace_back(0, 1 + k, 1 + (k + 1) % kPotSides);
  scene->meshes.push_back(std::move(soil));
}

// A closed cylinder standing on the ground (a pot, a post).
Mesh Cylinder(const Vec3& base, double radius, double height, SemanticClass cls) {
  Mesh m;
  m.cls = ToId(cls);
  for (int ring = 0; ring < 2; ++ring)
    for (int k = 0; k < kPotSides; ++k) {
      const double a = 2 * std::numbers::pi * k / kPotSides;
      m.vertices.push_back(
          (base + Vec3(radius * std::cos(a), radius * std::sin(a), ring * height)).cast<float>());
    }
  const int top = int(m.vertices.size());
  m.vertices.push_back((base + Vec3(0, 0, height)).cast<float>());
  for (int k = 0; k < kPotSides; ++k) {
    const int k1 = (k + 1) % kPotSides;
    m.triangles.emplace_back(k, k1, kPotSides + k1);
    m.triangles.emplace_back(k, kPotSides + k1, kPotSides + k);
    m.triangles.emplace_back(kPotSides + k, kPotSides + k1, top);
  }
  return m;
}

Mesh GroundPlane(double size, const Eigen::Vector2d& centre) {
  const float h = float(0.5 * size);
  const float x = float(centre.x()), y = float(centre.y());
  Mesh ground;
  ground.vertices = {Vec3f(x - h, y - h, 0.0f), Vec3f(x + h, y - h, 0.0f), Vec3f(x + h, y + h, 0.0f),
                     Vec3f(x - h, y + h, 0.0f)};
  ground.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  ground.cls = ToId(SemanticClass::kGround);
  ground.instance = 0;
  return ground;
}

// The trellis of `trellis` along rows at the y offsets `rows`, over
// [x_lo, x_hi]: wires, and posts one after every vines_per_post vines.
void AddTrellis(const plants::Trellis& trellis, const std::vector<double>& rows, double x_lo, double x_hi,
                Scene* scene) {
  for (double row : rows) {
    for (const plants::Wire& w : trellis.wires) {
      // In pieces of at most kWirePiece: one segment along the whole row
      // has a box that overlaps everything, and Embree's BVH over the
      // tubes suffers (measured: 25 ms per frame with 0.5 m pieces, 33 ms
      // with one segment once the posts left the tubes; 1 m pieces: 35 ms).
      Tube wire;
      const float r = float(0.5 * w.diameter);
      const int pieces = std::max(1, int(std::ceil((x_hi - x_lo) / kWirePiece)));
      for (int k = 0; k <= pieces; ++k) {
        const double x = x_lo + (x_hi - x_lo) * k / pieces;
        wire.points.emplace_back(float(x), float(w.y + row), float(w.z), r);
      }
      wire.cls = ToId(SemanticClass::kWire);
      scene->tubes.push_back(std::move(wire));
    }
    // Posts are flat-topped round timber: triangles, as the ground is.
    for (double x : plants::PostPositions(trellis, x_lo, x_hi)) {
      scene->meshes.push_back(
          Cylinder(Vec3(x, row, 0.0), 0.5 * trellis.post_diameter, trellis.post_height, SemanticClass::kPost));
    }
  }
}

}  // namespace

std::vector<Vec3> NeighbourOffsets(const SceneParams& params, const plants::PlantModel& target) {
  std::vector<Vec3> out;
  if (!target.trellis) return out;
  const int rows = params.neighbour_rows;
  for (int r = -rows; r <= rows; ++r) {
    const int n = r == 0 ? params.neighbours_in_row : params.neighbour_row_vines;
    for (int k = -n; k <= n; ++k)
      if (r != 0 || k != 0)
        out.emplace_back(k * target.trellis->vine_spacing, r * target.trellis->row_spacing, 0.0);
  }
  return out;
}

Scene AssembleScene(const SceneParams& params, const plants::PlantModel& plant,
                    const Neighbours& neighbours) {
  Scene scene;
  AddPlant(plant, true, &scene);
  for (const auto& n : neighbours) AddPlant(n, false, &scene);
  scene.secondary = MakeSecondaryTruth(plant);

  const Eigen::Vector2d centre = FootprintCentre(plant);
  if (params.trellis && plant.trellis) {
    const plants::Trellis& t = *plant.trellis;
    // The row spans the target and its neighbours, one vine spacing beyond.
    double x_lo = centre.x() - 0.5 * params.row_length, x_hi = centre.x() + 0.5 * params.row_length;
    std::vector<double> rows{0.0};
    for (const auto& n : neighbours) {
      const Eigen::Vector2d c = FootprintCentre(n);
      x_lo = std::min(x_lo, c.x() - t.vine_spacing);
      x_hi = std::max(x_hi, c.x() + t.vine_spacing);
      const double row = std::round(c.y() / std::max(t.row_spacing, 1e-9)) * t.row_spacing;
      if (std::find(rows.begin(), rows.end(), row) == rows.end()) rows.push_back(row);
    }
    std::sort(rows.begin(), rows.end());
    AddTrellis(t, rows, x_lo, x_hi, &scene);
    if (t.pot_diameter > 0) {
      // A pot under each vine, where its trunk stands.
      auto pot = [&](const plants::PlantModel& p) {
        if (p.organs.empty() || p.organs.front().skeleton.empty()) return;
        const Vec3 foot = p.organs.front().skeleton.front().head<3>();
        scene.meshes.push_back(
            Cylinder(Vec3(foot.x(), foot.y(), 0.0), 0.5 * t.pot_diameter, t.pot_height, SemanticClass::kPot));
      };
      pot(plant);
      for (const auto& n : neighbours) pot(n);
    }
  }
  if (params.trellis) {
    // A potted plant's own pot (the trellis switch covers the plant's
    // surroundings: trellis, posts and pots).
    if (plant.pot) AddPot(*plant.pot, &scene);
    for (const auto& n : neighbours)
      if (n.pot) AddPot(*n.pot, &scene);
  }
  if (params.ground) scene.meshes.push_back(GroundPlane(params.ground_size, centre));
  return scene;
}

}  // namespace pb::sim
