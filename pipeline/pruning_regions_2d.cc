#include "pipeline/pruning_regions_2d.h"

#include "core/classes.h"
#include "core/error.h"
#include "pipeline/image_components.h"

namespace pb::pipeline {
namespace {

// The pixels of one class, with components smaller than min_px cleared.
Image<uint8_t> CleanLayer(const LabelImage& labels, SemanticClass cls, int min_px) {
  const uint8_t id = ToId(cls);
  Image<uint8_t> layer(labels.width, labels.height, 0);
  for (size_t i = 0; i < labels.data.size(); ++i) layer.data[i] = labels.data[i] == id;
  const ImageComponents c = ConnectedComponents8(layer);
  for (size_t i = 0; i < layer.data.size(); ++i)
    if (c.label.data[i] >= 0 && c.size[c.label.data[i]] < min_px) layer.data[i] = 0;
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

PruningRegions2d FindPruningRegions2d(const LabelImage& labels, const PruningRegions2dParams& params) {
  const Image<uint8_t> S = CleanLayer(labels, SemanticClass::kStem, params.min_component_px);
  const Image<uint8_t> P = CleanLayer(labels, SemanticClass::kPetiole, params.min_component_px);
  const int k = params.kernel_px;
  const Image<uint8_t> roots = Intersection(DilateSquare(S, k), DilateSquare(P, k));
  // "The original petiole layer": P of step 1, after its noise is removed.
  PruningRegions2d out;
  out.mask = Intersection(DilateSquare(roots, k), P);

  const ImageComponents regions = ConnectedComponents8(out.mask);
  const Image<int>& label = regions.label;
  const int n = int(regions.size.size());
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
