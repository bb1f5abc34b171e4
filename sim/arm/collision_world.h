// Collision and clearance between the arm (with its shear) and the robot's
// world, with Bullet: the scene's tubes (plant organs, trellis wires) become
// capsules per skeleton segment, spheres spheres, meshes (posts, pots,
// leaves, fruit, the ground) convex hulls. Bullet stays inside
// collision_world.cc.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/arm/arm_kinematics.h"
#include "sim/scene.h"

namespace pb::sim {

// What an arm pose ran into.
struct CollisionHit {
  bool hit = false;
  uint8_t cls = 0;         // semantic class of the obstacle
  uint16_t instance = 0;   // its instance (target organ id + 1; 0 elsewhere)
  // The reason's class name: the obstacle's class ("wire", "cane", "post",
  // ...), "neighbour" for another plant's organs.
  std::string name;
};

// A ball [x, y, z, radius] the arm can reach into.
using Workspace = std::vector<Eigen::Vector4d>;

class CollisionWorld {
 public:
  // The primitives of `scene` that reach into one of the `workspace` balls
  // (all of them when it is empty): what lies beyond can never touch the
  // arm, and a row of neighbours costs setup time and broadphase work.
  explicit CollisionWorld(const Scene& scene, const Workspace& workspace = {});
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // The first obstacle closer than `clearance` (m) to a shape posed at
  // X_WB * shape.X_BS; the base link is never checked, and the jaws are not
  // checked against the instances in `slot_instances` (the cut branch in
  // the blade slot).
  CollisionHit Check(const std::vector<ArmShape>& shapes, const Pose& X_WB, double clearance,
                     const std::vector<uint16_t>& slot_instances) const;

  size_t num_objects() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pb::sim
