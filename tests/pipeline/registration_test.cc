#include "pipeline/registration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "core/error.h"
#include "pipeline/pipeline.h"
#include "tests/pipeline/synthetic.h"

namespace pb::pipeline {
namespace {

constexpr double kDeg = M_PI / 180.0;


// The spur region seen from the +y side at 0.4 m.
const Vec3 kTarget(0, 0, 1.06);
Pose FrontView() { return LookAt(kTarget + Vec3(0, 0.4, 0), kTarget); }

CameraCloudOf CloudsOf(const SensorStream& stream) {
  return [&stream](size_t k) { return BackprojectToCamera(stream.frames[k], stream.camera, {}); };
}

double TranslationError(const Pose& a, const Pose& b) { return (a.translation() - b.translation()).norm(); }
double RotationErrorDeg(const Pose& a, const Pose& b) { return RotationAngle(a.linear(), b.linear()) / kDeg; }

// Two renders of one view; the second is reported 10 mm and 3 degrees off
// (turned about the point it looks at). Registration puts it back.
SensorStream SameViewReportedOff(const testing::Scene& scene) {
  SensorStream stream;
  stream.camera = testing::VgaCamera();
  const Pose X_WC = FrontView();
  stream.frames.push_back(testing::RenderFrame(scene, stream.camera, X_WC));
  SensorFrame moved = testing::RenderFrame(scene, stream.camera, X_WC);
  const Vec3 p_C(0, 0, 0.4);
  Pose X_off = Pose::Identity();
  X_off.translate(Vec3(0.006, -0.008, 0.0) + p_C);
  X_off.rotate(Eigen::AngleAxisd(3 * kDeg, Vec3(1, 2, 0.5).normalized()));
  X_off.translate(-p_C);
  moved.X_WC = X_WC * X_off;
  stream.frames.push_back(std::move(moved));
  return stream;
}

class FrameToFrame : public ::testing::TestWithParam<const char*> {};

TEST_P(FrameToFrame, RealignsAViewReportedOffByAKnownMotion) {
  const testing::SpurRegion region = testing::MakeSpurRegion({0.0080, 0.0064, 0.0092});
  const SensorStream stream = SameViewReportedOff(region.scene);
  ASSERT_GT(TranslationError(stream.frames[1].X_WC, FrontView()), 0.009);
  RegistrationParams params;
  params.method = "frame_to_frame";
  params.objective = GetParam();
  // The 10 mm / 3 degree error moves points up to ~15 mm: wider than a
  // frame-to-frame step needs (the default 5 mm), so it is widened here.
  params.max_correspondence_distance = 0.02;
  params.max_iterations = 100;
  const Registration reg = RegisterFrames(stream, CloudsOf(stream), params);
  ASSERT_EQ(reg.use.size(), 2u);
  EXPECT_EQ(reg.use[0], FrameUse::kUsed);
  EXPECT_TRUE(reg.X_WC[0].isApprox(stream.frames[0].X_WC));
  ASSERT_EQ(reg.use[1], FrameUse::kUsed);
  EXPECT_LT(TranslationError(reg.X_WC[1], FrontView()), 0.0005);
  EXPECT_LT(RotationErrorDeg(reg.X_WC[1], FrontView()), 0.1);
}

// point_to_point is left out: from this start it stops in a local minimum
// 1.4 mm and 0.26 degrees off (its nearest-neighbour pairs slide along the
// canes), outside the tolerance here.
INSTANTIATE_TEST_SUITE_P(Objectives, FrameToFrame, ::testing::Values("point_to_plane", "gicp"));

// A frame of another object (a cane 15 cm from the camera, in front of the
// region) has nothing in common with the one before: not matched, kept at
// its reported motion, not fused; the next frame aligns to the last used.
TEST(FrameToFrameNoOverlap, IsNotMatchedAndNotFused) {
  const testing::SpurRegion region = testing::MakeSpurRegion({0.0080, 0.0064});
  testing::Scene stray;
  const Vec3 a(-0.05, 0.25, 1.05), b(0.05, 0.25, 1.08);
  stray.tubes.push_back({{a, b}, 0.005, SemanticClass::kCane});
  SensorStream stream;
  stream.camera = testing::VgaCamera();
  const Pose X_WC = FrontView();
  stream.frames.push_back(testing::RenderFrame(region.scene, stream.camera, X_WC));
  stream.frames.push_back(testing::RenderFrame(stray, stream.camera, X_WC));
  stream.frames.push_back(testing::RenderFrame(region.scene, stream.camera, X_WC));
  ASSERT_FALSE(BackprojectToCamera(stream.frames[1], stream.camera, {}).empty());

  PipelineParams params;
  params.registration.method = "frame_to_frame";
  const PipelineResult result = RunPipeline(stream, params, {});
  ASSERT_EQ(result.frame_use.size(), 3u);
  EXPECT_EQ(result.frame_use[0], FrameUse::kUsed);
  EXPECT_EQ(result.frame_use[1], FrameUse::kNotMatched);
  EXPECT_EQ(result.frame_use[2], FrameUse::kUsed);
  EXPECT_TRUE(result.poses[1].isApprox(X_WC));
  EXPECT_LT(TranslationError(result.poses[2], X_WC), 0.0005);
  ASSERT_FALSE(result.cloud.empty());
  for (const SemanticPoint& p : result.cloud) {
    const Vec3 q = p.p.cast<double>();
    const double s = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    ASSERT_GT((q - (a + s * (b - a))).norm(), 0.008) << "a point of the unmatched frame was fused";
  }
}

// A correction larger than the limits is rejected: the frame is discarded,
// keeps its reported motion and is not fused (VINUM drops frames whose
// transform is too large).
TEST(FrameToFrameCorrectionLimit, ATooLargeCorrectionIsDiscarded) {
  const testing::SpurRegion region = testing::MakeSpurRegion({0.0080, 0.0064, 0.0092});
  const SensorStream stream = SameViewReportedOff(region.scene);
  for (const char* limit : {"translation", "rotation"}) {
    SCOPED_TRACE(limit);
    RegistrationParams params;
    params.method = "frame_to_frame";
    params.max_correspondence_distance = 0.02;
    params.max_iterations = 100;
    // The needed correction is 10 mm and 3 degrees.
    if (std::string(limit) == "translation") params.max_correction_m = 0.005;
    else params.max_correction_deg = 1.0;
    const Registration reg = RegisterFrames(stream, CloudsOf(stream), params);
    ASSERT_EQ(reg.use.size(), 2u);
    EXPECT_EQ(reg.use[0], FrameUse::kUsed);
    EXPECT_EQ(reg.use[1], FrameUse::kDiscarded);
    EXPECT_LT((reg.X_WC[1].matrix() - stream.frames[1].X_WC.matrix()).norm(), 1e-9)
        << "a discarded frame keeps its reported motion";
  }
}

// points: all aligns every valid depth pixel (here the wire under the
// cordon too), and still puts the view back.
TEST(FrameToFrameAllPoints, AlignsEveryValidPixel) {
  const testing::SpurRegion region = testing::MakeSpurRegion({0.0080, 0.0064, 0.0092});
  const SensorStream stream = SameViewReportedOff(region.scene);
  const CameraCloud plant = BackprojectToCamera(stream.frames[0], stream.camera, {});
  const CameraCloud all = BackprojectToCamera(stream.frames[0], stream.camera, {}, false, /*plant_only=*/false);
  EXPECT_GT(all.size(), plant.size());
  EXPECT_TRUE(std::any_of(all.begin(), all.end(),
                          [](const CameraPoint& p) { return p.cls == ToId(SemanticClass::kWire); }));
  PipelineParams params;
  params.registration.method = "frame_to_frame";
  params.registration.points = "all";
  params.registration.max_correspondence_distance = 0.02;
  params.registration.max_iterations = 100;
  const PipelineResult result = RunPipeline(stream, params, {});
  ASSERT_EQ(result.frame_use[1], FrameUse::kUsed);
  EXPECT_LT(TranslationError(result.poses[1], FrontView()), 0.0005);
  EXPECT_LT(RotationErrorDeg(result.poses[1], FrontView()), 0.1);
}

// A stream of two scans of two regions 0.8 m apart (a robot moving on to
// the next pruning region): the first frame of the second scan is placed at
// its reported pose, as the stream's first frame is, and the second scan is
// registered to it; without the new-scan rule that frame has nothing to
// match and the rest of the stream is lost.
TEST(PoseGraphScans, AFarMoveStartsANewScanAtTheReportedPose) {
  const testing::SpurRegion region = testing::MakeSpurRegion({0.0080, 0.0064, 0.0092});
  const Vec3 shift(0.8, 0, 0);
  testing::Scene both = region.scene;
  for (testing::Tube t : region.scene.tubes) {
    for (Vec3& p : t.axis) p += shift;
    both.tubes.push_back(t);
  }
  const SensorStream a = SameViewReportedOff(both);
  SensorStream stream = a;
  Pose X_shift = Pose::Identity();
  X_shift.translate(shift);
  Pose reported_off = Pose::Identity();  // the new scan's start is reported 4 mm off
  reported_off.translate(Vec3(0.004, 0, 0));
  for (size_t k = 0; k < 2; ++k) {
    SensorFrame f = testing::RenderFrame(both, stream.camera, X_shift * FrontView());
    f.X_WC = X_shift * a.frames[k].X_WC * reported_off;
    f.timestamp = double(2 + k);
    stream.frames.push_back(std::move(f));
  }
  RegistrationParams params;
  params.method = "pose_graph";
  params.max_correspondence_distance = 0.02;
  params.max_iterations = 100;
  const Registration reg = RegisterFrames(stream, CloudsOf(stream), params);
  ASSERT_EQ(reg.use.size(), 4u);
  for (size_t k = 0; k < 4; ++k) EXPECT_EQ(reg.use[k], FrameUse::kUsed) << k;
  EXPECT_LT(TranslationError(reg.X_WC[1], FrontView()), 0.0005);
  EXPECT_EQ(reg.X_WC[2].matrix(), stream.frames[2].X_WC.matrix());
  // Frame 3 is registered to frame 2: the two views coincide.
  EXPECT_LT(TranslationError(reg.X_WC[3], reg.X_WC[2]), 0.0005);
  EXPECT_LT(RotationErrorDeg(reg.X_WC[3], reg.X_WC[2]), 0.1);

  params.new_scan_distance_m = 10.0;
  const Registration one_scan = RegisterFrames(stream, CloudsOf(stream), params);
  EXPECT_NE(one_scan.use[2], FrameUse::kUsed);
  EXPECT_NE(one_scan.use[3], FrameUse::kUsed);
}

// method none: exactly the reported poses, whatever they are.
TEST(RegisterFrames, NoneKeepsTheReportedPoses) {
  const testing::SpurRegion region = testing::MakeSpurRegion({0.0080});
  const SensorStream stream = SameViewReportedOff(region.scene);
  const Registration reg = RegisterFrames(stream, CloudsOf(stream), {});
  ASSERT_EQ(reg.X_WC.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(reg.X_WC[k].matrix(), stream.frames[k].X_WC.matrix());
    EXPECT_EQ(reg.use[k], FrameUse::kUsed);
  }
}

// The registration block as a run config holds it.
struct Config {
  PipelineParams pipeline;
  template <class A>
  void Visit(A& a) {
    a("pipeline", pipeline, "pipeline");
  }
};

std::string ErrorOf(const std::vector<std::string>& overrides) {
  try {
    LoadConfig<Config>("", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RegistrationParams, BadValuesAreRejectedNamingTheKey) {
  std::string msg = ErrorOf({"pipeline.registration.objective=foo"});
  EXPECT_NE(msg.find("pipeline.registration.objective"), std::string::npos) << msg;
  msg = ErrorOf({"pipeline.registration.max_correspondence_distance=-0.005"});
  EXPECT_NE(msg.find("pipeline.registration.max_correspondence_distance = -0.005"), std::string::npos) << msg;
  msg = ErrorOf({"pipeline.registration.voxel_size=-1"});
  EXPECT_NE(msg.find("pipeline.registration.voxel_size"), std::string::npos) << msg;
  msg = ErrorOf({"pipeline.registration.method=frame_to_frame", "pipeline.registration.normal_radius=0.001"});
  EXPECT_NE(msg.find("normal_radius (0.001) must be greater than voxel_size"), std::string::npos) << msg;
  EXPECT_EQ(ErrorOf({"pipeline.registration.method=frame_to_frame", "pipeline.registration.objective=gicp"}), "");
}

}  // namespace
}  // namespace pb::pipeline

namespace pb::pipeline {
namespace {

// An arc of views in front of the region whose reported poses drift by
// 1 mm and 0.3 degrees more with every frame (odometry drift: 6.7 mm at
// the end). The pose graph (frame-to-frame edges plus loop closures to the
// frames before) places every frame within 2 mm and 0.25 degrees of the
// truth, under a quarter of the drift; measured here at the default 3 mm
// voxels 1.53 mm and 0.21 deg, frame_to_frame alone 1.78 mm (at 2 mm
// voxels 1.2 and 1.15 mm: these thin canes lose points to coarser voxels).
TEST(PoseGraphRegistration, RemovesOdometryDriftAlongAnArc) {
  const testing::SpurRegion region = testing::MakeSpurRegion({0.0080, 0.0064, 0.0092});
  const testing::DriftingScan scan = testing::MakeDriftingArc(region.scene, kTarget);
  const SensorStream& stream = scan.stream;
  const std::vector<Pose>& truth = scan.truth;
  RegistrationParams params;
  params.method = "pose_graph";
  params.max_correspondence_distance = 0.01;
  const Registration reg = RegisterFrames(stream, CloudsOf(stream), params);
  params.method = "frame_to_frame";
  const Registration chain = RegisterFrames(stream, CloudsOf(stream), params);
  ASSERT_EQ(reg.X_WC.size(), truth.size());
  double worst_none = 0, worst_chain = 0, worst_graph = 0;
  for (size_t k = 0; k < truth.size(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    EXPECT_EQ(reg.use[k], FrameUse::kUsed);
    EXPECT_LT(RotationErrorDeg(reg.X_WC[k], truth[k]), 0.25);
    worst_graph = std::max(worst_graph, TranslationError(reg.X_WC[k], truth[k]));
    worst_chain = std::max(worst_chain, TranslationError(chain.X_WC[k], truth[k]));
    worst_none = std::max(worst_none, TranslationError(stream.frames[k].X_WC, truth[k]));
  }
  std::cout << "worst position error: none " << worst_none * 1e3 << " mm, frame_to_frame " << worst_chain * 1e3
            << " mm, pose_graph " << worst_graph * 1e3 << " mm\n";
  EXPECT_LT(worst_graph, 0.002);
  EXPECT_LT(worst_graph, 0.25 * worst_none);
  EXPECT_LT(worst_graph, worst_chain) << "the loop closures must help";
  EXPECT_GT(worst_none, 0.005) << "the drift must be visible without registration";
}

}  // namespace
}  // namespace pb::pipeline
