// Semantic point clouds: what the pipeline builds from labelled depth.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/classes.h"
#include "core/geometry.h"

namespace pb {

struct SemanticPoint {
  Vec3f p;            // world frame, m
  uint8_t cls = 0;    // SemanticClass id
  float prob = 1.0f;  // class probability reported by the segmentation
};

using SemanticCloud = std::vector<SemanticPoint>;

// Binary little-endian PLY with x y z, class-coloured r g b, class and prob.
// Written atomically.
void WriteSemanticPly(const std::filesystem::path& path, const SemanticCloud& cloud);

}  // namespace pb
