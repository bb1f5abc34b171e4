// The pepper paper's table 1 measure (eval/path_agreement.h).
#include <cmath>

#include <gtest/gtest.h>

#include "eval/path_agreement.h"

namespace pb::eval {
namespace {

TEST(PathAgreement, ThePapersAverageDifferenceIsItsTableOnes) {
  // Table 1's own coordinates give its own average differences: the sum of
  // the three distances from the mix path's point over four.
  ASSERT_EQ(PaperTable1().size(), 3u);
  for (const PaperTable1Row& row : PaperTable1()) {
    const Vec3 mix = row.point_mm.at("mix");
    const double d =
        PaperAverageDifferenceMm(mix, {row.point_mm.at("up"), row.point_mm.at("left"), row.point_mm.at("right")});
    EXPECT_NEAR(d, row.average_difference_mm, 0.01) << "start position " << row.start_position;
  }
}


TEST(PathAgreement, PerStartPositionTheMixPathAgainstTheOthersAndEachPathAgainstTheTruth) {
  // One plant, start position 2, the four paths; the truth at the origin.
  ExperimentConfig config;
  const char* types[] = {"pepper_up", "pepper_left", "pepper_right", "pepper_mix"};
  const Vec3 found_m[] = {{0.003, 0, 0}, {0, 0.004, 0}, {0, 0, 0.006}, {0, 0, 0}};
  ExperimentResult result;
  for (int v = 0; v < 4; ++v) {
    Variant variant;
    variant.episode.trajectory.type = types[v];
    variant.episode.trajectory.start_position = 2;
    config.variant_configs.push_back(variant);
    EpisodeResult e;
    e.index = 0;
    e.variant = v;
    e.true_lowest = Vec3::Zero();
    if (v != 1) e.pred_lowest = found_m[v];  // the left path found nothing
    result.episodes.push_back(e);
  }
  const std::vector<PathAgreementRow> rows = PathAgreement(config, result);
  ASSERT_EQ(rows.size(), 1u);
  const PathAgreementRow& r = rows[0];
  EXPECT_EQ(r.start_position, 2);
  EXPECT_EQ(r.plants, 1);
  EXPECT_NEAR(r.average_difference_mm, (3.0 + 6.0) / 3.0, 1e-9);  // two other points, plus the mix's own 0
  EXPECT_NEAR(r.mean_to_others_mm, (3.0 + 6.0) / 2.0, 1e-9);
  EXPECT_NEAR(r.truth_error_mm.at("up"), 3.0, 1e-9);
  EXPECT_NEAR(r.truth_error_mm.at("mix"), 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(r.truth_error_mm.at("left")));
  EXPECT_EQ(r.found.at("left"), 0);
  EXPECT_EQ(r.runs.at("left"), 1);
  EXPECT_EQ(r.identified.at("right"), 1);  // 6 mm: within the 10 mm gate
  EXPECT_NE(PathAgreementSection(config, result).find("| 2 | 1 | 3.00 | 6.15 | 4.50 |"), std::string::npos)
      << PathAgreementSection(config, result);
}

TEST(PathAgreement, NoMixPathNoSection) {
  ExperimentConfig config;
  Variant up;
  up.episode.trajectory.type = "pepper_up";
  config.variant_configs.push_back(up);
  EXPECT_TRUE(PathAgreement(config, ExperimentResult{}).empty());
  EXPECT_EQ(PathAgreementSection(config, ExperimentResult{}), "");
}

}  // namespace
}  // namespace pb::eval
