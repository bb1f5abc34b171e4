// The Embree renderer's RGB has texture enough for feature-based odometry:
// surfaces carry intensity structure beyond their shading, a corner
// detector finds features on the plant, and ORB matches between consecutive
// frames of a scan recover the camera's motion.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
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
  const testing::VineScan vine = testing::GrownVineScan();
  const Scene& scene = vine.scene;
  const std::vector<TimedPose>& poses = vine.poses;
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

// Frame-to-frame visual odometry as an RGB-D SLAM front end does it: ORB
// features of frame a lifted to 3D by its depth, matched to frame b, and
// the motion from a PnP RANSAC. Returns the number of inliers (0 when it
// fails) and the errors against the true relative pose.
struct OdometryStep {
  int inliers = 0;
  double translation_mm = 0, rotation_deg = 0;
};

OdometryStep Odometry(const RenderedFrame& a, const RenderedFrame& b, const CameraIntrinsics& k,
                      const Pose& X_WCa, const Pose& X_WCb) {
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(/*nfeatures=*/1500);
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  orb->detectAndCompute(Grey(a.rgb), cv::noArray(), ka, da);
  orb->detectAndCompute(Grey(b.rgb), cv::noArray(), kb, db);
  if (ka.empty() || kb.empty()) return {};
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_HAMMING).knnMatch(da, db, knn, 2);
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance > 0.8f * m[1].distance) continue;  // Lowe's ratio test
    const cv::Point2f pa = ka[size_t(m[0].queryIdx)].pt;
    const float z = a.depth.at(int(std::lround(pa.x)), int(std::lround(pa.y)));
    if (!(z > 0.0f)) continue;
    object.emplace_back(float(z * (pa.x - k.cx) / k.fx), float(z * (pa.y - k.cy) / k.fy), z);
    image.push_back(kb[size_t(m[0].trainIdx)].pt);
  }
  if (object.size() < 6) return {};
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  if (!cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false, 500, 2.0f, 0.999, inliers))
    return {};
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  Pose X_CbCa = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X_CbCa.linear()(r, c) = R(r, c);
    X_CbCa.translation()[r] = tvec.at<double>(r);
  }
  const Pose error = (X_WCb.inverse() * X_WCa).inverse() * X_CbCa;
  return {int(inliers.size()), 1e3 * error.translation().norm(),
          Eigen::AngleAxisd(error.linear()).angle() * 180.0 / 3.14159265358979};
}

std::string Describe(const OdometryStep& s) {
  return std::to_string(s.inliers) + " inliers, " + std::to_string(s.translation_mm) + " mm, " +
         std::to_string(s.rotation_deg) + " deg";
}

TEST(EmbreeRendererTexture, OrbOdometryRecoversTheMotionBetweenScanFrames) {
  // A zigzag scan of a full vine at 5 images/s (1 cm between frames), every
  // tenth step: ORB matches alone bring each step's motion back within
  // 3 mm and 0.3 deg. (Canes against sky and ground give flat albedo
  // corners too, so here texture adds matches rather than making them.)
  TrajectoryParams zigzag;
  zigzag.type = "zigzag";
  zigzag.frame_rate = 5.0;
  const testing::VineScan vine = testing::GrownVineScan(zigzag);
  const Scene& scene = vine.scene;
  const std::vector<TimedPose>& poses = vine.poses;
  const CameraIntrinsics camera = CameraParams{}.Intrinsics();
  const EmbreeRenderer textured(scene);
  EmbreeRendererParams flat_params;
  flat_params.texture = false;
  const EmbreeRenderer flat(scene, flat_params);
  constexpr int kSteps = 12, kEvery = 10;
  ASSERT_GT(poses.size(), size_t(kEvery * (kSteps - 1) + 1));
  for (int s = 0; s < kSteps; ++s) {
    const Pose& X_a = poses[size_t(kEvery * s)].X_WC;
    const Pose& X_b = poses[size_t(kEvery * s) + 1].X_WC;
    const OdometryStep t = Odometry(textured.Render(X_a, camera), textured.Render(X_b, camera), camera, X_a, X_b);
    const OdometryStep f = Odometry(flat.Render(X_a, camera), flat.Render(X_b, camera), camera, X_a, X_b);
    RecordProperty("step_" + std::to_string(s), Describe(t) + "; flat: " + Describe(f));
    EXPECT_GE(t.inliers, 60) << "step " << s;
    EXPECT_LT(t.translation_mm, 3.0) << "step " << s;
    EXPECT_LT(t.rotation_deg, 0.3) << "step " << s;
  }
}

TEST(EmbreeRendererTexture, OdometryOverBareGroundNeedsTheTexture) {
  // A platform camera looking down at the ground between the rows, moving
  // 1 cm: with flat albedo the image is smooth shading, nothing to match;
  // the soil, grass and clods give ORB the motion within 3 mm and 0.3 deg.
  Scene scene;
  scene.meshes.push_back(AssembleScene(SceneParams{}, plants::PlantModel{}).meshes.at(0));
  const CameraIntrinsics camera = CameraParams{}.Intrinsics();
  const Pose X_a = LookAt(Vec3(0.1, 0.6, 0.8), Vec3(0.1, 0.6, 0.0), Vec3::UnitY());
  const Pose X_b = LookAt(Vec3(0.11, 0.6, 0.8), Vec3(0.11, 0.6, 0.0), Vec3::UnitY());
  EmbreeRendererParams flat_params;
  flat_params.texture = false;
  const EmbreeRenderer textured(scene), flat(scene, flat_params);
  const OdometryStep t = Odometry(textured.Render(X_a, camera), textured.Render(X_b, camera), camera, X_a, X_b);
  const OdometryStep f = Odometry(flat.Render(X_a, camera), flat.Render(X_b, camera), camera, X_a, X_b);
  RecordProperty("textured", Describe(t));
  RecordProperty("flat", Describe(f));
  EXPECT_GE(t.inliers, 60);
  EXPECT_LT(t.translation_mm, 3.0);
  EXPECT_LT(t.rotation_deg, 0.3);
  EXPECT_LT(f.inliers, 10);
}

}  // namespace
}  // namespace pb::sim
