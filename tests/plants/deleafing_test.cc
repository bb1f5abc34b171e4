// The deleafing rules (plants/agronomy/deleafing.h) on hand-built graphs: a
// vertical stem tapering from 4 to 2 mm radius over 0.4 m, straight
// horizontal petioles starting on its axis at known heights, fruits.
#include "plants/agronomy/deleafing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/config.h"
#include "core/error.h"

namespace pb::agronomy {
namespace {

constexpr double kTol = 1e-9;

class GraphBuilder {
 public:
  // Stem 0 from z = `base` up to 0.4 m.
  explicit GraphBuilder(double base = 0.0) {
    GraphOrgan stem;
    stem.id = 0;
    stem.cls = SemanticClass::kStem;
    stem.axis = Polyline({Vec3(0, 0, base), Vec3(0, 0, 0.4)});
    stem.radius = {0.004, 0.002};
    stem.diameter = 0.006;
    graph_.organs.push_back(stem);
  }

  // Stem radius at height z (the stem's radius tapers linearly).
  double StemRadius(double z) const {
    const GraphOrgan& s = graph_.organs[0];
    return s.axis.Interpolate(s.radius, s.axis.Project(Vec3(0, 0, z)));
  }

  // A petiole leaving the stem axis at height z along x (rising at
  // `elevation` rad), `length` long, radius 1.5 mm at the stem and 1 mm at
  // the tip. Returns its id.
  int AddPetiole(double z, double length = 0.06, int parent = 0, double elevation = 0.0) {
    GraphOrgan p;
    p.id = int(graph_.organs.size());
    p.cls = SemanticClass::kPetiole;
    p.parent = parent;
    p.attach_s = parent == 0 ? z - graph_.organs[0].axis.points().front().z() : 0.0;
    p.axis = Polyline(
        {Vec3(0, 0, z), Vec3(0, 0, z) + length * Vec3(std::cos(elevation), 0, std::sin(elevation))});
    p.radius = {0.0015, 0.001};
    p.diameter = 0.0025;
    graph_.organs.push_back(p);
    return p.id;
  }

  int AddFruit(double z, double diameter) {
    GraphOrgan f;
    f.id = int(graph_.organs.size());
    f.cls = SemanticClass::kFruit;
    f.position = Vec3(0.05, 0.0, z);
    f.diameter = diameter;
    graph_.organs.push_back(f);
    return f.id;
  }

  GraphOrgan& organ(int id) { return graph_.organs[size_t(id)]; }
  PlantGraph graph() {
    graph_.LinkChildren();
    return graph_;
  }

 private:
  PlantGraph graph_;
};

DeleafingParams Policy(const std::string& policy) {
  DeleafingParams p;
  p.policy = policy;
  return p;
}

std::vector<int> CutOrgans(const std::vector<Cut>& cuts) {
  std::vector<int> out;
  for (const Cut& c : cuts) out.push_back(c.organ);
  return out;
}

TEST(Deleafing, AllCutsEveryPetioleInRankOrderNearTheStem) {
  GraphBuilder b;
  // Added out of height order on purpose: ranks follow the attachment height.
  const int mid = b.AddPetiole(0.15), low = b.AddPetiole(0.05), high = b.AddPetiole(0.30);
  const PlantGraph graph = b.graph();
  const DeleafingParams params = Policy("all");
  const std::vector<Cut> cuts = DeleafPetioles(graph, params);
  ASSERT_EQ(cuts.size(), 3u);
  EXPECT_EQ(CutOrgans(cuts), (std::vector<int>{low, mid, high}));
  const double heights[] = {0.05, 0.15, 0.30};
  for (size_t k = 0; k < cuts.size(); ++k) {
    const Cut& c = cuts[k];
    SCOPED_TRACE("cut " + std::to_string(k));
    EXPECT_EQ(c.id, int(k));
    EXPECT_EQ(c.type, CutType::kPetiole);
    EXPECT_EQ(c.rank, int(k) + 1);
    EXPECT_EQ(c.lowest, k == 0);
    EXPECT_EQ(c.region, -1);
    // Valid from 3 mm off the stem surface over 10 mm of petiole.
    const double r = b.StemRadius(heights[k]);
    EXPECT_NEAR(c.valid_s0, r + 0.003, kTol);
    EXPECT_NEAR(c.valid_s1, r + 0.013, kTol);
    EXPECT_NEAR(c.s, r + 0.008, kTol);
    EXPECT_TRUE(c.position.isApprox(Vec3(c.s, 0, heights[k]), kTol));
    EXPECT_TRUE(c.axis.isApprox(Vec3::UnitX(), kTol));
    // The petiole's diameter where it is cut (radius 1.5 -> 1 mm over 6 cm).
    EXPECT_NEAR(c.diameter, 2 * (0.0015 - 0.0005 * c.s / 0.06), kTol);
    EXPECT_NE(c.rule.find("every petiole"), std::string::npos) << c.rule;
  }
}

TEST(Deleafing, ARisingPetioleLeavesTheStemSurfaceFartherAlongIt) {
  GraphBuilder b;
  const double z = 0.1, r = b.StemRadius(z);
  b.AddPetiole(z, 0.06, 0, M_PI / 4);       // 45 deg from the stem axis
  b.AddPetiole(z + 0.1, 0.06, 0, 1.3);      // 15 deg: the sine is floored at 0.5
  const std::vector<PetioleAttachment> ranked = RankPetioles(b.graph());
  ASSERT_EQ(ranked.size(), 2u);
  EXPECT_NEAR(ranked[0].surface_s, r / std::sin(M_PI / 4), 1e-6);
  EXPECT_NEAR(ranked[1].surface_s, 2 * b.StemRadius(z + 0.1), 1e-6);
  const std::vector<Cut> cuts = DeleafPetioles(b.graph(), Policy("all"));
  ASSERT_EQ(cuts.size(), 2u);
  EXPECT_NEAR(cuts[0].valid_s0, r / std::sin(M_PI / 4) + 0.003, 1e-6);
  // Still on the petiole's axis: up and out at 45 degrees.
  EXPECT_NEAR(cuts[0].position.z() - z, cuts[0].position.x(), 1e-9);
}

TEST(Deleafing, RanksCountEveryPetioleAndTiesGoByOrganId) {
  GraphBuilder b;
  const int a = b.AddPetiole(0.10), c = b.AddPetiole(0.10), low = b.AddPetiole(0.02);
  const std::vector<PetioleAttachment> ranked = RankPetioles(b.graph());
  ASSERT_EQ(ranked.size(), 3u);
  EXPECT_EQ(ranked[0].petiole, low);
  EXPECT_EQ(ranked[1].petiole, a);
  EXPECT_EQ(ranked[2].petiole, c);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(ranked[k].rank, int(k) + 1);
    EXPECT_EQ(ranked[k].stem, 0);
  }
  EXPECT_NEAR(ranked[0].height, 0.02, kTol);
  EXPECT_NEAR(ranked[0].stem_radius, b.StemRadius(0.02), kTol);
}

TEST(Deleafing, OnlyPetiolesOnAStemAreRanked) {
  GraphBuilder b;
  const int on_stem = b.AddPetiole(0.20);
  b.AddPetiole(0.05, 0.06, -1);  // unattached: no stem, no cut, no rank
  const int fruit = b.AddFruit(0.10, 0.06);
  b.AddPetiole(0.04, 0.06, fruit);  // its parent is no stem
  const std::vector<Cut> cuts = DeleafPetioles(b.graph(), Policy("all"));
  ASSERT_EQ(cuts.size(), 1u);
  EXPECT_EQ(cuts[0].organ, on_stem);
  EXPECT_EQ(cuts[0].rank, 1);
  EXPECT_TRUE(cuts[0].lowest);
}

TEST(Deleafing, StemWithoutRadiiUsesHalfItsDiameter) {
  GraphBuilder b;
  b.AddPetiole(0.1);
  b.organ(0).radius.clear();
  const std::vector<Cut> cuts = DeleafPetioles(b.graph(), Policy("all"));
  ASSERT_EQ(cuts.size(), 1u);
  EXPECT_NEAR(cuts[0].valid_s0, 0.003 + 0.003, kTol);
}

TEST(Deleafing, LowestKCutsTheKLowest) {
  GraphBuilder b;
  const int p3 = b.AddPetiole(0.25), p1 = b.AddPetiole(0.05), p2 = b.AddPetiole(0.12);
  DeleafingParams params = Policy("lowest_k");
  params.k = 1;
  std::vector<Cut> cuts = DeleafPetioles(b.graph(), params);
  ASSERT_EQ(cuts.size(), 1u);
  EXPECT_EQ(cuts[0].organ, p1);
  EXPECT_TRUE(cuts[0].lowest);
  EXPECT_NE(cuts[0].rule.find("lowest 1 petiole"), std::string::npos) << cuts[0].rule;
  params.k = 2;
  cuts = DeleafPetioles(b.graph(), params);
  EXPECT_EQ(CutOrgans(cuts), (std::vector<int>{p1, p2}));
  EXPECT_FALSE(cuts[1].lowest);
  params.k = 10;  // more than there are: all of them
  EXPECT_EQ(CutOrgans(DeleafPetioles(b.graph(), params)), (std::vector<int>{p1, p2, p3}));
}

TEST(Deleafing, BelowHeightCountsFromTheStemBase) {
  // The stem starts at z = 0.1 (a pot's rim); 0.1 m above it is z = 0.2.
  GraphBuilder b(0.1);
  const int p1 = b.AddPetiole(0.15), p2 = b.AddPetiole(0.19);
  b.AddPetiole(0.21);
  b.AddPetiole(0.35);
  DeleafingParams params = Policy("below_height");
  params.height = 0.1;
  const std::vector<Cut> cuts = DeleafPetioles(b.graph(), params);
  EXPECT_EQ(CutOrgans(cuts), (std::vector<int>{p1, p2}));
  EXPECT_EQ(cuts[1].rank, 2);
  params.height = 0.0;
  EXPECT_TRUE(DeleafPetioles(b.graph(), params).empty());
}

TEST(Deleafing, BelowLowestFruitIgnoresSmallFruitAndNeedsAFruit) {
  GraphBuilder b;
  const int p1 = b.AddPetiole(0.05), p2 = b.AddPetiole(0.12);
  b.AddPetiole(0.22);
  const DeleafingParams params = Policy("below_lowest_fruit");
  // No fruit yet: nothing is cut.
  EXPECT_TRUE(DeleafPetioles(b.graph(), params).empty());
  b.AddFruit(0.18, 0.07);
  b.AddFruit(0.08, 0.01);  // a flower bud (below min_fruit_diameter) does not count
  b.AddFruit(0.30, 0.08);
  const std::vector<Cut> cuts = DeleafPetioles(b.graph(), params);
  EXPECT_EQ(CutOrgans(cuts), (std::vector<int>{p1, p2}));
  EXPECT_TRUE(cuts[0].lowest);
  EXPECT_NE(cuts[0].rule.find("lowest fruit"), std::string::npos) << cuts[0].rule;
}

TEST(Deleafing, IntervalIsClampedToThePetioleAndTheAxisDistance) {
  GraphBuilder b;
  const double z_short = 0.05, z_long = 0.10, z_stub = 0.15;
  // r(0.05) = 3.75 mm: valid from 6.75 mm, cut short by the petiole's end.
  const int short_petiole = b.AddPetiole(z_short, 0.012);
  const int long_petiole = b.AddPetiole(z_long, 0.08);
  // Shorter than the clearance: no interval, no cut, but it keeps its rank.
  b.AddPetiole(z_stub, 0.005);
  const int top = b.AddPetiole(0.2, 0.08);
  DeleafingParams params = Policy("all");
  params.interval_length = 0.05;  // beyond max_axis_distance (20 mm)
  const std::vector<Cut> cuts = DeleafPetioles(b.graph(), params);
  ASSERT_EQ(cuts.size(), 3u);
  EXPECT_EQ(CutOrgans(cuts), (std::vector<int>{short_petiole, long_petiole, top}));
  EXPECT_NEAR(cuts[0].valid_s0, b.StemRadius(z_short) + 0.003, kTol);
  EXPECT_NEAR(cuts[0].valid_s1, 0.012, kTol);
  EXPECT_NEAR(cuts[0].s, 0.5 * (cuts[0].valid_s0 + 0.012), kTol);
  EXPECT_NEAR(cuts[1].valid_s1, 0.020, kTol);
  EXPECT_EQ(cuts[2].rank, 4);
  for (const Cut& c : cuts) EXPECT_EQ(c.id, int(&c - cuts.data()));
  // A stem too thick for the interval (r + clearance beyond 20 mm): no cut.
  params.stem_clearance = 0.018;
  EXPECT_TRUE(DeleafPetioles(b.graph(), params).empty());
}

// The message of the InputError `params` raises (empty when valid).
std::string ValidationError(const DeleafingParams& params) {
  try {
    params.Validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Deleafing, ValidateNamesTheKey) {
  EXPECT_EQ(ValidationError({}), "");
  const auto expect_names = [](DeleafingParams p, const std::string& key) {
    const std::string message = ValidationError(p);
    EXPECT_NE(message.find(key), std::string::npos) << "'" << message << "' should name " << key;
    EXPECT_THROW(DeleafPetioles(PlantGraph{}, p), InputError) << key;
  };
  DeleafingParams p;
  p.policy = "lowest";
  expect_names(p, "policy");
  p = {};
  p.k = 0;
  expect_names(p, "k (0)");
  p = {};
  p.height = -0.1;
  expect_names(p, "height");
  p = {};
  p.stem_clearance = -0.001;
  expect_names(p, "stem_clearance");
  p = {};
  p.interval_length = 0.0;
  expect_names(p, "interval_length");
  p = {};
  p.max_axis_distance = 0.003;  // not beyond the 3 mm clearance
  expect_names(p, "max_axis_distance");
}

TEST(Deleafing, ConfigErrorsNameTheKey) {
  const auto message = [](const std::string& override_) {
    try {
      LoadConfig<DeleafingParams>("", {override_});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("policy=lowest").find("policy"), std::string::npos);
  EXPECT_NE(message("k=0").find("k"), std::string::npos);
  EXPECT_NE(message("polcy=all").find("policy"), std::string::npos);  // did you mean
  EXPECT_EQ(LoadConfig<DeleafingParams>("", {"policy=lowest_k", "k=3"}).k, 3);
}

}  // namespace
}  // namespace pb::agronomy
