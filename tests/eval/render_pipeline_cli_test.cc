// Black-box tests of `prunebench render` and `prunebench pipeline`: a dataset
// on disk from a scene file, the pipeline's outputs from it, and bad input
// (issue 5, "what it must show" 6): an unknown trajectory or camera preset, a
// corrupt PNG, a pose file with non-monotonic timestamps or a bad
// quaternion, a camera.json missing a field -- each exits 2 naming the file
// and the problem, and leaves no output folder behind.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/eval/run_prunebench.h"

#include "core/file_io.h"
#include "core/image_io.h"
#include "core/tum.h"

namespace fs = std::filesystem;

namespace {

using Result = pb::cli_testing::CliResult;

Result Prunebench(const std::string& args) { return pb::cli_testing::RunPrunebench(args); }

const std::string kScene = std::string(PB_SOURCE_DIR) + "/scenes/vine_row.yaml";
// One region's 15-pose scan at a small resolution keeps each render short.
const std::string kSmall = "trajectory.target=region camera.width=212 camera.height=120";

fs::path SuiteDir() { return fs::temp_directory_path() / "pb_render_cli"; }

class RenderPipelineCli : public ::testing::Test {
 protected:
  // One dataset for the whole suite; tests that damage it work on a copy.
  static void SetUpTestSuite() {
    fs::remove_all(SuiteDir());
    fs::create_directories(SuiteDir());
    render_ = Prunebench("render " + kScene + " " + kSmall + " --out " + Dataset().string() + " --preview");
  }
  static void TearDownTestSuite() { fs::remove_all(SuiteDir()); }
  static fs::path Dataset() { return SuiteDir() / "dataset"; }

  void SetUp() override {
    dir_ = SuiteDir() / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
  // A copy of the suite's dataset to damage.
  fs::path CopyDataset() const {
    const fs::path copy = dir_ / "dataset";
    fs::copy(Dataset(), copy, fs::copy_options::recursive);
    return copy;
  }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  static void ExpectMentions(const Result& r, std::initializer_list<std::string> needles) {
    for (const auto& n : needles)
      EXPECT_NE(r.output.find(n), std::string::npos) << "'" << n << "' not in:\n" << r.output;
  }
  static void ExpectNoOutput(const std::string& out) {
    EXPECT_FALSE(fs::exists(out)) << out;
    EXPECT_FALSE(fs::exists(out + ".partial")) << out;
  }

  static Result render_;
  fs::path dir_;
};

Result RenderPipelineCli::render_;

TEST_F(RenderPipelineCli, RenderWritesTheDatasetLayoutAndAPreview) {
  ASSERT_EQ(render_.code, 0) << render_.output;
  const fs::path d = Dataset();
  for (const char* sub : {"rgb", "depth", "segmentation", "confidence", "semantic", "instance"})
    for (const char* frame : {"000000.png", "000014.png"})
      EXPECT_TRUE(fs::exists(d / sub / frame)) << sub << "/" << frame;
  EXPECT_FALSE(fs::exists(d / "rgb" / "000015.png"));  // the 15-pose scan of one region
  for (const char* file : {"rgb.txt", "depth.txt", "groundtruth.txt", "odometry.txt", "camera.json",
                           "truth/plant.json", "truth/neighbour_1.json", "config.resolved.yaml",
                           "trajectory_preview.png"})
    EXPECT_TRUE(fs::exists(d / file)) << file;
  const pb::Json cam = pb::ReadJsonFile(d / "camera.json");
  EXPECT_EQ(cam["width"], 212);
  EXPECT_EQ(cam["preset"], "realsense_d405");
  EXPECT_EQ(cam["depth_scale"].get<double>(), 5000.0);
  for (const char* key : {"height", "fx", "fy", "cx", "cy", "min_depth", "max_depth", "depth_noise"})
    EXPECT_TRUE(cam.contains(key)) << key;
  EXPECT_FALSE(fs::exists(d.string() + ".partial"));
}

TEST_F(RenderPipelineCli, PipelineOnTheDatasetWritesCutsCloudOrgansAndTimings) {
  ASSERT_EQ(render_.code, 0) << render_.output;
  const Result r =
      Prunebench("pipeline " + Dataset().string() + " pipeline.cluster.min_points=20 --out " + Out("pipe"));
  ASSERT_EQ(r.code, 0) << r.output;
  const pb::Json cuts = pb::ReadJsonFile(Out("pipe") + "/cuts.json");
  EXPECT_EQ(cuts["schema"], "prunebench.cuts/1");
  EXPECT_TRUE(cuts["cuts"].is_array());
  EXPECT_EQ(pb::ReadJsonFile(Out("pipe") + "/organs.json")["schema"], "prunebench.organs/1");
  const pb::Json timings = pb::ReadJsonFile(Out("pipe") + "/timings.json");
  EXPECT_EQ(timings["frames"], 15);
  EXPECT_TRUE(timings["stages_s"].contains("fusion"));
  EXPECT_TRUE(timings["stages_s"].contains("registration"));
  EXPECT_GT(fs::file_size(Out("pipe") + "/cloud.ply"), 1000u);
  // The poses the frames were placed with, in TUM format: without
  // registration, the reported ones.
  const auto used = pb::ReadTumPoses(Out("pipe") + "/poses.txt");
  const auto reported = pb::ReadTumPoses(Dataset() / "odometry.txt");
  ASSERT_EQ(used.size(), reported.size());
  for (size_t k = 0; k < used.size(); ++k) {
    EXPECT_NEAR(used[k].t, reported[k].t, 1e-6);
    EXPECT_LT((used[k].X_WC.matrix() - reported[k].X_WC.matrix()).norm(), 1e-9) << k;
  }
  // What became of each frame: without registration, every one is used.
  const std::string uses = pb::ReadTextFile(Out("pipe") + "/frame_use.csv");
  EXPECT_EQ(uses.rfind("frame,timestamp,use\n", 0), 0u) << uses;
  size_t lines = 0, used_lines = 0;
  for (size_t p = 0; (p = uses.find('\n', p)) != std::string::npos; ++p) ++lines;
  for (size_t p = 0; (p = uses.find(",used\n", p)) != std::string::npos; ++p) ++used_lines;
  EXPECT_EQ(lines, 16u);
  EXPECT_EQ(used_lines, 15u);
  // The results score against the dataset's truth.
  const Result e = Prunebench("eval --truth " + (Dataset() / "truth" / "plant.json").string() + " --pred " +
                       Out("pipe") + "/cuts.json");
  EXPECT_EQ(e.code, 0) << e.output;
  ExpectMentions(e, {"cut_f1"});
}

TEST_F(RenderPipelineCli, AnyTrajectoryTypeAndAPoseFileRender) {
  const Result r = Prunebench("render " + kScene + " " + kSmall +
                       " --trajectory pepper_mix trajectory.frame_rate=2 --camera realsense_l515 --out " +
                       Out("mix"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(pb::ReadJsonFile(Out("mix") + "/camera.json")["preset"], "realsense_l515");
  // The true path of the first render, replayed as a pose file.
  ASSERT_EQ(render_.code, 0) << render_.output;
  const Result f = Prunebench("render " + kScene + " " + kSmall + " --trajectory " +
                       (Dataset() / "groundtruth.txt").string() + " --out " + Out("replay"));
  ASSERT_EQ(f.code, 0) << f.output;
  const auto original = pb::ReadTumPoses(Dataset() / "groundtruth.txt");
  const auto replayed = pb::ReadTumPoses(Out("replay") + "/groundtruth.txt");
  ASSERT_EQ(replayed.size(), original.size());
  for (size_t k = 0; k < original.size(); ++k) {
    EXPECT_EQ(replayed[k].t, original[k].t);
    EXPECT_TRUE(replayed[k].X_WC.isApprox(original[k].X_WC, 1e-12)) << k;
  }
}

TEST_F(RenderPipelineCli, RendererKeysReachTheRenderer) {
  // renderer.texture=false changes the RGB images only: depth and labels
  // come from the same rays.
  ASSERT_EQ(render_.code, 0) << render_.output;
  const Result r = Prunebench("render " + kScene + " " + kSmall + " renderer.texture=false --out " + Out("flat"));
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path flat = Out("flat");
  EXPECT_NE(pb::ReadTextFile(flat / "rgb" / "000000.png"), pb::ReadTextFile(Dataset() / "rgb" / "000000.png"));
  for (const char* sub : {"depth", "semantic", "instance"}) {
    EXPECT_EQ(pb::ReadTextFile(flat / sub / "000000.png"), pb::ReadTextFile(Dataset() / sub / "000000.png"))
        << sub;
  }
  EXPECT_NE(pb::ReadTextFile(flat / "config.resolved.yaml").find("texture: false"), std::string::npos);
  // Out of range: named with its key.
  const Result bad = Prunebench("render " + kScene + " renderer.thin_px=0.1 --out " + Out("bad"));
  EXPECT_EQ(bad.code, 2) << bad.output;
  ExpectMentions(bad, {"renderer.thin_px", "0.1"});
  ExpectNoOutput(Out("bad"));
}

TEST_F(RenderPipelineCli, TheMujocoEngineWritesTheSameDatasetLayout) {
  // renderer.engine=mujoco renders the same scene independently: the same
  // files, and labels that agree with Embree's on most pixels. Whole images
  // at 212 x 120, where edges (and canes under a pixel wide, which only
  // Embree supersamples) are a large share: 95-96 % agree; sim_parity_test
  // compares away from edges at full size (100 %).
  ASSERT_EQ(render_.code, 0) << render_.output;
  const Result r = Prunebench("render " + kScene + " " + kSmall + " renderer.engine=mujoco --out " + Out("mj"));
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path mj = Out("mj");
  for (const char* sub : {"rgb", "depth", "segmentation", "confidence", "semantic", "instance"})
    EXPECT_TRUE(fs::exists(mj / sub / "000014.png")) << sub;
  EXPECT_NE(pb::ReadTextFile(mj / "config.resolved.yaml").find("engine: mujoco"), std::string::npos);
  for (const char* frame : {"000000.png", "000007.png", "000014.png"}) {
    const pb::Image<uint8_t> a = pb::ReadPngGray8(Dataset() / "semantic" / frame);
    const pb::Image<uint8_t> b = pb::ReadPngGray8(mj / "semantic" / frame);
    ASSERT_EQ(a.data.size(), b.data.size());
    size_t equal = 0;
    for (size_t i = 0; i < a.data.size(); ++i) equal += a.data[i] == b.data[i];
    EXPECT_GE(double(equal) / double(a.data.size()), 0.93) << frame;
  }
  const Result bad = Prunebench("render " + kScene + " renderer.engine=optix --out " + Out("bad"));
  EXPECT_EQ(bad.code, 2) << bad.output;
  ExpectMentions(bad, {"renderer.engine", "optix", "mujoco"});
  ExpectNoOutput(Out("bad"));
}

TEST_F(RenderPipelineCli, UnknownTrajectoryOrCameraPresetExits2) {
  Result r = Prunebench("render " + kScene + " --trajectory spiral --out " + Out("a"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {"--trajectory 'spiral'", "unknown trajectory", "vinum_scan15", "pepper_mix"});
  ExpectNoOutput(Out("a"));
  r = Prunebench("render " + kScene + " --camera realsense_d999 --out " + Out("b"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {"--camera 'realsense_d999'", "unknown camera preset", "realsense_d405"});
  ExpectNoOutput(Out("b"));
  r = Prunebench("render " + kScene + " camera.preset=fisheye --out " + Out("c"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {"camera.preset", "fisheye"});
  ExpectNoOutput(Out("c"));
  // A preset named in the scene file is reported with the file and line.
  const std::string scene = Write("scene.yaml", "name: t\nsegmentation:\n  preset: oracle\n");
  r = Prunebench("render " + scene + " --out " + Out("d"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {scene + ":3", "oracle"});
  ExpectNoOutput(Out("d"));
}

TEST_F(RenderPipelineCli, APoseFileWithNonMonotonicTimestampsOrABadQuaternionExits2) {
  const std::string good = "0.0 0 0.4 1.0 0 0.7071068 -0.7071068 0\n1.0 0.05 0.4 1.0 0 0.7071068 -0.7071068 0\n";
  std::string poses = Write("back_in_time.txt", good + "0.5 0.1 0.4 1.0 0 0.7071068 -0.7071068 0\n");
  Result r = Prunebench("render " + kScene + " " + kSmall + " --trajectory " + poses + " --out " + Out("a"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {poses + ":3", "timestamp 0.5", "increase strictly"});
  ExpectNoOutput(Out("a"));
  poses = Write("bad_quaternion.txt", good + "2.0 0.1 0.4 1.0 0 0.5 -0.5 0\n");
  r = Prunebench("render " + kScene + " " + kSmall + " --trajectory " + poses + " --out " + Out("b"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {poses + ":3", "bad quaternion", "norm 0.707"});
  ExpectNoOutput(Out("b"));
  r = Prunebench("render " + kScene + " --trajectory " + Out("no_such_poses.txt") + " --out " + Out("c"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {Out("no_such_poses.txt"), "file not found"});
  // The same problems in a dataset's odometry.txt stop the pipeline.
  ASSERT_EQ(render_.code, 0) << render_.output;
  const fs::path d = CopyDataset();
  std::ofstream(d / "odometry.txt", std::ios::app) << "3.5 0 0 0 0 0 0 1\n";
  r = Prunebench("pipeline " + d.string() + " --out " + Out("p"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {(d / "odometry.txt").string() + ":", "timestamp 3.5", "increase strictly"});
  ExpectNoOutput(Out("p"));
}

TEST_F(RenderPipelineCli, ACorruptPngExits2NamingIt) {
  ASSERT_EQ(render_.code, 0) << render_.output;
  const fs::path d = CopyDataset();
  const fs::path png = d / "depth" / "000003.png";
  const std::string bytes = pb::ReadTextFile(png);
  std::ofstream(png, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 3);
  Result r = Prunebench("pipeline " + d.string() + " --out " + Out("p"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {png.string(), "corrupt PNG"});
  ExpectNoOutput(Out("p"));
  // A colour image where a label image belongs.
  fs::copy_file(d / "depth" / "000004.png", png, fs::copy_options::overwrite_existing);
  fs::copy_file(Dataset() / "rgb" / "000000.png", d / "segmentation" / "000005.png",
                fs::copy_options::overwrite_existing);
  r = Prunebench("pipeline " + d.string() + " --out " + Out("p"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {(d / "segmentation" / "000005.png").string(), "expected an 8-bit single-channel PNG"});
  ExpectNoOutput(Out("p"));
}

TEST_F(RenderPipelineCli, ACameraJsonMissingAFieldExits2NamingIt) {
  ASSERT_EQ(render_.code, 0) << render_.output;
  const fs::path d = CopyDataset();
  pb::Json cam = pb::ReadJsonFile(d / "camera.json");
  cam.erase("fy");
  pb::WriteFileAtomic(d / "camera.json", pb::DumpJson(cam));
  const Result r = Prunebench("pipeline " + d.string() + " --out " + Out("p"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {(d / "camera.json").string(), "missing field 'fy'"});
  ExpectNoOutput(Out("p"));
}

TEST_F(RenderPipelineCli, UsageErrorsExit2) {
  Result r = Prunebench("pipeline " + Out("nowhere") + " --out " + Out("p"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {Out("nowhere"), "dataset folder not found"});
  ExpectNoOutput(Out("p"));
  r = Prunebench("pipeline " + Dataset().string() + " pipeline.fusion.voxel=0.002 --out " + Out("p"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {"pipeline.fusion.voxel", "voxel_size"});
  r = Prunebench("render --out " + Out("r"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {"scene file is required"});
  // An output folder in use is never overwritten.
  fs::create_directories(Out("busy"));
  Write("busy/keep.txt", "mine");
  r = Prunebench("render " + kScene + " " + kSmall + " --out " + Out("busy"));
  EXPECT_EQ(r.code, 2) << r.output;
  ExpectMentions(r, {Out("busy"), "not empty"});
  EXPECT_TRUE(fs::exists(Out("busy") + "/keep.txt"));
}

}  // namespace
