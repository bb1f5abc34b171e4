#include "sim/dataset.h"

namespace pb::sim {

Dataset RenderIdealDataset(const EmbreeRenderer& renderer, const CameraIntrinsics& camera,
                           const std::vector<TimedPose>& trajectory) {
  Dataset dataset;
  dataset.sensors.camera = camera;
  dataset.sensors.frames.reserve(trajectory.size());
  dataset.X_WC_true.reserve(trajectory.size());
  dataset.semantic.reserve(trajectory.size());
  dataset.instance.reserve(trajectory.size());
  for (const TimedPose& pose : trajectory) {
    RenderedFrame rendered = renderer.Render(pose.X_WC, camera);
    SensorFrame frame;
    frame.timestamp = pose.t;
    frame.X_WC = pose.X_WC;
    frame.rgb = std::move(rendered.rgb);
    frame.depth = std::move(rendered.depth);
    // An ideal network: the true classes, fully confident.
    frame.segmentation = rendered.semantic;
    frame.confidence = ConfidenceImage(camera.width, camera.height, 255);
    dataset.sensors.frames.push_back(std::move(frame));
    dataset.X_WC_true.push_back(pose.X_WC);
    dataset.semantic.push_back(std::move(rendered.semantic));
    dataset.instance.push_back(std::move(rendered.instance));
  }
  return dataset;
}

}  // namespace pb::sim
