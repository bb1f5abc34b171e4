// The plant graph from the Vid2Cuts vine graph on a synthetic cane-pruned
// vine: a trunk up to the head, two-year wood along x both ways, canes rising from one
// with count nodes (a swelling and a bud ball flagged as bud), a basal bud,
// a dry cane and a broken one.
#include "pipeline/vine_organs.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/pipeline/synthetic.h"

namespace pb::pipeline {
namespace {

using agronomy::GraphOrgan;
using agronomy::PlantGraph;
using testing::Ball;
using testing::Scene;
using testing::Tube;

constexpr double kHeadZ = 0.65;
constexpr double kSpurZ = kHeadZ + 0.03;  // where the two-year wood turns along x
constexpr double kSpurEnd = 0.42;
constexpr double kWoodRadius = 0.008;  // the two-year wood
constexpr double kCaneRadius = 0.004;
constexpr double kNodeS[] = {0.06, 0.12, 0.18, 0.24};
constexpr double kBasalS = 0.013;
const Vec3 kEye(0.15, -1.0, 0.8);

struct SyntheticVine {
  SemanticCloud cloud;
  // Canes by x of their base: 0.06 broken (leaning to -x), 0.14 and 0.26
  // with nodes (0.14 with a basal bud), 0.36 dry.
  std::vector<double> cane_x = {0.06, 0.14, 0.26, 0.36};
  std::vector<std::vector<Vec3>> bud_dirs;  // per node of canes 1 and 2
};

// Flags the points within `radius` of `centre`.
void Flag(SemanticCloud* cloud, const Vec3& centre, double radius, uint8_t flag) {
  for (SemanticPoint& p : *cloud)
    if ((p.p.cast<double>() - centre).norm() <= radius + 1e-4) p.secondary |= flag;
}

SyntheticVine MakeVine() {
  SyntheticVine v;
  Scene scene;
  scene.tubes.push_back(Tube{{{0, 0, 0.3}, {0, 0, kHeadZ}}, 0.02, SemanticClass::kTrunk});
  // Two-year wood both ways, rising together from the head for 3 cm (their
  // points one blob there, as at a real head).
  scene.tubes.push_back(Tube{{{0, 0, kHeadZ}, {0, 0, kSpurZ}, {kSpurEnd, 0, kSpurZ}}, kWoodRadius,
                             SemanticClass::kSpur});
  scene.tubes.push_back(
      Tube{{{0, 0, kHeadZ}, {0, 0, kSpurZ}, {-0.2, 0, kSpurZ + 0.03}}, kWoodRadius, SemanticClass::kSpur});
  // The broken cane: 25 cm leaning 30 deg, then 6 cm hanging from the break.
  {
    const Vec3 base(v.cane_x[0], 0, kSpurZ), d(-0.5, 0, std::sqrt(0.75));
    const Vec3 kink = base + 0.25 * d;
    const Vec3 hang = (0.35 * d - Vec3::UnitZ()).normalized();
    scene.tubes.push_back(Tube{{base, kink, kink + 0.06 * hang}, kCaneRadius, SemanticClass::kCane});
  }
  // Buds alternate left and right, towards the camera.
  const Vec3 left = Vec3(-1, -1, 0).normalized(), right = Vec3(1, -1, 0).normalized();
  std::vector<Ball> buds;
  for (int c : {1, 2}) {
    const double x = v.cane_x[c];
    scene.tubes.push_back(Tube{{{x, 0, kSpurZ}, {x, 0, kSpurZ + 0.3}}, kCaneRadius, SemanticClass::kCane});
    v.bud_dirs.emplace_back();
    for (size_t k = 0; k < std::size(kNodeS); ++k) {
      const Vec3 centre(x, 0, kSpurZ + kNodeS[k]);
      const Vec3 dir = (k + c) % 2 ? left : right;
      v.bud_dirs.back().push_back(dir);
      scene.balls.push_back(Ball{centre, 1.4 * kCaneRadius, SemanticClass::kNode});
      buds.push_back(Ball{centre + 0.0075 * dir, 0.003, SemanticClass::kNode});
    }
  }
  // The basal bud of cane 1: a cane-class ball beside its base.
  const Ball basal{Vec3(v.cane_x[1], 0, kSpurZ + kBasalS) + 0.005 * Vec3(0, -1, 0), 0.0025,
                   SemanticClass::kCane};
  buds.push_back(basal);
  scene.balls.insert(scene.balls.end(), buds.begin(), buds.end());
  scene.tubes.push_back(
      Tube{{{v.cane_x[3], 0, kSpurZ}, {v.cane_x[3], 0, kSpurZ + 0.25}}, kCaneRadius, SemanticClass::kCane});
  v.cloud = testing::SampleFacing(scene, kEye, 0.0015);
  for (const Ball& b : buds) Flag(&v.cloud, b.centre, b.radius, kSecondaryBud);
  for (SemanticPoint& p : v.cloud)
    if (p.cls == ToId(SemanticClass::kCane) && p.p.x() > 0.33) p.secondary |= kSecondaryDry;
  return v;
}

struct Result {
  SyntheticVine vine;
  VineGraph graph;
  PlantGraph plant;
  std::vector<int> cane_of;  // organ id of each synthetic cane, -1 if none
};

const Result& Build() {
  static const Result r = [] {
    Result r;
    r.vine = MakeVine();
    r.graph = BuildVineGraph(r.vine.cloud, {});
    r.plant = VineGraphToPlantGraph(r.vine.cloud, r.graph, {}, 0.15);
    for (double x : r.vine.cane_x) {
      int id = -1;
      for (const GraphOrgan& o : r.plant.organs)
        if (o.cls == SemanticClass::kCane && std::abs(o.axis.points().front().x() - x) < 0.01) id = o.id;
      r.cane_of.push_back(id);
    }
    return r;
  }();
  return r;
}

int Count(const PlantGraph& g, SemanticClass cls) {
  int n = 0;
  for (const GraphOrgan& o : g.organs) n += o.cls == cls;
  return n;
}

double AngleDeg(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(VineOrgans, TrunkTwoYearWoodAndCanes) {
  const Result& r = Build();
  const PlantGraph& g = r.plant;
  ASSERT_FALSE(g.organs.empty());
  for (size_t i = 0; i < g.organs.size(); ++i) EXPECT_EQ(g.organs[i].id, int(i));
  const GraphOrgan& trunk = g.organs[0];
  EXPECT_EQ(trunk.cls, SemanticClass::kTrunk);
  EXPECT_EQ(trunk.parent, -1);
  EXPECT_LT(trunk.axis.points().front().z(), 0.32);
  EXPECT_NEAR(trunk.axis.points().back().z(), kHeadZ, 0.03);
  EXPECT_EQ(Count(g, SemanticClass::kTrunk), 1);
  EXPECT_EQ(Count(g, SemanticClass::kSpur), 2);
  EXPECT_EQ(Count(g, SemanticClass::kCane), 4);
  // Both two-year branches fork from the head, though the tree hangs one
  // on the other (see TwoYearWoodOnTwoYearWoodForksFromTheOlderWood).
  int spur = -1;
  for (const GraphOrgan& o : g.organs)
    if (o.cls == SemanticClass::kSpur) {
      EXPECT_EQ(o.parent, 0) << "organ " << o.id << " at " << o.attach_s;
      if (o.axis.points().back().x() > 0) spur = o.id;
    }
  ASSERT_GE(spur, 0);
  EXPECT_EQ(g.organs[spur].parent, 0);
  EXPECT_EQ(g.organs[spur].wood_age, 2);
  EXPECT_NEAR(g.organs[spur].diameter, 2 * kWoodRadius, 0.0015);
  for (size_t c = 0; c < r.cane_of.size(); ++c) {
    ASSERT_GE(r.cane_of[c], 0) << "cane " << c << " not found";
    const GraphOrgan& cane = g.organs[r.cane_of[c]];
    EXPECT_EQ(cane.parent, spur) << "cane " << c;
    EXPECT_EQ(cane.wood_age, 1);
    // Where it leaves the two-year wood; along it the fitted axis rounds
    // the corner where that wood turns from rising along x.
    const GraphOrgan& on = g.organs[spur];
    EXPECT_LT((on.axis.PointAt(cane.attach_s) - Vec3(r.vine.cane_x[c], 0, kSpurZ)).norm(), 0.005) << "cane " << c;
    EXPECT_NEAR(cane.attach_s, kSpurZ - kHeadZ + r.vine.cane_x[c], 0.015) << "cane " << c;
    EXPECT_NEAR(cane.diameter, 2 * kCaneRadius, 0.001) << "cane " << c;
  }
}

TEST(VineOrgans, TwoYearWoodOnTwoYearWoodForksFromTheOlderWood) {
  // Without the head fork the tree still hangs one two-year branch on the
  // other; two-year wood grows from older wood, so both are the trunk's.
  const Result& r = Build();
  VineOrganParams params;
  params.head_fork_distance = 0;
  const PlantGraph g = VineGraphToPlantGraph(r.vine.cloud, r.graph, params, 0.15);
  int on_trunk = 0, spurs = 0;
  for (const GraphOrgan& o : g.organs)
    if (o.cls == SemanticClass::kSpur) ++spurs, on_trunk += o.parent == 0;
  EXPECT_EQ(spurs, 2);
  EXPECT_EQ(on_trunk, 2);
}

TEST(VineOrgans, TheTrunkEndsAtTheHeadNotInItsKnot) {
  // The synthetic vine with a knot of trunk wood leaving the head sideways
  // and down (as the old wood of a real head; it may stay a trunk-class
  // branch of its own): the trunk's axis must still end at the head, where
  // the two-year wood leaves and the rules measure sides from.
  Result r;
  r.vine = MakeVine();
  Scene knot;
  knot.tubes.push_back(Tube{{{0, 0, kHeadZ}, {0.05, 0, kHeadZ - 0.01}, {0.07, 0, kHeadZ - 0.05}}, 0.012,
                            SemanticClass::kTrunk});
  const SemanticCloud extra = testing::SampleFacing(knot, kEye, 0.0015);
  r.vine.cloud.insert(r.vine.cloud.end(), extra.begin(), extra.end());
  r.graph = BuildVineGraph(r.vine.cloud, {});
  const PlantGraph g = VineGraphToPlantGraph(r.vine.cloud, r.graph, {}, 0.15);
  ASSERT_FALSE(g.organs.empty());
  const GraphOrgan& trunk = g.organs[0];
  EXPECT_EQ(trunk.cls, SemanticClass::kTrunk);
  EXPECT_NEAR(trunk.axis.points().back().z(), kHeadZ, 0.03);
  EXPECT_NEAR(trunk.axis.points().back().x(), 0.0, 0.01);
  int spurs = 0;
  for (const GraphOrgan& o : g.organs)
    if (o.cls == SemanticClass::kSpur) {
      ++spurs;
      EXPECT_EQ(o.parent, 0) << "organ " << o.id;
    }
  EXPECT_EQ(spurs, 2);
}

TEST(VineOrgans, NodesAlongTheCanesWithBudDirections) {
  const Result& r = Build();
  const PlantGraph& g = r.plant;
  for (int c : {1, 2}) {
    const int id = r.cane_of[c];
    ASSERT_GE(id, 0);
    std::vector<int> count, basal;
    for (int n : g.ChildrenOfClass(id, SemanticClass::kNode)) (g.organs[n].basal ? basal : count).push_back(n);
    ASSERT_EQ(count.size(), std::size(kNodeS)) << "cane " << c;
    for (size_t k = 0; k < count.size(); ++k) {
      const GraphOrgan& n = g.organs[count[k]];
      EXPECT_NEAR(n.attach_s, kNodeS[k], 0.003) << "cane " << c << " node " << k;
      ASSERT_GT(n.bud_direction.norm(), 0.5) << "cane " << c << " node " << k;
      // The true bud direction perpendicular to the (vertical) cane.
      EXPECT_LT(AngleDeg(n.bud_direction, r.vine.bud_dirs[c - 1][k]), 20.0) << "cane " << c << " node " << k;
    }
    EXPECT_EQ(basal.size(), c == 1 ? 1u : 0u) << "cane " << c;
    if (!basal.empty()) {
      EXPECT_NEAR(g.organs[basal[0]].attach_s, kBasalS, 0.004);
    }
  }
}

TEST(VineOrgans, DryAndBrokenCanes) {
  const Result& r = Build();
  const PlantGraph& g = r.plant;
  for (size_t c = 0; c < r.cane_of.size(); ++c) {
    ASSERT_GE(r.cane_of[c], 0);
    const GraphOrgan& cane = g.organs[r.cane_of[c]];
    EXPECT_EQ(cane.dry, c == 3) << "cane " << c;
    EXPECT_EQ(cane.broken, c == 0) << "cane " << c;
  }
  for (const GraphOrgan& o : g.organs) {
    if (o.cls != SemanticClass::kCane) {
      EXPECT_FALSE(o.dry) << "organ " << o.id;
    }
  }
}

TEST(VineOrgans, BrokenWindowLongerThanTheTipIsRefused) {
  VineOrganParams params;
  params.broken_window = 0.2;
  try {
    params.Validate();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken_window (0.2)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pb::pipeline
