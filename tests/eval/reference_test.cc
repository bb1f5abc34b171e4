// The reference run (`reference: ideal_sensors`): what the ideal twin of a
// config is, and, through the prunebench program, that summary.json's
// reference block is what a separate ideal-sensor run gives and that its
// deltas are the metric minus the reference.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/eval/run_prunebench.h"

#include "core/file_io.h"
#include "eval/experiment.h"
#include "eval/reference.h"
#include "sim/sensor_model.h"

namespace fs = std::filesystem;

namespace pb::eval {
namespace {

using cli_testing::CliResult;
using cli_testing::RunPrunebench;

// The realistic default, made small: one vine, three views per region.
constexpr const char* kSmallRealistic =
    "run scenes/experiments/default_realistic.yaml episodes=1 trajectory.views_per_region=3";
// The same overrides that IdealSensors applies, spelled as a user would.
constexpr const char* kIdealOverrides =
    " camera.depth.model=ideal segmentation.preset=perfect pose.preset=true reference=none";

ExperimentConfig Realistic() {
  return LoadConfig<ExperimentConfig>(
      std::string(PB_SOURCE_DIR) + "/scenes/experiments/default_realistic.yaml", {});
}

TEST(IdealSensors, KeepTheCameraGeometryAndDropEveryError) {
  const ExperimentConfig config = Realistic();
  ASSERT_EQ(config.episode.sensors.camera.depth.model, "stereo");
  ASSERT_NE(config.episode.sensors.segmentation.preset, "perfect");
  ASSERT_NE(config.episode.sensors.pose.preset, "true");
  const sim::SensorParams ideal = sim::IdealSensors(config.episode.sensors);
  const sim::CameraParams& c = config.episode.sensors.camera;
  EXPECT_EQ(ideal.camera.preset, c.preset);
  EXPECT_EQ(ideal.camera.width, c.width);
  EXPECT_EQ(ideal.camera.height, c.height);
  EXPECT_EQ(ideal.camera.hfov_deg, c.hfov_deg);
  EXPECT_EQ(ideal.camera.min_depth, c.min_depth);
  EXPECT_EQ(ideal.camera.max_depth, c.max_depth);
  EXPECT_EQ(ideal.camera.depth.model, "ideal");
  EXPECT_EQ(ideal.segmentation.preset, "perfect");
  EXPECT_EQ(ideal.pose.preset, "true");
  EXPECT_EQ(ideal.pose.hand_eye_trans_m, 0.0);
}

TEST(ReferenceConfig, ChangesOnlyTheSensors) {
  const ExperimentConfig config = Realistic();
  ASSERT_EQ(config.reference, "ideal_sensors");
  ExperimentConfig ref = ReferenceConfig(config);
  EXPECT_EQ(ref.reference, "none");
  EXPECT_NE(ToYaml(ref), ToYaml(config));
  // Put the sensors and the key back: nothing else may differ (plants,
  // seeds, trajectory, pipeline), or the delta would not be the sensors'.
  ref.episode.sensors = config.episode.sensors;
  ref.reference = config.reference;
  EXPECT_EQ(ToYaml(ref), ToYaml(config));
}

TEST(MetricDeltas, RunMinusReferenceNaNWhereUndefined) {
  const Metrics run = {{"cut_recall", 0.75}, {"cut_error_mm_median", 3.5}, {"cut_type_accuracy", std::nan("")},
                       {"truth_cuts", 12}};
  const Metrics ref = {{"cut_recall", 1.0}, {"cut_error_mm_median", 1.25}, {"cut_type_accuracy", 1.0},
                       {"truth_cuts", 12}, {"only_in_reference", 1.0}};
  const Metrics d = MetricDeltas(run, ref);
  ASSERT_EQ(d.size(), run.size());  // the run's keys, no more
  EXPECT_DOUBLE_EQ(d.at("cut_recall"), -0.25);
  EXPECT_DOUBLE_EQ(d.at("cut_error_mm_median"), 2.25);
  EXPECT_TRUE(std::isnan(d.at("cut_type_accuracy")));
  EXPECT_EQ(d.at("truth_cuts"), 0.0);
}

class ReferenceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pb_reference_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return Out(name);
  }
  fs::path dir_;
};

// Null stays null, numbers as numbers: one value of a metrics block.
double JsonNumber(const Json& v) { return v.is_null() ? std::nan("") : v.get<double>(); }

TEST_F(ReferenceCli, SummaryReportsDeltasToASeparateIdealRun) {
  const CliResult run = RunPrunebench(std::string(kSmallRealistic) + " --out " + Out("run"));
  ASSERT_EQ(run.code, 0) << run.output;
  // The progress lines say which run each episode belongs to.
  EXPECT_NE(run.output.find("[run 1/1] episode 0"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("[ideal_sensors 1/1] episode 0"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("delta vs ideal sensors:"), std::string::npos) << run.output;

  const Json summary = ReadJsonFile(Out("run") + "/summary.json");
  ASSERT_TRUE(summary.contains("reference")) << summary.dump(2);
  const Json& metrics = summary["metrics"];
  const Json& ref = summary["reference"];
  EXPECT_EQ(ref["kind"], "ideal_sensors");
  ASSERT_EQ(ref["metrics"].size(), metrics.size());
  ASSERT_EQ(ref["delta"].size(), metrics.size());
  for (const auto& [key, value] : metrics.items()) {
    SCOPED_TRACE(key);
    ASSERT_TRUE(ref["metrics"].contains(key));
    ASSERT_TRUE(ref["delta"].contains(key));
    const double m = JsonNumber(value), r = JsonNumber(ref["metrics"][key]);
    const double d = JsonNumber(ref["delta"][key]);
    if (std::isnan(m) || std::isnan(r)) {
      EXPECT_TRUE(ref["delta"][key].is_null());
    } else {
      EXPECT_EQ(d, m - r);  // exact: JSON numbers round-trip
    }
  }
  // Same plants in both runs, and the realistic sensors do cost something.
  EXPECT_EQ(ref["delta"]["truth_cuts"].get<double>(), 0.0);
  EXPECT_NE(ref["metrics"].dump(), metrics.dump());
  const std::string report = ReadTextFile(Out("run") + "/report.md");
  EXPECT_NE(report.find("| metric | this run | ideal sensors | delta |"), std::string::npos) << report;
  EXPECT_TRUE(fs::exists(Out("run") + "/figures/ideal_sensors/episode_0.png"));

  // A separate run with the sensors made ideal by hand gives the reference
  // metrics exactly (same seed, same plants, same poses).
  const CliResult ideal =
      RunPrunebench(std::string(kSmallRealistic) + kIdealOverrides + " --out " + Out("ideal"));
  ASSERT_EQ(ideal.code, 0) << ideal.output;
  const Json ideal_summary = ReadJsonFile(Out("ideal") + "/summary.json");
  EXPECT_EQ(ideal_summary["metrics"].dump(), ref["metrics"].dump());
  EXPECT_FALSE(ideal_summary.contains("reference"));

  // The block is additive: without it the run's own files are unchanged.
  const CliResult plain =
      RunPrunebench(std::string(kSmallRealistic) + " reference=none --out " + Out("plain"));
  ASSERT_EQ(plain.code, 0) << plain.output;
  const Json plain_summary = ReadJsonFile(Out("plain") + "/summary.json");
  EXPECT_FALSE(plain_summary.contains("reference"));
  EXPECT_EQ(plain_summary["metrics"].dump(), metrics.dump());
  EXPECT_EQ(ReadTextFile(Out("plain") + "/episodes.csv"), ReadTextFile(Out("run") + "/episodes.csv"));
  EXPECT_EQ(plain.output.find("[run "), std::string::npos) << plain.output;
}

TEST_F(ReferenceCli, AnIdealRunIsItsOwnReference) {
  const CliResult r = RunPrunebench(
      "run scenes/experiments/smoke.yaml episodes=1 trajectory.views_per_region=3 "
      "reference=ideal_sensors --out " + Out("run"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("[ideal_sensors "), std::string::npos) << r.output;  // not run twice
  EXPECT_NE(r.output.find("its own reference"), std::string::npos) << r.output;
  const Json summary = ReadJsonFile(Out("run") + "/summary.json");
  EXPECT_EQ(summary["reference"]["metrics"].dump(), summary["metrics"].dump());
  for (const auto& [key, d] : summary["reference"]["delta"].items()) {
    if (d.is_null()) continue;
    EXPECT_EQ(d.get<double>(), 0.0) << key;
  }
}

TEST_F(ReferenceCli, UnknownKindExits2NamingTheKey) {
  CliResult r = RunPrunebench("run scenes/experiments/smoke.yaml reference=ideal --out " + Out("a"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("reference = 'ideal'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ideal_sensors"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Out("a")));
  const std::string exp = Write("exp.yaml", "name: t\nepisodes: 1\nreference: perfect_sensors\n");
  r = RunPrunebench("run " + exp + " --out " + Out("b"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(exp + ":3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reference = 'perfect_sensors'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Out("b")));
}

// The nightly gate judges a run's own metrics; the reference block is a
// yardstick, not a baseline, whatever it holds.
TEST_F(ReferenceCli, CompareJudgesOnlyTheRunsOwnMetrics) {
  const std::string base = Write(
      "base.json",
      R"({"schema": "prunebench.summary/1", "metrics": {"cut_recall": 0.9, "cut_error_mm_median": 2.0}})");
  const std::string same_with_ref = Write("same.json", R"({"schema": "prunebench.summary/1",
      "metrics": {"cut_recall": 0.9, "cut_error_mm_median": 2.0},
      "reference": {"kind": "ideal_sensors", "metrics": {"cut_recall": 1.0, "cut_error_mm_median": null},
                    "delta": {"cut_recall": -0.1, "cut_error_mm_median": null}}})");
  CliResult r = RunPrunebench("compare " + base + " " + same_with_ref);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("no regression in 2 metrics"), std::string::npos) << r.output;
  r = RunPrunebench("compare " + same_with_ref + " " + base);
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string worse_with_ref = Write("worse.json", R"({"schema": "prunebench.summary/1",
      "metrics": {"cut_recall": 0.8, "cut_error_mm_median": 2.0},
      "reference": {"kind": "ideal_sensors", "metrics": {"cut_recall": 0.9, "cut_error_mm_median": 2.0},
                    "delta": {"cut_recall": -0.1, "cut_error_mm_median": 0.0}}})");
  r = RunPrunebench("compare " + base + " " + worse_with_ref);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("cut_recall"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace pb::eval
