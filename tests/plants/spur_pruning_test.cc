// Every branch of the spur-pruning flowchart (grapevine paper, fig. 5) on
// hand-built graphs: a straight vertical spur, canes attached at known arc
// lengths, nodes at known arc lengths along each cane.
#include "plants/agronomy/spur_pruning.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace pb::agronomy {
namespace {

constexpr double kTol = 1e-9;
constexpr double kThin = 0.006, kThick = 0.009;

// Cane nodes at these arc lengths: the keep-2 cut lies in (0.08, 0.14), the
// keep-1 cut in (0.03, 0.08).
const std::vector<double> kNodes = {0.03, 0.08, 0.14, 0.21, 0.29};

class RegionBuilder {
 public:
  RegionBuilder() {
    // Spur 0: vertical, from the origin up 0.08 m, radius 6 mm.
    GraphOrgan spur;
    spur.id = 0;
    spur.cls = SemanticClass::kSpur;
    spur.axis = Polyline({Vec3(0, 0, 0), Vec3(0, 0, 0.08)});
    spur.radius = {0.006, 0.006};
    graph_.organs.push_back(spur);
    region_.id = 4;
    region_.base_organ = 0;
  }

  // A straight cane leaving the spur at `attach_s`, tilted in x, radius
  // tapering from 5 to 3 mm over its 0.5 m. Returns its id.
  int AddCane(double attach_s, double diameter, const std::vector<double>& nodes = kNodes,
              double tilt_x = 0.5) {
    GraphOrgan cane;
    cane.id = int(graph_.organs.size());
    cane.cls = SemanticClass::kCane;
    cane.parent = 0;
    cane.attach_s = attach_s;
    const Vec3 base(0, 0, attach_s);
    cane.axis = Polyline({base, base + 0.5 * Vec3(tilt_x, 0, 1).normalized()});
    cane.radius = {0.005, 0.003};
    cane.diameter = diameter;
    graph_.organs.push_back(cane);
    // Nodes listed out of order on purpose: the rules must sort by attach_s.
    for (size_t k = nodes.size(); k-- > 0;) AddNode(cane.id, nodes[k]);
    region_.canes.push_back(cane.id);
    return cane.id;
  }

  // A cane whose axis bends after 0.1 m, to check arc-length placement.
  int AddBentCane(double attach_s, double diameter) {
    const int id = AddCane(attach_s, diameter);
    const Vec3 base(0, 0, attach_s);
    graph_.organs[size_t(id)].axis =
        Polyline({base, base + Vec3(0, 0, 0.1), base + Vec3(0, 0, 0.1) + Vec3(0.3, 0, 0)});
    graph_.organs[size_t(id)].radius = {0.005, 0.004, 0.003};
    return id;
  }

  std::vector<Cut> Prune(const SpurPruningParams& params = {}) {
    graph_.regions = {region_};
    graph_.LinkChildren();
    return PruneSpurRegion(graph_, graph_.regions[0], params);
  }

  const PlantGraph& graph() const { return graph_; }

 private:
  void AddNode(int cane, double s) {
    GraphOrgan node;
    node.id = int(graph_.organs.size());
    node.cls = SemanticClass::kNode;
    node.parent = cane;
    node.attach_s = s;
    graph_.organs.push_back(node);
  }

  PlantGraph graph_;
  GraphRegion region_;
};

// A cut on `cane` between nodes at arc lengths a < b.
void ExpectCaneCut(const Cut& cut, const PlantGraph& g, int cane, CutType type, double a, double b,
                   double margin = 0.15) {
  const GraphOrgan& organ = g.organ(cane);
  EXPECT_EQ(cut.type, type);
  EXPECT_EQ(cut.organ, cane);
  EXPECT_EQ(cut.region, 4);
  EXPECT_NEAR(cut.s, 0.5 * (a + b), kTol);
  EXPECT_NEAR(cut.valid_s0, a + margin * (b - a), kTol);
  EXPECT_NEAR(cut.valid_s1, b - margin * (b - a), kTol);
  const Vec3 expected = organ.axis.points()[0] + cut.s * organ.axis.TangentAt(0);
  EXPECT_NEAR((cut.position - expected).norm(), 0.0, kTol);
  EXPECT_NEAR((cut.axis - organ.axis.TangentAt(0)).norm(), 0.0, kTol);
  EXPECT_NEAR(cut.diameter, 2 * (0.005 - 0.002 * cut.s / 0.5), kTol);
}

// A removal cut on the spur between the attachments a < b of two canes.
void ExpectRemoval(const Cut& cut, double a, double b) {
  EXPECT_EQ(cut.type, CutType::kRemoval);
  EXPECT_EQ(cut.organ, 0);
  EXPECT_EQ(cut.region, 4);
  EXPECT_NEAR(cut.s, 0.5 * (a + b), kTol);
  EXPECT_NEAR((cut.position - Vec3(0, 0, 0.5 * (a + b))).norm(), 0.0, kTol);
  EXPECT_NEAR(cut.valid_s0, a + 0.15 * (b - a), kTol);
  EXPECT_NEAR(cut.valid_s1, b - 0.15 * (b - a), kTol);
  EXPECT_NEAR((cut.axis - Vec3::UnitZ()).norm(), 0.0, kTol);
  EXPECT_NEAR(cut.diameter, 0.012, kTol);
}

TEST(SpurPruning, OneThinCaneGetsBaseBudCutKeepingOneNode) {
  RegionBuilder b;
  const int c = b.AddCane(0.01, kThin);
  const auto cuts = b.Prune();
  ASSERT_EQ(cuts.size(), 1u);
  ExpectCaneCut(cuts[0], b.graph(), c, CutType::kBaseBud, 0.03, 0.08);
  EXPECT_EQ(cuts[0].rule, "1 cane, < 7 mm: base-bud cut");
}

TEST(SpurPruning, OneThickCaneGetsSpurCutKeepingTwoNodes) {
  RegionBuilder b;
  const int c = b.AddCane(0.01, kThick);
  const auto cuts = b.Prune();
  ASSERT_EQ(cuts.size(), 1u);
  ExpectCaneCut(cuts[0], b.graph(), c, CutType::kSpur, 0.08, 0.14);
  EXPECT_EQ(cuts[0].rule, "1 cane, >= 7 mm: spur cut");
}

TEST(SpurPruning, ThicknessExactlyAtThresholdCountsAsThick) {
  for (int canes = 1; canes <= 3; ++canes) {
    RegionBuilder b;
    const int c = b.AddCane(0.01, 0.007);
    for (int k = 1; k < canes; ++k) b.AddCane(0.01 + 0.02 * k, kThin);
    const auto cuts = b.Prune();
    ASSERT_FALSE(cuts.empty());
    EXPECT_EQ(cuts[0].organ, c);
    EXPECT_NE(cuts[0].type, CutType::kBaseBud) << canes << " canes";
  }
  // Just below the threshold is thin.
  RegionBuilder b;
  b.AddCane(0.01, std::nextafter(0.007, 0.0));
  EXPECT_EQ(b.Prune()[0].type, CutType::kBaseBud);
}

TEST(SpurPruning, TwoCanesLowestThinThenOneCaneRuleOnNextThick) {
  RegionBuilder b;
  const int c0 = b.AddCane(0.01, kThin);
  const int c1 = b.AddCane(0.03, kThick, kNodes, -0.5);
  const auto cuts = b.Prune();
  ASSERT_EQ(cuts.size(), 2u);
  ExpectCaneCut(cuts[0], b.graph(), c0, CutType::kBaseBud, 0.03, 0.08);
  EXPECT_EQ(cuts[0].rule, "2 canes, lowest < 7 mm: base-bud cut");
  ExpectCaneCut(cuts[1], b.graph(), c1, CutType::kSpur, 0.08, 0.14);
  EXPECT_EQ(cuts[1].rule, "2 canes, lowest < 7 mm: base-bud cut; then 1 cane, >= 7 mm: spur cut");
}

TEST(SpurPruning, TwoCanesLowestThinThenOneCaneRuleOnNextThin) {
  RegionBuilder b;
  const int c0 = b.AddCane(0.01, kThin);
  const int c1 = b.AddCane(0.03, kThin, kNodes, -0.5);
  const auto cuts = b.Prune();
  ASSERT_EQ(cuts.size(), 2u);
  ExpectCaneCut(cuts[0], b.graph(), c0, CutType::kBaseBud, 0.03, 0.08);
  ExpectCaneCut(cuts[1], b.graph(), c1, CutType::kBaseBud, 0.03, 0.08);
  EXPECT_EQ(cuts[1].rule, "2 canes, lowest < 7 mm: base-bud cut; then 1 cane, < 7 mm: base-bud cut");
}

TEST(SpurPruning, TwoCanesLowestThickSpurCutAndRemovalAboveIt) {
  for (double upper : {kThin, kThick}) {
    RegionBuilder b;
    const int c0 = b.AddCane(0.01, kThick);
    b.AddCane(0.03, upper, kNodes, -0.5);
    const auto cuts = b.Prune();
    ASSERT_EQ(cuts.size(), 2u);
    ExpectCaneCut(cuts[0], b.graph(), c0, CutType::kSpur, 0.08, 0.14);
    EXPECT_EQ(cuts[0].rule, "2 canes, lowest >= 7 mm: spur cut");
    ExpectRemoval(cuts[1], 0.01, 0.03);
    EXPECT_EQ(cuts[1].rule, "2 canes, lowest >= 7 mm: remove the rest of the region");
  }
}

TEST(SpurPruning, ThreeCanesLowestThickReplacementCutAndRemoval) {
  RegionBuilder b;
  const int c0 = b.AddCane(0.01, kThick);
  b.AddCane(0.03, kThick, kNodes, -0.5);
  b.AddCane(0.05, kThin);
  const auto cuts = b.Prune();
  ASSERT_EQ(cuts.size(), 2u);
  ExpectCaneCut(cuts[0], b.graph(), c0, CutType::kReplacement, 0.08, 0.14);
  EXPECT_EQ(cuts[0].rule, "3 canes, lowest >= 7 mm: replacement cut");
  ExpectRemoval(cuts[1], 0.01, 0.03);
  EXPECT_EQ(cuts[1].rule, "3 canes, lowest >= 7 mm: remove the rest of the region");
}

TEST(SpurPruning, ThreeCanesLowestThinThenTwoCaneRuleWithThickSecond) {
  RegionBuilder b;
  const int c0 = b.AddCane(0.01, kThin);
  const int c1 = b.AddCane(0.03, kThick, kNodes, -0.5);
  b.AddCane(0.05, kThin);
  const auto cuts = b.Prune();
  ASSERT_EQ(cuts.size(), 3u);
  ExpectCaneCut(cuts[0], b.graph(), c0, CutType::kBaseBud, 0.03, 0.08);
  EXPECT_EQ(cuts[0].rule, "3 canes, lowest < 7 mm: base-bud cut");
  ExpectCaneCut(cuts[1], b.graph(), c1, CutType::kSpur, 0.08, 0.14);
  EXPECT_EQ(cuts[1].rule, "3 canes, lowest < 7 mm: base-bud cut; then 2 canes, lowest >= 7 mm: spur cut");
  // The removal sits between the kept (second) cane and the third.
  ExpectRemoval(cuts[2], 0.03, 0.05);
  EXPECT_EQ(
      cuts[2].rule,
      "3 canes, lowest < 7 mm: base-bud cut; then 2 canes, lowest >= 7 mm: remove the rest of the region");
}

TEST(SpurPruning, ThreeCanesLowestThinSecondThinThenOneCaneRule) {
  for (double top : {kThin, kThick}) {
    RegionBuilder b;
    const int c0 = b.AddCane(0.01, kThin);
    const int c1 = b.AddCane(0.03, kThin, kNodes, -0.5);
    const int c2 = b.AddCane(0.05, top);
    const auto cuts = b.Prune();
    ASSERT_EQ(cuts.size(), 3u);
    ExpectCaneCut(cuts[0], b.graph(), c0, CutType::kBaseBud, 0.03, 0.08);
    ExpectCaneCut(cuts[1], b.graph(), c1, CutType::kBaseBud, 0.03, 0.08);
    EXPECT_EQ(cuts[1].rule,
              "3 canes, lowest < 7 mm: base-bud cut; then 2 canes, lowest < 7 mm: base-bud cut");
    if (top == kThick) {
      ExpectCaneCut(cuts[2], b.graph(), c2, CutType::kSpur, 0.08, 0.14);
      EXPECT_EQ(cuts[2].rule,
                "3 canes, lowest < 7 mm: base-bud cut; then 2 canes, lowest < 7 mm: base-bud cut; "
                "then 1 cane, >= 7 mm: spur cut");
    } else {
      ExpectCaneCut(cuts[2], b.graph(), c2, CutType::kBaseBud, 0.03, 0.08);
      EXPECT_EQ(cuts[2].rule,
                "3 canes, lowest < 7 mm: base-bud cut; then 2 canes, lowest < 7 mm: base-bud cut; "
                "then 1 cane, < 7 mm: base-bud cut");
    }
  }
}

TEST(SpurPruning, MoreThanThreeCanesAreTreatedLikeThree) {
  {
    RegionBuilder b;
    const int c0 = b.AddCane(0.01, kThick);
    for (int k = 1; k < 4; ++k) b.AddCane(0.01 + 0.015 * k, kThick);
    const auto cuts = b.Prune();
    ASSERT_EQ(cuts.size(), 2u);
    ExpectCaneCut(cuts[0], b.graph(), c0, CutType::kReplacement, 0.08, 0.14);
    EXPECT_EQ(cuts[0].rule, "4 canes, lowest >= 7 mm: replacement cut");
    ExpectRemoval(cuts[1], 0.01, 0.025);
  }
  {
    // Thin lowest: base-bud cut, then the 3-cane rule on the rest.
    RegionBuilder b;
    const int c0 = b.AddCane(0.01, kThin);
    const int c1 = b.AddCane(0.025, kThick, kNodes, -0.5);
    b.AddCane(0.04, kThick);
    b.AddCane(0.055, kThick, kNodes, -0.5);
    const auto cuts = b.Prune();
    ASSERT_EQ(cuts.size(), 3u);
    ExpectCaneCut(cuts[0], b.graph(), c0, CutType::kBaseBud, 0.03, 0.08);
    ExpectCaneCut(cuts[1], b.graph(), c1, CutType::kReplacement, 0.08, 0.14);
    EXPECT_EQ(cuts[1].rule,
              "4 canes, lowest < 7 mm: base-bud cut; then 3 canes, lowest >= 7 mm: replacement cut");
    ExpectRemoval(cuts[2], 0.025, 0.04);
  }
}

TEST(SpurPruning, CaneWithoutANodeAboveTheKeptOnesGetsNoCut) {
  RegionBuilder b;
  b.AddCane(0.01, kThick, {0.03, 0.08});  // exactly spur_nodes nodes: nothing to shorten
  EXPECT_TRUE(b.Prune().empty());
  RegionBuilder thin;
  thin.AddCane(0.01, kThin, {0.03});
  EXPECT_TRUE(thin.Prune().empty());
}

TEST(SpurPruning, EmptyRegionGivesNoCuts) {
  RegionBuilder b;
  EXPECT_TRUE(b.Prune().empty());
}

TEST(SpurPruning, CutPlacedByArcLengthOnABentCane) {
  RegionBuilder b;
  const int c = b.AddBentCane(0.01, kThick);
  const auto cuts = b.Prune();
  ASSERT_EQ(cuts.size(), 1u);
  // s = 0.11 lies 0.01 m past the bend at 0.1 m.
  EXPECT_NEAR(cuts[0].s, 0.11, kTol);
  EXPECT_NEAR((cuts[0].position - Vec3(0.01, 0, 0.01 + 0.1)).norm(), 0.0, kTol);
  EXPECT_NEAR((cuts[0].axis - Vec3::UnitX()).norm(), 0.0, kTol);
  EXPECT_EQ(cuts[0].organ, c);
  // Radius 4 mm at the bend, 3 mm at the tip 0.3 m further.
  EXPECT_NEAR(cuts[0].diameter, 2 * (0.004 - 0.001 * 0.01 / 0.3), kTol);
}

TEST(SpurPruning, ParametersChangeNodesThresholdAndMargin) {
  SpurPruningParams p;
  p.thickness_threshold = 0.0065;
  p.spur_nodes = 3;
  p.base_bud_nodes = 2;
  p.interval_margin = 0.0;
  {
    RegionBuilder b;
    const int c = b.AddCane(0.01, 0.0066);  // thick for 6.5 mm, thin for 7 mm
    const auto cuts = b.Prune(p);
    ASSERT_EQ(cuts.size(), 1u);
    ExpectCaneCut(cuts[0], b.graph(), c, CutType::kSpur, 0.14, 0.21, 0.0);
    EXPECT_EQ(cuts[0].rule, "1 cane, >= 6.5 mm: spur cut");
  }
  {
    RegionBuilder b;
    const int c = b.AddCane(0.01, 0.0064);
    const auto cuts = b.Prune(p);
    ASSERT_EQ(cuts.size(), 1u);
    ExpectCaneCut(cuts[0], b.graph(), c, CutType::kBaseBud, 0.08, 0.14, 0.0);
  }
}

TEST(SpurPruning, RegionsNumberedFromZeroAcrossRegions) {
  RegionBuilder b;
  b.AddCane(0.01, kThick);
  b.AddCane(0.03, kThick, kNodes, -0.5);
  PlantGraph g = b.graph();
  GraphRegion r0;
  r0.id = 0;
  r0.base_organ = 0;
  r0.canes = {1};
  GraphRegion r1;
  r1.id = 1;
  r1.base_organ = 0;
  r1.canes = {1, 7};  // the second cane's id: spur, cane 1, its 5 nodes, cane 7
  ASSERT_EQ(g.organ(7).cls, SemanticClass::kCane);
  g.regions = {r0, r1};
  g.LinkChildren();
  const auto cuts = PruneSpurRegions(g, {});
  ASSERT_EQ(cuts.size(), 3u);
  for (size_t i = 0; i < cuts.size(); ++i) EXPECT_EQ(cuts[i].id, int(i));
  EXPECT_EQ(cuts[0].region, 0);
  EXPECT_EQ(cuts[1].region, 1);
  EXPECT_EQ(cuts[2].type, CutType::kRemoval);
}

TEST(SpurPruning, RemovalNeedsABaseOrgan) {
  RegionBuilder b;
  b.AddCane(0.01, kThick);
  b.AddCane(0.03, kThick, kNodes, -0.5);
  PlantGraph g = b.graph();
  GraphRegion r;
  r.id = 0;
  r.base_organ = -1;  // e.g. the pipeline did not find the spur
  r.canes = {1, 7};
  g.LinkChildren();
  const auto cuts = PruneSpurRegion(g, r, {});
  ASSERT_EQ(cuts.size(), 1u);
  EXPECT_EQ(cuts[0].type, CutType::kSpur);
}

TEST(SpurPruning, MeanBasalDiameterIsArcLengthWeighted) {
  GraphOrgan o;
  // 0.1 m at radius 5 mm -> 4 mm (linear), then 0.2 m at 4 mm -> 2 mm.
  o.axis = Polyline({Vec3(0, 0, 0), Vec3(0, 0, 0.1), Vec3(0.2, 0, 0.1)});
  o.radius = {0.005, 0.004, 0.002};
  EXPECT_NEAR(MeanBasalDiameter(o, 0.1), 2 * 0.0045, 1e-12);
  // Over 0.15 m: 0.1 m averaging 4.5 mm, 0.05 m from 4 mm to 3.5 mm.
  EXPECT_NEAR(MeanBasalDiameter(o, 0.15), 2 * (0.1 * 0.0045 + 0.05 * 0.00375) / 0.15, 1e-12);
  // A span longer than the organ averages the whole organ.
  EXPECT_NEAR(MeanBasalDiameter(o, 5.0), 2 * (0.1 * 0.0045 + 0.2 * 0.003) / 0.3, 1e-12);
}

TEST(SpurPruning, ValidateNamesTheField) {
  SpurPruningParams p;
  p.base_bud_nodes = 3;
  p.spur_nodes = 2;
  try {
    p.Validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "base_bud_nodes (3) must not exceed spur_nodes (2)");
  }
  SpurPruningParams q;
  q.thickness_threshold = -0.001;
  EXPECT_THROW(q.Validate(), InputError);
  try {
    q.Validate();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("thickness_threshold"), std::string::npos);
  }
  SpurPruningParams m;
  m.interval_margin = 0.5;
  EXPECT_THROW(m.Validate(), InputError);
}

TEST(SpurPruning, ConfigRejectsInconsistentRules) {
  try {
    LoadConfig<SpurPruningParams>("", {"base_bud_nodes=3"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("base_bud_nodes (3) must not exceed spur_nodes (2)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pb::agronomy
