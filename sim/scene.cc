#include "sim/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "core/classes.h"
#include "core/error.h"

namespace pb::sim {
namespace {

// Bud size and position relative to its node's swelling.
constexpr double kBudRadiusScale = 0.45;
constexpr double kBudOffsetScale = 0.9;  // centre offset; the bud pokes out of the node
// Cordon segments steeper than this are the rise from the trunk head, which
// the wire does not support.
constexpr double kMaxWireSupportSlope = 0.35;  // tan(~20 deg)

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

uint16_t InstanceOf(const plants::Organ& organ) {
  PB_CHECK(organ.id >= 0 && organ.id < 65535,
           "organ id " + std::to_string(organ.id) + " does not fit a 16-bit instance id");
  return uint16_t(organ.id + 1);
}

// Centre of the plant's footprint in x and y (the ground and the wire are
// centred on it).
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

// The wire under the cordon arms: the lowest underside of the near-horizontal
// cordon segments, at the cordon's mean y. Empty when there is no cordon.
std::optional<Tube> CordonWire(const SceneParams& params, const plants::PlantModel& plant,
                               double centre_x) {
  const double wire_r = 0.5 * params.wire_diameter;
  double underside = std::numeric_limits<double>::infinity();
  double y_sum = 0.0;
  int y_count = 0;
  double all_underside = underside;
  for (const auto& organ : plant.organs) {
    if (organ.cls != SemanticClass::kCordon) continue;
    const auto& sk = organ.skeleton;
    for (size_t i = 0; i < sk.size(); ++i) {
      all_underside = std::min(all_underside, sk[i].z() - sk[i].w());
      y_sum += sk[i].y();
      ++y_count;
    }
    for (size_t i = 0; i + 1 < sk.size(); ++i) {
      const Eigen::Vector4d d = sk[i + 1] - sk[i];
      const double run = std::hypot(d.x(), d.y());
      if (std::abs(d.z()) > kMaxWireSupportSlope * run) continue;
      underside = std::min({underside, sk[i].z() - sk[i].w(), sk[i + 1].z() - sk[i + 1].w()});
    }
  }
  if (y_count == 0) return std::nullopt;
  // A cordon without a horizontal stretch still gets its wire under its lowest point.
  if (!std::isfinite(underside)) underside = all_underside;
  const float z = float(underside - wire_r);
  const float y = float(y_sum / y_count);
  const float half = float(0.5 * params.wire_length);
  Tube wire;
  wire.points = {Eigen::Vector4f(float(centre_x) - half, y, z, float(wire_r)),
                 Eigen::Vector4f(float(centre_x) + half, y, z, float(wire_r))};
  wire.cls = ToId(SemanticClass::kWire);
  wire.instance = 0;
  return wire;
}

Mesh GroundPlane(double size, const Eigen::Vector2d& centre) {
  const float h = float(0.5 * size);
  const float x = float(centre.x()), y = float(centre.y());
  Mesh ground;
  ground.vertices = {Vec3f(x - h, y - h, 0.0f), Vec3f(x + h, y - h, 0.0f),
                     Vec3f(x + h, y + h, 0.0f), Vec3f(x - h, y + h, 0.0f)};
  ground.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  ground.cls = ToId(SemanticClass::kGround);
  ground.instance = 0;
  return ground;
}

}  // namespace

Scene AssembleScene(const SceneParams& params, const plants::PlantModel& plant) {
  Scene scene;
  for (const auto& organ : plant.organs) {
    if (IsTubular(organ.cls) && organ.skeleton.size() >= 2) {
      Tube tube;
      tube.points.reserve(organ.skeleton.size());
      for (const auto& s : organ.skeleton) tube.points.push_back(s.cast<float>());
      tube.cls = ToId(organ.cls);
      tube.instance = InstanceOf(organ);
      scene.tubes.push_back(std::move(tube));
    } else if (organ.cls == SemanticClass::kNode && organ.radius > 0.0) {
      const uint16_t instance = InstanceOf(organ);
      Sphere node;
      node.center = organ.position.cast<float>();
      node.radius = float(organ.radius);
      node.cls = ToId(SemanticClass::kNode);
      node.instance = instance;
      scene.spheres.push_back(node);
      if (organ.bud_direction.norm() > 1e-9) {
        Sphere bud = node;
        bud.center = (organ.position +
                      kBudOffsetScale * organ.radius * organ.bud_direction.normalized())
                         .cast<float>();
        bud.radius = float(kBudRadiusScale * organ.radius);
        scene.spheres.push_back(bud);
      }
    }
    // Other organs (pepper leaf and fruit surfaces) have no representation yet.
  }

  const Eigen::Vector2d centre = FootprintCentre(plant);
  if (params.cordon_wire) {
    if (auto wire = CordonWire(params, plant, centre.x())) scene.tubes.push_back(*wire);
  }
  if (params.ground) scene.meshes.push_back(GroundPlane(params.ground_size, centre));
  return scene;
}

}  // namespace pb::sim
