// Pruning regions and pruning points in one predicted label image (the
// pepper paper, sec. 3.1): where a petiole meets a stem in the image.
//
//   1. split the labels into a stem layer S and a petiole layer P;
//   2. drop connected components of either layer smaller than
//      min_component_px (segmentation noise);
//   3. dilate both with a kernel_px x kernel_px all-ones kernel; their
//      intersection (eq. 4) marks the petioles' roots;
//   4. dilate the intersection again with the same kernel and intersect it
//      with the original (step 1) P layer: the pruning regions. The centre
//      of each connected region is a 2D pruning point.
//
// Our own small image code (image_components.h) rather than OpenCV's
// connectedComponents and dilate, which the paper used: the pipeline has no
// OpenCV dependency, and a box dilation and an 8-connected labelling are a
// few lines each.
#pragma once

#include <cstdint>
#include <vector>

#include "core/config.h"
#include "core/image.h"

namespace pb::pipeline {

struct PruningRegions2dParams {
  // Components of the stem or petiole layer with fewer pixels are noise.
  // The paper gives no size. 16 px: at 0.4 m an L515-like camera (fx about
  // 460 px) sees a 3 mm petiole about 3.5 px wide, so 16 px is under 5 mm
  // of petiole, less than the stretch that reaches from a stem to a leaf,
  // while the speckle a segmentation network leaves is a few pixels.
  int min_component_px = 16;
  // Edge of the square all-ones dilation kernel (px), centred on the pixel
  // as cv::dilate's default anchor is (eq. 3 read literally would shift
  // the layer by half a kernel). The paper: 7.
  int kernel_px = 7;

  template <class A>
  void Visit(A& a) {
    a("min_component_px", min_component_px, "stem or petiole image components smaller than this are noise (px)",
      Range{1, 100000});
    a("kernel_px", kernel_px, "edge of the all-ones dilation kernel (px, odd)", Range{1, 63});
  }
  void Validate() const;
};

// A 2D pruning point: the centre (mean pixel position, column u and row v)
// of one connected pruning region, and the region's size.
struct PruningPoint2d {
  double u = 0.0;
  double v = 0.0;
  int pixels = 0;
};

struct PruningRegions2d {
  Image<uint8_t> mask;  // 1 where a pixel belongs to a pruning region
  std::vector<PruningPoint2d> points;  // one per 8-connected region, in raster order of their first pixel
};

PruningRegions2d FindPruningRegions2d(const LabelImage& labels, const PruningRegions2dParams& params);

}  // namespace pb::pipeline
