// Binary morphology on label images: 8-connected components and square
// dilation, for the stages that clean up or combine per-frame masks
// (RemoveSmallMasks in backproject.h, pruning_regions_2d.h).
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.h"

namespace pb::pipeline {

struct ImageComponents {
  Image<int> label;       // component per pixel, -1 where not taken
  std::vector<int> size;  // pixels per component
};

// 8-connected components of equal value among the pixels whose value v has
// take[v] set, numbered in raster order of their first pixel.
ImageComponents ConnectedComponents8(const Image<uint8_t>& image, const bool (&take)[256]);
// The same for the set (non-zero) pixels of a binary mask.
ImageComponents ConnectedComponents8(const Image<uint8_t>& mask);

// Dilation of a binary mask by a centred k x k all-ones kernel (k odd).
Image<uint8_t> DilateSquare(const Image<uint8_t>& mask, int k);

}  // namespace pb::pipeline
