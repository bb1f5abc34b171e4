#include "sim/scene.h"

#include <gtest/gtest.h>

#include "core/classes.h"
#include "sim_test_util.h"

namespace pb::sim {
namespace {

using testing::NodeOrgan;
using testing::TubeOrgan;
using V4 = Eigen::Vector4d;

// A small bilateral-cordon vine: the cordon arms rise from the trunk head
// before running horizontally, as grown vines do.
plants::PlantModel SmallVine() {
  plants::PlantModel plant;
  plant.species = "grapevine";
  plant.organs.push_back(TubeOrgan(0, SemanticClass::kTrunk, -1,
                                   {V4(0, 0, 0, 0.025), V4(0, 0, 0.75, 0.022)}));
  plant.organs.push_back(TubeOrgan(1, SemanticClass::kCordon, 0,
                                   {V4(0, 0, 0.75, 0.019), V4(0.05, 0, 0.93, 0.019),
                                    V4(0.45, 0, 0.95, 0.015)}));
  plant.organs.push_back(TubeOrgan(2, SemanticClass::kCordon, 0,
                                   {V4(0, 0, 0.75, 0.019), V4(-0.05, 0, 0.93, 0.019),
                                    V4(-0.45, 0, 0.95, 0.015)}));
  plant.organs.push_back(TubeOrgan(3, SemanticClass::kSpur, 1,
                                   {V4(0.2, 0, 0.94, 0.006), V4(0.2, 0.01, 0.99, 0.0055)}));
  plant.organs.push_back(TubeOrgan(4, SemanticClass::kCane, 3,
                                   {V4(0.2, 0.01, 0.99, 0.004), V4(0.21, 0.015, 1.1, 0.0035),
                                    V4(0.22, 0.02, 1.3, 0.003)}));
  plant.organs.push_back(NodeOrgan(5, 4, Vec3(0.205, 0.012, 1.05), 0.0052, Vec3(0, 2, 0)));
  plant.organs.push_back(NodeOrgan(6, 4, Vec3(0.215, 0.017, 1.2), 0.0045, Vec3::Zero()));
  plants::Organ leaf;  // no geometry the scene can represent yet
  leaf.id = 7;
  leaf.cls = SemanticClass::kLeaf;
  leaf.parent = 4;
  plant.organs.push_back(leaf);
  return plant;
}

const Tube* FindTube(const Scene& s, SemanticClass cls) {
  for (const Tube& t : s.tubes)
    if (t.cls == ToId(cls)) return &t;
  return nullptr;
}

TEST(AssembleScene, OrgansBecomeTubesAndSpheresTaggedWithOrganIds) {
  const plants::PlantModel plant = SmallVine();
  SceneParams params;
  params.cordon_wire = false;
  params.ground = false;
  const Scene scene = AssembleScene(params, plant);

  ASSERT_EQ(scene.tubes.size(), 5u);
  for (int id = 0; id < 5; ++id) {
    const Tube& t = scene.tubes[id];
    const plants::Organ& o = plant.organs[id];
    EXPECT_EQ(t.cls, ToId(o.cls));
    EXPECT_EQ(t.instance, id + 1);
    ASSERT_EQ(t.points.size(), o.skeleton.size());
    for (size_t i = 0; i < t.points.size(); ++i)
      EXPECT_TRUE(t.points[i].isApprox(o.skeleton[i].cast<float>()));
  }
  EXPECT_TRUE(scene.meshes.empty());

  // Node 5 has a bud, node 6 none; the leaf adds nothing.
  ASSERT_EQ(scene.spheres.size(), 3u);
  const Sphere& node = scene.spheres[0];
  const Sphere& bud = scene.spheres[1];
  EXPECT_TRUE(node.center.isApprox(Vec3f(0.205f, 0.012f, 1.05f)));
  EXPECT_FLOAT_EQ(node.radius, 0.0052f);
  for (const Sphere* s : {&node, &bud}) {
    EXPECT_EQ(s->cls, ToId(SemanticClass::kNode));
    EXPECT_EQ(s->instance, 6);
  }
  // The bud sits on the node, toward bud_direction, and pokes out of it.
  const Vec3f offset = bud.center - node.center;
  EXPECT_GT(offset.normalized().dot(Vec3f::UnitY()), 0.999f);
  EXPECT_LT(offset.norm(), node.radius);
  EXPECT_GT(offset.norm() + bud.radius, node.radius * 1.2f);
  EXPECT_NEAR(bud.radius, 0.45f * node.radius, 0.1f * node.radius);
  EXPECT_EQ(scene.spheres[2].instance, 7);
}

TEST(AssembleScene, CordonWireRunsAlongXUnderTheHorizontalArms) {
  const plants::PlantModel plant = SmallVine();
  SceneParams params;
  params.ground = false;
  const Scene scene = AssembleScene(params, plant);
  const Tube* wire = FindTube(scene, SemanticClass::kWire);
  ASSERT_NE(wire, nullptr);
  EXPECT_EQ(wire->instance, 0);
  ASSERT_EQ(wire->points.size(), 2u);
  const float r = float(0.5 * params.wire_diameter);
  const Eigen::Vector4f a = wire->points[0], b = wire->points[1];
  EXPECT_FLOAT_EQ(a.w(), r);
  EXPECT_FLOAT_EQ(b.w(), r);
  EXPECT_NEAR(b.x() - a.x(), params.wire_length, 1e-5);
  EXPECT_NEAR(0.5f * (a.x() + b.x()), 0.0f, 1e-5);  // centred on the vine
  EXPECT_FLOAT_EQ(a.y(), 0.0f);
  EXPECT_FLOAT_EQ(b.y(), 0.0f);
  EXPECT_FLOAT_EQ(a.z(), b.z());
  // Touches the underside of the horizontal stretch (lowest: 0.93 - 0.019),
  // not the trunk head the arms rise from.
  EXPECT_NEAR(a.z(), 0.93 - 0.019 - r, 1e-5);
}

TEST(AssembleScene, NoWireWithoutCordonAndGroundAtZeroWhenAsked) {
  plants::PlantModel plant = SmallVine();
  plant.organs.erase(plant.organs.begin() + 1, plant.organs.begin() + 3);  // drop the cordon
  SceneParams params;
  const Scene scene = AssembleScene(params, plant);
  EXPECT_EQ(FindTube(scene, SemanticClass::kWire), nullptr);

  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& ground = scene.meshes[0];
  EXPECT_EQ(ground.cls, ToId(SemanticClass::kGround));
  EXPECT_EQ(ground.instance, 0);
  ASSERT_EQ(ground.triangles.size(), 2u);
  double area = 0.0;
  for (const auto& tri : ground.triangles) {
    const Vec3f e1 = ground.vertices[tri[1]] - ground.vertices[tri[0]];
    const Vec3f e2 = ground.vertices[tri[2]] - ground.vertices[tri[0]];
    area += 0.5 * e1.cross(e2).norm();
  }
  EXPECT_NEAR(area, params.ground_size * params.ground_size, 1e-4);
  for (const Vec3f& v : ground.vertices) EXPECT_FLOAT_EQ(v.z(), 0.0f);

  params.ground = false;
  EXPECT_TRUE(AssembleScene(params, plant).meshes.empty());
}

}  // namespace
}  // namespace pb::sim
