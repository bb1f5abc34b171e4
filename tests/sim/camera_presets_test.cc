// Camera presets: the sensor facts of REFERENCE.md section 2, the "preset
// first, then overrides" rule of the config, and RenderDataset, which runs
// every sensor model of a SensorParams.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/classes.h"
#include "core/config.h"
#include "core/error.h"
#include "sim/camera.h"
#include "sim/sensor_model.h"

namespace pb::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Spec {
  const char* preset;
  int width, height;
  double hfov_deg, vfov_deg;
  double min_depth;
  const char* model;
  double baseline_m;      // 0: not a triangulating sensor
  double disparity_step;  // px
};

// REFERENCE.md section 2 (and the task's Kinect v1 numbers).
const Spec kSpecs[] = {
    {"realsense_d405", 848, 480, 87, 58, 0.07, "stereo", 0.018, 1.0 / 32},
    {"realsense_d435", 848, 480, 87, 58, 0.28, "stereo", 0.050, 1.0 / 32},
    {"realsense_l515", 640, 480, 70, 55, 0.25, "tof", 0, 0},
    {"kinect_v1", 640, 480, 57, 43, 0.5, "kinect_nguyen", 0.075, 1.0 / 8},
};

TEST(CameraPresets, MatchTheSensorSheets) {
  for (const Spec& s : kSpecs) {
    SCOPED_TRACE(s.preset);
    const CameraParams p = CameraParams::FromPreset(s.preset);
    EXPECT_EQ(p.preset, s.preset);
    EXPECT_EQ(p.width, s.width);
    EXPECT_EQ(p.height, s.height);
    EXPECT_DOUBLE_EQ(p.hfov_deg, s.hfov_deg);
    EXPECT_DOUBLE_EQ(p.min_depth, s.min_depth);
    EXPECT_GT(p.max_depth, 0.45);
    EXPECT_EQ(p.depth.model, s.model);
    if (s.baseline_m > 0) {
      EXPECT_DOUBLE_EQ(p.depth.baseline_m, s.baseline_m);
      EXPECT_DOUBLE_EQ(p.depth.disparity_step_px, s.disparity_step);
    }
    EXPECT_GT(p.depth.depth_unit_m, 0.0);
    const CameraIntrinsics k = p.Intrinsics();
    EXPECT_NEAR(2 * std::atan(0.5 * k.width / k.fx) / kDeg, s.hfov_deg, 1e-9);
    // Square pixels: the vertical field of view follows, within the sheets'
    // tolerance of the nominal value.
    EXPECT_NEAR(2 * std::atan(0.5 * k.height / k.fy) / kDeg, s.vfov_deg, 2.0);
    EXPECT_DOUBLE_EQ(k.min_depth, p.min_depth);
  }
  const CameraParams ideal = CameraParams::FromPreset("ideal");
  EXPECT_EQ(ideal.depth.model, "ideal");
  EXPECT_EQ(ToJson(ideal), ToJson(CameraParams{}));
  EXPECT_EQ(CameraPresetNames().size(), 5u);
}

TEST(CameraPresets, D405FocalLengthGivesTheTuningGuideRms) {
  // RMS = z^2 s / (f B) with s = 0.08: the guide's 0.40 mm at 0.2 m and
  // 2.5 mm at 0.5 m for the D405.
  const CameraParams p = CameraParams::FromPreset("realsense_d405");
  const double f = p.Intrinsics().fx, B = p.depth.baseline_m, s = p.depth.subpixel_px;
  EXPECT_NEAR(0.2 * 0.2 * s / (f * B), 0.40e-3, 0.02e-3);
  EXPECT_NEAR(0.5 * 0.5 * s / (f * B), 2.5e-3, 0.1e-3);
}

struct Config {
  SensorParams sensors;
  template <class A>
  void Visit(A& a) {
    sensors.Visit(a);  // camera.*, segmentation.*, pose.* at the top level
  }
};

TEST(CameraPresets, PresetFirstThenOverridesFromTheCommandLine) {
  const Config c = LoadConfig<Config>(
      "", {"camera.preset=realsense_d405", "camera.width=640", "camera.depth.subpixel_px=0.05"});
  const CameraParams& cam = c.sensors.camera;
  EXPECT_EQ(cam.preset, "realsense_d405");
  EXPECT_EQ(cam.width, 640);                  // overridden
  EXPECT_EQ(cam.height, 480);                 // from the preset
  EXPECT_DOUBLE_EQ(cam.hfov_deg, 87.0);       // from the preset
  EXPECT_DOUBLE_EQ(cam.min_depth, 0.07);      // from the preset
  EXPECT_EQ(cam.depth.model, "stereo");       // from the preset
  EXPECT_DOUBLE_EQ(cam.depth.baseline_m, 0.018);
  EXPECT_DOUBLE_EQ(cam.depth.subpixel_px, 0.05);  // overridden
}

TEST(CameraPresets, OverridesWinWhateverTheirOrderInTheFile) {
  const YAML::Node node = YAML::Load("width: 1024\nheight: 768\npreset: realsense_l515\n");
  const CameraParams p = ReadConfigNode<CameraParams>(node, "cam.yaml", "camera");
  EXPECT_EQ(p.width, 1024);
  EXPECT_EQ(p.height, 768);
  EXPECT_DOUBLE_EQ(p.hfov_deg, 70.0);
  EXPECT_EQ(p.depth.model, "tof");
}

TEST(CameraPresets, ResolvedConfigReadsBackToTheSameCamera) {
  const Config c = LoadConfig<Config>("", {"camera.preset=kinect_v1", "camera.max_depth=3.5",
                                           "segmentation.preset=vid2cuts_ddrnet",
                                           "pose.preset=arm"});
  const std::string yaml = ToYaml(c);
  ConfigDocument doc;
  doc.root = YAML::Load(yaml);
  const Config back = ReadConfig<Config>(doc);
  EXPECT_EQ(ToJson(back), ToJson(c));
  EXPECT_DOUBLE_EQ(back.sensors.camera.max_depth, 3.5);
  EXPECT_EQ(back.sensors.segmentation.classes.size(), 7u);
}

TEST(CameraPresets, UnknownPresetNamesItAndTheValidOnes) {
  for (const char* key : {"camera.preset", "segmentation.preset", "pose.preset"}) {
    SCOPED_TRACE(key);
    try {
      LoadConfig<Config>("", {std::string(key) + "=realsense_d999"});
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("realsense_d999"), std::string::npos) << m;
      EXPECT_NE(m.find(key), std::string::npos) << m;
    }
  }
  try {
    LoadConfig<Config>("", {"camera.preset=realsense_d999"});
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const auto& name : CameraPresetNames()) EXPECT_NE(m.find(name), std::string::npos) << m;
  }
  try {
    CameraParams::FromPreset("zed2");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("zed2"), std::string::npos) << m;
    EXPECT_NE(m.find("realsense_l515"), std::string::npos) << m;
  }
  EXPECT_THROW(SegmentationParams::FromPreset("unet"), InputError);
  EXPECT_THROW(PoseNoiseParams::FromPreset("gps"), InputError);
}

TEST(CameraPresets, InvalidDepthModelFieldsAreNamed) {
  try {
    LoadConfig<Config>("", {"camera.preset=realsense_d435", "camera.depth.thin_none_px=0.5"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("thin_none_px"), std::string::npos) << m;
  }
  try {
    LoadConfig<Config>("", {"camera.depth.model=sonar"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("sonar"), std::string::npos) << m;
    EXPECT_NE(m.find("kinect_nguyen"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace pb::sim

namespace pb::sim {
namespace {

// A cordon-like tube in front of a wall, seen along a short arc.
struct SmallScan {
  Scene scene;
  std::vector<TimedPose> trajectory;
  SmallScan() {
    Tube t;
    for (double x : {-0.5, 0.5}) t.points.emplace_back(float(x), 0.0f, 1.0f, 0.01f);
    t.cls = ToId(SemanticClass::kCane);
    t.instance = 4;
    scene.tubes.push_back(t);
    Mesh wall;
    wall.vertices = {Vec3f(-3, -0.3f, -1), Vec3f(3, -0.3f, -1), Vec3f(3, -0.3f, 3),
                     Vec3f(-3, -0.3f, 3)};
    wall.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
    wall.cls = ToId(SemanticClass::kPost);
    scene.meshes.push_back(wall);
    TrajectoryParams tp;
    tp.views_per_region = 4;
    tp.distance = 0.35;
    trajectory = MakeTrajectory(tp, {Vec3(0, 0, 0.95)});
  }
};

TEST(RenderDataset, IdealSensorsReproduceTheIdealDataset) {
  const SmallScan scan;
  Rng rng(1);
  const SensorParams ideal;
  const Dataset a = RenderDataset(scan.scene, ideal, scan.trajectory, rng);
  const Dataset b = RenderIdealDataset(EmbreeRenderer(scan.scene), ideal.camera.Intrinsics(), scan.trajectory);
  ASSERT_EQ(a.sensors.frames.size(), b.sensors.frames.size());
  for (size_t i = 0; i < a.sensors.frames.size(); ++i) {
    EXPECT_EQ(a.sensors.frames[i].depth.data, b.sensors.frames[i].depth.data);
    EXPECT_EQ(a.sensors.frames[i].segmentation.data, b.sensors.frames[i].segmentation.data);
    EXPECT_EQ(a.sensors.frames[i].confidence.data, b.sensors.frames[i].confidence.data);
    EXPECT_TRUE(a.sensors.frames[i].X_WC.isApprox(b.sensors.frames[i].X_WC, 1e-12));
    EXPECT_EQ(a.semantic[i].data, b.semantic[i].data);
  }
}

TEST(RenderDataset, RealisticSensorsAreSeededAndUseOneStreamPerModel) {
  const SmallScan scan;
  SensorParams real;
  real.camera = CameraParams::FromPreset("realsense_d405");
  real.segmentation = SegmentationParams::FromPreset("vid2cuts_ddrnet");
  real.pose = PoseNoiseParams::FromPreset("odometry");
  Rng r1(7), r2(7);
  const Dataset a = RenderDataset(scan.scene, real, scan.trajectory, r1);
  const Dataset b = RenderDataset(scan.scene, real, scan.trajectory, r2);
  ASSERT_EQ(a.sensors.frames.size(), scan.trajectory.size());
  EXPECT_EQ(a.sensors.camera.width, 848);
  for (size_t i = 0; i < a.sensors.frames.size(); ++i) {
    const SensorFrame& f = a.sensors.frames[i];
    EXPECT_EQ(f.depth.data, b.sensors.frames[i].depth.data);
    EXPECT_EQ(f.segmentation.data, b.sensors.frames[i].segmentation.data);
    EXPECT_EQ(f.confidence.data, b.sensors.frames[i].confidence.data);
    EXPECT_TRUE(f.X_WC.matrix() == b.sensors.frames[i].X_WC.matrix());
    EXPECT_TRUE(a.X_WC_true[i].matrix() == scan.trajectory[i].X_WC.matrix());
    EXPECT_NE(f.segmentation.data, a.semantic[i].data);  // the network errs
    if (i > 0) {
      EXPECT_FALSE(f.X_WC.isApprox(a.X_WC_true[i], 1e-9));  // odometry drifts
    }
  }
  // Another segmentation model leaves depth and poses untouched.
  SensorParams other = real;
  other.segmentation = SegmentationParams::FromPreset("moderate");
  Rng r3(7);
  const Dataset c = RenderDataset(scan.scene, other, scan.trajectory, r3);
  for (size_t i = 0; i < c.sensors.frames.size(); ++i) {
    EXPECT_EQ(c.sensors.frames[i].depth.data, a.sensors.frames[i].depth.data);
    EXPECT_TRUE(c.sensors.frames[i].X_WC.matrix() == a.sensors.frames[i].X_WC.matrix());
  }
}

}  // namespace
}  // namespace pb::sim
