#include "sim/scene.h"

#include <gtest/gtest.h>

#include <set>

#include "core/classes.h"
#include "plants/grapevine.h"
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
  plant.organs.push_back(
      TubeOrgan(0, SemanticClass::kTrunk, -1, {V4(0, 0, 0, 0.025), V4(0, 0, 0.75, 0.022)}));
  plant.organs.push_back(
      TubeOrgan(1, SemanticClass::kCordon, 0,
                {V4(0, 0, 0.75, 0.019), V4(0.05, 0, 0.93, 0.019), V4(0.45, 0, 0.95, 0.015)}));
  plant.organs.push_back(
      TubeOrgan(2, SemanticClass::kCordon, 0,
                {V4(0, 0, 0.75, 0.019), V4(-0.05, 0, 0.93, 0.019), V4(-0.45, 0, 0.95, 0.015)}));
  plant.organs.push_back(
      TubeOrgan(3, SemanticClass::kSpur, 1, {V4(0.2, 0, 0.94, 0.006), V4(0.2, 0.01, 0.99, 0.0055)}));
  plant.organs.push_back(
      TubeOrgan(4, SemanticClass::kCane, 3,
                {V4(0.2, 0.01, 0.99, 0.004), V4(0.21, 0.015, 1.1, 0.0035), V4(0.22, 0.02, 1.3, 0.003)}));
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

std::vector<const Tube*> TubesOf(const Scene& s, SemanticClass cls) {
  std::vector<const Tube*> out;
  for (const Tube& t : s.tubes)
    if (t.cls == ToId(cls)) out.push_back(&t);
  return out;
}

// The grown vine's trellis: its wires along the whole row, posts between
// vines, no instance ids.
TEST(AssembleScene, TrellisWiresRunAlongTheRowWithPostsBetweenVines) {
  const plants::PlantModel vine = plants::GrowGrapevine({}, {}, 3);
  ASSERT_TRUE(vine.trellis.has_value());
  const plants::Trellis& t = *vine.trellis;
  SceneParams params;
  params.ground = false;
  const Scene scene = AssembleScene(params, vine);
  const auto wires = TubesOf(scene, SemanticClass::kWire);
  ASSERT_EQ(wires.size(), t.wires.size());
  for (size_t k = 0; k < wires.size(); ++k) {
    const Tube& w = *wires[k];
    EXPECT_EQ(w.instance, 0);
    // Straight along x over the whole row, in pieces of at most half a metre.
    ASSERT_GE(w.points.size(), 2u);
    EXPECT_NEAR(w.points.back().x() - w.points.front().x(), params.row_length, 1e-4);
    for (size_t i = 1; i < w.points.size(); ++i) {
      EXPECT_GT(w.points[i].x(), w.points[i - 1].x());
      EXPECT_LE(w.points[i].x() - w.points[i - 1].x(), 0.5 + 1e-5);
    }
    for (const auto& p : w.points) {
      EXPECT_NEAR(p.y(), t.wires[k].y, 1e-6);
      EXPECT_NEAR(p.z(), t.wires[k].z, 1e-6);
      EXPECT_NEAR(p.w(), 0.5 * t.wires[k].diameter, 1e-7);
    }
  }
  // The cordon wire lies under the cordon arms, touching them.
  double lowest_gap = 1.0;
  for (const auto& o : vine.organs)
    if (o.cls == SemanticClass::kCordon)
      for (const auto& q : o.skeleton)
        lowest_gap = std::min(lowest_gap, std::hypot(q.y() - t.wires[0].y, q.z() - t.wires[0].z) - q[3] -
                                              0.5 * t.wires[0].diameter);
  EXPECT_GE(lowest_gap, -1e-6);
  EXPECT_LT(lowest_gap, 0.002);
  // Posts: closed triangle cylinders of the post's diameter from the ground
  // to its height, at the post positions.
  EXPECT_TRUE(TubesOf(scene, SemanticClass::kPost).empty());
  std::vector<const Mesh*> posts;
  for (const Mesh& m : scene.meshes)
    if (m.cls == ToId(SemanticClass::kPost)) posts.push_back(&m);
  const auto xs = plants::PostPositions(t, -0.5 * params.row_length, 0.5 * params.row_length);
  ASSERT_EQ(posts.size(), xs.size());
  ASSERT_FALSE(posts.empty());
  for (size_t k = 0; k < posts.size(); ++k) {
    EXPECT_EQ(posts[k]->instance, 0);
    const Vec3f top_centre = posts[k]->vertices.back();  // the cap's centre closes the vertex list
    EXPECT_NEAR(top_centre.x(), xs[k], 1e-5);
    EXPECT_NEAR(top_centre.z(), t.post_height, 1e-5);
    float z_lo = 1e9f;
    for (size_t i = 0; i + 1 < posts[k]->vertices.size(); ++i) {
      const Vec3f& v = posts[k]->vertices[i];
      z_lo = std::min(z_lo, v.z());
      EXPECT_NEAR(std::hypot(v.x() - top_centre.x(), v.y() - top_centre.y()), 0.5 * t.post_diameter, 1e-5);
    }
    EXPECT_FLOAT_EQ(z_lo, 0.0f);
  }
  // A post half a vine spacing from the vine, then one every vines_per_post
  // vines; none touches the vine's wood.
  const auto along = plants::PostPositions(t, -10, 10);
  ASSERT_GE(along.size(), 2u);
  EXPECT_NE(std::find_if(along.begin(), along.end(),
                         [&](double x) { return std::abs(x - 0.5 * t.vine_spacing) < 1e-9; }),
            along.end());
  EXPECT_NEAR(along[1] - along[0], t.vine_spacing * t.vines_per_post, 1e-9);
  for (const auto& o : vine.organs)
    for (const auto& q : o.skeleton)
      for (double x : xs) EXPECT_GT(std::abs(q.x() - x), 0.5 * t.post_diameter + q[3]);
}

TEST(AssembleScene, PottedVinesStandInAPot) {
  plants::GrapevineParams p;
  p.ApplyPreset("vinum_potted");
  const plants::PlantModel vine = plants::GrowGrapevine(p, {}, 1);
  SceneParams params;
  params.ground = false;
  const Scene scene = AssembleScene(params, vine);
  std::vector<const Mesh*> pots;
  for (const Mesh& m : scene.meshes)
    if (m.cls != ToId(SemanticClass::kPost)) pots.push_back(&m);
  ASSERT_EQ(pots.size(), 1u);
  const Mesh& pot = *pots[0];
  EXPECT_EQ(pot.cls, ToId(SemanticClass::kPot));
  float top = 0, reach = 0;
  const Vec3 foot = vine.organs[0].skeleton.front().head<3>();
  for (const Vec3f& v : pot.vertices) {
    top = std::max(top, v.z());
    reach = std::max(reach, float(std::hypot(v.x() - foot.x(), v.y() - foot.y())));
  }
  EXPECT_NEAR(top, p.pot_height, 1e-6);
  EXPECT_NEAR(reach, 0.5 * p.pot_diameter, 1e-6);
  EXPECT_LT(foot.z(), p.pot_height);  // the trunk grows out of the soil inside
}

// Neighbours at the vine and row spacing: other vines beside and behind the
// target, real classes but no instance ids; the wires run over them all.
TEST(AssembleScene, NeighboursStandAtTheRowSpacingWithoutInstanceIds) {
  const plants::PlantModel vine = plants::GrowGrapevine({}, {}, 3);
  const plants::Trellis& t = *vine.trellis;
  SceneParams params;
  params.ground = false;
  params.neighbours_in_row = 1;
  params.neighbour_rows = 1;
  params.neighbour_row_vines = 1;
  const std::vector<Vec3> offsets = NeighbourOffsets(params, vine);
  ASSERT_EQ(offsets.size(), 8u);
  std::set<std::pair<int, int>> cells;
  for (const Vec3& o : offsets) {
    const int k = int(std::lround(o.x() / t.vine_spacing)), r = int(std::lround(o.y() / t.row_spacing));
    EXPECT_NEAR(o.x(), k * t.vine_spacing, 1e-12);
    EXPECT_NEAR(o.y(), r * t.row_spacing, 1e-12);
    EXPECT_FALSE(k == 0 && r == 0);
    cells.insert({k, r});
  }
  EXPECT_EQ(cells.size(), 8u);
  Neighbours neighbours;
  for (size_t k = 0; k < offsets.size(); ++k)
    neighbours.push_back(plants::Translated(plants::GrowGrapevine({}, {}, 100 + k), offsets[k]));
  const Scene alone = AssembleScene(params, vine);
  const Scene scene = AssembleScene(params, vine, neighbours);
  size_t tubes = 0;
  for (const auto& n : neighbours)
    for (const auto& o : n.organs) tubes += !o.skeleton.empty();
  std::set<uint16_t> target_ids;
  int zero = 0;
  for (const Tube& tube : scene.tubes) {
    if (tube.cls == ToId(SemanticClass::kWire) || tube.cls == ToId(SemanticClass::kPost)) continue;
    if (tube.instance == 0) {
      ++zero;
    } else {
      EXPECT_TRUE(target_ids.insert(tube.instance).second);
    }
  }
  EXPECT_EQ(size_t(zero), tubes);
  // Three rows of wires, each over the neighbours and a vine spacing beyond.
  const auto wires = TubesOf(scene, SemanticClass::kWire);
  EXPECT_EQ(wires.size(), 3 * t.wires.size());
  for (const Tube* w : wires) EXPECT_GE(w->points.back().x() - w->points.front().x(), 4 * t.vine_spacing - 0.3);
  EXPECT_GT(scene.spheres.size(), alone.spheres.size());
  // Rows only (the default): nobody beside the target.
  SceneParams rows_only;
  for (const Vec3& o : NeighbourOffsets(rows_only, vine)) EXPECT_NE(o.y(), 0.0);
  EXPECT_EQ(NeighbourOffsets(rows_only, vine).size(), 6u);
  EXPECT_TRUE(NeighbourOffsets(rows_only, SmallVine()).empty()) << "no trellis, no row";
}

TEST(AssembleScene, BasalBudsAreLabelledAsTheirCane) {
  plants::PlantModel plant = SmallVine();
  plants::Organ basal = NodeOrgan(8, 4, Vec3(0.2, 0.01, 1.0), 0.002, Vec3(1, 0, 0));
  basal.basal = true;
  plant.organs.push_back(basal);
  SceneParams params;
  const Scene scene = AssembleScene(params, plant);
  const Sphere& bud = scene.spheres.back();
  EXPECT_EQ(bud.cls, ToId(SemanticClass::kCane));
  EXPECT_EQ(bud.instance, 5);  // the cane's
  EXPECT_NEAR(bud.center.x(), 0.2 + plants::kBasalBudOffsetScale * 0.002, 1e-6);
}

TEST(AssembleScene, NoTrellisWithoutOneAndGroundAtZeroWhenAsked) {
  const plants::PlantModel plant = SmallVine();  // a hand-made vine without a trellis
  SceneParams params;
  const Scene scene = AssembleScene(params, plant);
  EXPECT_EQ(FindTube(scene, SemanticClass::kWire), nullptr);
  EXPECT_EQ(FindTube(scene, SemanticClass::kPost), nullptr);
  for (const Mesh& m : scene.meshes) EXPECT_NE(m.cls, ToId(SemanticClass::kPost));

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
