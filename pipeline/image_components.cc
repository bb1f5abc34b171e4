#include "pipeline/image_components.h"

#include <algorithm>

#include "core/error.h"

namespace pb::pipeline {

ImageComponents ConnectedComponents8(const Image<uint8_t>& image, const bool (&take)[256]) {
  const int w = image.width, h = image.height;
  ImageComponents out;
  out.label = Image<int>(w, h, -1);
  Image<int>& label = out.label;
  // Flood fill of each component in turn from its first pixel.
  std::vector<int> stack;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const uint8_t c = image.at(u, v);
      if (!take[c] || label.at(u, v) >= 0) continue;
      const int n = int(out.size.size());
      out.size.push_back(0);
      label.at(u, v) = n;
      stack.assign(1, v * w + u);
      while (!stack.empty()) {
        const int p = stack.back();
        stack.pop_back();
        ++out.size[n];
        const int pu = p % w, pv = p / w;
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du) {
            const int qu = pu + du, qv = pv + dv;
            if (!image.contains(qu, qv) || image.at(qu, qv) != c || label.at(qu, qv) >= 0) continue;
            label.at(qu, qv) = n;
            stack.push_back(qv * w + qu);
          }
      }
    }
  return out;
}

ImageComponents ConnectedComponents8(const Image<uint8_t>& mask) {
  // Any non-zero value is set; neighbouring set pixels of different values
  // are one component, so the mask is made 0/1 first.
  Image<uint8_t> binary(mask.width, mask.height, 0);
  for (size_t i = 0; i < mask.data.size(); ++i) binary.data[i] = mask.data[i] != 0;
  bool take[256] = {};
  take[1] = true;
  return ConnectedComponents8(binary, take);
}

Image<uint8_t> DilateSquare(const Image<uint8_t>& mask, int k) {
  PB_CHECK(k >= 1 && k % 2 == 1, "dilation kernel edge must be odd");
  const int w = mask.width, h = mask.height, r = k / 2;
  // A square kernel is separable: a row pass, then a column pass, each
  // setting a pixel when any pixel within r of it is set.
  Image<uint8_t> rows(w, h, 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (mask.at(u, v))
        for (int x = std::max(0, u - r); x <= std::min(w - 1, u + r); ++x) rows.at(x, v) = 1;
  Image<uint8_t> out(w, h, 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (rows.at(u, v))
        for (int y = std::max(0, v - r); y <= std::min(h - 1, v + r); ++y) out.at(u, y) = 1;
  return out;
}

}  // namespace pb::pipeline
