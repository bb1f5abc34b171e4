#include "eval/vinum_table4.h"

#include <cmath>

#include <gtest/gtest.h>

#include "eval/metric_table.h"
#include "eval/report.h"

namespace pb::eval {
namespace {

using pipeline::FrameUse;

TEST(VinumTable4, EqualRunsOfFramesAreTheRegions) {
  pipeline::PipelineResult r;
  // Region 0: 15 frames, 2 not matched, 1 discarded; region 1: 15, 4 not matched.
  r.frame_use.assign(30, FrameUse::kUsed);
  r.frame_use[3] = r.frame_use[4] = FrameUse::kNotMatched;
  r.frame_use[5] = FrameUse::kDiscarded;
  for (int k : {16, 17, 20, 29}) r.frame_use[k] = FrameUse::kNotMatched;
  r.cloud.resize(1000);
  const Tally t = RegionUseTally(r, 2);
  EXPECT_EQ(t.Samples(kRegionFramesCaptured), (std::vector<double>{15, 15}));
  EXPECT_EQ(t.Samples(kRegionFramesNotMatched), (std::vector<double>{2, 4}));
  EXPECT_EQ(t.Samples(kRegionFramesDiscarded), (std::vector<double>{1, 0}));
  EXPECT_EQ(t.Samples(kRegionFramesUsed), (std::vector<double>{12, 11}));
  EXPECT_EQ(t.Samples(kRegionFusedPoints), (std::vector<double>{500, 500}));
  // Runs of unequal length cannot be told apart: the episode is one row.
  EXPECT_EQ(RegionUseTally(r, 4).Samples(kRegionFramesCaptured), (std::vector<double>{30}));

  const Metrics m = ComputeMetrics(t, EvalParams{});
  EXPECT_DOUBLE_EQ(m.at("region_frames_not_matched_mean"), 3.0);
  EXPECT_DOUBLE_EQ(m.at("region_frames_not_matched_sd"), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(m.at("region_frames_used_mean"), 11.5);
  EXPECT_TRUE(std::isnan(ComputeMetrics(RegionUseTally(r, 1), EvalParams{}).at("region_frames_used_sd")));
  // Without the samples the metrics are absent (other experiments unchanged).
  EXPECT_EQ(ComputeMetrics(Tally{}, EvalParams{}).count("region_frames_used_mean"), 0u);
}

// The paper's scan on the smoke experiment's vine: its table beside ours in
// report.md, one row per region of 15 frames.
TEST(VinumTable4, PaperScanRunReportsTheTableBesideThePapers) {
  const std::string smoke = std::string(PB_SOURCE_DIR) + "/scenes/experiments/smoke.yaml";
  const ExperimentConfig plain = LoadConfig<ExperimentConfig>(smoke, {"episodes=1"});
  EXPECT_FALSE(WantsVinumTable4(plain));
  ExperimentConfig vinum_stack = plain;
  vinum_stack.pipeline = pipeline::PipelineParams::FromPreset("vinum");
  EXPECT_TRUE(WantsVinumTable4(vinum_stack));

  const ExperimentConfig config =
      LoadConfig<ExperimentConfig>(smoke, {"episodes=1", "trajectory.type=vinum_scan15"});
  ASSERT_TRUE(WantsVinumTable4(config));
  const ExperimentResult r = RunExperiment(config, "", nullptr);
  const int regions = r.episodes.at(0).regions;
  ASSERT_GT(regions, 0);
  EXPECT_EQ(r.metrics.at("region_frames_captured_mean"), 15.0);
  EXPECT_NEAR(r.metrics.at("region_fused_points_mean") * regions, double(r.episodes[0].fused_points), 1e-6);
  const std::string report = ReportMarkdown(config, r);
  EXPECT_NE(report.find("## VINUM table 4"), std::string::npos);
  EXPECT_NE(report.find("| Used | "), std::string::npos);
  EXPECT_NE(report.find("37.60 ± 12.83"), std::string::npos);
  EXPECT_NE(report.find("40724.76 ± 8860.66"), std::string::npos);
  EXPECT_NE(report.find("`region_frames_used_mean`"), std::string::npos);
  // Another experiment's report has neither the table nor the definitions.
  const std::string other = ReportMarkdown(plain, r);
  EXPECT_EQ(other.find("## VINUM table 4"), std::string::npos);
  EXPECT_EQ(other.find("`region_frames_used_mean`"), std::string::npos);
}

}  // namespace
}  // namespace pb::eval
