// A picture of a grown plant for a person to judge at a glance: a front
// view (from the robot's side, +y) and a side view (from +x, +y to the
// right), organs coloured by class and drawn far to near, the trellis, and
// the ground-truth cuts marked across their branch by type.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>

#include "core/image.h"
#include "core/plot_layout.h"
#include "plants/agronomy/plant_graph.h"
#include "plants/plant_model.h"

namespace pb::plants {

// Marker colour of a cut type in the preview (sRGB).
std::array<uint8_t, 3> CutColor(agronomy::CutType type);

// Where a world point lands in the preview: `view` 0 front, 1 side.
struct PreviewLayout {
  double scale = 0.0;                             // pixels per metre
  double x0 = 0, y0 = 0, z0 = 0;                  // world coordinates at the panels' left / bottom edges
  int front_left = 0, side_left = 0, bottom = 0;  // pixel columns of the panels, row of z0
  Eigen::Vector2d Project(const Vec3& p, int view) const;
  // The panel of `view`, for drawing through plants/plant_sketch.h.
  PlotPanel Panel(int view) const;
};

// `height_px` is the height of the drawing area (the panels add a title).
RgbImage RenderPreview(const PlantModel& plant, int height_px = 900, PreviewLayout* layout = nullptr);
// RenderPreview written as PNG, atomically.
void WritePreviewPng(const std::filesystem::path& path, const PlantModel& plant);

}  // namespace pb::plants
