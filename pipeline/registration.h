// The registration stage: turns the poses a robot reports for its frames
// into the poses the pipeline places them with, and says which frames are
// used. It sees every frame before fusion starts, so a method that needs
// the whole scan (a pose graph) fits the same slot as one that works frame
// by frame.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "core/sensor_stream.h"
#include "pipeline/backproject.h"

namespace pb::pipeline {

struct RegistrationParams {
  // none: every frame at its reported pose.
  std::string method = "none";

  template <class A>
  void Visit(A& a) {
    a("method", method, "pose registration of the frames: none (the reported poses as they are)",
      Choices{"none"});
  }
};

// What became of a frame.
enum class FrameUse {
  kUsed,        // fused at its registered pose
  kNoDepth,     // nothing to back-project
  kNotMatched,  // registration found no alignment (not fused)
  kDiscarded,   // the alignment was rejected (not fused)
};
std::string_view FrameUseName(FrameUse u);  // "used", "no_depth", "not_matched", "discarded"

struct Registration {
  std::vector<Pose> X_WC;     // per frame, the pose the pipeline uses
  std::vector<FrameUse> use;  // per frame
};

// Back-projects frame k in its camera frame, as the pipeline does before
// fusing it; registration methods that align clouds call it.
using CameraCloudOf = std::function<CameraCloud(size_t k)>;

Registration RegisterFrames(const SensorStream& stream, const CameraCloudOf& cloud_of,
                            const RegistrationParams& params);

}  // namespace pb::pipeline
