#include "pipeline/keyframes.h"

#include <algorithm>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/classes.h"
#include "core/error.h"

namespace pb::pipeline {

double LaplacianVariance(const RgbImage& rgb) {
  PB_CHECK(rgb.data.size() == size_t(rgb.width) * rgb.height, "image size");
  static_assert(sizeof(Rgb8) == 3, "RgbImage rows must be packed RGB");
  const cv::Mat colour(rgb.height, rgb.width, CV_8UC3, const_cast<Rgb8*>(rgb.data.data()));
  cv::Mat grey, laplacian;
  cv::cvtColor(colour, grey, cv::COLOR_RGB2GRAY);
  cv::Laplacian(grey, laplacian, CV_64F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(laplacian, mean, stddev);
  return stddev[0] * stddev[0];
}

namespace {

KeyframeScore ScoreFrame(const SensorFrame& frame, size_t index, const KeyframeParams& params) {
  const LabelImage& labels = frame.segmentation;
  if (frame.rgb.empty())
    throw InputError("keyframe selection: frame " + std::to_string(index) + " has no RGB image");
  if (labels.width != frame.rgb.width || labels.height != frame.rgb.height)
    throw InputError("keyframe selection: frame " + std::to_string(index) + " has a " +
                     std::to_string(labels.width) + "x" + std::to_string(labels.height) +
                     " segmentation but a " + std::to_string(frame.rgb.width) + "x" +
                     std::to_string(frame.rgb.height) + " RGB image");
  bool plant[256];
  for (int id = 0; id < 256; ++id) plant[id] = IsPlantClass(FromId(uint8_t(id)));
  size_t foreground = 0;
  int trunk = 0;
  for (uint8_t c : labels.data) {
    foreground += plant[c];
    trunk += c == ToId(SemanticClass::kTrunk) || c == ToId(SemanticClass::kStem);
  }
  KeyframeScore s;
  s.foreground_share = labels.data.empty() ? 0.0 : double(foreground) / double(labels.data.size());
  s.trunk_px = trunk;
  s.sharpness = LaplacianVariance(frame.rgb);
  s.qualifies = s.foreground_share >= params.min_foreground_share && s.trunk_px >= params.min_trunk_px;
  return s;
}

}  // namespace

KeyframeSelection SelectKeyframes(const SensorStream& stream, const KeyframeParams& params) {
  PB_CHECK(params.sectors >= 1 && params.frames_per_sector >= 1, "KeyframeParams out of range");
  const size_t n = stream.frames.size();
  KeyframeSelection out;
  out.frames.reserve(n);
  // Score every frame, each in its sector of the frame index.
  std::vector<std::vector<int>> candidates(size_t(params.sectors));
  for (size_t i = 0; i < n; ++i) {
    KeyframeScore s = ScoreFrame(stream.frames[i], i, params);
    s.sector = int(i * size_t(params.sectors) / n);
    if (s.qualifies) candidates[size_t(s.sector)].push_back(int(i));
    out.frames.push_back(s);
  }
  // Per sector the sharpest qualifying frames; a stable sort keeps the
  // lower index first among equals.
  for (std::vector<int>& c : candidates) {
    std::stable_sort(c.begin(), c.end(),
                     [&](int a, int b) { return out.frames[a].sharpness > out.frames[b].sharpness; });
    c.resize(std::min(c.size(), size_t(params.frames_per_sector)));
    out.keyframes.insert(out.keyframes.end(), c.begin(), c.end());
  }
  std::sort(out.keyframes.begin(), out.keyframes.end());
  return out;
}

}  // namespace pb::pipeline
