// How the scene looks, shared by both renderers so that their RGB images can
// be compared: each class's flat albedo and the light of the sun and the sky.
// The Embree renderer lays its procedural textures over these albedos and
// lights with a sun and a sky hemisphere; MuJoCo, which has neither textures
// nor hemisphere light, uses the albedos as materials, the sun as its
// directional light and the hemisphere's mean as ambient light.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "core/geometry.h"
#include "core/image.h"

namespace pb::sim {

using LinearRgb = std::array<float, 3>;  // 0..1 per channel, written to 8 bits as is

// Flat albedo of class `cls`: bark and wood tones rather than the label
// palette, so that RGB does not give away the classes. Unknown ids are grey.
LinearRgb ClassAlbedo(uint8_t cls);

// Towards the sun: from above, on the robot's side of the row.
Vec3f SunDirection();

// Light reaching a surface: the sun's times the cosine of its incidence,
// plus a sky hemisphere that is kSkyLight on a surface facing straight up
// and kBounceLight (the brownish ground) on one facing straight down.
inline constexpr LinearRgb kSunLight{0.62f, 0.595f, 0.546f};
inline constexpr LinearRgb kSkyLight{0.36f, 0.40f, 0.46f};
inline constexpr LinearRgb kBounceLight{0.16f, 0.14f, 0.11f};
// The hemisphere's light on a vertical surface, its mean over all facings,
// and half its difference between facing up and facing down: the light is
// kMeanSkyLight + n_z kSkyFromAbove for a unit normal n.
inline constexpr LinearRgb kMeanSkyLight{0.5f * (kSkyLight[0] + kBounceLight[0]),
                                         0.5f * (kSkyLight[1] + kBounceLight[1]),
                                         0.5f * (kSkyLight[2] + kBounceLight[2])};
inline constexpr LinearRgb kSkyFromAbove{0.5f * (kSkyLight[0] - kBounceLight[0]),
                                         0.5f * (kSkyLight[1] - kBounceLight[1]),
                                         0.5f * (kSkyLight[2] - kBounceLight[2])};

// What a ray that hits nothing sees, without texture.
inline constexpr LinearRgb kFlatSky{0.70f, 0.80f, 0.92f};

// A channel to 8 bits, rounded and clamped. Integer clamping: it compiles
// to conditional moves, where a float clamp before the conversion compiles
// to jumps (this runs for every pixel).
inline uint8_t ToByte(float x) { return uint8_t(std::min(std::max(int(x * 255.0f + 0.5f), 0), 255)); }
inline Rgb8 ToRgb8(const LinearRgb& c) { return {ToByte(c[0]), ToByte(c[1]), ToByte(c[2])}; }

}  // namespace pb::sim
