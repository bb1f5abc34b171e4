// Small fixtures shared by the sim tests.
#pragma once

#include <numbers>
#include <vector>

#include "core/camera.h"
#include "core/image.h"
#include "plants/grapevine.h"
#include "plants/plant_model.h"
#include "sim/scene.h"
#include "sim/trajectory.h"

namespace pb::sim::testing {

// Odd image sizes put the principal point on a pixel centre, so the centre
// pixel's ray is the optical axis.
inline CameraIntrinsics OddCamera(double min_depth = 0.05, double max_depth = 5.0) {
  return CameraIntrinsics::FromHfov(641, 481, 69.0 * std::numbers::pi / 180.0, min_depth,
                                    max_depth);
}

inline Tube MakeTube(std::vector<Vec3> axis, float radius, SemanticClass cls, uint16_t instance) {
  Tube t;
  for (const Vec3& p : axis) t.points.emplace_back(float(p.x()), float(p.y()), float(p.z()), radius);
  t.cls = ToId(cls);
  t.instance = instance;
  return t;
}

// Camera-frame point of pixel (u, v) with depth z, by the TUM convention.
inline Vec3 BackProject(const CameraIntrinsics& k, int u, int v, double z) {
  return {(u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z};
}

inline double Luma(const Rgb8& c) { return 0.299 * c.r + 0.587 * c.g + 0.114 * c.b; }

inline plants::Organ TubeOrgan(int id, SemanticClass cls, int parent,
                               std::vector<Eigen::Vector4d> skeleton) {
  plants::Organ o;
  o.id = id;
  o.cls = cls;
  o.parent = parent;
  o.skeleton = std::move(skeleton);
  return o;
}

inline plants::Organ NodeOrgan(int id, int parent, const Vec3& position, double radius,
                               const Vec3& bud_direction) {
  plants::Organ o;
  o.id = id;
  o.cls = SemanticClass::kNode;
  o.parent = parent;
  o.position = position;
  o.radius = radius;
  o.bud_direction = bud_direction;
  return o;
}

// A full grown vine (seed 1, default parameters and rules) in the default
// scene, and the poses of `trajectory` around its pruning regions.
struct VineScan {
  plants::PlantModel plant;
  Scene scene;
  std::vector<TimedPose> poses;
};

inline VineScan GrownVineScan(const TrajectoryParams& trajectory = {}) {
  VineScan v;
  v.plant = plants::GrowGrapevine(plants::GrapevineParams{}, agronomy::PruningRules{}, 1);
  v.scene = AssembleScene(SceneParams{}, v.plant);
  std::vector<Vec3> targets;
  for (const auto& region : v.plant.regions) targets.push_back(region.anchor);
  v.poses = MakeTrajectory(trajectory, targets);
  return v;
}

}  // namespace pb::sim::testing
