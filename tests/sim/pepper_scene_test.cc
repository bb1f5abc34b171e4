// A grown sweet pepper as a scene: leaf blades and fruit become labelled
// meshes, flower buds spheres, the pot a wall with a rim and its soil, and a
// rendered view shows every pepper class with instance ids of the right
// organs.
#include <gtest/gtest.h>

#include <map>
#include <numbers>

#include "plants/pepper.h"
#include "sim/renderer.h"
#include "sim/scene.h"

namespace pb::sim {
namespace {

plants::PlantModel Pepper(uint64_t seed) {
  plants::PepperParams pp;
  pp.ApplyPreset("greenhouse");
  return plants::GrowPepper(pp, {}, seed);
}

TEST(PepperScene, MeshesSpheresAndPot) {
  const plants::PlantModel plant = Pepper(2);
  const Scene scene = AssembleScene(SceneParams{}, plant);
  size_t mesh_organs = 0, point_organs = 0, tubes = 0;
  for (const auto& o : plant.organs) {
    mesh_organs += !o.mesh.empty();
    point_organs += o.mesh.empty() && o.skeleton.empty() && o.radius > 0;
    tubes += o.skeleton.size() >= 2;
  }
  ASSERT_GT(mesh_organs, 10u);
  ASSERT_GT(point_organs, 0u) << "flower buds";
  // Every organ mesh, the pot, its soil and the ground.
  EXPECT_EQ(scene.meshes.size(), mesh_organs + 3);
  EXPECT_EQ(scene.spheres.size(), point_organs);
  EXPECT_EQ(scene.tubes.size(), tubes);
  int pots = 0, soils = 0;
  for (const Mesh& m : scene.meshes) {
    pots += m.cls == ToId(SemanticClass::kPot);
    soils += m.cls == ToId(SemanticClass::kGround) && m.instance == 0;
    if (m.instance > 0) {
      const auto& organ = plant.organs[size_t(m.instance - 1)];
      EXPECT_EQ(ToId(organ.cls), m.cls);
      EXPECT_EQ(m.vertices.size(), organ.mesh.vertices.size());
    }
  }
  EXPECT_EQ(pots, 1);
  EXPECT_EQ(soils, 2);  // the pot's soil and the ground
  SceneParams bare;
  bare.trellis = false;
  EXPECT_EQ(AssembleScene(bare, plant).meshes.size(), mesh_organs + 1) << "no pot without scene.trellis";
}

TEST(PepperScene, RenderedViewShowsEveryClassWithItsOrgans) {
  const plants::PlantModel plant = Pepper(2);
  const EmbreeRenderer renderer(AssembleScene(SceneParams{}, plant));
  const CameraIntrinsics camera = CameraIntrinsics::FromHfov(640, 480, 70 * std::numbers::pi / 180, 0.1, 5.0);
  // From the robot's side, 0.9 m away, looking at the lower half of the plant.
  const RenderedFrame f = renderer.Render(LookAt(Vec3(0.0, 0.9, 0.45), Vec3(0.0, 0.0, 0.4)), camera);
  std::map<SemanticClass, int> pixels;
  int wrong_instance = 0;
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const SemanticClass c = FromId(f.semantic.at(u, v));
      ++pixels[c];
      const int inst = f.instance.at(u, v);
      if (inst > 0 && plant.organs[size_t(inst - 1)].cls != c) ++wrong_instance;
    }
  for (SemanticClass c : {SemanticClass::kStem, SemanticClass::kPetiole, SemanticClass::kLeaf,
                          SemanticClass::kFruit, SemanticClass::kPot, SemanticClass::kGround})
    EXPECT_GT(pixels[c], 50) << ClassName(c);
  EXPECT_GT(pixels[SemanticClass::kLeaf], pixels[SemanticClass::kPetiole]);
  EXPECT_EQ(wrong_instance, 0);
}

}  // namespace
}  // namespace pb::sim
