// Value noise for the renderer's procedural textures: lattice values
// smoothly interpolated, our own (no image files) and exactly reproducible.
// Inline: the texture loops call it per batch of points.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/geometry.h"
#include "sim/render_types.h"

namespace pb::sim::render {

inline uint32_t Hash(uint32_t seed, int x, int y) {
  uint32_t h = seed ^ (uint32_t(x) * 0x9E3779B1u) ^ (uint32_t(y) * 0x85EBCA77u);
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return h;
}

// Lattice values from a 128 x 128 table of hashed bytes, small enough to
// stay in L1: a lookup is several times cheaper than hashing every lattice
// point, which the frame budget needs. A seed shifts the table; 3D noise
// shears it by z (the shear with the longest shortest period, 27 cells), so
// patterns repeat only beyond an organ's size at our cell sizes.
// Points are evaluated in batches, as loops the compiler vectorises (the
// table lookups stay scalar); a lane's value does not depend on the batch.
class Lattice {
 public:
  // The table, padded with a copy of its first row and column so that a
  // cell's four corners lie at fixed offsets from the first.
  Lattice() {
    for (int y = 0; y <= kSize; ++y) {
      for (int x = 0; x <= kSize; ++x)
        values_[size_t(y * kStride + x)] = uint8_t(Hash(0x68E31DA4u, x % kSize, y % kSize) >> 24);
    }
  }

  // out[i] in [0, 1] at (x[i], y[i]), one feature per unit cell, i < n <= kMaxBatch.
  void Noise2(int n, uint32_t seed, const float* x, const float* y, float* out) const {
    const int sx = int(seed & kMask), sy = int((seed >> kBits) & kMask);
    alignas(64) std::array<float, kMaxBatch> fx, fy;
    alignas(64) std::array<int, kMaxBatch> corner;
    for (int i = 0; i < n; ++i) {
      const int xi = Floor(x[i]), yi = Floor(y[i]);
      fx[i] = Fade(x[i] - float(xi));
      fy[i] = Fade(y[i] - float(yi));
      corner[i] = Corner(xi + sx, yi + sy);
    }
    Bilinear(n, corner.data(), fx.data(), fy.data(), out);
  }
  void Noise3(int n, uint32_t seed, const float* x, const float* y, const float* z, float* out) const {
    const int sx = int(seed & kMask), sy = int((seed >> kBits) & kMask);
    alignas(64) std::array<float, kMaxBatch> fx, fy, fz, upper;
    alignas(64) std::array<int, kMaxBatch> lower_corner, upper_corner;
    for (int i = 0; i < n; ++i) {
      const int xi = Floor(x[i]), yi = Floor(y[i]), zi = Floor(z[i]);
      fx[i] = Fade(x[i] - float(xi));
      fy[i] = Fade(y[i] - float(yi));
      fz[i] = Fade(z[i] - float(zi));
      const int cx = xi + sx + kShearX * zi, cy = yi + sy + kShearY * zi;
      lower_corner[i] = Corner(cx, cy);
      upper_corner[i] = Corner(cx + kShearX, cy + kShearY);
    }
    Bilinear(n, lower_corner.data(), fx.data(), fy.data(), out);
    Bilinear(n, upper_corner.data(), fx.data(), fy.data(), upper.data());
    for (int i = 0; i < n; ++i) out[i] = Lerp(out[i], upper[i], fz[i]);
  }
  // One point.
  float Noise2(uint32_t seed, float x, float y) const {
    float out;
    Noise2(1, seed, &x, &y, &out);
    return out;
  }
  float Noise3(uint32_t seed, const Vec3f& p) const {
    float out;
    Noise3(1, seed, &p.x(), &p.y(), &p.z(), &out);
    return out;
  }

 private:
  static constexpr int kBits = 7, kSize = 1 << kBits, kStride = kSize + 1;
  static constexpr int kMask = kSize - 1;
  static constexpr int kShearX = 118, kShearY = 102;

  // Index of the cell's first corner for lattice point (x, y), wrapped.
  static int Corner(int x, int y) { return (y & kMask) * kStride + (x & kMask); }

  void Bilinear(int n, const int* corner, const float* fx, const float* fy, float* out) const {
    alignas(64) std::array<uint8_t, kMaxBatch> c00, c10, c01, c11;
    for (int i = 0; i < n; ++i) {
      const uint8_t* c = &values_[size_t(corner[i])];
      c00[i] = c[0];
      c10[i] = c[1];
      c01[i] = c[kStride];
      c11[i] = c[kStride + 1];
    }
    for (int i = 0; i < n; ++i) {
      const float a = Lerp(float(c00[i]), float(c10[i]), fx[i]);
      const float b = Lerp(float(c01[i]), float(c11[i]), fx[i]);
      out[i] = Lerp(a, b, fy[i]) * (1.0f / 255.0f);
    }
  }
  std::array<uint8_t, kStride * kStride> values_;
};

}  // namespace pb::sim::render
