// Scan variants of an experiment (its `variants` key): each variant's
// overrides resolved on the experiment, bad ones reported with the file, the
// variant and the key.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/eval/run_prunebench.h"

#include "core/error.h"
#include "eval/experiment.h"

namespace fs = std::filesystem;

namespace pb::eval {
namespace {

// An experiment file with the given `variants` line, in a fresh folder.
fs::path WriteExperiment(const std::string& name, const std::string& variants) {
  const fs::path dir = fs::temp_directory_path() / ("pb_variants_" + name);
  fs::create_directories(dir);
  const fs::path file = dir / "experiment.yaml";
  std::ofstream(file) << "name: " << name << "\nepisodes: 2\nplant:\n  species: pepper\n"
                      << "trajectory:\n  type: pepper_mix\n  start_position: 1\n"
                      << "variants: " << variants << "\n";
  return file;
}

std::string LoadError(const fs::path& file) {
  try {
    LoadExperiment(file, {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Variants, EachVariantIsTheExperimentWithItsOverrides) {
  const fs::path file = WriteExperiment(
      "good", "['trajectory.type=pepper_up trajectory.start_position=2', 'pipeline.preset=pepper_lowest']");
  const ExperimentConfig config = LoadExperiment(file, {"trajectory.distance=0.5"});
  ASSERT_EQ(config.variant_configs.size(), 2u);
  const Variant& up = config.variant_configs[0];
  EXPECT_EQ(up.overrides, "trajectory.type=pepper_up trajectory.start_position=2");
  EXPECT_EQ(up.episode.trajectory.type, "pepper_up");
  EXPECT_EQ(up.episode.trajectory.start_position, 2);
  EXPECT_EQ(up.episode.trajectory.distance, 0.5);  // the command line's override holds in each variant
  EXPECT_EQ(up.pipeline.preset, "prunebench");
  const Variant& lowest = config.variant_configs[1];
  EXPECT_EQ(lowest.episode.trajectory.type, "pepper_mix");
  EXPECT_EQ(lowest.pipeline.preset, "pepper_lowest");
  EXPECT_EQ(lowest.pipeline.pepper.method, "lowest_region");
  // The experiment's own blocks are left as they were.
  EXPECT_EQ(config.episode.trajectory.type, "pepper_mix");
  EXPECT_EQ(config.pipeline.preset, "prunebench");
  EXPECT_EQ(EpisodeStem(3, -1), "episode_3");
  EXPECT_EQ(EpisodeStem(3, 1), "episode_3_v1");
}

TEST(Variants, AnUnknownKeyNamesTheFileTheVariantAndTheClosestKey) {
  const fs::path file = WriteExperiment("typo", "['trajectory.start_position=2', 'trajectory.typ=pepper_up']");
  const std::string e = LoadError(file);
  EXPECT_NE(e.find(file.string()), std::string::npos) << e;
  EXPECT_NE(e.find("variants[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("'trajectory.typ'"), std::string::npos) << e;
  EXPECT_NE(e.find("trajectory.type"), std::string::npos) << e;
}

TEST(Variants, AValueOutOfRangeNamesTheVariant) {
  const fs::path file = WriteExperiment("range", "['trajectory.start_position=7']");
  const std::string e = LoadError(file);
  EXPECT_NE(e.find("variants[0] 'trajectory.start_position=7'"), std::string::npos) << e;
}

TEST(Variants, SharedKeysAndEmptyVariantsAreRejected) {
  EXPECT_NE(LoadError(WriteExperiment("seed", "['seed=3']")).find("cannot differ between variants"),
            std::string::npos);
  EXPECT_NE(LoadError(WriteExperiment("eval", "['eval.headline_gate_mm=5']")).find("'eval.headline_gate_mm'"),
            std::string::npos);
  EXPECT_NE(LoadError(WriteExperiment("empty", "['  ']")).find("an empty variant"), std::string::npos);
}

TEST(Variants, TheProgramExitsWithTwoOnABadVariant) {
  const fs::path file = WriteExperiment("cli", "['trajectory.typ=pepper_up']");
  const cli_testing::CliResult r =
      cli_testing::RunPrunebench("run " + file.string() + " --out " + (file.parent_path() / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("variants[0]"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(file.parent_path() / "out"));
}

}  // namespace
}  // namespace pb::eval
