#include "pipeline/registration.h"

#include "core/error.h"

namespace pb::pipeline {

std::string_view FrameUseName(FrameUse u) {
  switch (u) {
    case FrameUse::kUsed: return "used";
    case FrameUse::kNoDepth: return "no_depth";
    case FrameUse::kNotMatched: return "not_matched";
    case FrameUse::kDiscarded: return "discarded";
  }
  return "?";
}

Registration RegisterFrames(const SensorStream& stream, const CameraCloudOf& cloud_of,
                            const RegistrationParams& params) {
  PB_CHECK(params.method == "none", "registration method '" + params.method + "' is not implemented");
  Registration out;
  out.X_WC.reserve(stream.frames.size());
  out.use.reserve(stream.frames.size());
  for (const SensorFrame& frame : stream.frames) {
    out.X_WC.push_back(frame.X_WC);
    out.use.push_back(frame.depth.empty() ? FrameUse::kNoDepth : FrameUse::kUsed);
  }
  return out;
}

}  // namespace pb::pipeline
