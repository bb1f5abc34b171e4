// Small types the stages of the Embree renderer (sim/renderer.cc) pass to
// each other: packet shape, colours, batches of hits waiting for shading and
// one camera view. Inline and exact, because they run for every pixel.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/image.h"
#include "sim/appearance.h"

namespace pb::sim::render {

// Packet shape: 4 x 4 neighbouring pixels traverse the BVH together (the
// native width with AVX-512; measured ~7 % faster than 4 x 2 packets).
inline constexpr int kTileW = 4;
inline constexpr int kTileH = 4;
inline constexpr int kPacket = kTileW * kTileH;
static_assert(kPacket == 16, "tiles feed rtcIntersect16");

// Most points textured together: enough for the vector loops to pay, few
// enough that the batches of the classes in view stay in L1.
inline constexpr int kMaxBatch = 32;

// A colour (sRGB-like, 0..1). A plain struct rather than a Vec3f: it
// returns in registers, where an Eigen vector returned from a call that is
// not inlined goes through memory and stalls store forwarding every pixel.
struct Colour {
  float r, g, b;
  Colour& operator+=(const Colour& c) {
    r += c.r;
    g += c.g;
    b += c.b;
    return *this;
  }
};
inline Colour operator+(const Colour& a, const Colour& b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
inline Colour operator-(const Colour& a, const Colour& b) { return {a.r - b.r, a.g - b.g, a.b - b.b}; }
inline Colour operator*(const Colour& a, const Colour& b) { return {a.r * b.r, a.g * b.g, a.b * b.b}; }
inline Colour operator*(const Colour& a, float s) { return {a.r * s, a.g * s, a.b * s}; }
inline Colour operator*(float s, const Colour& a) { return a * s; }

// Channel by channel: returning a 3-byte Rgb8 by value costs a
// store-forwarding stall per pixel.
inline void Store(const Colour& c, Rgb8& out) {
  out.r = ToByte(c.r);
  out.g = ToByte(c.g);
  out.b = ToByte(c.b);
}
inline Colour FromRgb8(const Rgb8& c) { return Colour{float(c.r), float(c.g), float(c.b)} * (1.0f / 255.0f); }
constexpr Colour FromLinear(const LinearRgb& c) { return {c[0], c[1], c[2]}; }

// What a ray that hits nothing sees without texture.
inline constexpr Colour kPlainSky = FromLinear(kFlatSky);

// floor() without the libm call (arguments stay far inside int range).
inline int Floor(float x) {
  const int i = int(x);
  return i - (x < float(i));
}
inline float Fade(float t) { return t * t * (3.0f - 2.0f * t); }
inline float Lerp(float a, float b, float t) { return a + (b - a) * t; }
// max(x, 0) without a select: exact, and the compiler vectorises it where it
// does not vectorise a select between computed values.
inline float PositivePart(float x) { return 0.5f * (x + std::abs(x)); }
// Clamps to [0, 1], exactly, the same way (std::clamp compiles to jumps that
// mispredict per pixel and keep loops scalar).
inline float Clamp01(float x) {
  const float m = PositivePart(x);
  return m - PositivePart(m - 1.0f);
}
inline float SmoothStep(float e0, float e1, float x) { return Fade(Clamp01((x - e0) * (1.0f / (e1 - e0)))); }

// Where a shaded point's colour goes: a pixel of the image, or the sum of a
// supersampled pixel's sub-samples.
struct Target {
  Rgb8* pixel = nullptr;
  Colour* sum = nullptr;
};

// Hits of one class waiting for their colour, in arrays so that lighting
// and texture run as vector loops over many points: a packet holds too few
// of one class for the loops to pay.
struct Points {
  int n = 0;
  uint8_t cls = 0;
  alignas(64) std::array<float, kMaxBatch> x, y, z;     // the point (m)
  alignas(64) std::array<float, kMaxBatch> ax, ay, az;  // wood: the nearest point of the axis
  alignas(64) std::array<float, kMaxBatch> dx, dy, dz;  // the ray
  alignas(64) std::array<float, kMaxBatch> gx, gy, gz;  // the geometric normal, unnormalised
  alignas(64) std::array<float, kMaxBatch> t;           // optical depth
  alignas(64) std::array<float, kMaxBatch> resolution;  // pixels per metre on the surface
  std::array<Target, kMaxBatch> target;
};

// N colours channel by channel, for vector loops over them.
template <size_t N>
struct Channels {
  alignas(64) std::array<float, N> r, g, b;
  void Set(size_t i, const Colour& c) {
    r[i] = c.r;
    g[i] = c.g;
    b[i] = c.b;
  }
  Colour Get(size_t i) const { return {r[i], g[i], b[i]}; }
};
using LaneColours = Channels<kPacket>;
using PointColours = Channels<kMaxBatch>;

// One camera view: rays are d = R_WC (x, y, 1), so the hit distance t along
// d is the optical depth.
struct View {
  int w = 0, h = 0;
  CameraIntrinsics camera;
  Eigen::Matrix3f R_WC;
  Vec3f o;
  std::vector<float> ray_x, ray_y;  // camera-frame x, y of each column's and row's ray
  float min_depth = 0, max_depth = 0;
  float f = 0;                // focal length (px), the inverse of a pixel's angle
  float f_max = 0;            // the larger of fx, fy (px): widths in the image
  float thin_per_radius = 0;  // a tube or sphere of radius r is thin beyond depth r * this
  Vec3f sun;

  Vec3f Dir(float x_C, float y_C) const { return R_WC.col(0) * x_C + R_WC.col(1) * y_C + R_WC.col(2); }
};

}  // namespace pb::sim::render
