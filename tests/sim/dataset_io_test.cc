// Datasets on disk (issue 5, "what it must show" 3): a rendered dataset,
// written by WriteDataset, is read back by a second, independent path (the
// PNGs through OpenCV, the TUM back-projection written out here, poses from
// groundtruth.txt by plain stream parsing) to the same cloud within 0.5 mm
// as the in-memory back-projection; and the pipeline gives the same cuts from
// disk (pipeline::ReadSensorStream) as from memory.
#include "sim/dataset_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/classes.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "pipeline/backproject.h"
#include "pipeline/dataset_reader.h"
#include "pipeline/pipeline.h"
#include "plants/grapevine.h"
#include "sim/dataset.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/sensor_model.h"
#include "sim/trajectory.h"

namespace pb::sim {
namespace {

namespace fs = std::filesystem;

// The tolerance; 16-bit depth at 5000 per metre quantises to 0.2 mm.
constexpr double kRoundTripTolerance = 0.5e-3;  // m

// One rendered scan, shared by the tests (rendering is the slow part).
struct Fixture {
  plants::PlantModel plant;
  Neighbours neighbours;
  Dataset dataset;
  agronomy::PruningRules rules;
  fs::path dir;
  // What rendered it (with Rng(5)).
  Scene scene;
  SensorParams sensors;
  std::vector<TimedPose> trajectory;
};

const Fixture& Shared() {
  static const std::unique_ptr<Fixture> f = [] {
    auto f = std::make_unique<Fixture>();
    f->plant = plants::GrowGrapevine(plants::GrapevineParams{}, f->rules, 11);
    SceneParams scene;
    scene.neighbours_in_row = 1;  // a neighbour's truth file too
    for (const Vec3& offset : NeighbourOffsets(scene, f->plant))
      f->neighbours.push_back(plants::Translated(plants::GrowGrapevine({}, f->rules, 12), offset));
    f->scene = AssembleScene(scene, f->plant, f->neighbours);
    // A realistic sensor: stereo depth noise, reported poses off the truth.
    SensorParams& sensors = f->sensors;
    sensors.camera = CameraParams::FromPreset("realsense_d405");
    sensors.camera.width = 424;
    sensors.camera.height = 240;
    sensors.pose = PoseNoiseParams::FromPreset("arm");
    TrajectoryParams tp;
    tp.type = "vinum_scan15";
    tp.distance = 0.35;
    std::vector<Vec3> targets;
    for (const auto& r : f->plant.regions) targets.push_back(r.anchor);
    targets.resize(std::min<size_t>(targets.size(), 2));
    f->trajectory = MakeTrajectory(tp, targets);
    Rng rng(5);
    f->dataset = RenderDataset(f->scene, sensors, f->trajectory, rng);
    f->dir = fs::temp_directory_path() / "pb_dataset_io_test";
    fs::remove_all(f->dir);
    WriteDataset(f->dir, f->dataset, CameraInfo::From(sensors.camera), f->plant, f->neighbours);
    return f;
  }();
  return *f;
}

// groundtruth.txt parsed without core/tum: "t tx ty tz qx qy qz qw".
std::vector<Pose> ParseTumPosesByHand(const fs::path& file) {
  std::ifstream in(file);
  std::vector<Pose> poses;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    double t, tx, ty, tz, qx, qy, qz, qw;
    words >> t >> tx >> ty >> tz >> qx >> qy >> qz >> qw;
    Pose X = Pose::Identity();
    X.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    X.translation() = Vec3(tx, ty, tz);
    poses.push_back(X);
  }
  return poses;
}

TEST(WriteDataset, WritesTheDesignLayout) {
  const Fixture& f = Shared();
  const size_t n = f.dataset.sensors.frames.size();
  ASSERT_EQ(n, 30u);  // two regions of the 15-pose scan
  EXPECT_FALSE(fs::exists(f.dir.string() + ".partial"));
  for (const char* sub : {"rgb", "depth", "segmentation", "confidence", "secondary", "semantic", "instance"}) {
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(f.dir / sub)) files += e.path().extension() == ".png";
    EXPECT_EQ(files, n) << sub;
    EXPECT_TRUE(fs::exists(f.dir / sub / "000029.png")) << sub;
  }
  // Image formats as DESIGN.md states them.
  const auto type_of = [&](const char* sub) {
    return cv::imread((f.dir / sub / "000007.png").string(), cv::IMREAD_UNCHANGED).type();
  };
  EXPECT_EQ(type_of("rgb"), CV_8UC3);
  EXPECT_EQ(type_of("depth"), CV_16UC1);
  EXPECT_EQ(type_of("segmentation"), CV_8UC1);
  EXPECT_EQ(type_of("confidence"), CV_8UC1);
  EXPECT_EQ(type_of("secondary"), CV_8UC1);
  EXPECT_EQ(type_of("semantic"), CV_8UC1);
  EXPECT_EQ(type_of("instance"), CV_16UC1);
  // camera.json holds exactly the DESIGN fields.
  const Json cam = ReadJsonFile(f.dir / "camera.json");
  std::vector<std::string> keys;
  for (auto it = cam.begin(); it != cam.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"width", "height", "fx", "fy", "cx", "cy", "depth_scale",
                                            "min_depth", "max_depth", "preset", "depth_noise"}));
  EXPECT_EQ(cam["depth_scale"].get<double>(), 5000.0);
  EXPECT_EQ(cam["preset"], "realsense_d405");
  EXPECT_EQ(cam["depth_noise"]["model"], "stereo");
  EXPECT_EQ(cam["width"], 424);
  // TUM lists and poses, one line per frame after the comments.
  for (const char* list : {"rgb.txt", "depth.txt", "groundtruth.txt", "odometry.txt"}) {
    std::ifstream in(f.dir / list);
    size_t lines = 0;
    for (std::string l; std::getline(in, l);) lines += !l.empty() && l[0] != '#';
    EXPECT_EQ(lines, n) << list;
  }
  // The truth: the target and its neighbours, as plant.json.
  const plants::PlantModel truth = plants::ReadPlantJson(f.dir / "truth" / "plant.json");
  EXPECT_EQ(truth.cuts.size(), f.plant.cuts.size());
  EXPECT_EQ(truth.organs.size(), f.plant.organs.size());
  ASSERT_GE(f.neighbours.size(), 2u);
  for (size_t k = 1; k <= f.neighbours.size(); ++k)
    EXPECT_TRUE(fs::exists(f.dir / "truth" / ("neighbour_" + std::to_string(k) + ".json"))) << k;
  EXPECT_FALSE(fs::exists(f.dir / "truth" / ("neighbour_" + std::to_string(f.neighbours.size() + 1) + ".json")));
}

TEST(WriteDataset, OpenCvAndTheTumConventionGiveTheInMemoryCloud) {
  const Fixture& f = Shared();
  // Second path, independent of core/image_io, core/tum and the reader.
  const Json cam = Json::parse(std::ifstream(f.dir / "camera.json"));
  const double fx = cam["fx"], fy = cam["fy"], cx = cam["cx"], cy = cam["cy"], scale = cam["depth_scale"];
  const std::vector<Pose> truth = ParseTumPosesByHand(f.dir / "groundtruth.txt");
  const auto& frames = f.dataset.sensors.frames;
  ASSERT_EQ(truth.size(), frames.size());

  pipeline::BackprojectParams bp;
  bp.max_depth = 10.0;  // every valid pixel
  double max_error = 0.0, sum_error = 0.0;
  size_t compared = 0, only_one_side = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu.png", k);
    const cv::Mat depth = cv::imread((f.dir / "depth" / name).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat labels = cv::imread((f.dir / "segmentation" / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(depth.type(), CV_16UC1);
    ASSERT_EQ(labels.type(), CV_8UC1);

    // First path: the pipeline's back-projection of the in-memory frame at
    // its true pose. Its points come in row-major pixel order.
    SensorFrame frame = frames[k];
    frame.X_WC = f.dataset.X_WC_true[k];
    const SemanticCloud memory = pipeline::BackprojectFrame(frame, f.dataset.sensors.camera, bp);
    size_t next = 0;
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        const bool plant = IsPlantClass(FromId(labels.at<uint8_t>(v, u)));
        const uint16_t d = depth.at<uint16_t>(v, u);
        const bool on_disk = plant && d > 0;
        const bool in_memory = plant && frame.depth.at(u, v) > 0.0f;
        if (in_memory != on_disk) ++only_one_side;
        if (!in_memory) continue;
        const SemanticPoint& m = memory.at(next++);
        if (!on_disk) continue;
        const double z = d / scale;
        const Vec3 p_C((u - cx) * z / fx, (v - cy) * z / fy, z);
        const Vec3 p_W = truth[k] * p_C;
        const double e = (p_W - m.p.cast<double>()).norm();
        max_error = std::max(max_error, e);
        sum_error += e;
        ++compared;
        EXPECT_EQ(m.cls, labels.at<uint8_t>(v, u));
      }
    }
    EXPECT_EQ(next, memory.size());
  }
  std::printf("round trip: %zu points, max error %.4f mm, mean %.4f mm, %zu pixels valid on one side only\n",
              compared, max_error * 1e3, sum_error / std::max<size_t>(compared, 1) * 1e3, only_one_side);
  ::testing::Test::RecordProperty("max_error_mm", std::to_string(max_error * 1e3));
  EXPECT_GT(compared, 10000u);
  EXPECT_LT(max_error, kRoundTripTolerance);
  EXPECT_EQ(only_one_side, 0u);  // no depth is lost or invented on the way
}

TEST(WriteDataset, OdometryHoldsTheReportedPosesAndGroundtruthTheTrueOnes) {
  const Fixture& f = Shared();
  const std::vector<Pose> truth = ParseTumPosesByHand(f.dir / "groundtruth.txt");
  const std::vector<Pose> reported = ParseTumPosesByHand(f.dir / "odometry.txt");
  ASSERT_EQ(reported.size(), f.dataset.sensors.frames.size());
  double apart = 0;
  for (size_t k = 0; k < reported.size(); ++k) {
    EXPECT_LT((truth[k].matrix() - f.dataset.X_WC_true[k].matrix()).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT((reported[k].matrix() - f.dataset.sensors.frames[k].X_WC.matrix()).cwiseAbs().maxCoeff(),
              1e-8);
    apart = std::max(apart, (truth[k].translation() - reported[k].translation()).norm());
  }
  EXPECT_GT(apart, 1e-4);  // the arm preset's hand-eye offset: the files really differ
}

TEST(WriteDataset, TheReaderGivesBackWhatThePipelineReadsFromMemory) {
  const Fixture& f = Shared();
  const SensorStream disk = pipeline::ReadSensorStream(f.dir);
  const SensorStream& memory = f.dataset.sensors;
  EXPECT_EQ(disk.camera.width, memory.camera.width);
  EXPECT_DOUBLE_EQ(disk.camera.fx, memory.camera.fx);
  EXPECT_DOUBLE_EQ(disk.camera.cy, memory.camera.cy);
  EXPECT_DOUBLE_EQ(disk.camera.max_depth, memory.camera.max_depth);
  ASSERT_EQ(disk.frames.size(), memory.frames.size());
  size_t flagged = 0;  // secondary pixels: the scan shows buds and wounds
  for (size_t k = 0; k < disk.frames.size(); ++k) {
    const SensorFrame &a = disk.frames[k], &b = memory.frames[k];
    EXPECT_NEAR(a.timestamp, b.timestamp, 1e-6);
    EXPECT_LT((a.X_WC.matrix() - b.X_WC.matrix()).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_EQ(a.segmentation.data, b.segmentation.data);  // lossless
    EXPECT_EQ(a.confidence.data, b.confidence.data);
    ASSERT_EQ(a.secondary.data.size(), b.secondary.data.size());
    EXPECT_EQ(a.secondary.data, b.secondary.data);
    for (uint8_t bits : b.secondary.data) flagged += bits != 0;
    ASSERT_EQ(a.rgb.data.size(), b.rgb.data.size());
    EXPECT_EQ(0, std::memcmp(a.rgb.data.data(), b.rgb.data.data(), a.rgb.data.size() * sizeof(Rgb8)));
    float worst = 0;
    for (size_t i = 0; i < a.depth.data.size(); ++i)
      worst = std::max(worst, std::abs(a.depth.data[i] - b.depth.data[i]));
    EXPECT_LE(worst, 0.5f / 5000.0f + 1e-7f);  // half a depth unit
  }
  EXPECT_GT(flagged, 100u);
}

// Matches each cut of `a` to the nearest cut of `b`; expects the same number
// of cuts, each within `tolerance` of its match and of the same type.
void ExpectSameCuts(const pipeline::PipelineResult& a, const pipeline::PipelineResult& b,
                    double tolerance, const char* what) {
  EXPECT_FALSE(a.cuts.empty()) << what;
  EXPECT_EQ(a.cuts.size(), b.cuts.size()) << what;
  double worst = 0;
  for (const auto& cut : a.cuts) {
    const agronomy::Cut* nearest = nullptr;
    for (const auto& other : b.cuts)
      if (!nearest || (other.position - cut.position).norm() < (nearest->position - cut.position).norm())
        nearest = &other;
    if (!nearest) break;
    const double d = (nearest->position - cut.position).norm();
    worst = std::max(worst, d);
    EXPECT_LT(d, tolerance) << what << ": no counterpart for the cut at "
                            << cut.position.transpose() << " (" << cut.rule << ")";
    if (d < tolerance) {
      EXPECT_EQ(nearest->type, cut.type) << what << ": at " << cut.position.transpose() << ": '"
                                         << cut.rule << "' vs '" << nearest->rule << "'";
    }
  }
  std::printf("%s: %zu vs %zu cuts, worst distance to the nearest %.4f mm (%zu vs %zu fused points)\n",
              what, a.cuts.size(), b.cuts.size(), worst * 1e3, a.cloud.size(), b.cloud.size());
}

// Ideal sensors: an ideal camera, the true labels, the true poses.
struct IdealScan {
  agronomy::PruningRules rules;
  plants::PlantModel plant;
  Dataset dataset;
};

IdealScan RenderIdealScan() {
  IdealScan s;
  s.plant = plants::GrowGrapevine(plants::GrapevineParams{}, s.rules, 11);
  const EmbreeRenderer renderer(AssembleScene(SceneParams{}, s.plant));
  std::vector<Vec3> targets;
  for (const auto& r : s.plant.regions) targets.push_back(r.anchor);
  s.dataset = RenderIdealDataset(renderer, CameraParams{}.Intrinsics(),
                                 MakeTrajectory(TrajectoryParams{}, targets));
  return s;
}

SensorStream WithDepthInTumUnits(SensorStream stream) {
  for (SensorFrame& frame : stream.frames) frame.depth = DecodeDepth(EncodeDepth(frame.depth));
  return stream;
}

// The skeleton's episode from disk and from memory: the same cuts within
// the round trip's tolerance, although 1/5000 m depth units move the fused
// cloud (2.9 % more voxels from disk on this scan; 15 cuts each, the worst
// 0.05 mm apart). Disabled while an earlier renderer made one region's
// graph gain a cane under that rounding; it has passed since thin canes are
// supersampled. The test below shows that the disk holds exactly what the
// pipeline reads, up to the rounding.
TEST(WriteDataset, ThePipelineFindsTheSameCutsOnDiskAsInMemory) {
  const IdealScan s = RenderIdealScan();
  const fs::path dir = fs::temp_directory_path() / "pb_dataset_io_ideal";
  fs::remove_all(dir);
  WriteDataset(dir, s.dataset, CameraInfo{}, s.plant, {});
  const pipeline::PipelineParams params;
  const auto from_memory = pipeline::RunPipeline(s.dataset.sensors, params, s.rules);
  const auto from_disk = pipeline::RunPipeline(pipeline::ReadSensorStream(dir), params, s.rules);
  ExpectSameCuts(from_disk, from_memory, kRoundTripTolerance, "ideal sensors, disk vs memory");
  ExpectSameCuts(from_memory, from_disk, kRoundTripTolerance, "ideal sensors, memory vs disk");
  fs::remove_all(dir);
}

TEST(WriteDataset, TheDiskHoldsExactlyWhatThePipelineReadsUpToDepthUnits) {
  // The pipeline on the dataset read back and on the in-memory frames with
  // depth rounded to the same 1/5000 m units agree exactly, for ideal and
  // for noisy sensors (stereo depth, segmentation errors, arm poses): the
  // files lose nothing else.
  const pipeline::PipelineParams params;
  const IdealScan s = RenderIdealScan();
  const fs::path dir = fs::temp_directory_path() / "pb_dataset_io_ideal_units";
  fs::remove_all(dir);
  WriteDataset(dir, s.dataset, CameraInfo{}, s.plant, {});
  const auto ideal_disk = pipeline::RunPipeline(pipeline::ReadSensorStream(dir), params, s.rules);
  const auto ideal_memory = pipeline::RunPipeline(WithDepthInTumUnits(s.dataset.sensors), params, s.rules);
  ExpectSameCuts(ideal_disk, ideal_memory, 1e-9, "ideal sensors, disk vs memory in depth units");
  EXPECT_EQ(ideal_disk.cloud.size(), ideal_memory.cloud.size());
  fs::remove_all(dir);

  const Fixture& f = Shared();
  const auto noisy_disk = pipeline::RunPipeline(pipeline::ReadSensorStream(f.dir), params, f.rules);
  const auto noisy_memory = pipeline::RunPipeline(WithDepthInTumUnits(f.dataset.sensors), params, f.rules);
  ExpectSameCuts(noisy_disk, noisy_memory, 1e-9, "noisy sensors, disk vs memory in depth units");
  EXPECT_EQ(noisy_disk.cloud.size(), noisy_memory.cloud.size());
}

TEST(WriteDataset, StreamingFramesToDiskWritesTheSameBytes) {
  // prunebench render writes each frame as it is rendered; the files are
  // those of the in-memory dataset written at once.
  const Fixture& f = Shared();
  const fs::path dir = fs::temp_directory_path() / "pb_dataset_io_stream";
  fs::remove_all(dir);
  fs::create_directories(dir);
  DatasetWriter writer(dir, f.sensors.camera.Intrinsics(), CameraInfo::From(f.sensors.camera));
  Rng rng(5);
  size_t frames = 0;
  RenderFrames(f.scene, f.sensors, f.trajectory, rng, [&](size_t k, DatasetFrame&& frame) {
    EXPECT_EQ(k, frames++);
    writer.Add(frame.sensors, frame.X_WC_true, frame.semantic, frame.instance);
  });
  writer.Finish(f.plant, f.neighbours);
  ASSERT_EQ(frames, f.trajectory.size());
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(f.dir)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), f.dir);
    ASSERT_TRUE(fs::exists(dir / rel)) << rel;
    EXPECT_EQ(ReadTextFile(dir / rel), ReadTextFile(entry.path())) << rel;
    ++files;
  }
  size_t streamed = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) streamed += entry.is_regular_file();
  EXPECT_EQ(streamed, files);
  EXPECT_GT(files, 6 * frames);
  fs::remove_all(dir);
}

TEST(WriteDataset, RefusesAFolderInUseAndLeavesNoPartialOutput) {
  const Fixture& f = Shared();
  const fs::path dir = fs::temp_directory_path() / "pb_dataset_io_busy";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "keep.txt") << "mine";
  try {
    WriteDataset(dir, f.dataset, CameraInfo{}, f.plant, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not empty"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir / "keep.txt"));
  EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pb::sim
