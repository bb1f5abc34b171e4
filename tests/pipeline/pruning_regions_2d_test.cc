// The pepper paper's 2D pruning regions (sec. 3.1) on a hand-made label
// image whose petiole roots are known pixel for pixel.
#include <gtest/gtest.h>

#include "core/classes.h"
#include "pipeline/pruning_regions_2d.h"

namespace pb::pipeline {
namespace {

void Fill(LabelImage* img, int u0, int u1, int v0, int v1, SemanticClass cls) {
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) img->at(u, v) = ToId(cls);
}

// A stem (columns 20-24) with a petiole leaving it to the right (rows
// 10-12, columns 25-44); a second petiole far from any stem (rows 30-32,
// columns 40-55) with a 2x2 speck of stem beside it; a 2x2 speck of
// petiole on the stem's other side.
LabelImage Scene() {
  LabelImage img(80, 50, ToId(SemanticClass::kBackground));
  Fill(&img, 20, 24, 0, 39, SemanticClass::kStem);
  Fill(&img, 25, 44, 10, 12, SemanticClass::kPetiole);
  Fill(&img, 40, 55, 30, 32, SemanticClass::kPetiole);
  Fill(&img, 37, 38, 30, 31, SemanticClass::kStem);
  Fill(&img, 17, 18, 20, 21, SemanticClass::kPetiole);
  Fill(&img, 60, 70, 40, 45, SemanticClass::kLeaf);
  return img;
}

TEST(PruningRegions2d, RootOfAPetioleIsItsFirstKernelWidthNextToTheStem) {
  const PruningRegions2d r = FindPruningRegions2d(Scene(), PruningRegions2dParams{});
  // Dilated by 3 px each way the stem (u 17-27) and the petiole (u 22-47,
  // v 7-15) meet in u 22-27, v 7-15; that dilated again (u 19-30, v 4-18)
  // and cut with the petiole leaves u 25-30, v 10-12. The specks are noise
  // (under 16 px), so the lone petiole has no root and the stem no second.
  for (int v = 0; v < 50; ++v)
    for (int u = 0; u < 80; ++u) {
      const bool expected = u >= 25 && u <= 30 && v >= 10 && v <= 12;
      EXPECT_EQ(r.mask.at(u, v), expected ? 1 : 0) << "pixel " << u << "," << v;
    }
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_EQ(r.points[0].pixels, 18);
  EXPECT_DOUBLE_EQ(r.points[0].u, 27.5);
  EXPECT_DOUBLE_EQ(r.points[0].v, 11.0);
}

TEST(PruningRegions2d, WithoutNoiseRemovalASpeckOfStemMakesARoot) {
  PruningRegions2dParams params;
  params.min_component_px = 1;
  const PruningRegions2d r = FindPruningRegions2d(Scene(), params);
  // The speck of stem at u 37-38 now touches the lone petiole, and the
  // speck of petiole at u 17-18 the stem: three regions, in raster order.
  ASSERT_EQ(r.points.size(), 3u);
  EXPECT_EQ(r.points[0].pixels, 18);  // the true root (rows 10-12) comes first
  EXPECT_DOUBLE_EQ(r.points[0].u, 27.5);
  EXPECT_EQ(r.points[1].pixels, 4);   // the petiole speck, all of it next to the stem
  EXPECT_GE(r.points[2].u, 40.0);
}

}  // namespace
}  // namespace pb::pipeline
