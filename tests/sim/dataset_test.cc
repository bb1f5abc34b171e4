#include "sim/dataset.h"

#include <gtest/gtest.h>

#include "core/classes.h"
#include "sim_test_util.h"

namespace pb::sim {
namespace {

TEST(RenderIdealDataset, ReportsTrueDepthLabelsAndPosesForEveryView) {
  Scene scene;
  scene.tubes.push_back(testing::MakeTube({{-1, 0, 1}, {1, 0, 1}}, 0.01f, SemanticClass::kCordon, 5));
  const EmbreeRenderer renderer(scene);
  const CameraIntrinsics k = CameraIntrinsics::FromHfov(65, 49, 1.2, 0.05, 3.0);
  TrajectoryParams tp;
  tp.views_per_region = 3;
  tp.frame_rate = 10.0;
  const auto trajectory = MakeTrajectory(tp, {Vec3(0, 0, 0.9)});
  const Dataset ds = RenderIdealDataset(renderer, k, trajectory);

  ASSERT_EQ(ds.sensors.frames.size(), 3u);
  ASSERT_EQ(ds.X_WC_true.size(), 3u);
  ASSERT_EQ(ds.semantic.size(), 3u);
  ASSERT_EQ(ds.instance.size(), 3u);
  EXPECT_EQ(ds.sensors.camera.width, 65);
  EXPECT_DOUBLE_EQ(ds.sensors.camera.fx, k.fx);
  for (size_t i = 0; i < 3; ++i) {
    const SensorFrame& f = ds.sensors.frames[i];
    const RenderedFrame direct = renderer.Render(trajectory[i].X_WC, k);
    EXPECT_DOUBLE_EQ(f.timestamp, trajectory[i].t);
    EXPECT_TRUE(f.X_WC.matrix() == trajectory[i].X_WC.matrix());
    EXPECT_TRUE(ds.X_WC_true[i].matrix() == trajectory[i].X_WC.matrix());
    EXPECT_EQ(f.depth.data, direct.depth.data);
    EXPECT_EQ(f.segmentation.data, direct.semantic.data);
    EXPECT_EQ(ds.semantic[i].data, direct.semantic.data);
    EXPECT_EQ(ds.instance[i].data, direct.instance.data);
    ASSERT_EQ(f.rgb.width, 65);
    ASSERT_EQ(f.confidence.data.size(), size_t(65 * 49));
    for (uint8_t c : f.confidence.data) ASSERT_EQ(c, 255);
    // The cordon is in view: the scan is not empty.
    int hits = 0;
    for (uint16_t id : ds.instance[i].data) hits += id == 5;
    EXPECT_GT(hits, 10);
  }
}

}  // namespace
}  // namespace pb::sim
