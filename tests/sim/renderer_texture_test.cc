// The Embree renderer's RGB has texture enough for feature-based odometry:
// surfaces carry intensity structure beyond their shading, and a corner
// detector finds features on the plant.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <string>
#include <vector>

#include "core/classes.h"
#include "plants/grapevine.h"
#include "sim/camera.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/trajectory.h"
#include "sim_test_util.h"

namespace pb::sim {
namespace {

using testing::MakeTube;
using testing::OddCamera;

cv::Mat Grey(const RgbImage& rgb) {
  const cv::Mat colour(rgb.height, rgb.width, CV_8UC3, const_cast<Rgb8*>(rgb.data.data()));
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

// Pixels of class `cls` at least `margin` pixels inside its image.
cv::Mat Interior(const LabelImage& labels, SemanticClass cls, int margin) {
  cv::Mat mask(labels.height, labels.width, CV_8U);
  for (int v = 0; v < labels.height; ++v) {
    for (int u = 0; u < labels.width; ++u) mask.at<uint8_t>(v, u) = labels.at(u, v) == ToId(cls) ? 255 : 0;
  }
  cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * margin + 1, 2 * margin + 1)));
  return mask;
}

// Local intensity variance over `mask`: the mean square of the grey image
// minus its 7 x 7 Gaussian blur (grey levels^2). Shading, which changes
// over the whole surface, hardly contributes; texture does.
double LocalVariance(const cv::Mat& grey, const cv::Mat& mask) {
  cv::Mat g, blurred;
  grey.convertTo(g, CV_32F);
  cv::GaussianBlur(g, blurred, cv::Size(7, 7), 2.0);
  const cv::Mat detail = g - blurred;
  return cv::mean(detail.mul(detail), mask)[0];
}

// Mean squared Sobel gradient of the grey image over `mask` (grey levels^2
// per pixel^2).
double GradientEnergy(const cv::Mat& grey, const cv::Mat& mask) {
  cv::Mat gx, gy;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3, 0.125);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3, 0.125);
  return cv::mean(gx.mul(gx) + gy.mul(gy), mask)[0];
}

struct Views {
  RenderedFrame textured, flat;
};

Views RenderBoth(const Scene& scene, const Pose& X_WC, const CameraIntrinsics& camera) {
  EmbreeRendererParams flat;
  flat.texture = false;
  return {EmbreeRenderer(scene).Render(X_WC, camera), EmbreeRenderer(scene, flat).Render(X_WC, camera)};
}

TEST(EmbreeRendererTexture, CaneAndGroundCarryStructureBeyondTheirShading) {
  // A cane 12 mm thick seen from 0.3 m (its middle, away from the steep fall
  // of light towards its silhouette), and the ground seen from above: on
  // both, the texture adds local variance and gradients that flat albedo
  // (where only the light changes, smoothly, across the surface) lacks.
  Scene scene;
  scene.tubes.push_back(MakeTube({{-0.4, 0, 0.3}, {0.4, 0, 0.33}}, 0.006f, SemanticClass::kCane, 1));
  scene.meshes.push_back(AssembleScene(SceneParams{}, plants::PlantModel{}).meshes.at(0));
  ASSERT_EQ(scene.meshes[0].cls, ToId(SemanticClass::kGround));
  const CameraIntrinsics camera = OddCamera();
  struct Case {
    std::string name;
    Pose X_WC;
    SemanticClass cls;
    int margin;
  };
  for (const Case& c : {Case{"cane", LookAt(Vec3(0, 0.3, 0.31), Vec3(0, 0, 0.31)), SemanticClass::kCane, 4},
                        Case{"ground", LookAt(Vec3(0.1, 0.6, 0.8), Vec3(0.1, 0.6, 0.0), Vec3::UnitY()),
                             SemanticClass::kGround, 2}}) {
    const Views views = RenderBoth(scene, c.X_WC, camera);
    const cv::Mat mask = Interior(views.textured.semantic, c.cls, c.margin);
    ASSERT_GT(cv::countNonZero(mask), 2000) << c.name;
    const cv::Mat textured = Grey(views.textured.rgb), flat = Grey(views.flat.rgb);
    const double variance = LocalVariance(textured, mask), variance_flat = LocalVariance(flat, mask);
    const double energy = GradientEnergy(textured, mask), energy_flat = GradientEnergy(flat, mask);
    RecordProperty(c.name + "_local_variance", std::to_string(variance));
    RecordProperty(c.name + "_local_variance_flat", std::to_string(variance_flat));
    RecordProperty(c.name + "_gradient_energy", std::to_string(energy));
    RecordProperty(c.name + "_gradient_energy_flat", std::to_string(energy_flat));
    EXPECT_GT(variance, 5.0 * variance_flat + 4.0) << c.name << ": " << variance << " vs " << variance_flat;
    // Gradients include the light's fall across the cane, which texture
    // only adds to.
    EXPECT_GT(energy, 1.5 * energy_flat + 4.0) << c.name << ": " << energy << " vs " << energy_flat;
  }
}

TEST(EmbreeRendererTexture, CornerDetectorsFindFeaturesOnAVine) {
  // A full grown vine with its trellis and ground from the first view of its
  // scan: FAST and ORB find many features, most of them thanks to the
  // texture, and many on the plant itself.
  const plants::PlantModel plant =
      plants::GrowGrapevine(plants::GrapevineParams{}, agronomy::SpurPruningParams{}, 1);
  const Scene scene = AssembleScene(SceneParams{}, plant);
  std::vector<Vec3> targets;
  for (const auto& region : plant.regions) targets.push_back(region.anchor);
  const std::vector<TimedPose> poses = MakeTrajectory(TrajectoryParams{}, targets);
  ASSERT_FALSE(poses.empty());
  const CameraIntrinsics camera = CameraParams{}.Intrinsics();
  const Views views = RenderBoth(scene, poses[0].X_WC, camera);

  auto count = [&](const RenderedFrame& frame, size_t* on_plant) {
    std::vector<cv::KeyPoint> keypoints;
    cv::FAST(Grey(frame.rgb), keypoints, /*threshold=*/20);
    *on_plant = 0;
    for (const cv::KeyPoint& kp : keypoints) {
      *on_plant += IsPlantClass(FromId(frame.semantic.at(int(kp.pt.x), int(kp.pt.y))));
    }
    return keypoints.size();
  };
  size_t plant_textured = 0, plant_flat = 0;
  const size_t textured = count(views.textured, &plant_textured);
  const size_t flat = count(views.flat, &plant_flat);
  RecordProperty("fast_textured", std::to_string(textured));
  RecordProperty("fast_flat", std::to_string(flat));
  RecordProperty("fast_textured_on_plant", std::to_string(plant_textured));
  RecordProperty("fast_flat_on_plant", std::to_string(plant_flat));
  EXPECT_GE(textured, 800u);
  EXPECT_GE(textured, 2 * flat);
  EXPECT_GE(plant_textured, 150u);
  EXPECT_GE(2 * plant_textured, 3 * plant_flat);

  // ORB (FAST corners with a descriptor), as a visual odometry would use.
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(/*nfeatures=*/1000);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  orb->detectAndCompute(Grey(views.textured.rgb), cv::noArray(), keypoints, descriptors);
  RecordProperty("orb_textured", std::to_string(keypoints.size()));
  EXPECT_GE(keypoints.size(), 500u);
}

}  // namespace
}  // namespace pb::sim
