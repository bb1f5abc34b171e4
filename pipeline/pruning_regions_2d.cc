#include "pipeline/pruning_regions_2d.h"

#include <algorithm>

#include "core/classes.h"
#include "core/error.h"

namespace pb::pipeline {
namespace {

// The pixels of one class, with components smaller than min_px cleared.
Image<uint8_t> CleanLayer(const LabelImage& labels, SemanticClass cls, int min_px) {
  const uint8_t id = ToId(cls);
  Image<uint8_t> layer(labels.width, labels.height, 0);
  for (size_t i = 0; i < labels.data.size(); ++i) layer.data[i] = labels.data[i] == id;
  int n = 0;
  const Image<int> label = ConnectedComponents8(layer, &n);
  std::vector<int> size(n, 0);
  for (int l : label.data)
    if (l >= 0) ++size[l];
  for (size_t i = 0; i < layer.data.size(); ++i)
    if (label.data[i] >= 0 && size[label.data[i]] < min_px) layer.data[i] = 0;
  return layer;
}

Image<uint8_t> Intersection(const Image<uint8_t>& a, const Image<uint8_t>& b) {
  Image<uint8_t> out(a.width, a.height, 0);
  for (size_t i = 0; i < a.data.size(); ++i) out.data[i] = a.data[i] && b.data[i];
  return out;
}

}  // namespace

void PruningRegions2dParams::Validate() const {
  if (kernel_px % 2 == 0)
    throw InputError("kernel_px = " + std::to_string(kernel_px) + ": must be odd (a kernel centred on its pixel)");
}

Image<int> ConnectedComponents8(const Image<uint8_t>& mask, int* num_components) {
  const int w = mask.width, h = mask.height;
  Image<int> label(w, h, -1);
  std::vector<int> stack;
  int n = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (!mask.at(u, v) || label.at(u, v) >= 0) continue;
      label.at(u, v) = n;
      stack.assign(1, v * w + u);
      while (!stack.empty()) {
        const int p = stack.back();
        stack.pop_back();
        const int pu = p % w, pv = p / w;
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du) {
            const int qu = pu + du, qv = pv + dv;
            if (!mask.contains(qu, qv) || !mask.at(qu, qv) || label.at(qu, qv) >= 0) continue;
            label.at(qu, qv) = n;
            stack.push_back(qv * w + qu);
          }
      }
      ++n;
    }
  *num_components = n;
  return label;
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

PruningRegions2d FindPruningRegions2d(const LabelImage& labels, const PruningRegions2dParams& params) {
  const Image<uint8_t> S = CleanLayer(labels, SemanticClass::kStem, params.min_component_px);
  const Image<uint8_t> P = CleanLayer(labels, SemanticClass::kPetiole, params.min_component_px);
  const int k = params.kernel_px;
  const Image<uint8_t> roots = Intersection(DilateSquare(S, k), DilateSquare(P, k));
  // "The original petiole layer": P of step 1, after its noise is removed.
  PruningRegions2d out;
  out.mask = Intersection(DilateSquare(roots, k), P);

  int n = 0;
  const Image<int> label = ConnectedComponents8(out.mask, &n);
  std::vector<double> su(n, 0.0), sv(n, 0.0);
  out.points.assign(n, PruningPoint2d{});
  for (int v = 0; v < label.height; ++v)
    for (int u = 0; u < label.width; ++u) {
      const int l = label.at(u, v);
      if (l < 0) continue;
      su[l] += u;
      sv[l] += v;
      ++out.points[l].pixels;
    }
  for (int l = 0; l < n; ++l) {
    out.points[l].u = su[l] / out.points[l].pixels;
    out.points[l].v = sv[l] / out.points[l].pixels;
  }
  return out;
}

}  // namespace pb::pipeline
