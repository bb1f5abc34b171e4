// 8-connected components and square dilation (pipeline/image_components.h).
#include <gtest/gtest.h>

#include "pipeline/image_components.h"

namespace pb::pipeline {
namespace {

TEST(ImageComponents, DilationIsCentredAndComponentsEightConnected) {
  Image<uint8_t> dot(9, 9, 0);
  dot.at(4, 4) = 1;
  const Image<uint8_t> d = DilateSquare(dot, 7);
  int set = 0;
  for (int v = 0; v < 9; ++v)
    for (int u = 0; u < 9; ++u) {
      set += d.at(u, v);
      EXPECT_EQ(d.at(u, v), (u >= 1 && u <= 7 && v >= 1 && v <= 7) ? 1 : 0);
    }
  EXPECT_EQ(set, 49);
  Image<uint8_t> diagonal(4, 4, 0);
  diagonal.at(0, 0) = diagonal.at(1, 1) = diagonal.at(3, 3) = 1;
  const ImageComponents c = ConnectedComponents8(diagonal);
  const Image<int>& label = c.label;
  EXPECT_EQ(c.size, (std::vector<int>{2, 1}));
  EXPECT_EQ(label.at(1, 1), label.at(0, 0));
  EXPECT_NE(label.at(3, 3), label.at(0, 0));
}

TEST(ImageComponents, OfALabelImageEachComponentHasOneValue) {
  // Two touching labels are two components; an untaken label is none.
  Image<uint8_t> img(4, 1, 0);
  img.at(0, 0) = img.at(1, 0) = 9;
  img.at(2, 0) = 10;
  img.at(3, 0) = 11;
  bool take[256] = {};
  take[9] = take[10] = true;
  const ImageComponents c = ConnectedComponents8(img, take);
  EXPECT_EQ(c.size, (std::vector<int>{2, 1}));
  EXPECT_EQ(c.label.at(3, 0), -1);
}

}  // namespace
}  // namespace pb::pipeline
