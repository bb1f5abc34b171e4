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
  // Probability that the point is a node (VINUM sec. 2.2 keeps it beside the
  // class probability). Our segmentation gives one label and its confidence
  // per pixel (core/sensor_stream.h), not VINUM's overlapping instance
  // masks, so it is `prob` where the label is node and 0 elsewhere.
  float node_prob = 0.0f;
  // Secondary labels (SecondaryFlag bits, core/classes.h) of the observation
  // the point took its class from; 0 without a secondary output.
  uint8_t secondary = 0;
};

using SemanticCloud = std::vector<SemanticPoint>;

// Binary little-endian PLY with x y z (float), class-coloured red green blue
// (uchar), class (uchar), prob and node_prob (float), and secondary (uchar,
// the SecondaryFlag bits). Written atomically.
void WriteSemanticPly(const std::filesystem::path& path, const SemanticCloud& cloud);

}  // namespace pb
