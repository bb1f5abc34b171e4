// The pepper paper's stack (pipeline.preset pepper_lowest) end to end on
// the pepper_lab setting (ideal sensors), and scan variants through a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "eval/experiment.h"
#include "eval/report.h"
#include "plants/organ_axis.h"

namespace pb::eval {
namespace {

constexpr const char* kPepperLab = PB_SOURCE_DIR "/scenes/experiments/pepper_lab.yaml";

// The petiole organ of `plant` whose surface lies nearest to p.
int NearestPetiole(const plants::PlantModel& plant, const Vec3& p) {
  int best = -1;
  double best_gap = 1e9;
  for (const plants::Organ& o : plant.organs) {
    if (o.cls != SemanticClass::kPetiole || o.skeleton.size() < 2) continue;
    const plants::OrganProjection at = plants::ProjectOntoOrgan(o, p);
    if (at.distance - at.radius < best_gap) best_gap = at.distance - at.radius, best = o.id;
  }
  return best;
}

// Measured over pepper_lab's 20 episodes (ideal sensors): the lowest group
// of fused pruning-region points lies on the true lowest petiole in 20 of
// 20, and its centre is within 10 mm of the true cut in 17 of 20
// (lowest_cut_identified_rate 0.85, below the 0.9 asked of our stack). The
// misses are not the wrong petiole: there the group reaches 49-78 mm out
// along the petiole (22-26 mm where it is found), because in some views
// stretches of the petiole are seen over the stem, and 2D proximity cannot
// tell that from touching; the union of all frames' regions then moves the
// centre 11-23 mm out. The first 5 episodes hold one such miss (episode 0).
TEST(PepperLowest, FindsTheLowestPetioleWithIdealSensorsButNotAlwaysItsRoot) {
  const ExperimentConfig config = LoadExperiment(kPepperLab, {"pipeline.preset=pepper_lowest"});
  ASSERT_EQ(config.pipeline.pepper.method, "lowest_region");
  int right_petiole = 0, identified = 0;
  const int n = 5;
  for (int i = 0; i < n; ++i) {
    const Episode episode = MakeEpisode(config.episode, config.seed, i, config.file);
    const sim::Dataset data = RenderEpisodeDataset(config.episode, episode);
    const pipeline::PipelineResult r = pipeline::RunPipeline(data.sensors, config.pipeline, config.episode.rules);
    EXPECT_EQ(r.rules, "lowest_region");
    EXPECT_FALSE(r.region_cloud.empty());
    ASSERT_EQ(r.cuts.size(), 1u) << "episode " << i;  // one proposal: the lowest petiole's
    const agronomy::Cut& cut = r.cuts[0];
    EXPECT_TRUE(cut.lowest);
    const plants::PlantModel& plant = episode.plants.target;
    const auto truth = std::find_if(plant.cuts.begin(), plant.cuts.end(), [](const auto& c) { return c.lowest; });
    ASSERT_NE(truth, plant.cuts.end());
    right_petiole += NearestPetiole(plant, cut.position) == truth->organ;
    identified += (cut.position - truth->position).norm() <= config.eval.headline_gate_mm * 1e-3;
  }
  EXPECT_EQ(right_petiole, n);
  EXPECT_GE(identified, n - 1);
}

TEST(Variants, EachEpisodesPlantRunsOncePerVariant) {
  // pepper_lab with two variants, one plant, a frame every 2 s.
  ConfigDocument doc = LoadConfigDocument(kPepperLab);
  doc.root["variants"] = YAML::Load("['trajectory.type=pepper_up', 'trajectory.start_position=2']");
  doc.root["episodes"] = 1;
  doc.root["trajectory"]["frame_rate"] = 0.5;
  ExperimentConfig config = ReadConfig<ExperimentConfig>(doc);
  ResolveVariants(doc, &config);
  const ExperimentResult r = RunExperiment(config, "", nullptr);
  ASSERT_EQ(r.episodes.size(), 2u);
  EXPECT_EQ(r.episodes[0].plant_seed, r.episodes[1].plant_seed);
  EXPECT_EQ(r.episodes[0].variant, 0);
  EXPECT_EQ(r.episodes[1].variant, 1);
  std::istringstream csv(EpisodesCsv(config, r));
  std::string header, row0, row1;
  std::getline(csv, header);
  std::getline(csv, row0);
  std::getline(csv, row1);
  EXPECT_EQ(header.rfind("episode,variant,overrides,plant_seed,", 0), 0u) << header;
  EXPECT_EQ(row0.rfind("0,0,\"trajectory.type=pepper_up\",", 0), 0u) << row0;
  EXPECT_EQ(row1.rfind("0,1,\"trajectory.start_position=2\",", 0), 0u) << row1;
}

}  // namespace
}  // namespace pb::eval
