#include "sim/sensor_model.h"

#include "sim/depth_noise.h"

namespace pb::sim {

SensorParams IdealSensors(const SensorParams& sensors) {
  SensorParams ideal = sensors;
  // The depth range stays: the renderer clips to it, and it is geometry, not noise.
  ideal.camera.depth = DepthNoiseParams{};
  ideal.segmentation = SegmentationParams::FromPreset("perfect");
  ideal.pose = PoseNoiseParams::FromPreset("true");
  return ideal;
}

Dataset RenderDataset(const Scene& scene, const SensorParams& sensors,
                      const std::vector<TimedPose>& trajectory, Rng& rng) {
  const CameraIntrinsics camera = sensors.camera.Intrinsics();
  SceneRenderer renderer(scene, camera, sensors.renderer);
  Rng depth_rng = rng.Fork("depth");
  Rng segmentation_rng = rng.Fork("segmentation");
  Rng pose_rng = rng.Fork("pose");
  DepthNoiseModel depth(sensors.camera.depth, camera);
  SegmentationErrorModel segmentation(sensors.segmentation, segmentation_rng.NextU64());

  Dataset dataset;
  dataset.sensors.camera = camera;
  dataset.X_WC_true.reserve(trajectory.size());
  for (const TimedPose& pose : trajectory) dataset.X_WC_true.push_back(pose.X_WC);
  const std::vector<Pose> reported = ApplyPoseNoise(sensors.pose, dataset.X_WC_true, pose_rng);

  dataset.sensors.frames.reserve(trajectory.size());
  dataset.semantic.reserve(trajectory.size());
  dataset.instance.reserve(trajectory.size());
  for (size_t k = 0; k < trajectory.size(); ++k) {
    RenderedFrame rendered = renderer.Render(trajectory[k].X_WC);
    SensorFrame frame;
    frame.timestamp = trajectory[k].t;
    frame.X_WC = reported[k];
    depth.Apply(rendered, depth_rng, &frame.depth);
    // The network sees the scene from where the camera truly was.
    segmentation.Apply(rendered, camera, trajectory[k].X_WC, segmentation_rng,
                       &frame.segmentation, &frame.confidence);
    frame.rgb = std::move(rendered.rgb);
    dataset.sensors.frames.push_back(std::move(frame));
    dataset.semantic.push_back(std::move(rendered.semantic));
    dataset.instance.push_back(std::move(rendered.instance));
  }
  return dataset;
}

}  // namespace pb::sim
