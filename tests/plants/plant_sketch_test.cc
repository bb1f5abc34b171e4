// Drawing organs through a plot panel: where they land, their colours and
// the line width cap.
#include "plants/plant_sketch.h"

#include <gtest/gtest.h>

namespace pb::plants {
namespace {

// A 200 x 100 px panel of the x-z plane at 1000 px/m, z = 0 on row 90.
PlotPanel Front() { return PlotPanel{.scale = 1000.0, .h0 = 0.0, .v0 = 0.0, .left = 0.0, .row0 = 90.0}; }

// A horizontal cane 20 mm thick at z = 50 mm, from x = 20 to 180 mm.
PlantModel Cane() {
  PlantModel plant;
  Organ cane;
  cane.id = 0;
  cane.cls = SemanticClass::kCane;
  cane.skeleton = {Eigen::Vector4d(0.02, 0, 0.05, 0.01), Eigen::Vector4d(0.18, 0, 0.05, 0.01)};
  plant.organs.push_back(cane);
  return plant;
}

bool Is(const Rgb8& p, const std::array<uint8_t, 3>& c) { return p.r == c[0] && p.g == c[1] && p.b == c[2]; }

TEST(PlantSketch, DrawsASegmentInItsClassColourWhereItLies) {
  RgbImage image(200, 100, Rgb8{255, 255, 255});
  std::vector<SketchItem> items[2];
  AddOrganItems(Cane(), OrganStyle{}, items);
  ASSERT_EQ(items[0].size(), 1u);
  DrawSketchItems(image, Front(), items[0]);
  const auto cane = ClassColor(SemanticClass::kCane);
  EXPECT_TRUE(Is(image.at(100, 40), cane));      // on the axis
  EXPECT_TRUE(Is(image.at(100, 32), cane));      // 8 of its 10 mm radius above
  EXPECT_TRUE(Is(image.at(100, 20), {255, 255, 255}));  // 20 mm above: background
  EXPECT_TRUE(Is(image.at(5, 40), {255, 255, 255}));    // left of its start
}

TEST(PlantSketch, FadesPlainColoursAndCapsTheWidth) {
  RgbImage image(200, 100, Rgb8{255, 255, 255});
  std::vector<SketchItem> items[2];
  AddOrganItems(Cane(), OrganStyle{.fade = 1.0}, items);
  DrawSketchItems(image, Front(), items[0], 4);
  EXPECT_TRUE(Is(image.at(100, 40), {255, 255, 255}));  // faded all the way to white
  items[0].clear();
  items[1].clear();
  AddOrganItems(Cane(), OrganStyle{}, items);
  DrawSketchItems(image, Front(), items[0], 4);
  EXPECT_TRUE(Is(image.at(100, 40), ClassColor(SemanticClass::kCane)));
  EXPECT_TRUE(Is(image.at(100, 34), {255, 255, 255}));  // 6 px off the axis: beyond the 4 px cap
}

}  // namespace
}  // namespace pb::plants
