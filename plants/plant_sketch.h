// Drawing a plant's organs into a picture (OpenCV stays inside
// plant_sketch.cc): skeleton segments as thick lines, leaf and fruit
// triangles, point organs as discs, in one view of a PlotPanel. Shared by
// the plant preview (plants/preview.h) and the trajectory preview
// (eval/trajectory_preview.h).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/geometry.h"
#include "core/image.h"
#include "core/plot_layout.h"
#include "plants/plant_model.h"

namespace pb::plants {

using SketchColour = std::array<double, 3>;  // RGB 0..255; drawing rounds it

// Something to draw in one view: a thick segment, a disc, an upright box or
// a filled triangle.
struct SketchItem {
  enum class Kind : uint8_t { kSegment, kDisc, kBox, kTriangle };
  double depth;   // larger is nearer the viewer
  Kind kind;
  Vec3 a, b;      // segment ends, the disc centre in a, or the box's bottom and top centres
  double radius;  // m: half the segment's width, the disc's radius, the box's half width
  SketchColour colour;
  Vec3 c = Vec3::Zero();  // triangles: the third corner
};

// How organs are coloured.
struct OrganStyle {
  // The plant as pruned: dead wood grey-brown, what the cuts remove pale,
  // triangles shaded by how squarely they face the viewer, buds beside
  // their nodes and wounds at cut ends. Otherwise plain class colours.
  bool show_pruning = false;
  double fade = 0.0;  // share of white mixed into the plain class colours
};

// `colour` mixed 55 % with near-white: what the cuts remove.
std::array<uint8_t, 3> Pale(std::array<uint8_t, 3> colour);
// Whether every petiole is cut (the full deleafing truth): then the preview
// pales nothing, as paling every leaf would only wash the picture out.
bool EveryPetioleCut(const PlantModel& plant);

// Appends the organs of `plant` to items[0] (front view, depth +y) and
// items[1] (side view, depth +x), in organ order.
void AddOrganItems(const PlantModel& plant, const OrganStyle& style, std::vector<SketchItem> items[2]);

// Draws `items` in their order into `image` through `panel`, antialiased at
// 1/16 px; lines are at most max_width_px wide.
void DrawSketchItems(RgbImage& image, const PlotPanel& panel, const std::vector<SketchItem>& items,
                     int max_width_px = std::numeric_limits<int>::max());

}  // namespace pb::plants
