// One episode path for `run` and `render` (eval/episode.h): the dataset that
// `prunebench render` writes for an experiment's episode holds the frames
// that `prunebench run` scores in that episode, and an empty scan is an
// input error in both commands.
#include "eval/episode.h"

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/image_io.h"
#include "core/tum.h"
#include "eval/experiment.h"
#include "pipeline/dataset_reader.h"
#include "tests/eval/run_prunebench.h"

namespace pb::eval {
namespace {

namespace fs = std::filesystem;

template <class T>
bool SameBytes(const Image<T>& a, const Image<T>& b) {
  return a.width == b.width && a.height == b.height && a.data.size() == b.data.size() &&
         std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(T)) == 0;
}

void ExpectSamePose(const Pose& a, const Pose& b, const std::string& what) {
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-9) << what;
  EXPECT_LT((a.linear() - b.linear()).norm(), 1e-9) << what;
}

// Realistic sensors, so that depth noise, segmentation errors and pose
// noise (each from its own stream) must line up too; episode 1, so the
// episode index reaches every stream.
TEST(EpisodePath, RenderOfAnExperimentEpisodeIsWhatRunScores) {
  const std::string file = std::string(PB_SOURCE_DIR) + "/scenes/experiments/default_realistic.yaml";
  const std::vector<std::string> overrides = {"episodes=2", "camera.width=160", "camera.height=120",
                                              "trajectory.views_per_region=2", "reference=none"};
  ExperimentConfig config = LoadConfig<ExperimentConfig>(file, overrides);
  sim::Dataset used;
  const EpisodeResult ep = RunEpisode(config, 1, "", [&](const sim::Dataset& d) { used = d; });
  ASSERT_GT(ep.frames, 0);

  const fs::path dir = fs::temp_directory_path() / "pb_episode_render";
  fs::remove_all(dir);
  std::string args = "render " + file + " --episode 1 --out " + dir.string();
  for (const auto& o : overrides) args += " " + o;
  const auto r = cli_testing::RunPrunebench(args);
  ASSERT_EQ(r.code, 0) << r.output;

  const SensorStream disk = pipeline::ReadSensorStream(dir);
  ASSERT_EQ(disk.frames.size(), used.sensors.frames.size());
  const std::vector<StampedPose> truth = ReadTumPoses(dir / "groundtruth.txt");
  ASSERT_EQ(truth.size(), used.X_WC_true.size());
  for (size_t k = 0; k < disk.frames.size(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    const SensorFrame& a = disk.frames[k];
    const SensorFrame& b = used.sensors.frames[k];
    EXPECT_NEAR(a.timestamp, b.timestamp, 1e-6);
    EXPECT_TRUE(SameBytes(a.rgb, b.rgb));
    EXPECT_TRUE(SameBytes(a.segmentation, b.segmentation));
    EXPECT_TRUE(SameBytes(a.confidence, b.confidence));
    // On disk depth is in 1/5000 m units.
    EXPECT_TRUE(SameBytes(EncodeDepth(a.depth), EncodeDepth(b.depth)));
    ExpectSamePose(a.X_WC, b.X_WC, "reported pose");
    ExpectSamePose(truth[k].X_WC, used.X_WC_true[k], "true pose");
    EXPECT_TRUE(SameBytes(ReadPngGray8(dir / "semantic" / (std::string(6 - std::to_string(k).size(), '0') +
                                                           std::to_string(k) + ".png")),
                          used.semantic[k]));
  }
  fs::remove_all(dir);
}

TEST(EpisodePath, AnEmptyScanIsAnInputErrorInRunAndRender) {
  // A pepper has no pruning regions to aim a region scan at.
  const std::string file = std::string(PB_SOURCE_DIR) + "/scenes/experiments/smoke.yaml";
  const std::string keys = " plant.species=pepper trajectory.target=regions episodes=1";
  const fs::path out = fs::temp_directory_path() / "pb_episode_empty";
  fs::remove_all(out);
  ExperimentConfig config = LoadConfig<ExperimentConfig>(file, {"plant.species=pepper", "trajectory.target=regions"});
  EXPECT_THROW(MakeEpisode(config.episode, config.seed, 0, file), InputError);
  for (const std::string command : {"run ", "render "}) {
    const auto r = cli_testing::RunPrunebench(command + file + keys + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << command << r.output;
    EXPECT_NE(r.output.find("trajectory.target = 'regions' gives nothing to scan"), std::string::npos)
        << command << r.output;
    EXPECT_FALSE(fs::exists(out)) << command;
    EXPECT_FALSE(fs::exists(out.string() + ".partial")) << command;
  }
}

}  // namespace
}  // namespace pb::eval
