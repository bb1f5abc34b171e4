#include "sim/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/config.h"
#include "core/error.h"

namespace pb::sim {
namespace {

TEST(CameraParams, IntrinsicsFollowTheFieldOfView) {
  CameraParams p;
  p.width = 848;
  p.height = 480;
  p.hfov_deg = 87.0;
  const CameraIntrinsics k = p.Intrinsics();
  EXPECT_EQ(k.width, 848);
  EXPECT_EQ(k.height, 480);
  EXPECT_NEAR(k.fx, 0.5 * 848 / std::tan(0.5 * 87.0 * std::numbers::pi / 180.0), 1e-9);
  EXPECT_DOUBLE_EQ(k.fy, k.fx);
  EXPECT_DOUBLE_EQ(k.min_depth, p.min_depth);
  EXPECT_DOUBLE_EQ(k.max_depth, p.max_depth);
  // The edge pixel's ray leaves at half the field of view.
  EXPECT_NEAR(std::atan(k.Ray(-0.5, k.cy).x()), -0.5 * 87.0 * std::numbers::pi / 180.0, 1e-9);
}

TEST(CameraParams, RejectsInvertedDepthRangeNamingTheFields) {
  CameraParams p;
  p.min_depth = 1.0;
  p.max_depth = 0.5;
  try {
    p.Validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("min_depth"), std::string::npos) << m;
    EXPECT_NE(m.find("max_depth"), std::string::npos) << m;
  }
  EXPECT_THROW(p.Intrinsics(), InputError);
}

TEST(CameraParams, YamlWithInvertedRangeFailsWithItsPath) {
  const YAML::Node node = YAML::Load("min_depth: 2.0\nmax_depth: 1.0\n");
  try {
    ReadConfigNode<CameraParams>(node, "scene.yaml", "camera");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("camera"), std::string::npos) << m;
    EXPECT_NE(m.find("min_depth"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace pb::sim
