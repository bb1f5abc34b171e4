// The procedural sweet pepper over 200 seeds of each preset: organ structure
// (petioles on stems, blades on petioles), no blade or fruit through a stem,
// the ranges of the parameters, phyllotaxy, height by growth stage, and the
// petiole cuts: inside their valid interval, close to the stem, ranked by
// height with the lowest flagged. Plus determinism and validation.
#include "plants/pepper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"
#include "core/polyline.h"
#include "organ_axis.h"

namespace pb::plants {
namespace {

constexpr int kSeeds = 200;

using testing::Axis;
using testing::Radii;

PepperParams Preset(const std::string& name) {
  PepperParams p;
  p.ApplyPreset(name);
  return p;
}

// Length of a leaf blade along its midrib (the middle column of the grid).
double MidribLength(const SurfaceMesh& m) {
  constexpr int kAcross = 7;
  double len = 0;
  for (size_t i = kAcross + kAcross / 2; i < m.vertices.size(); i += kAcross)
    len += (m.vertices[i] - m.vertices[i - kAcross]).norm();
  return len;
}

class PepperPresets : public ::testing::TestWithParam<std::string> {};

TEST_P(PepperPresets, StructureGeometryAndCutsOver200Seeds) {
  const PepperParams pp = Preset(GetParam());
  const agronomy::PruningRules rules;  // deleafing policy all: a cut on every petiole
  int plants_with_fruit = 0, petioles_total = 0, dropped_total = 0;
  std::vector<double> phyllotaxy_steps;
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE("preset " + GetParam() + " seed " + std::to_string(seed));
    const PlantModel plant = GrowPepper(pp, rules, uint64_t(seed));
    ASSERT_EQ(plant.species, "pepper");
    ASSERT_TRUE(plant.pot.has_value());
    dropped_total += plant.params["drawn"]["dropped_leaves"].get<int>();
    std::vector<const Organ*> stems, petioles, leaves, fruit;
    for (const Organ& o : plant.organs) {
      ASSERT_LT(o.parent, o.id) << "parents come first";
      if (o.cls == SemanticClass::kStem) stems.push_back(&o);
      if (o.cls == SemanticClass::kPetiole) petioles.push_back(&o);
      if (o.cls == SemanticClass::kLeaf) leaves.push_back(&o);
      if (o.cls == SemanticClass::kFruit && !o.mesh.empty()) fruit.push_back(&o);
    }
    ASSERT_FALSE(stems.empty());
    EXPECT_EQ(stems.front()->parent, -1);
    plants_with_fruit += !fruit.empty();
    petioles_total += int(petioles.size());

    // Stems: diameters within the range, every branch starting on its parent.
    for (const Organ* s : stems) {
      for (const auto& q : s->skeleton) {
        EXPECT_GE(2 * q[3], pp.stem_diameter_tip - 1e-12);
        EXPECT_LE(2 * q[3], pp.stem_diameter_mature + 1e-12);
      }
      if (s->parent >= 0) {
        const Organ& parent = plant.organs[size_t(s->parent)];
        ASSERT_EQ(parent.cls, SemanticClass::kStem);
        EXPECT_LT((Axis(parent).PointAt(s->attach_s) - s->skeleton.front().head<3>()).norm(), 1e-9);
      }
    }
    // Petioles on a stem, starting on its axis; within the length range.
    for (const Organ* p : petioles) {
      ASSERT_GE(p->parent, 0);
      const Organ& stem = plant.organs[size_t(p->parent)];
      ASSERT_EQ(stem.cls, SemanticClass::kStem);
      EXPECT_LT((Axis(stem).PointAt(p->attach_s) - p->skeleton.front().head<3>()).norm(), 1e-9);
      // Resampling a curve into chords shortens it by well under a millimetre.
      const double length = Axis(*p).length();
      EXPECT_GE(length, pp.petiole_length_min - 1e-3);
      EXPECT_LE(length, pp.petiole_length_max + 1e-9);
      EXPECT_LE(p->skeleton.front()[3], 0.5 * pp.petiole_diameter * 1.1 * 1.15 + 1e-12);
    }
    // Every blade on the tip of its petiole, sized within range, clear of every stem.
    ASSERT_EQ(leaves.size(), petioles.size());
    for (const Organ* l : leaves) {
      ASSERT_GE(l->parent, 0);
      const Organ& petiole = plant.organs[size_t(l->parent)];
      ASSERT_EQ(petiole.cls, SemanticClass::kPetiole);
      const Vec3 tip = petiole.skeleton.back().head<3>();
      double nearest = std::numeric_limits<double>::infinity();
      for (const Vec3& v : l->mesh.vertices) nearest = std::min(nearest, (v - tip).norm());
      EXPECT_LT(nearest, 1e-9) << "blade off its petiole";
      const double length = MidribLength(l->mesh);
      EXPECT_GE(length, pp.leaf_length_min - 1e-9);
      EXPECT_LE(length, pp.leaf_length_max + 1e-9);
      for (const Organ* s : stems) EXPECT_GT(MeshTubeClearance(l->mesh, s->skeleton), 0.0) << "leaf through a stem";
    }
    for (const Organ* f : fruit) {
      const Organ& peduncle = plant.organs[size_t(f->parent)];
      ASSERT_EQ(peduncle.cls, SemanticClass::kStem);
      for (const Organ* s : stems)
        if (s != &peduncle) EXPECT_GT(MeshTubeClearance(f->mesh, s->skeleton), 0.0) << "fruit through a stem";
    }
    // Main-stem leaves: 7-12 (some may have been left out), ~137.5 deg apart.
    std::vector<const Organ*> main;
    for (const Organ* p : petioles)
      if (p->parent == stems.front()->id) main.push_back(p);
    EXPECT_LE(int(main.size()), pp.main_leaves_max);
    EXPECT_GE(int(main.size()) + plant.params["drawn"]["dropped_leaves"].get<int>(), pp.main_leaves_min);
    for (size_t k = 1; k < main.size(); ++k) {
      const Vec3 a = main[k - 1]->skeleton.back().head<3>() - main[k - 1]->skeleton.front().head<3>();
      const Vec3 b = main[k]->skeleton.back().head<3>() - main[k]->skeleton.front().head<3>();
      double d = std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x());
      d = std::remainder(d, 2 * std::numbers::pi);
      if (d < 0) d += 2 * std::numbers::pi;
      phyllotaxy_steps.push_back(d * 180 / std::numbers::pi);
    }

    // Cuts: one per petiole, inside its interval, close to the stem, ranked by height.
    ASSERT_EQ(plant.cuts.size(), petioles.size());
    int lowest_count = 0;
    const Organ* lowest_petiole = nullptr;
    for (const Organ* p : petioles)
      if (!lowest_petiole || p->skeleton.front().z() < lowest_petiole->skeleton.front().z()) lowest_petiole = p;
    double previous_height = -1;
    for (const agronomy::Cut& c : plant.cuts) {
      ASSERT_EQ(c.type, agronomy::CutType::kPetiole);
      const Organ& petiole = plant.organs[size_t(c.organ)];
      ASSERT_EQ(petiole.cls, SemanticClass::kPetiole);
      const Organ& stem = plant.organs[size_t(petiole.parent)];
      EXPECT_GE(c.s, c.valid_s0);
      EXPECT_LE(c.s, c.valid_s1);
      EXPECT_LT(c.valid_s0, c.valid_s1);
      EXPECT_LT((Axis(petiole).PointAt(c.s) - c.position).norm(), 1e-9);
      double from_axis = 0;
      Axis(stem).Project(c.position, &from_axis);
      EXPECT_LE(from_axis, 0.020) << "cut too far from the stem axis";
      // The interval starts off the stem's surface.
      double start_from_axis = 0;
      const double at = Axis(stem).Project(Axis(petiole).PointAt(c.valid_s0), &start_from_axis);
      EXPECT_GT(start_from_axis, Axis(stem).Interpolate(Radii(stem), at) + 0.0005);
      EXPECT_GE(petiole.skeleton.front().z(), previous_height) << "ranks follow heights";
      previous_height = petiole.skeleton.front().z();
      if (c.lowest) {
        ++lowest_count;
        EXPECT_EQ(c.organ, lowest_petiole->id);
        EXPECT_EQ(c.rank, 1);
      }
    }
    EXPECT_EQ(lowest_count, petioles.empty() ? 0 : 1);
  }
  std::sort(phyllotaxy_steps.begin(), phyllotaxy_steps.end());
  const double median = phyllotaxy_steps[phyllotaxy_steps.size() / 2];
  EXPECT_NEAR(median, 137.5, 8.0);
  // Leaves left out for want of room stay rare.
  EXPECT_LT(dropped_total, petioles_total / 20) << dropped_total << " of " << petioles_total;
  if (GetParam() == "greenhouse") EXPECT_GT(plants_with_fruit, kSeeds * 3 / 4);
  if (GetParam() == "lab_potted") EXPECT_LT(plants_with_fruit, kSeeds / 2);
}

INSTANTIATE_TEST_SUITE_P(Presets, PepperPresets, ::testing::Values("none", "lab_potted", "greenhouse"));

// Plant height (soil to the highest stem point) follows the growth stage.
TEST(Pepper, HeightFollowsGrowthStage) {
  for (double stage : {0.0, 1.0}) {
    PepperParams pp;
    pp.growth_stage = stage;
    pp.growth_stage_spread = 0;
    for (int seed = 0; seed < 30; ++seed) {
      const PlantModel plant = GrowPepper(pp, {}, uint64_t(seed));
      double top = 0;
      for (const Organ& o : plant.organs)
        for (const auto& q : o.skeleton) top = std::max(top, q.z());
      const double height = top - (pp.pot_height - pp.soil_depth);
      if (stage == 0.0) {
        EXPECT_GT(height, 0.2);
        EXPECT_LT(height, 0.45);
      } else {
        EXPECT_GT(height, 0.9);
        EXPECT_LT(height, 1.5);
      }
    }
  }
}

TEST(Pepper, SameSeedSameJsonAndRoundTrip) {
  const PepperParams pp = Preset("greenhouse");
  const std::string a = DumpJson(PlantToJson(GrowPepper(pp, {}, 11)));
  EXPECT_EQ(a, DumpJson(PlantToJson(GrowPepper(pp, {}, 11))));
  EXPECT_NE(a, DumpJson(PlantToJson(GrowPepper(pp, {}, 12))));
  const PlantModel back = PlantFromJson(ParseJson(a, "plant"), "plant");
  EXPECT_EQ(DumpJson(PlantToJson(back)), a);
  EXPECT_TRUE(back.pot.has_value());
}

TEST(Pepper, PoliciesSelectFromTheRankedPetioles) {
  const PepperParams pp = Preset("greenhouse");
  agronomy::PruningRules all, lowest3, below, fruit;
  lowest3.deleafing.policy = "lowest_k";
  lowest3.deleafing.k = 3;
  below.deleafing.policy = "below_height";
  below.deleafing.height = 0.15;
  fruit.deleafing.policy = "below_lowest_fruit";
  const PlantModel full = GrowPepper(pp, all, 5);
  const PlantModel three = GrowPepper(pp, lowest3, 5);
  ASSERT_EQ(three.cuts.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(three.cuts[size_t(k)].organ, full.cuts[size_t(k)].organ);
    EXPECT_EQ(three.cuts[size_t(k)].rank, k + 1);
  }
  const PlantModel low = GrowPepper(pp, below, 5);
  const double base = full.organs.front().skeleton.front().z();
  for (const auto& c : low.cuts)
    EXPECT_LT(full.organs[size_t(c.organ)].skeleton.front().z(), base + 0.15);
  EXPECT_LT(low.cuts.size(), full.cuts.size());
  const PlantModel by_fruit = GrowPepper(pp, fruit, 5);
  double lowest_fruit = std::numeric_limits<double>::infinity();
  for (const Organ& o : full.organs)
    if (o.cls == SemanticClass::kFruit && 2 * o.radius >= fruit.deleafing.min_fruit_diameter)
      lowest_fruit = std::min(lowest_fruit, o.position.z());
  ASSERT_TRUE(std::isfinite(lowest_fruit)) << "seed 5 of greenhouse should bear fruit";
  ASSERT_FALSE(by_fruit.cuts.empty());
  for (const auto& c : by_fruit.cuts) EXPECT_LT(full.organs[size_t(c.organ)].skeleton.front().z(), lowest_fruit);
}

TEST(Pepper, InvalidParametersNameTheField) {
  PepperParams pp;
  pp.leaf_length_min = 0.2;
  pp.leaf_length_max = 0.1;
  try {
    GrowPepper(pp, {}, 1);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("leaf_length_min"), std::string::npos) << e.what();
  }
  PepperParams bad_preset;
  EXPECT_THROW(bad_preset.ApplyPreset("jungle"), InputError);
}

// Distance helpers against brute-force sampling.
TEST(SurfaceMesh, SegmentTriangleDistanceMatchesSampling) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_NEAR(SegmentTriangleDistance(Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 2), a, b, c), 1.0, 1e-12);
  EXPECT_EQ(SegmentTriangleDistance(Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), a, b, c), 0.0);
  EXPECT_NEAR(SegmentTriangleDistance(Vec3(2, -1, 0.5), Vec3(2, 1, 0.5), a, b, c), std::sqrt(1 + 0.25), 1e-12);
  // Random segments: the closed form is never above a dense sampling, and close to it.
  uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(1ull << 53) * 2 - 1;
  };
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 p0(next(), next(), next()), p1(next(), next(), next());
    const double d = SegmentTriangleDistance(p0, p1, a, b, c);
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; i + j <= 40; ++j)
        for (int k = 0; k <= 40; ++k) {
          const Vec3 q = a + (b - a) * (i / 40.0) + (c - a) * (j / 40.0);
          const Vec3 s = p0 + (p1 - p0) * (k / 40.0);
          sampled = std::min(sampled, (q - s).norm());
        }
    EXPECT_LE(d, sampled + 1e-12);
    EXPECT_GT(d, sampled - 0.05);
  }
}

}  // namespace
}  // namespace pb::plants
