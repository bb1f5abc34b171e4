// The pipeline's dataset reader and the core file formats under it (PNG,
// TUM lists and poses), on small datasets written by hand: no sim/ here,
// the reader must work on any folder in the layout, e.g. a real recording.
#include "pipeline/dataset_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/tum.h"

namespace pb::pipeline {
namespace {

namespace fs = std::filesystem;

constexpr int kW = 8, kH = 6, kFrames = 3;

std::string Name(int k) { return "00000" + std::to_string(k) + ".png"; }

Pose TestPose(int k) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(0.3 * k + 0.1, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Vec3(0.1 * k, 0.5, 1.0 - 0.05 * k);
  return X;
}

// Expects `f` to throw an InputError whose message holds every `needle`.
template <class F>
void ExpectInputError(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const auto& n : needles) EXPECT_NE(m.find(n), std::string::npos) << "'" << n << "' not in: " << m;
  }
}

class DatasetReader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pb_reader_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    for (const char* sub : {"rgb", "depth", "segmentation", "confidence"}) fs::create_directories(dir_ / sub);
    Json camera = {{"width", kW},   {"height", kH},     {"fx", 10.0},        {"fy", 11.0},
                   {"cx", 3.5},     {"cy", 2.5},        {"depth_scale", 5000}, {"min_depth", 0.05},
                   {"max_depth", 3.0}, {"preset", "ideal"}, {"depth_noise", {{"model", "ideal"}}}};
    WriteFileAtomic(dir_ / "camera.json", DumpJson(camera));
    std::vector<StampedPath> rgb, depth;
    std::vector<StampedPose> poses;
    for (int k = 0; k < kFrames; ++k) {
      const double t = 10.0 + 0.5 * k;
      Image<uint16_t> d(kW, kH);
      LabelImage seg(kW, kH);
      ConfidenceImage conf(kW, kH);
      RgbImage colour(kW, kH);
      for (int v = 0; v < kH; ++v)
        for (int u = 0; u < kW; ++u) {
          d.at(u, v) = uint16_t(2000 + 100 * k + 10 * v + u);  // 0.4 m and up
          seg.at(u, v) = uint8_t((u + v + k) % 6);
          conf.at(u, v) = uint8_t(200 + u + k);
          colour.at(u, v) = Rgb8{uint8_t(u * 30), uint8_t(v * 40), uint8_t(k * 50)};
        }
      d.at(0, 0) = 0;  // no data
      WritePng(dir_ / "depth" / Name(k), d);
      WritePng(dir_ / "segmentation" / Name(k), seg);
      WritePng(dir_ / "confidence" / Name(k), conf);
      WritePng(dir_ / "rgb" / Name(k), colour);
      depth.push_back({t, "depth/" + Name(k)});
      rgb.push_back({t, "rgb/" + Name(k)});
      poses.push_back({t, TestPose(k)});
    }
    WriteTumList(dir_ / "depth.txt", depth, "depth");
    WriteTumList(dir_ / "rgb.txt", rgb, "rgb");
    WriteTumPoses(dir_ / "odometry.txt", poses, "odometry");
  }
  void TearDown() override { fs::remove_all(dir_); }

  void WriteText(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::trunc) << text;
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void EditCamera(const std::function<void(Json&)>& edit) {
    Json j = ReadJsonFile(dir_ / "camera.json");
    edit(j);
    WriteFileAtomic(dir_ / "camera.json", DumpJson(j));
  }

  fs::path dir_;
};

TEST_F(DatasetReader, ReadsIntrinsicsImagesAndReportedPoses) {
  const SensorStream s = ReadSensorStream(dir_);
  EXPECT_EQ(s.camera.width, kW);
  EXPECT_EQ(s.camera.height, kH);
  EXPECT_DOUBLE_EQ(s.camera.fx, 10.0);
  EXPECT_DOUBLE_EQ(s.camera.fy, 11.0);
  EXPECT_DOUBLE_EQ(s.camera.cx, 3.5);
  EXPECT_DOUBLE_EQ(s.camera.cy, 2.5);
  EXPECT_DOUBLE_EQ(s.camera.max_depth, 3.0);
  ASSERT_EQ(s.frames.size(), size_t(kFrames));
  for (int k = 0; k < kFrames; ++k) {
    const SensorFrame& f = s.frames[size_t(k)];
    EXPECT_NEAR(f.timestamp, 10.0 + 0.5 * k, 1e-9);
    EXPECT_LT((f.X_WC.matrix() - TestPose(k).matrix()).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_EQ(f.depth.at(0, 0), 0.0f);
    EXPECT_FLOAT_EQ(f.depth.at(3, 2), float((2000 + 100 * k + 20 + 3) / 5000.0));
    EXPECT_EQ(f.segmentation.at(5, 4), uint8_t((5 + 4 + k) % 6));
    EXPECT_EQ(f.confidence.at(7, 1), uint8_t(207 + k));
    EXPECT_EQ(f.rgb.at(2, 3).r, 60);
    EXPECT_EQ(f.rgb.at(2, 3).g, 120);
    EXPECT_EQ(f.rgb.at(2, 3).b, 50 * k);
  }
}

TEST_F(DatasetReader, MatchesStreamsByNearestTimestampLikeTum) {
  // A real recording: colour 10 ms after depth, poses at 100 Hz.
  std::vector<StampedPath> rgb;
  for (int k = 0; k < kFrames; ++k) rgb.push_back({10.01 + 0.5 * k, "rgb/" + Name(k)});
  WriteTumList(dir_ / "rgb.txt", rgb, "");
  std::vector<StampedPose> poses;
  for (int i = 0; i <= 120; ++i) {
    Pose X = Pose::Identity();
    X.translation() = Vec3(0.001 * i, 0, 0);
    poses.push_back({9.997 + 0.01 * i, X});
  }
  WriteTumPoses(dir_ / "odometry.txt", poses, "");
  const SensorStream s = ReadSensorStream(dir_);
  ASSERT_EQ(s.frames.size(), size_t(kFrames));
  // Depth at 10.5 takes the pose stamped 10.497 (i = 50).
  EXPECT_NEAR(s.frames[1].X_WC.translation().x(), 0.050, 1e-9);
  EXPECT_EQ(s.frames[1].rgb.at(2, 3).b, 50);
}

TEST_F(DatasetReader, WithoutAConfidenceFolderEveryLabelIsCertain) {
  fs::remove_all(dir_ / "confidence");
  const SensorStream s = ReadSensorStream(dir_);
  ASSERT_EQ(s.frames.size(), size_t(kFrames));
  EXPECT_TRUE(s.frames[0].confidence.empty());
}

TEST_F(DatasetReader, ReadsTheSecondaryLabelsWhenThereAreAny) {
  // Without a secondary/ folder (older datasets): empty images.
  for (const SensorFrame& f : ReadSensorStream(dir_).frames) EXPECT_TRUE(f.secondary.empty());
  fs::create_directories(dir_ / "secondary");
  std::vector<LabelImage> written;
  for (int k = 0; k < kFrames; ++k) {
    LabelImage s(kW, kH);
    for (int v = 0; v < kH; ++v)
      for (int u = 0; u < kW; ++u) s.at(u, v) = uint8_t((u * 3 + v + k) % 8);  // every flag combination
    WritePng(dir_ / "secondary" / Name(k), s);
    written.push_back(s);
  }
  const SensorStream s = ReadSensorStream(dir_);
  ASSERT_EQ(s.frames.size(), size_t(kFrames));
  for (int k = 0; k < kFrames; ++k) {
    EXPECT_EQ(s.frames[size_t(k)].secondary.width, kW);
    EXPECT_EQ(s.frames[size_t(k)].secondary.data, written[size_t(k)].data);
  }
  // A folder, then every frame needs its image, of the camera's size and
  // with SecondaryFlag bits only.
  WritePng(dir_ / "secondary" / Name(1), LabelImage(kW, kH + 1, 0));
  ExpectInputError([&] { ReadSensorStream(dir_); },
                   {Path("secondary/" + Name(1)), "image is 8x7", Path("camera.json"), "says 8x6"});
  LabelImage bad(kW, kH, 4);
  bad.at(5, 2) = 6 | 16;
  WritePng(dir_ / "secondary" / Name(1), bad);
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("secondary/" + Name(1)), "(5, 2)", "value 22"});
  fs::remove(dir_ / "secondary" / Name(1));
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("secondary/" + Name(1)), "file not found"});
}

TEST_F(DatasetReader, NeverOpensTheGroundTruth) {
  // Truth files that would fail to parse are simply not read.
  WriteText("groundtruth.txt", "garbage\n");
  fs::create_directories(dir_ / "semantic");
  WriteText("semantic/000000.png", "not a png");
  EXPECT_NO_THROW(ReadSensorStream(dir_));
}

TEST_F(DatasetReader, CorruptOrMissingImagesNameTheFile) {
  // Truncated: the header survives, the rest is lost.
  const std::string bytes = ReadTextFile(dir_ / "depth" / Name(1));
  WriteText("depth/" + Name(1), bytes.substr(0, bytes.size() / 2));
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("depth/" + Name(1)), "corrupt PNG"});
  WriteText("depth/" + Name(1), "this is not an image at all");
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("depth/" + Name(1)), "not a PNG"});
  // Right signature and trailer, broken data in between.
  std::string mangled = bytes;
  for (size_t i = 40; i + 20 < mangled.size(); ++i) mangled[i] = char(0x5a);
  WriteText("depth/" + Name(1), mangled);
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("depth/" + Name(1)), "corrupt PNG"});
  // 8-bit where 16-bit depth belongs.
  WritePng(dir_ / "depth" / Name(1), LabelImage(kW, kH, 7));
  ExpectInputError([&] { ReadSensorStream(dir_); },
                   {Path("depth/" + Name(1)), "expected a 16-bit single-channel PNG, found 8-bit 1-channel"});
  WritePng(dir_ / "depth" / Name(1), Image<uint16_t>(kW, kH, 100));
  fs::remove(dir_ / "segmentation" / Name(2));
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("segmentation/" + Name(2)), "file not found"});
}

TEST_F(DatasetReader, AnImageOfTheWrongSizeNamesBothFiles) {
  WritePng(dir_ / "segmentation" / Name(0), LabelImage(kW - 1, kH, 1));
  ExpectInputError([&] { ReadSensorStream(dir_); },
                   {Path("segmentation/" + Name(0)), "image is 7x6", Path("camera.json"), "says 8x6"});
}

TEST_F(DatasetReader, CameraJsonProblemsNameTheFileAndTheField) {
  for (const char* field : {"width", "fx", "cy", "depth_scale", "max_depth"}) {
    SetUp();
    EditCamera([&](Json& j) { j.erase(field); });
    ExpectInputError([&] { ReadSensorStream(dir_); },
                     {Path("camera.json"), std::string("missing field '") + field + "'"});
  }
  SetUp();
  EditCamera([](Json& j) { j["fx"] = -3.0; });
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("camera.json"), "fx", "positive"});
  EditCamera([](Json& j) {
    j["fx"] = 10.0;
    j["depth_scale"] = 0;
  });
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("camera.json"), "depth_scale"});
  WriteText("camera.json", "{\"width\": 8,\n\"height\": }\n");
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("camera.json") + ":2", "not valid JSON"});
  fs::remove(dir_ / "camera.json");
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("camera.json"), "file not found"});
}

TEST_F(DatasetReader, PoseFileProblemsNameTheFileAndLine) {
  const std::string good = "# odometry\n10.0 0 0 0 0 0 0 1\n10.5 0 0 0 0 0 0 1\n";
  WriteText("odometry.txt", good + "10.4 0 0 0 0 0 0 1\n");
  ExpectInputError([&] { ReadSensorStream(dir_); },
                   {Path("odometry.txt") + ":4", "timestamp 10.4", "increase strictly"});
  WriteText("odometry.txt", good + "10.5 0 0 0 0 0 0 1\n");  // repeated
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("odometry.txt") + ":4", "increase strictly"});
  WriteText("odometry.txt", good + "11.0 0 0 0 0.5 0 0 0.5\n");
  ExpectInputError([&] { ReadSensorStream(dir_); },
                   {Path("odometry.txt") + ":4", "bad quaternion", "norm 0.707"});
  WriteText("odometry.txt", good + "11.0 0 0 0 nan 0 0 1\n");
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("odometry.txt") + ":4", "qx", "not a finite number"});
  WriteText("odometry.txt", good + "11.0 0 0 0 0 0 1\n");
  ExpectInputError([&] { ReadSensorStream(dir_); },
                   {Path("odometry.txt") + ":4", "expected 8 fields", "found 7"});
  WriteText("odometry.txt", good + "11.0 0 0 zero 0 0 0 1\n");
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("odometry.txt") + ":4", "tz 'zero' is not a number"});
  // The third depth frame (t = 11.0) has no pose.
  WriteText("odometry.txt", good);
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("odometry.txt"), "no entry within 0.02 s", "t = 11"});
}

TEST_F(DatasetReader, ImageListProblemsNameTheFileAndLine) {
  WriteText("depth.txt", "10.0 depth/000000.png\n9.0 depth/000001.png\n");
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("depth.txt") + ":2", "increase strictly"});
  WriteText("depth.txt", "10.0 depth/000000.png extra\n");
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("depth.txt") + ":1", "expected 2 fields"});
  WriteText("depth.txt", "# nothing\n");
  ExpectInputError([&] { ReadSensorStream(dir_); }, {Path("depth.txt"), "no frames"});
  ExpectInputError([&] { ReadSensorStream(dir_ / "nope"); }, {"nope", "dataset folder not found"});
}

TEST(Tum, PosesRoundTripAndKeepOneQuaternionSign) {
  const fs::path file = fs::temp_directory_path() / "pb_tum_roundtrip.txt";
  std::vector<StampedPose> poses;
  for (int k = 0; k < 50; ++k) {
    Pose X = Pose::Identity();
    X.linear() = Eigen::AngleAxisd(0.13 * k - 3.0, Vec3(std::sin(k), 1.0, std::cos(k)).normalized())
                     .toRotationMatrix();
    X.translation() = Vec3(std::sin(0.7 * k), -2.0 + 0.1 * k, 1.0 / (k + 1));
    poses.push_back({1305031102.175304 + k / 30.0, X});
  }
  WriteTumPoses(file, poses, "round trip\ntwo comment lines");
  const std::vector<StampedPose> back = ReadTumPoses(file);
  ASSERT_EQ(back.size(), poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_NEAR(back[k].t, poses[k].t, 1e-6);
    EXPECT_LT((back[k].X_WC.translation() - poses[k].X_WC.translation()).norm(), 1e-8);
    EXPECT_LT(RotationAngle(back[k].X_WC.linear(), poses[k].X_WC.linear()), 1e-8);
  }
  for (const std::string line : {"# round trip", "# two comment lines", "# timestamp tx ty tz qx qy qz qw"})
    EXPECT_NE(ReadTextFile(file).find(line), std::string::npos);
  // qw >= 0 on every line.
  std::ifstream in(file);
  for (std::string l; std::getline(in, l);) {
    if (l.empty() || l[0] == '#') continue;
    std::istringstream words(l);
    double v[8];
    for (double& x : v) words >> x;
    EXPECT_GE(v[7], 0.0) << l;
  }
  fs::remove(file);
}

TEST(Tum, ListsRoundTripAndSkipCommentsAndBlankLines) {
  const fs::path file = fs::temp_directory_path() / "pb_tum_list.txt";
  WriteTumList(file, {{0.0, "rgb/000000.png"}, {0.033333, "rgb/000001.png"}}, "colour");
  std::ofstream(file, std::ios::app) << "\n   \n# trailing comment\n";
  const auto list = ReadTumList(file);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1].path, "rgb/000001.png");
  EXPECT_NEAR(list[1].t, 0.033333, 1e-9);
  fs::remove(file);
  ExpectInputError([&] { ReadTumList(file); }, {file.string(), "file not found"});
}

TEST(Tum, AQuaternionRoundedToFewDecimalsIsAccepted) {
  const fs::path file = fs::temp_directory_path() / "pb_tum_rounded.txt";
  std::ofstream(file) << "1.0 1 2 3 0.6574 0.6126 -0.2949 -0.3248\n";  // TUM fr1/xyz style
  const auto poses = ReadTumPoses(file);
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_NEAR(poses[0].X_WC.linear().determinant(), 1.0, 1e-12);
  fs::remove(file);
}

TEST(ImageIo, DepthUnitsRoundToTheNearestFifthOfAMillimetre) {
  DepthImage d(6, 1);
  d.data = {0.0f, 0.43213f, -1.0f, std::numeric_limits<float>::quiet_NaN(), 13.2f, 13.1f};
  const Image<uint16_t> units = EncodeDepth(d);
  EXPECT_EQ(units.data[0], 0);
  EXPECT_EQ(units.data[1], 2161);  // 2160.65 -> 2161
  EXPECT_EQ(units.data[2], 0);
  EXPECT_EQ(units.data[3], 0);
  EXPECT_EQ(units.data[4], 0);  // beyond 65535 / 5000 m: no data, not a clamped depth
  EXPECT_EQ(units.data[5], 65500);
  const DepthImage back = DecodeDepth(units);
  EXPECT_NEAR(back.data[1], 0.43213, 0.5 / 5000);
  EXPECT_EQ(back.data[0], 0.0f);
}

TEST(ImageIo, EveryFormatRoundTripsAndAWrongFormatIsNamed) {
  const fs::path dir = fs::temp_directory_path() / "pb_image_io";
  fs::create_directories(dir);
  Image<uint16_t> wide(5, 3);
  LabelImage gray(5, 3);
  RgbImage rgb(5, 3);
  for (size_t i = 0; i < 15; ++i) {
    wide.data[i] = uint16_t(4000 * i + 7);
    gray.data[i] = uint8_t(17 * i);
    rgb.data[i] = Rgb8{uint8_t(i), uint8_t(100 + i), uint8_t(250 - i)};
  }
  WritePng(dir / "wide.png", wide);
  WritePng(dir / "gray.png", gray);
  WritePng(dir / "rgb.png", rgb);
  EXPECT_EQ(ReadPngGray16(dir / "wide.png").data, wide.data);
  EXPECT_EQ(ReadPngGray8(dir / "gray.png").data, gray.data);
  const RgbImage back = ReadPngRgb8(dir / "rgb.png");
  for (size_t i = 0; i < 15; ++i) {
    EXPECT_EQ(back.data[i].r, rgb.data[i].r);
    EXPECT_EQ(back.data[i].g, rgb.data[i].g);
    EXPECT_EQ(back.data[i].b, rgb.data[i].b);
  }
  ExpectInputError([&] { ReadPngRgb8(dir / "gray.png"); },
                   {(dir / "gray.png").string(), "expected an 8-bit RGB PNG, found 8-bit 1-channel"});
  ExpectInputError([&] { ReadPngGray8(dir / "wide.png"); }, {"found 16-bit 1-channel"});
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pb::pipeline
