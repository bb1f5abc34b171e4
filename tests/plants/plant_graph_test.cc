// The plant graph helpers and the "cuts" format of plant.json / cuts.json.
#include "plants/agronomy/plant_graph.h"

#include <gtest/gtest.h>

#include <functional>

#include "core/error.h"

namespace pb::agronomy {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

Cut SampleCut() {
  Cut c;
  c.id = 3;
  c.type = CutType::kReplacement;
  c.organ = 12;
  c.region = 2;
  c.position = Vec3(0.1, -0.2, 1.0000000000000002);
  c.axis = Vec3(0, 0.6, 0.8);
  c.diameter = 0.0081;
  c.s = 0.1125;
  c.valid_s0 = 0.094;
  c.valid_s1 = 0.131;
  c.rule = "3 canes, lowest >= 7 mm: replacement cut";
  return c;
}

TEST(PlantGraph, ChildrenOfClassSortedByAttachS) {
  PlantGraph g;
  auto add = [&](SemanticClass cls, int parent, double s) {
    GraphOrgan o;
    o.id = int(g.organs.size());
    o.cls = cls;
    o.parent = parent;
    o.attach_s = s;
    g.organs.push_back(o);
    return o.id;
  };
  const int cane = add(SemanticClass::kCane, -1, 0);
  const int n_hi = add(SemanticClass::kNode, cane, 0.2);
  const int n_lo = add(SemanticClass::kNode, cane, 0.05);
  add(SemanticClass::kLeaf, cane, 0.01);
  const int n_mid = add(SemanticClass::kNode, cane, 0.1);
  g.LinkChildren();
  EXPECT_EQ(g.ChildrenOfClass(cane, SemanticClass::kNode), (std::vector<int>{n_lo, n_mid, n_hi}));
  EXPECT_EQ(g.organ(cane).children.size(), 4u);
  EXPECT_EQ(g.organ(cane).children.front(), 3);  // the leaf at 0.01 comes first
  EXPECT_TRUE(g.ChildrenOfClass(n_lo, SemanticClass::kNode).empty());
}

TEST(PlantGraph, CutTypeNames) {
  for (auto t :
       {CutType::kBaseBud, CutType::kSpur, CutType::kReplacement, CutType::kRemoval, CutType::kPetiole})
    EXPECT_EQ(CutTypeFromName(CutTypeName(t)), t);
  EXPECT_EQ(CutTypeName(CutType::kBaseBud), "base_bud");
  EXPECT_EQ(CutTypeName(CutType::kRemoval), "removal");
  EXPECT_FALSE(CutTypeFromName("base-bud").has_value());
}

TEST(PlantGraph, CutJsonHasTheDesignFieldsAndRoundTrips) {
  const Cut c = SampleCut();
  const Json j = CutToJson(c);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"id", "type", "organ", "region", "position", "axis", "diameter",
                                            "s", "valid_s", "rule"}));
  EXPECT_EQ(j["type"], "replacement");
  EXPECT_EQ(j["valid_s"], Json::array({0.094, 0.131}));
  const Cut back = CutFromJson(ParseJson(DumpJson(j), "mem"), "mem");
  EXPECT_EQ(DumpJson(CutToJson(back)), DumpJson(j));
  EXPECT_EQ(back.position, c.position);  // doubles survive exactly
}

TEST(PlantGraph, PepperCutsCarryRankAndLowest) {
  Cut c = SampleCut();
  c.type = CutType::kPetiole;
  c.rank = 1;
  c.lowest = true;
  const Json j = CutToJson(c);
  EXPECT_EQ(j["rank"], 1);
  EXPECT_EQ(j["lowest"], true);
  const Cut back = CutFromJson(j, "mem");
  EXPECT_EQ(back.rank, 1);
  EXPECT_TRUE(back.lowest);
}

TEST(PlantGraph, CutFromJsonNamesTheMissingOrBadField) {
  Json cuts = CutsToJson({SampleCut(), SampleCut()});
  cuts[1].erase("position");
  EXPECT_EQ(ErrorOf([&] { CutsFromJson(cuts, "truth/plant.json"); }),
            "truth/plant.json: cut 1: missing field 'position'");

  Json bad_type = CutToJson(SampleCut());
  bad_type["type"] = "prune";
  EXPECT_NE(ErrorOf([&] { CutFromJson(bad_type, "f: cut 0"); }).find("f: cut 0: field 'type' = 'prune'"),
            std::string::npos);

  Json bad_axis = CutToJson(SampleCut());
  bad_axis["axis"] = Json::array({1, 2});
  EXPECT_NE(ErrorOf([&] { CutFromJson(bad_axis, "f"); }).find("field 'axis' must be [x, y, z]"),
            std::string::npos);

  Json bad_interval = CutToJson(SampleCut());
  bad_interval["valid_s"] = Json::array({0.2, 0.1});
  EXPECT_NE(ErrorOf([&] { CutFromJson(bad_interval, "f"); }).find("field 'valid_s'"), std::string::npos);

  Json bad_number = CutToJson(SampleCut());
  bad_number["diameter"] = "thick";
  EXPECT_NE(ErrorOf([&] { CutFromJson(bad_number, "f"); }).find("field 'diameter' must be a finite number"),
            std::string::npos);

  EXPECT_NE(ErrorOf([&] { CutsFromJson(Json::object(), "f"); }).find("expected an array"), std::string::npos);
}

}  // namespace
}  // namespace pb::agronomy
