// Small random-field helpers shared by the sensor error models (internal to
// sim/): fast per-pixel normals, hashed values and coherent value noise.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/rng.h"

namespace pb::sim::noise {

// Standard normal approximated by the Irwin-Hall sum of four 16-bit uniforms
// from one draw: exact mean and variance, tails cut at +-3.46. Per-pixel noise
// needs ~300k normals a frame; the polar method costs 5x more.
inline float FastNormal(uint64_t bits) {
  const float s = float(bits & 0xFFFF) + float((bits >> 16) & 0xFFFF) +
                  float((bits >> 32) & 0xFFFF) + float(bits >> 48);
  // Sum of 4 U(0,1) has mean 2 and variance 1/3.
  return (s * (1.0f / 65535.0f) - 2.0f) * 1.7320508f;
}
inline float FastNormal(Rng& rng) { return FastNormal(rng.NextU64()); }

inline uint64_t Mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A reproducible 64-bit hash of a key under a seed (no stream state), so a
// decision keyed on an organ or a place is the same in every frame.
inline uint64_t Hash(uint64_t seed, uint64_t key) {
  return Mix(seed ^ Mix(key + 0x9E3779B97F4A7C15ull));
}

// Standard normal CDF.
inline float NormalCdf(float x) { return 0.5f * std::erfc(-x * 0.70710678f); }

// Four independent channels of 3D value noise in [-1, 1] at `p / cell`,
// anchored in the world: the same surface point gets the same values from
// every view. One hash per lattice corner serves all channels.
struct ValueNoise3 {
  uint64_t seed = 0;
  float inv_cell = 1.0f;

  void Eval(float x, float y, float z, float out[4]) const {
    x *= inv_cell;
    y *= inv_cell;
    z *= inv_cell;
    const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
    const int64_t ix = int64_t(fx), iy = int64_t(fy), iz = int64_t(fz);
    float tx = x - fx, ty = y - fy, tz = z - fz;
    // Smoothstep weights: no creases along lattice planes.
    tx = tx * tx * (3 - 2 * tx);
    ty = ty * ty * (3 - 2 * ty);
    tz = tz * tz * (3 - 2 * tz);
    for (int c = 0; c < 4; ++c) out[c] = 0.0f;
    for (int corner = 0; corner < 8; ++corner) {
      const int dx = corner & 1, dy = (corner >> 1) & 1, dz = corner >> 2;
      // One mixing round suffices: the lattice key is already spread by
      // odd multipliers.
      const uint64_t h = Mix(seed ^ (uint64_t(ix + dx) * 0x8CB92BA72F3D8DD7ull) ^
                             (uint64_t(iy + dy) * 0xD6E8FEB86659FD93ull) ^
                             (uint64_t(iz + dz) * 0xA0761D6478BD642Full));
      const float w = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz);
      for (int c = 0; c < 4; ++c)
        out[c] += w * (float((h >> (16 * c)) & 0xFFFF) * (2.0f / 65535.0f) - 1.0f);
    }
  }
};

// Maps a float to a uint32 whose unsigned order is the float's order.
inline uint32_t OrderedBits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

// Sort key that puts higher scores first and breaks ties by index, so that
// selections are deterministic.
inline uint64_t DescendingKey(float score, uint32_t index) {
  return (uint64_t(~OrderedBits(score)) << 32) | index;
}
inline uint32_t KeyIndex(uint64_t key) { return uint32_t(key & 0xFFFFFFFFu); }

}  // namespace pb::sim::noise
