#include "sim/sensor_model.h"

#include "sim/depth_noise.h"
#include "sim/secondary_labels.h"

namespace pb::sim {

SensorParams IdealSensors(const SensorParams& sensors) {
  SensorParams ideal = sensors;
  // The depth range stays: the renderer clips to it, and it is geometry, not noise.
  ideal.camera.depth = DepthNoiseParams{};
  ideal.segmentation = SegmentationParams::FromPreset("perfect");
  ideal.pose = PoseNoiseParams::FromPreset("true");
  return ideal;
}

void RenderFrames(const Scene& scene, const SensorParams& sensors, const std::vector<TimedPose>& trajectory,
                  Rng& rng, const FrameSink& sink) {
  const CameraIntrinsics camera = sensors.camera.Intrinsics();
  SceneRenderer renderer(scene, camera, sensors.renderer);
  Rng depth_rng = rng.Fork("depth");
  Rng segmentation_rng = rng.Fork("segmentation");
  Rng pose_rng = rng.Fork("pose");
  // Forked last: the streams above are those of a build without it.
  Rng secondary_rng = rng.Fork("secondary");
  DepthNoiseModel depth(sensors.camera.depth, camera);
  SegmentationErrorModel segmentation(sensors.segmentation, segmentation_rng.NextU64());

  std::vector<Pose> X_WC_true;
  X_WC_true.reserve(trajectory.size());
  for (const TimedPose& pose : trajectory) X_WC_true.push_back(pose.X_WC);
  const std::vector<Pose> reported = ApplyPoseNoise(sensors.pose, X_WC_true, pose_rng);

  RenderedFrame rendered;
  LabelImage true_secondary;
  for (size_t k = 0; k < trajectory.size(); ++k) {
    renderer.Render(trajectory[k].X_WC, &rendered);
    DatasetFrame frame;
    frame.sensors.timestamp = trajectory[k].t;
    frame.sensors.X_WC = reported[k];
    frame.X_WC_true = X_WC_true[k];
    depth.Apply(rendered, depth_rng, &frame.sensors.depth);
    // The network sees the scene from where the camera truly was.
    segmentation.Apply(rendered, camera, trajectory[k].X_WC, segmentation_rng, &frame.sensors.segmentation,
                       &frame.sensors.confidence);
    LabelTrueSecondary(scene.secondary, rendered.depth, rendered.instance, camera, trajectory[k].X_WC,
                       &true_secondary);
    segmentation.ApplySecondary(rendered, true_secondary, frame.sensors.segmentation, camera,
                                trajectory[k].X_WC, secondary_rng, &frame.sensors.secondary);
    frame.sensors.rgb = std::move(rendered.rgb);
    frame.semantic = std::move(rendered.semantic);
    frame.instance = std::move(rendered.instance);
    sink(k, std::move(frame));
  }
}

Dataset RenderDataset(const Scene& scene, const SensorParams& sensors,
                      const std::vector<TimedPose>& trajectory, Rng& rng) {
  Dataset dataset;
  dataset.sensors.camera = sensors.camera.Intrinsics();
  dataset.sensors.frames.reserve(trajectory.size());
  dataset.X_WC_true.reserve(trajectory.size());
  dataset.semantic.reserve(trajectory.size());
  dataset.instance.reserve(trajectory.size());
  RenderFrames(scene, sensors, trajectory, rng, [&](size_t, DatasetFrame&& frame) {
    dataset.sensors.frames.push_back(std::move(frame.sensors));
    dataset.X_WC_true.push_back(frame.X_WC_true);
    dataset.semantic.push_back(std::move(frame.semantic));
    dataset.instance.push_back(std::move(frame.instance));
  });
  return dataset;
}

}  // namespace pb::sim
