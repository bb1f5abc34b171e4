// Row-major images. Pixel (u, v) is column u, row v; its centre is at integer
// coordinates (OpenCV and TUM convention).
#pragma once

#include <cstdint>
#include <vector>

#include "core/error.h"

namespace pb {

template <class T>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<T> data;

  Image() = default;
  Image(int w, int h, T fill = T{}) : width(w), height(h), data(size_t(w) * h, fill) {}

  T& at(int u, int v) { return data[size_t(v) * width + u]; }
  const T& at(int u, int v) const { return data[size_t(v) * width + u]; }
  bool contains(int u, int v) const { return u >= 0 && v >= 0 && u < width && v < height; }
  bool empty() const { return data.empty(); }
  // Resizes to w x h filled with `fill`, keeping the allocation when it is
  // big enough (for buffers reused frame after frame).
  void Assign(int w, int h, T fill) {
    width = w;
    height = h;
    data.assign(size_t(w) * h, fill);
  }
};

struct Rgb8 {
  uint8_t r = 0, g = 0, b = 0;
};

using DepthImage = Image<float>;       // metres along the optical axis, 0 = no data
using LabelImage = Image<uint8_t>;     // SemanticClass ids
using InstanceImage = Image<uint16_t>; // true organ id + 1, 0 = none
using ConfidenceImage = Image<uint8_t>;  // class probability * 255
using RgbImage = Image<Rgb8>;

}  // namespace pb
