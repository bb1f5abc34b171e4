// The whole path once: grow -> render -> pipeline -> score, as `prunebench
// run` does it. With ideal sensors and true poses, cuts must be near perfect.
#include <gtest/gtest.h>

#include "eval/experiment.h"
#include "eval/report.h"

namespace pb::eval {
namespace {

ExperimentConfig SmallConfig(uint64_t seed) {
  return LoadConfig<ExperimentConfig>(std::string(PB_SOURCE_DIR) + "/scenes/experiments/smoke.yaml",
                                      {"seed=" + std::to_string(seed)});
}

TEST(EndToEnd, IdealSensorsGiveNearPerfectCuts) {
  const ExperimentConfig config = SmallConfig(11);
  const ExperimentResult r = RunExperiment(config, "", nullptr);
  const Metrics& m = r.metrics;
  EXPECT_GE(m.at("cut_precision"), 0.95);
  EXPECT_GE(m.at("cut_recall"), 0.95);
  EXPECT_LE(m.at("cut_error_mm_median"), 3.0);
  EXPECT_GE(m.at("cut_type_accuracy"), 0.95);
  EXPECT_GT(m.at("truth_cuts"), 10);
}

TEST(EndToEnd, SameSeedSameBytesOtherSeedOtherPlants) {
  const ExperimentConfig config = SmallConfig(3);
  const ExperimentResult a = RunExperiment(config, "", nullptr);
  const ExperimentResult b = RunExperiment(config, "", nullptr);
  EXPECT_EQ(EpisodesCsv(config, a), EpisodesCsv(config, b));
  EXPECT_EQ(SummaryJson(config, a)["metrics"].dump(), SummaryJson(config, b)["metrics"].dump());
  const ExperimentConfig other = SmallConfig(4);
  const ExperimentResult c = RunExperiment(other, "", nullptr);
  EXPECT_NE(a.episodes[0].plant_seed, c.episodes[0].plant_seed);
  EXPECT_NE(EpisodesCsv(config, a), EpisodesCsv(other, c));
}

// The MuJoCo renderer as the source of the frames instead of Embree: the
// same pipeline on an independent rendering of the same scenes proposes the
// same cuts to within a millimetre (a check on both renderers and on the
// pipeline's dependence on one of them).
TEST(EndToEnd, MujocoFramesGiveTheSameCuts) {
  const ExperimentConfig embree = SmallConfig(11);
  ExperimentConfig mujoco = embree;
  mujoco.episode.sensors.renderer.engine = "mujoco";
  const ExperimentResult e = RunExperiment(embree, "", nullptr);
  const ExperimentResult m = RunExperiment(mujoco, "", nullptr);
  EXPECT_EQ(m.metrics.at("truth_cuts"), e.metrics.at("truth_cuts"));
  EXPECT_GE(m.metrics.at("cut_precision"), 0.95);
  EXPECT_GE(m.metrics.at("cut_recall"), 0.95);
  EXPECT_GE(m.metrics.at("cut_type_accuracy"), 0.95);
  EXPECT_NEAR(m.metrics.at("cut_error_mm_median"), e.metrics.at("cut_error_mm_median"), 1.0);
  RecordProperty("mujoco_cut_error_mm_median", std::to_string(m.metrics.at("cut_error_mm_median")));
  RecordProperty("embree_cut_error_mm_median", std::to_string(e.metrics.at("cut_error_mm_median")));
}

// Issue 4's acceptance: the pepper paper's task with ideal sensors. The
// lowest petiole's proposed cut lies within 10 mm of the true one in at
// least 90 % of the episodes (10 plants here; the experiment file runs 20).
TEST(EndToEnd, PepperLabFindsTheLowestPetiole) {
  const ExperimentConfig config = LoadConfig<ExperimentConfig>(
      std::string(PB_SOURCE_DIR) + "/scenes/experiments/pepper_lab.yaml", {"episodes=10"});
  const ExperimentResult r = RunExperiment(config, "", nullptr);
  const Metrics& m = r.metrics;
  EXPECT_GE(m.at("lowest_cut_identified_rate"), 0.9);
  EXPECT_GE(m.at("lowest_cut_found_rate"), 0.9);
  EXPECT_EQ(m.at("truth_cuts"), 10);
  for (const auto& e : r.episodes) EXPECT_EQ(e.tally.Count("truth_cuts"), 1) << "lowest_k = 1: one true cut per plant";
}

}  // namespace
}  // namespace pb::eval

namespace pb::eval {
namespace {

// Issue 13: the VINUM stack as published (pipeline.preset=vinum) on the
// smoke vines with ideal sensors and true poses. Its pose-graph registration
// is part of the stack; on exact poses its ICP still moves them (about 1 mm
// ATE on the default vines), which doubles surfaces a little and costs some
// cuts. With the reported poses used as they are, it reaches 0.9.
TEST(EndToEnd, VinumStackOnIdealVines) {
  const std::string file = std::string(PB_SOURCE_DIR) + "/scenes/experiments/smoke.yaml";
  const ExperimentConfig as_published =
      LoadConfig<ExperimentConfig>(file, {"seed=11", "pipeline.preset=vinum"});
  ASSERT_EQ(as_published.pipeline.cluster.method, "hdbscan");
  ASSERT_EQ(as_published.pipeline.graph.method, "vinum");
  const Metrics a = RunExperiment(as_published, "", nullptr).metrics;
  EXPECT_GE(a.at("cut_precision"), 0.9);
  EXPECT_GE(a.at("cut_recall"), 0.85);
  const ExperimentConfig true_poses = LoadConfig<ExperimentConfig>(
      file, {"seed=11", "pipeline.preset=vinum", "pipeline.registration.method=none"});
  const Metrics b = RunExperiment(true_poses, "", nullptr).metrics;
  EXPECT_GE(b.at("cut_precision"), 0.9);
  EXPECT_GE(b.at("cut_recall"), 0.9);
  EXPECT_GE(b.at("cut_type_accuracy"), 0.9);
  RecordProperty("vinum_cut_recall", std::to_string(a.at("cut_recall")));
  RecordProperty("vinum_no_registration_cut_recall", std::to_string(b.at("cut_recall")));
}

}  // namespace
}  // namespace pb::eval
