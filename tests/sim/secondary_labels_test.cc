// True secondary labels (wounds, dry wood, buds) of rendered views of a
// hand-made plant whose bud directions and cut ends are known.
#include "sim/secondary_labels.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/classes.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim_test_util.h"

namespace pb::sim {
namespace {

using testing::NodeOrgan;
using testing::OddCamera;
using testing::TubeOrgan;

constexpr double kNodeRadius = 0.005, kBasalRadius = 0.003, kStubRadius = 0.006;

// A cane along x at z = 0.5 with a count node at x = 0 whose bud points up
// and toward the camera, a basal bud near its base pointing up, and a stub of arm wood cut flat,
// its cut end turned toward the camera (at y = 0.3, looking along -y).
plants::PlantModel TestPlant(bool dry_cane) {
  plants::PlantModel plant;
  plant.species = "grapevine";
  plant.organs.push_back(TubeOrgan(0, SemanticClass::kCane, -1,
                                   {{-0.06, 0, 0.5, 0.004}, {0.0, 0, 0.5, 0.004}, {0.06, 0, 0.5, 0.004}}));
  plant.organs[0].dry = dry_cane;
  plant.organs.push_back(NodeOrgan(1, 0, Vec3(0, 0, 0.5), kNodeRadius, Vec3(0, 1, 1)));
  plant.organs.push_back(NodeOrgan(2, 0, Vec3(-0.04, 0, 0.5), kBasalRadius, Vec3(0, 0, 2)));
  plant.organs[2].basal = true;
  plant.organs.push_back(TubeOrgan(3, SemanticClass::kArm, -1,
                                   {{0.05, -0.03, 0.56, kStubRadius}, {0.035, 0.0, 0.56, kStubRadius}}));
  plant.organs[3].wound = true;
  return plant;
}

Pose View() { return LookAt(Vec3(0, 0.3, 0.5), Vec3(0, 0, 0.52)); }

struct Labelled {
  CameraIntrinsics camera = OddCamera();
  RenderedFrame frame;
  LabelImage secondary;
};

Labelled Label(const plants::PlantModel& plant) {
  SceneParams sp;
  sp.ground = false;
  sp.trellis = false;
  const Scene scene = AssembleScene(sp, plant);
  Labelled l;
  l.frame = EmbreeRenderer(scene).Render(View(), l.camera);
  LabelTrueSecondary(scene.secondary, l.frame.depth, l.frame.instance, l.camera, View(), &l.secondary);
  return l;
}

// The pixel a world point projects to.
std::pair<int, int> PixelOf(const CameraIntrinsics& k, const Vec3& p_W) {
  const Eigen::Vector2d px = k.Project(View().inverse() * p_W);
  return {int(std::lround(px.x())), int(std::lround(px.y()))};
}

// Image radius (px) of a ball of `radius` around p_W, plus one pixel.
double ImageRadius(const CameraIntrinsics& k, const Vec3& p_W, double radius) {
  return radius * k.fx / (View().inverse() * p_W).z() + 1.0;
}

TEST(TrueSecondary, BudsAreTheBudSpheresOnTheirInstances) {
  const Labelled l = Label(TestPlant(false));
  const CameraIntrinsics& k = l.camera;
  const Vec3 bud = Vec3(0, 0, 0.5) + plants::kBudOffsetScale * kNodeRadius * Vec3(0, 1, 1).normalized();
  const Vec3 basal = Vec3(-0.04, 0, 0.5) + plants::kBasalBudOffsetScale * kBasalRadius * Vec3::UnitZ();
  const double bud_px = ImageRadius(k, bud, 1.1 * plants::kBudRadiusScale * kNodeRadius + 0.0002);
  const double basal_px = ImageRadius(k, basal, 1.1 * kBasalRadius + 0.0002);
  const auto [bu, bv] = PixelOf(k, bud);
  const auto [au, av] = PixelOf(k, basal);
  int on_node = 0, on_cane = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const uint8_t s = l.secondary.at(u, v);
      const uint16_t id = l.frame.instance.at(u, v);
      if (!(s & kSecondaryBud)) continue;
      EXPECT_EQ(s, kSecondaryBud) << "nothing here is dry or cut";
      if (id == 2) {
        ++on_node;
        EXPECT_LE(std::hypot(u - bu, v - bv), bud_px) << u << "," << v;
      } else {
        ASSERT_EQ(id, 1) << "a bud pixel on instance " << id << " at " << u << "," << v;
        ++on_cane;
        EXPECT_LE(std::hypot(u - au, v - av), basal_px) << u << "," << v;
      }
    }
  }
  // Most of each bud's disc is in view, and labelled.
  auto disc = [&](const Vec3& c, double r) { return 3.14159 * std::pow(ImageRadius(k, c, r) - 1, 2); };
  EXPECT_GT(on_node, 0.4 * disc(bud, plants::kBudRadiusScale * kNodeRadius));
  EXPECT_GT(on_cane, 0.4 * disc(basal, kBasalRadius));
  // The bud's centre is bud, the node's front (below it) is node and not bud.
  EXPECT_EQ(l.frame.instance.at(bu, bv), 2);
  EXPECT_EQ(l.secondary.at(bu, bv), kSecondaryBud);
  const auto [nu, nv] = PixelOf(k, Vec3(0, 0, 0.5));
  ASSERT_EQ(l.frame.instance.at(nu, nv), 2);
  EXPECT_EQ(l.secondary.at(nu, nv), 0);
  EXPECT_EQ(l.secondary.at(au, av), kSecondaryBud);
  // The cane away from its buds is plain.
  const auto [cu, cv] = PixelOf(k, Vec3(0.025, 0, 0.5));
  ASSERT_EQ(l.frame.instance.at(cu, cv), 1);
  EXPECT_EQ(l.secondary.at(cu, cv), 0);
}

TEST(TrueSecondary, WoundIsTheCutEndOfItsOrgan) {
  const Labelled l = Label(TestPlant(false));
  const CameraIntrinsics& k = l.camera;
  const Vec3 end(0.035, 0.0, 0.56);
  const double end_px = ImageRadius(k, end, 1.1 * kStubRadius + 0.0002);
  const auto [eu, ev] = PixelOf(k, end);
  int wound = 0, stub = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const uint8_t s = l.secondary.at(u, v);
      stub += l.frame.instance.at(u, v) == 4;
      if (!(s & kSecondaryWound)) continue;
      ++wound;
      EXPECT_EQ(l.frame.instance.at(u, v), 4);
      EXPECT_LE(std::hypot(u - eu, v - ev), end_px) << u << "," << v;
    }
  }
  EXPECT_GT(wound, 30);
  EXPECT_GT(stub, wound + 30) << "the bark behind the cut is not wound";
  EXPECT_EQ(l.secondary.at(eu, ev), kSecondaryWound);
  // Halfway along the stub: bark.
  const auto [mu, mv] = PixelOf(k, Vec3(0.0425, -0.015, 0.56));
  ASSERT_EQ(l.frame.instance.at(mu, mv), 4);
  EXPECT_EQ(l.secondary.at(mu, mv), 0);
}

TEST(TrueSecondary, DryCaneWithItsNodesAndBuds) {
  const Labelled l = Label(TestPlant(true));
  int dry = 0, buds = 0;
  for (size_t i = 0; i < l.secondary.data.size(); ++i) {
    const uint16_t id = l.frame.instance.data[i];
    const uint8_t s = l.secondary.data[i];
    const bool on_cane = id == 1 || id == 2;  // the cane (with its basal bud) and its node
    EXPECT_EQ(bool(s & kSecondaryDry), on_cane) << "instance " << id;
    dry += bool(s & kSecondaryDry);
    buds += bool(s & kSecondaryBud);
  }
  EXPECT_GT(dry, 500);
  EXPECT_GT(buds, 20) << "a dry bud is still a bud";
}

}  // namespace
}  // namespace pb::sim
