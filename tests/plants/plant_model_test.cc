// plant.json reading and writing, the true plant graph, and the PLY/OBJ
// previews.
#include "plants/plant_model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.h"
#include "plants/grapevine.h"

namespace pb::plants {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("pb_plants_test_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

const PlantModel& Vine() {
  static const PlantModel vine = GrowGrapevine({}, {}, 7);
  return vine;
}

TEST(PlantModel, JsonFollowsTheDesignLayout) {
  const Json j = PlantToJson(Vine());
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"schema", "species", "seed", "params", "organs",
                                            "pruning_regions", "cuts", "trellis"}));
  EXPECT_EQ(j["schema"], "prunebench.plant/1");
  EXPECT_EQ(j["species"], "grapevine");
  EXPECT_EQ(j["seed"], 7);
  const Json& trunk = j["organs"][0];
  EXPECT_EQ(trunk["class"], "trunk");
  EXPECT_EQ(trunk["parent"], -1);
  EXPECT_EQ(trunk["skeleton"][0].size(), 4u);
  bool saw_node = false;
  for (const auto& o : j["organs"]) {
    if (o["class"] != "node") continue;
    saw_node = true;
    EXPECT_TRUE(o.contains("position") && o.contains("radius") && o.contains("bud_direction") &&
                o.contains("rank"));
    EXPECT_FALSE(o.contains("skeleton"));
  }
  EXPECT_TRUE(saw_node);
  const Json& region = j["pruning_regions"][0];
  const int base = region["organs"][0];
  EXPECT_EQ(j["organs"][size_t(base)]["class"], "spur");
  for (size_t k = 1; k < region["organs"].size(); ++k)
    EXPECT_EQ(j["organs"][region["organs"][k].get<size_t>()]["class"], "cane");
}

TEST(PlantModel, FileRoundTripAndClearErrors) {
  TempDir dir;
  const fs::path file = dir.path() / "plant.json";
  WriteFileAtomic(file, DumpJson(PlantToJson(Vine())));
  EXPECT_EQ(DumpJson(PlantToJson(ReadPlantJson(file))), DumpJson(PlantToJson(Vine())));

  const Json good = PlantToJson(Vine());
  const std::string where = file.string();
  auto read = [&](const Json& j) { return ErrorOf([&] { PlantFromJson(j, where); }); };

  Json j = good;
  j.erase("organs");
  EXPECT_EQ(read(j), where + ": missing field 'organs'");
  j = good;
  j["schema"] = "prunebench.plant/0";
  EXPECT_NE(read(j).find("field 'schema'"), std::string::npos);
  j = good;
  j["organs"][3]["class"] = "branch";
  EXPECT_EQ(read(j), where + ": organ 3: field 'class' = 'branch': not a plant organ class");
  j = good;
  j["organs"][2]["skeleton"][1] = Json::array({0, 0, 1});
  EXPECT_NE(read(j).find(where + ": organ 2: field 'skeleton' point 1"), std::string::npos);
  j = good;
  j["organs"][5]["parent"] = 100000;
  EXPECT_NE(read(j).find("organ 5: field 'parent' = 100000: no such organ"), std::string::npos);
  j = good;
  j["cuts"][0].erase("valid_s");
  EXPECT_EQ(read(j), where + ": cut 0: missing field 'valid_s'");
  j = good;
  j["pruning_regions"][0]["organs"] = Json::array();
  EXPECT_NE(read(j).find("pruning region 0: field 'organs'"), std::string::npos);

  EXPECT_NE(ErrorOf([&] { ReadPlantJson(dir.path() / "missing.json"); }).find("missing.json"),
            std::string::npos);
  WriteFileAtomic(dir.path() / "broken.json", "{\"schema\": ");
  EXPECT_NE(ErrorOf([&] { ReadPlantJson(dir.path() / "broken.json"); }).find("not valid JSON"),
            std::string::npos);
}

TEST(PlantModel, GraphCarriesAxesRadiiNodesAndThickness) {
  const PlantModel& vine = Vine();
  const auto graph = ToPlantGraph(vine, 0.15);
  ASSERT_EQ(graph.organs.size(), vine.organs.size());
  ASSERT_EQ(graph.regions.size(), vine.regions.size());
  for (const auto& o : vine.organs) {
    const auto& g = graph.organ(o.id);
    EXPECT_EQ(g.cls, o.cls);
    EXPECT_EQ(g.parent, o.parent);
    if (o.cls == SemanticClass::kNode) {
      EXPECT_EQ(g.position, o.position);
      EXPECT_TRUE(g.axis.empty());
      continue;
    }
    ASSERT_EQ(g.axis.points().size(), o.skeleton.size());
    EXPECT_EQ(g.radius.back(), o.skeleton.back()[3]);
    if (o.cls == SemanticClass::kCane) {
      EXPECT_DOUBLE_EQ(g.diameter, agronomy::MeanBasalDiameter(g, 0.15));
      EXPECT_GE(graph.ChildrenOfClass(o.id, SemanticClass::kNode).size(), 4u);
    }
  }
  // The rules on the graph reproduce the stored truth.
  EXPECT_EQ(agronomy::CutsToJson(agronomy::PruneSpurRegions(graph, {})), agronomy::CutsToJson(vine.cuts));
}

TEST(PlantModel, PlyAndObjAreDeterministicAndWellFormed) {
  TempDir dir;
  WritePlantPly(dir.path() / "a.ply", Vine());
  WritePlantPly(dir.path() / "b.ply", Vine());
  const std::string ply = ReadTextFile(dir.path() / "a.ply");
  EXPECT_EQ(ply, ReadTextFile(dir.path() / "b.ply"));
  std::istringstream in(ply);
  std::string line;
  size_t declared = 0;
  while (std::getline(in, line) && line != "end_header")
    if (line.rfind("element vertex ", 0) == 0) declared = std::stoul(line.substr(15));
  ASSERT_GT(declared, 1000u);
  size_t rows = 0, node_rows = 0;
  const auto node_color = ClassColor(SemanticClass::kNode);
  while (std::getline(in, line)) {
    std::istringstream row(line);
    double x, y, z, nx, ny, nz;
    int r, g, b, cls, organ;
    ASSERT_TRUE(row >> x >> y >> z >> nx >> ny >> nz >> r >> g >> b >> cls >> organ) << line;
    const auto color = ClassColor(FromId(uint8_t(cls)));
    EXPECT_EQ(r, color[0]);
    EXPECT_EQ(g, color[1]);
    EXPECT_EQ(b, color[2]);
    ASSERT_LT(size_t(organ), Vine().organs.size());
    EXPECT_EQ(cls, ToId(Vine().organs[size_t(organ)].cls));
    node_rows += color == node_color;
    ++rows;
  }
  EXPECT_EQ(rows, declared);
  EXPECT_GT(node_rows, 0u);

  WritePlantObj(dir.path() / "a.obj", Vine());
  WritePlantObj(dir.path() / "b.obj", Vine());
  const std::string obj = ReadTextFile(dir.path() / "a.obj");
  EXPECT_EQ(obj, ReadTextFile(dir.path() / "b.obj"));
  std::istringstream objin(obj);
  size_t vertices = 0, groups = 0, max_index = 0;
  while (std::getline(objin, line)) {
    if (line.rfind("v ", 0) == 0) ++vertices;
    if (line.rfind("g organ_", 0) == 0) ++groups;
    if (line.rfind("f ", 0) == 0) {
      std::istringstream f(line.substr(2));
      size_t a;
      while (f >> a) max_index = std::max(max_index, a);
    }
  }
  EXPECT_EQ(groups, Vine().organs.size());
  EXPECT_EQ(max_index, vertices);
  EXPECT_NE(obj.find("g organ_0_trunk\n"), std::string::npos);
  EXPECT_NE(obj.find("g organ_1_cordon\n"), std::string::npos);
  // Tubes: rings of 8 vertices per skeleton point plus two cap centres;
  // node spheres: two poles and 5 rings of 8.
  size_t expected = 0;
  for (const auto& o : Vine().organs) expected += o.skeleton.empty() ? 2 + 5 * 8 : 8 * o.skeleton.size() + 2;
  EXPECT_EQ(vertices, expected);
}

// Wood ages, dry/broken/wound flags, basal buds and bud orientations, and the
// trellis: written only when set, read back strictly.
TEST(PlantModel, AttributesAndTrellisRoundTripAndAreChecked) {
  GrapevineParams p;
  p.ApplyPreset("field_cane_pruned");
  const PlantModel vine = GrowGrapevine(p, {}, 11);
  const Json j = PlantToJson(vine);
  bool basal = false, wound = false, age = false;
  for (const auto& o : j["organs"]) {
    basal |= o.contains("basal");
    wound |= o.contains("wound");
    age |= o.contains("wood_age");
    if (o["class"] == "node") { EXPECT_TRUE(o.contains("bud")) << o.dump(); }
    if (o.contains("basal")) { EXPECT_EQ(o["rank"], 0); }
  }
  EXPECT_TRUE(basal && wound && age);
  ASSERT_TRUE(j.contains("trellis"));
  EXPECT_EQ(j["trellis"]["wires"].size(), 1 + 2 * p.catch_wire_heights.size());
  const PlantModel back = PlantFromJson(j, "mem");
  ASSERT_TRUE(back.trellis.has_value());
  EXPECT_EQ(DumpJson(PlantToJson(back)), DumpJson(j));

  const std::string where = "plant.json";
  auto read = [&](const Json& doc) { return ErrorOf([&] { PlantFromJson(doc, where); }); };
  size_t node = 0;
  while (j["organs"][node]["class"] != "node") ++node;
  Json bad = j;
  bad["organs"][node]["bud"] = "north";
  EXPECT_NE(read(bad).find("field 'bud' = 'north': expected up, down, side or flower"), std::string::npos) << read(bad);
  bad = j;
  bad["organs"][0]["wood_age"] = -1;
  EXPECT_NE(read(bad).find("organ 0: field 'wood_age' must not be negative"), std::string::npos);
  bad = j;
  bad["trellis"]["wires"][0].erase("z");
  EXPECT_EQ(read(bad), where + ": trellis wire 0: missing field 'z'");
  bad = j;
  bad["trellis"]["vines_per_post"] = 0;
  EXPECT_NE(read(bad).find("vines_per_post"), std::string::npos);
  // Without a trellis (older files, hand-made plants) there is none.
  bad = j;
  bad.erase("trellis");
  EXPECT_FALSE(PlantFromJson(bad, where).trellis.has_value());
}

TEST(PlantModel, TranslatedMovesEverythingButNotTheRowDirection) {
  const PlantModel& vine = Vine();
  const Vec3 d(1.5, -2.2, 0.1);
  const PlantModel moved = Translated(vine, d);
  for (size_t i = 0; i < vine.organs.size(); ++i) {
    const Organ &a = vine.organs[i], &b = moved.organs[i];
    for (size_t k = 0; k < a.skeleton.size(); ++k)
      EXPECT_LT((b.skeleton[k].head<3>() - a.skeleton[k].head<3>() - d).norm(), 1e-12);
    if (a.skeleton.empty()) { EXPECT_LT((b.position - a.position - d).norm(), 1e-12); }
  }
  for (size_t i = 0; i < vine.cuts.size(); ++i)
    EXPECT_LT((moved.cuts[i].position - vine.cuts[i].position - d).norm(), 1e-12);
  ASSERT_TRUE(moved.trellis.has_value());
  EXPECT_DOUBLE_EQ(moved.trellis->wires[0].y, vine.trellis->wires[0].y + d.y());
  EXPECT_DOUBLE_EQ(moved.trellis->wires[0].z, vine.trellis->wires[0].z + d.z());
}

TEST(PlantModel, PostsStandBetweenVinesEveryFewVines) {
  Trellis t;
  t.vine_spacing = 1.5;
  t.vines_per_post = 3;
  EXPECT_EQ(PostPositions(t, -5, 5), (std::vector<double>{-3.75, 0.75}));
  t.vines_per_post = 1;
  EXPECT_EQ(PostPositions(t, -1, 1), (std::vector<double>{-0.75, 0.75}));
  EXPECT_TRUE(PostPositions(t, 1, -1).empty());
}

}  // namespace
}  // namespace pb::plants
