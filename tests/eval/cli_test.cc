// Black-box tests of the prunebench program: exit codes, messages, outputs.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "tests/eval/run_prunebench.h"

#include "core/file_io.h"

namespace fs = std::filesystem;

namespace {

using Result = pb::cli_testing::CliResult;

Result RunCli(const std::string& args) { return pb::cli_testing::RunPrunebench(args); }

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pb_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(Cli, HelpAndVersion) {
  EXPECT_EQ(RunCli("--help").code, 0);
  const Result v = RunCli("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.output.find("prunebench 0.1.0"), std::string::npos) << v.output;
  EXPECT_EQ(RunCli("").code, 2);
  EXPECT_EQ(RunCli("frobnicate").code, 2);
}

TEST_F(Cli, UnknownKeyInExperimentFile) {
  const std::string exp = Write("exp.yaml", "name: t\nepisodes: 1\ntrajectory:\n  view_per_region: 3\n");
  const Result r = RunCli("run " + exp + " --out " + Out("run"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(exp + ":4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'trajectory.views_per_region'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Out("run")));
  EXPECT_FALSE(fs::exists(Out("run.partial")));
}

TEST_F(Cli, MalformedYamlNamesLine) {
  const std::string exp = Write("bad.yaml", "name: t\nepisodes: [1\n");
  const Result r = RunCli("run " + exp + " --out " + Out("run"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(exp + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("malformed YAML"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Out("run")));
}

TEST_F(Cli, MissingExperimentFile) {
  const Result r = RunCli("run /nonexistent/experiment.yaml --out " + Out("run"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/nonexistent/experiment.yaml: file not found"), std::string::npos) << r.output;
}

TEST_F(Cli, OutOfRangeAndUnknownOverride) {
  Result r = RunCli("run scenes/experiments/smoke.yaml trajectory.distance=-1 --out " + Out("run"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("trajectory.distance = -1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("out of range"), std::string::npos) << r.output;
  r = RunCli("run scenes/experiments/smoke.yaml camera.widht=320 --out " + Out("run"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("did you mean 'camera.width'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Out("run")));
}

// The rules live in one block (rules.spur, rules.cane, rules.deleafing);
// the old spellings, in a file or on the command line and in every
// command, are refused with the key's new place.
TEST_F(Cli, OldRuleKeysNameTheirNewPlace) {
  const std::string exp = Write("old.yaml", "name: t\nepisodes: 1\nrules:\n  thickness_threshold: 0.006\n");
  Result r = RunCli("run " + exp + " --out " + Out("run"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(exp + ":4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'rules.spur.thickness_threshold'"), std::string::npos) << r.output;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run scenes/experiments/smoke.yaml rules.spur_nodes=3", "rules.spur.spur_nodes"},
      {"run scenes/experiments/pepper_lab.yaml deleafing.policy=all", "rules.deleafing.policy"},
      {"run scenes/experiments/smoke.yaml plant.cane_rules.thickness_min=0.006", "rules.cane.thickness_min"},
      {"render scenes/vine_row.yaml rules.base_bud_nodes=1", "rules.spur.base_bud_nodes"},
      {"grow grapevine cane_rules.eps_distance=0.004", "rules.cane.eps_distance"},
      {"grow pepper deleafing.k=2", "rules.deleafing.k"},
      {"pipeline scenes rules.thickness_threshold=0.006", "rules.spur.thickness_threshold"},
  };
  for (const auto& [command, suggestion] : cases) {
    r = RunCli(command + " --out " + Out("out"));
    EXPECT_EQ(r.code, 2) << command << "\n" << r.output;
    EXPECT_NE(r.output.find("did you mean '" + suggestion + "'"), std::string::npos) << command << "\n" << r.output;
    EXPECT_FALSE(fs::exists(Out("out"))) << command;
  }
  // The new keys are accepted and mean the same in grow as in run.
  r = RunCli("grow grapevine rules.spur.spur_nodes=3 rules.thickness_span=0.1 --out " + Out("g"));
  ASSERT_EQ(r.code, 0) << r.output;
  const pb::Json plant = pb::ReadJsonFile(Out("g") + "/plant.json");
  EXPECT_EQ(plant["params"]["rules"]["spur"]["spur_nodes"], 3);
  EXPECT_EQ(plant["params"]["rules"]["thickness_span"], 0.1);
}

TEST_F(Cli, CompareAndEvalRejectMalformedJson) {
  const std::string bad = Write("bad.json", "{\"schema\": \"prunebench.summary/1\", \"metrics\": {\n");
  const std::string good =
      Write("good.json", "{\"schema\": \"prunebench.summary/1\", \"metrics\": {\"cut_recall\": 0.9}}");
  Result r = RunCli("compare " + good + " " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(bad + ":2: not valid JSON"), std::string::npos) << r.output;
  r = RunCli("eval --truth " + bad + " --pred " + good);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("not valid JSON"), std::string::npos) << r.output;
  r = RunCli("compare " + good + " " + Write("notsummary.json", "[1, 2]"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("not a prunebench summary"), std::string::npos) << r.output;
}

TEST_F(Cli, CompareExitCodes) {
  const std::string base =
      Write("base.json", "{\"schema\": \"prunebench.summary/1\", \"metrics\": {\"cut_recall\": 0.95, \"cut_error_mm_median\": 2.0}}");
  const std::string worse =
      Write("worse.json", "{\"schema\": \"prunebench.summary/1\", \"metrics\": {\"cut_recall\": 0.90, \"cut_error_mm_median\": 2.0}}");
  EXPECT_EQ(RunCli("compare " + base + " " + base).code, 0);
  const Result r = RunCli("compare " + base + " " + worse);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("regressed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cut_recall"), std::string::npos) << r.output;
  const std::string tol = Write("tol.yaml", "metrics:\n  cut_recall: {abs: 0.1}\n");
  EXPECT_EQ(RunCli("compare " + base + " " + worse + " --tolerances " + tol).code, 0);
  const std::string bad_tol = Write("badtol.yaml", "rates: {absolute: 0.1}\n");
  const Result t = RunCli("compare " + base + " " + worse + " --tolerances " + bad_tol);
  EXPECT_EQ(t.code, 2);
  EXPECT_NE(t.output.find("did you mean 'rates.abs'"), std::string::npos) << t.output;
}

TEST_F(Cli, GrowIsDeterministicAndValidates) {
  ASSERT_EQ(RunCli("grow grapevine --seed 4 --out " + Out("a")).code, 0);
  ASSERT_EQ(RunCli("grow grapevine --seed 4 --out " + Out("b")).code, 0);
  ASSERT_EQ(RunCli("grow grapevine --seed 5 --out " + Out("c")).code, 0);
  const std::string a = pb::ReadTextFile(Out("a") + "/plant.json");
  EXPECT_EQ(a, pb::ReadTextFile(Out("b") + "/plant.json"));
  EXPECT_NE(a, pb::ReadTextFile(Out("c") + "/plant.json"));
  EXPECT_TRUE(fs::exists(Out("a") + "/plant.ply"));
  EXPECT_TRUE(fs::exists(Out("a") + "/plant.obj"));
  const Result r = RunCli("grow grapevine --seed 4 cane_length_min=0.9 --out " + Out("d"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("cane_length_min"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Out("d")));
  // The written truth scores perfectly against its own cuts.
  const pb::Json cuts = pb::ReadJsonFile(Out("a") + "/plant.json")["cuts"];
  const std::string pred = Write("pred.json", cuts.dump());
  const Result e = RunCli("eval --truth " + Out("a") + "/plant.json --pred " + pred);
  EXPECT_EQ(e.code, 0) << e.output;
  const pb::Json m = pb::ParseJson(e.output, "eval output")["metrics"];
  EXPECT_DOUBLE_EQ(m["cut_recall"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(m["cut_precision"].get<double>(), 1.0);
}

}  // namespace

namespace {

TEST_F(Cli, GrowPresetsWritePreviewAndBadPresetsExit2) {
  const Result ok = RunCli("grow grapevine --seed 2 preset=field_cane_pruned --out " + Out("p"));
  ASSERT_EQ(ok.code, 0) << ok.output;
  EXPECT_TRUE(fs::exists(Out("p") + "/preview.png"));
  const pb::Json params = pb::ReadJsonFile(Out("p") + "/plant.json")["params"]["grapevine"];
  EXPECT_EQ(params["preset"], "field_cane_pruned");
  EXPECT_EQ(params["training"], "cane_pruned");
  const Result bad = RunCli("grow grapevine --seed 2 preset=huge --out " + Out("q"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("preset = 'huge': unknown preset"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(Out("q")));
  // A preset's field overridden out of its bounds names the key.
  const Result tight = RunCli("grow grapevine --seed 2 preset=vinum_potted cordon_arm_length=0.5 --out " + Out("r"));
  EXPECT_EQ(tight.code, 2);
  EXPECT_NE(tight.output.find("cordon_arm_length"), std::string::npos) << tight.output;
}

}  // namespace

namespace {

TEST_F(Cli, GrowPepperWritesItsFilesDeterministicallyAndValidates) {
  const Result a = RunCli("grow pepper --seed 3 preset=greenhouse --out " + Out("pa"));
  ASSERT_EQ(a.code, 0) << a.output;
  ASSERT_EQ(RunCli("grow pepper --seed 3 preset=greenhouse --out " + Out("pb")).code, 0);
  ASSERT_EQ(RunCli("grow pepper --seed 4 preset=greenhouse --out " + Out("pc")).code, 0);
  for (const char* f : {"plant.json", "plant.ply", "plant.obj", "preview.png"})
    EXPECT_TRUE(fs::exists(Out("pa") + "/" + f)) << f;
  const std::string json = pb::ReadTextFile(Out("pa") + "/plant.json");
  EXPECT_EQ(json, pb::ReadTextFile(Out("pb") + "/plant.json"));
  EXPECT_NE(json, pb::ReadTextFile(Out("pc") + "/plant.json"));
  const pb::Json plant = pb::ParseJson(json, "plant.json");
  EXPECT_EQ(plant["species"], "pepper");
  EXPECT_EQ(plant["params"]["pepper"]["preset"], "greenhouse");
  EXPECT_EQ(plant["params"]["rules"]["deleafing"]["policy"], "all");
  EXPECT_TRUE(plant.contains("pot"));
  // Rules and generator keys from the command line land in plant.json.
  const Result k = RunCli("grow pepper --seed 3 rules.deleafing.policy=lowest_k rules.deleafing.k=2 leaf_aspect=0.5 --out " +
                          Out("pk"));
  ASSERT_EQ(k.code, 0) << k.output;
  const pb::Json two = pb::ReadJsonFile(Out("pk") + "/plant.json");
  EXPECT_EQ(two["cuts"].size(), 2u);
  EXPECT_EQ(two["params"]["pepper"]["leaf_aspect"], 0.5);
  // Invalid parameters exit 2 naming the parameter, and write nothing.
  for (const std::string bad : {"leaf_length_min=0.5", "leaf_length_min=0.2 leaf_length_max=0.1",
                                "preset=jungle", "rules.deleafing.policy=most", "growth_stage=2"}) {
    const std::string key = bad.substr(0, bad.find('='));
    const Result r = RunCli("grow pepper --seed 3 " + bad + " --out " + Out("bad"));
    EXPECT_EQ(r.code, 2) << bad << "\n" << r.output;
    EXPECT_NE(r.output.find(key), std::string::npos) << bad << "\n" << r.output;
    EXPECT_FALSE(fs::exists(Out("bad"))) << bad;
  }
}

}  // namespace

namespace {

// `prunebench reach` (issue 12): reach.json and reach.png for a grown
// plant's cuts (and proposed cuts), the same twice, bad arm.* values exit 2
// naming the key and write nothing.
TEST_F(Cli, ReachWritesVerdictsAndRejectsBadArmKeys) {
  ASSERT_EQ(RunCli("grow grapevine --seed 4 preset=vinum_potted --out " + Out("rv")).code, 0);
  const std::string plant = Out("rv") + "/plant.json";
  const pb::Json cuts = pb::ReadJsonFile(plant)["cuts"];
  const std::string pred = Write("reach_pred.json", cuts.dump());
  const Result a = RunCli("reach --truth " + plant + " --pred " + pred + " --out " + Out("ra"));
  ASSERT_EQ(a.code, 0) << a.output;
  const Result b = RunCli("reach --truth " + plant + " --pred " + pred + " --out " + Out("rb"));
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_EQ(pb::ReadTextFile(Out("ra") + "/reach.json"), pb::ReadTextFile(Out("rb") + "/reach.json"));
  EXPECT_TRUE(fs::exists(Out("ra") + "/reach.png"));
  const pb::Json j = pb::ReadJsonFile(Out("ra") + "/reach.json");
  ASSERT_EQ(j["truth_cuts"].size(), cuts.size());
  ASSERT_EQ(j["proposed_cuts"].size(), cuts.size());
  for (const auto& c : j["truth_cuts"]) {
    const pb::Json& r = c["reach"];
    EXPECT_EQ(r["reachable"].get<bool>(), r["reason"].get<std::string>().empty());
    EXPECT_GE(r["index"].get<double>(), 0.0);
    EXPECT_LE(r["index"].get<double>(), 1.0);
  }
  EXPECT_TRUE(j["metrics"].contains("truth_reachable_rate"));
  // Proposed cuts at the true positions are the true cuts: the same verdicts.
  EXPECT_DOUBLE_EQ(j["metrics"]["truth_reachable_rate"].get<double>(),
                   j["metrics"]["proposed_reachable_rate"].get<double>());

  for (const std::string bad : {"arm.tilt_deg=90", "arm.model=ur10", "arm.placement=orbit", "arm.opening_m=-1"}) {
    const Result r = RunCli("reach --truth " + plant + " " + bad + " --out " + Out("rbad"));
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find(bad.substr(0, bad.find('='))), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(Out("rbad")));
  }
  const Result run = RunCli("run scenes/experiments/smoke.yaml arm.clearance_m=0.5 --out " + Out("rrun"));
  EXPECT_EQ(run.code, 2) << run.output;
  EXPECT_NE(run.output.find("arm.clearance_m"), std::string::npos) << run.output;
}

}  // namespace
