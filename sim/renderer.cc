#include "sim/renderer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

#include "core/classes.h"
#include "core/error.h"
#include "sim/appearance.h"

namespace pb::sim {
namespace {

// Packet shape: 4 x 4 neighbouring pixels traverse the BVH together (the
// native width with AVX-512; measured ~7 % faster than 4 x 2 packets).
constexpr int kTileW = 4;
constexpr int kTileH = 4;
constexpr int kPacket = kTileW * kTileH;
static_assert(kPacket == 16, "tiles feed rtcIntersect16");

// Sub-samples of a supersampled pixel besides its centre ray: the 3 x 3 grid
// at -1/3, 0, +1/3 px, the four nearest the centre first (the depth of a
// thin structure comes from the first of its hits in this order).
constexpr int kSubSamples = 8;
constexpr float kThird = 1.0f / 3.0f;
constexpr std::array<std::array<float, 2>, kSubSamples> kSubOffsets = {{
    {-kThird, 0.0f}, {kThird, 0.0f}, {0.0f, -kThird}, {0.0f, kThird},
    {-kThird, -kThird}, {kThird, -kThird}, {-kThird, kThird}, {kThird, kThird}}};
constexpr int kNearRing = 4;  // kSubOffsets[0..3] are 1/3 px from the centre, the rest sqrt(2)/3
static_assert(kPacket == 2 * kSubSamples, "two supersampled pixels per packet");

// Samples (of 9) a thin structure `width_px` wide in the image needs to take
// a pixel: the share of the footprint that the pixel holding most of the
// structure always has. A tube (a band) puts at least half of min(1, width)
// into one pixel of every row across it; on the samples' 1/3 px lattice,
// from 1/3 to 2/3 px it covers at least one column of 3 samples that one
// pixel holds, up to 1 px at least two (split at worst 3 + 3), wider at
// least three (split at worst 6 + 3). A sphere (a blob) puts a quarter of
// min(1, its area) into one pixel. So a thin organ keeps a label about one
// pixel wide, or about its own width beyond a pixel (as a depth sensor model
// reading widths from labels expects), and a bud a pixel across is kept.
int SamplesToTake(float width_px, bool blob) {
  if (blob) {
    const float area_px = 0.25f * std::numbers::pi_v<float> * width_px * width_px;
    return std::max(1, int(std::lround(9.0f * 0.25f * std::min(area_px, 1.0f))));
  }
  return width_px < 2.0f / 3.0f ? 2 : width_px < 1.0f ? 3 : 5;
}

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
Colour operator+(const Colour& a, const Colour& b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
Colour operator-(const Colour& a, const Colour& b) { return {a.r - b.r, a.g - b.g, a.b - b.b}; }
Colour operator*(const Colour& a, const Colour& b) { return {a.r * b.r, a.g * b.g, a.b * b.b}; }
Colour operator*(const Colour& a, float s) { return {a.r * s, a.g * s, a.b * s}; }
Colour operator*(float s, const Colour& a) { return a * s; }

// Channel by channel: returning a 3-byte Rgb8 by value costs a
// store-forwarding stall per pixel.
inline void Store(const Colour& c, Rgb8& out) {
  out.r = ToByte(c.r);
  out.g = ToByte(c.g);
  out.b = ToByte(c.b);
}
Colour FromRgb8(const Rgb8& c) { return Colour{float(c.r), float(c.g), float(c.b)} * (1.0f / 255.0f); }
constexpr Colour FromLinear(const LinearRgb& c) { return {c[0], c[1], c[2]}; }

// Lighting (sim/appearance.h): a sun from above the robot side and a sky
// hemisphere, bluish from above and the brownish bounce of the ground from
// below.
constexpr Colour kSun = FromLinear(kSunLight);
constexpr Colour kSky = FromLinear(kSkyLight);
constexpr Colour kBounce = FromLinear(kBounceLight);

// Background colours: sky from the horizon haze to the zenith, clouds, the
// foliage of distant rows, and the haze that swallows the far ground.
constexpr Colour kPlainSky = FromLinear(kFlatSky);
constexpr Colour kHorizon{0.78f, 0.84f, 0.90f};
constexpr Colour kZenith{0.38f, 0.56f, 0.86f};
constexpr Colour kCloud{0.93f, 0.94f, 0.96f};
constexpr Colour kFarRows{0.17f, 0.25f, 0.12f};
constexpr Colour kHaze{0.66f, 0.69f, 0.70f};
constexpr Colour kGrass{0.30f, 0.42f, 0.17f};
constexpr Colour kVein{0.12f, 0.13f, 0.05f};
constexpr float kFarGround = 150.0f;  // m; the ground plane beyond the scene's ends in haze here
constexpr float kFarRowsTop = 0.06f;  // elevation sine above which no far row reaches

// ---- Value noise: lattice values smoothly interpolated, our own (no image
// files) and exactly reproducible.

uint32_t Hash(uint32_t seed, int x, int y) {
  uint32_t h = seed ^ (uint32_t(x) * 0x9E3779B1u) ^ (uint32_t(y) * 0x85EBCA77u);
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return h;
}
// floor() without the libm call (arguments stay far inside int range).
int Floor(float x) {
  const int i = int(x);
  return i - (x < float(i));
}
float Fade(float t) { return t * t * (3.0f - 2.0f * t); }
float Lerp(float a, float b, float t) { return a + (b - a) * t; }
// max(x, 0) without a select: exact, and the compiler vectorises it where it
// does not vectorise a select between computed values.
float PositivePart(float x) { return 0.5f * (x + std::abs(x)); }
// Clamps to [0, 1], exactly, the same way (std::clamp compiles to jumps that
// mispredict per pixel and keep loops scalar).
float Clamp01(float x) {
  const float m = PositivePart(x);
  return m - PositivePart(m - 1.0f);
}
float SmoothStep(float e0, float e1, float x) { return Fade(Clamp01((x - e0) * (1.0f / (e1 - e0)))); }
// Seeds of the octaves of one pattern (a seed's low 14 bits shift the lattice).
constexpr uint32_t Octave(uint32_t seed, uint32_t k) { return seed + k * 0x2F1Bu; }

// Most points textured together: enough for the vector loops to pay, few
// enough that the batches of the classes in view stay in L1.
constexpr int kMaxBatch = 32;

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

// Weight of a pattern with cells of `cell` m on a surface where a pixel
// covers 1 / `resolution` m: 1 when the pixel resolves a cell, fading to 0
// when a cell is half a pixel, so that unresolved detail blurs out instead
// of aliasing.
float Detail(float cell, float resolution) { return Clamp01(2.0f * cell * resolution - 1.0f); }

// ---- Surface looks per class.

enum class Pattern : uint8_t { kPlain, kWood, kLeaf, kFruit, kPot, kGround };

// One entry per class: the flat albedo (ClassAlbedo, sim/appearance.h) and
// the pattern laid over it. Wood: `grain` cells across the axis,
// `stretch` times longer along it (bark strips when `strips`), and
// isotropic `blotch` cells; contrasts are relative albedo changes.
struct Look {
  LinearRgb albedo;
  Pattern pattern = Pattern::kPlain;
  float stretch = 1.0f, grain_m = 0.0f, grain_contrast = 0.0f;
  bool strips = false;
  float blotch_m = 0.0f, blotch_contrast = 0.0f;
  // Derived once: 1 - 1 / stretch, 1 / grain_m, 1 / blotch_m.
  float shear = 0.0f, per_grain = 0.0f, per_blotch = 0.0f;
};

// The looks by class id; the last entry serves unknown ids.
std::array<Look, kNumClasses + 1> MakeLooks() {
  std::array<Look, kNumClasses + 1> l{};
  l.fill(Look{ClassAlbedo(uint8_t(kNumClasses))});
  using C = SemanticClass;
  auto wood = [&](C c, float stretch, float grain_m, float grain_contrast, bool strips, float blotch_m,
                  float blotch_contrast) {
    l[ToId(c)] = Look{ClassAlbedo(ToId(c)), Pattern::kWood,  stretch,
                      grain_m,              grain_contrast,  strips,
                      blotch_m,             blotch_contrast, 1.0f - 1.0f / stretch,
                      1.0f / grain_m,       1.0f / blotch_m};
  };
  auto patterned = [&](C c, Pattern pattern) { l[ToId(c)] = Look{ClassAlbedo(ToId(c)), pattern}; };
  // Old wood: long shaggy strips; one-year canes: smoother, finer grain.
  wood(C::kTrunk, 7.0f, 0.004f, 0.75f, true, 0.02f, 0.35f);
  wood(C::kCordon, 7.0f, 0.0035f, 0.7f, true, 0.018f, 0.35f);
  wood(C::kArm, 6.0f, 0.003f, 0.65f, true, 0.015f, 0.3f);
  wood(C::kSpur, 5.0f, 0.0025f, 0.6f, true, 0.012f, 0.3f);
  wood(C::kCane, 4.0f, 0.002f, 0.9f, false, 0.01f, 0.4f);
  wood(C::kNode, 1.0f, 0.0015f, 0.8f, false, 0.005f, 0.3f);
  wood(C::kWire, 10.0f, 0.002f, 0.25f, false, 0.03f, 0.1f);
  wood(C::kPost, 10.0f, 0.004f, 0.5f, true, 0.05f, 0.3f);
  wood(C::kStem, 6.0f, 0.002f, 0.6f, false, 0.012f, 0.25f);
  wood(C::kPetiole, 5.0f, 0.0015f, 0.5f, false, 0.01f, 0.2f);
  patterned(C::kLeaf, Pattern::kLeaf);
  patterned(C::kFruit, Pattern::kFruit);
  patterned(C::kPot, Pattern::kPot);
  patterned(C::kGround, Pattern::kGround);
  return l;
}

Colour FlatAlbedo(const Look& look) { return FromLinear(look.albedo); }

// Each class its own pattern, so touching organs do not share one.
constexpr uint32_t ClassSeed(uint8_t cls) { return 0x5BD1E995u * (uint32_t(cls) + 1u); }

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

// Lights the hits of `p` seen from o: their points, the light on the side
// of each surface that faces the camera (a degenerate normal faces the
// camera) and the surface's resolution, for a camera of focal length f.
// Vector loops: square roots go through Eigen, whose vector sqrt has no
// errno check (which keeps the compiler from vectorising std::sqrt), and
// the normal's choices are blends rather than selects.
inline void LightPoints(Points& p, const Vec3f& o, float f, const Vec3f& sun, PointColours& light) {
  const int n = p.n;
  alignas(64) std::array<float, kMaxBatch> len2_d, len2_n, inv_len_d, inv_len_n;
  for (int i = 0; i < n; ++i) {
    p.x[i] = o.x() + p.t[i] * p.dx[i];
    p.y[i] = o.y() + p.t[i] * p.dy[i];
    p.z[i] = o.z() + p.t[i] * p.dz[i];
    len2_d[i] = p.dx[i] * p.dx[i] + p.dy[i] * p.dy[i] + p.dz[i] * p.dz[i];
    len2_n[i] = p.gx[i] * p.gx[i] + p.gy[i] * p.gy[i] + p.gz[i] * p.gz[i];
  }
  using Map = Eigen::Map<Eigen::ArrayXf, Eigen::Aligned64>;
  Map(inv_len_d.data(), n) = Map(len2_d.data(), n).sqrt().inverse();
  Map(inv_len_n.data(), n) = Map(len2_n.data(), n).max(1e-30f).sqrt().inverse();
  for (int i = 0; i < n; ++i) {
    const float degenerate = len2_n[i] > 0.0f ? 0.0f : 1.0f;
    const float ux = p.gx[i] * inv_len_n[i], uy = p.gy[i] * inv_len_n[i], uz = p.gz[i] * inv_len_n[i];
    const float nx = ux + degenerate * (-p.dx[i] * inv_len_d[i] - ux);
    const float ny = uy + degenerate * (-p.dy[i] * inv_len_d[i] - uy);
    const float nz = uz + degenerate * (-p.dz[i] * inv_len_d[i] - uz);
    const float cos_view = (nx * p.dx[i] + ny * p.dy[i] + nz * p.dz[i]) * inv_len_d[i];
    const float side = cos_view > 0.0f ? -1.0f : 1.0f;
    const float sun_in = PositivePart(side * (nx * sun.x() + ny * sun.y() + nz * sun.z()));
    const float up = 0.5f + 0.5f * side * nz;
    light.r[i] = kSun.r * sun_in + kBounce.r + up * (kSky.r - kBounce.r);
    light.g[i] = kSun.g * sun_in + kBounce.g + up * (kSky.g - kBounce.g);
    light.b[i] = kSun.b * sun_in + kBounce.b + up * (kSky.b - kBounce.b);
    // Pixels per metre on the surface, for fading detail they cannot resolve.
    p.resolution[i] = (0.2f + PositivePart(std::abs(cos_view) - 0.2f)) * inv_len_d[i] * f / p.t[i];
  }
}

// The procedural patterns: functions of a world point (and of a tube's
// axis), at `resolution` pixels per metre on the surface; albedo.r[i] ...
// for point i of a batch of one class.
class Textures {
 public:
  const Look& LookOf(uint8_t cls) const { return looks_[std::min<size_t>(cls, kNumClasses)]; }

  // With `texture` false, the flat albedo.
  void Albedo(const Points& p, bool texture, PointColours& albedo) const {
    const Look& look = LookOf(p.cls);
    const uint32_t seed = ClassSeed(p.cls);
    switch (texture ? look.pattern : Pattern::kPlain) {
      case Pattern::kWood: return Wood(p, look, seed, albedo);
      case Pattern::kGround: return Ground(p, look, seed, albedo);
      case Pattern::kLeaf: return Leaf(p, look, seed, albedo);
      case Pattern::kFruit: return Speckle(p, look, seed, 0.005f, 0.2f, albedo);
      case Pattern::kPot: return Pot(p, look, seed, albedo);
      case Pattern::kPlain: break;
    }
    for (int i = 0; i < p.n; ++i) albedo.Set(size_t(i), FlatAlbedo(look));
  }

  // What a ray along d from o sees when it hits nothing, but for the far
  // rows: below the horizon the ground plane z = 0 continues beyond the
  // scene's ground into haze, above it sky and clouds. A function of the
  // direction (and of the camera's height for the far ground), smooth enough
  // to interpolate between rays a few pixels apart.
  Colour Backdrop(const Vec3f& o, const Vec3f& d, float f, const Vec3f& sun) const {
    const float len = d.norm();
    const float ez = d.z() / len;  // sine of the elevation
    if (ez < 0.0f) {
      if (o.z() <= 0.0f) return kHaze;
      const float t = -o.z() / d.z(), dist = t * len;
      if (dist >= kFarGround) return kHaze;
      const uint8_t ground = ToId(SemanticClass::kGround);
      Points p;
      p.n = 1;
      p.cls = ground;
      p.dx[0] = d.x();
      p.dy[0] = d.y();
      p.dz[0] = d.z();
      p.gx[0] = 0.0f;
      p.gy[0] = 0.0f;
      p.gz[0] = 1.0f;
      p.t[0] = t;
      PointColours light, albedo;
      LightPoints(p, o, f, sun, light);
      Ground(p, LookOf(ground), ClassSeed(ground), albedo);
      const Colour c = albedo.Get(0) * light.Get(0);
      return c + (dist * (1.0f / kFarGround)) * (kHaze - c);
    }
    Colour sky = kHorizon + std::min(1.0f, 1.6f * ez) * (kZenith - kHorizon);
    if (ez > 0.02f) {
      // Clouds on a plane at infinity, (x, y) / z of the direction.
      const float inv_z = 1.0f / d.z();
      const float cx = d.x() * inv_z, cy = d.y() * inv_z;
      const float cloud = 0.65f * noise_.Noise2(0x2C1B3C6Du, 1.5f * cx, 1.5f * cy) +
                          0.35f * noise_.Noise2(0x297A2D39u, 5.0f * cx, 5.0f * cy);
      sky += SmoothStep(0.45f, 0.75f, cloud) * (kCloud - sky);
    }
    return sky;
  }

  // Whether a ray along d meets the band of distant rows above the horizon,
  // whose top wanders with the azimuth, and if so their colour: foliage
  // with pixel-sized detail, so evaluated ray by ray.
  bool FarRows(const Vec3f& d, Colour* colour) const {
    const float horizontal2 = d.x() * d.x() + d.y() * d.y();
    if (!(horizontal2 > 0.0f)) return false;
    const float ez = d.z() / std::sqrt(horizontal2 + d.z() * d.z());
    if (ez < 0.0f || ez >= kFarRowsTop) return false;
    // The azimuth as a point on a circle: noise along it is periodic without
    // an atan2.
    const float inv_h = 1.0f / std::sqrt(horizontal2);
    const float ax = d.x() * inv_h, ay = d.y() * inv_h;
    const float top = 0.02f + 0.025f * noise_.Noise2(0x27D4EB2Fu, 20.0f * ax, 20.0f * ay) +
                      0.012f * noise_.Noise2(0x165667B1u, 90.0f * ax, 90.0f * ay);
    if (ez >= top) return false;
    const float leaves = noise_.Noise3(0x61C88647u, Vec3f(300.0f * ax, 300.0f * ay, 300.0f * ez));
    *colour = kFarRows * (0.55f + 0.9f * leaves);
    return true;
  }

 private:
  // Wood and other tubular organs. The axis point a turns the point into
  // grain coordinates q = p - (1 - 1/stretch) a, which move 1/stretch as
  // fast as p along the axis and as fast around it: the grain runs along
  // the organ and stays continuous across bent joints.
  void Wood(const Points& p, const Look& l, uint32_t seed, PointColours& albedo) const {
    const int n = p.n;
    alignas(64) std::array<float, kMaxBatch> qx, qy, qz, bx, by, bz, grain, blotch, grain_w, blotch_w;
    bool any_grain = false, any_blotch = false;
    for (int i = 0; i < n; ++i) {
      qx[i] = (p.x[i] - l.shear * p.ax[i]) * l.per_grain;
      qy[i] = (p.y[i] - l.shear * p.ay[i]) * l.per_grain;
      qz[i] = (p.z[i] - l.shear * p.az[i]) * l.per_grain;
      bx[i] = p.x[i] * l.per_blotch;
      by[i] = p.y[i] * l.per_blotch;
      bz[i] = p.z[i] * l.per_blotch;
      grain_w[i] = l.grain_contrast * Detail(l.grain_m, p.resolution[i]);
      blotch_w[i] = l.blotch_contrast * Detail(l.blotch_m, p.resolution[i]);
    }
    for (int i = 0; i < n; ++i) {
      any_grain |= grain_w[i] > 0.0f;
      any_blotch |= blotch_w[i] > 0.0f;
    }
    grain.fill(0.5f);
    blotch.fill(0.5f);
    if (any_grain) noise_.Noise3(n, seed, qx.data(), qy.data(), qz.data(), grain.data());
    if (any_blotch) noise_.Noise3(n, Octave(seed, 1), bx.data(), by.data(), bz.data(), blotch.data());
    // Bark strips: the grain pushed towards light and dark. Blotches get
    // crisp edges (lichen, lenticels, bark scales): corners for a feature
    // detector, where smooth noise has none.
    if (l.strips) {
      for (int i = 0; i < n; ++i) grain[i] = SmoothStep(0.3f, 0.7f, grain[i]);
    }
    for (int i = 0; i < n; ++i) blotch[i] = SmoothStep(0.4f, 0.6f, blotch[i]);
    const Colour base = FlatAlbedo(l);
    for (int i = 0; i < n; ++i) {
      const float m = 1.0f + grain_w[i] * (grain[i] - 0.5f) + blotch_w[i] * (blotch[i] - 0.5f);
      albedo.r[i] = base.r * m;
      albedo.g[i] = base.g * m;
      albedo.b[i] = base.b * m;
    }
  }

  // Ground (horizontal): soil, darker and damper where tufts of grass grow,
  // and clods; a function of (x, y) only.
  void Ground(const Points& p, const Look& look, uint32_t seed, PointColours& albedo) const {
    const int n = p.n;
    alignas(64) std::array<float, kMaxBatch> tx, ty, cx, cy, tuft, clod, clod_w;
    bool any_clod = false;
    for (int i = 0; i < n; ++i) {
      tx[i] = p.x[i] * (1.0f / 0.08f);
      ty[i] = p.y[i] * (1.0f / 0.08f);
      cx[i] = p.x[i] * (1.0f / 0.011f);
      cy[i] = p.y[i] * (1.0f / 0.011f);
      clod_w[i] = 0.7f * Detail(0.011f, p.resolution[i]);
    }
    for (int i = 0; i < n; ++i) any_clod |= clod_w[i] > 0.0f;
    clod.fill(0.5f);
    noise_.Noise2(n, Octave(seed, 1), tx.data(), ty.data(), tuft.data());
    if (any_clod) noise_.Noise2(n, Octave(seed, 2), cx.data(), cy.data(), clod.data());
    const Colour soil = FlatAlbedo(look);
    for (int i = 0; i < n; ++i) {
      const float damp = 1.15f - 0.4f * tuft[i];
      const float grass = SmoothStep(0.6f, 0.66f, tuft[i]);
      // Clods with crisp edges (corners for a feature detector).
      const float m = 1.0f + clod_w[i] * (SmoothStep(0.4f, 0.6f, clod[i]) - 0.5f);
      albedo.r[i] = (soil.r * damp + grass * (kGrass.r - soil.r * damp)) * m;
      albedo.g[i] = (soil.g * damp + grass * (kGrass.g - soil.g * damp)) * m;
      albedo.b[i] = (soil.b * damp + grass * (kGrass.b - soil.b * damp)) * m;
    }
  }

  // Leaves: mottle, and lighter veins where a coarser noise crosses its
  // middle value (a network of thin ridges).
  void Leaf(const Points& p, const Look& look, uint32_t seed, PointColours& albedo) const {
    const int n = p.n;
    alignas(64) std::array<float, kMaxBatch> mx, my, mz, vx, vy, vz, mottle, ridge;
    for (int i = 0; i < n; ++i) {
      mx[i] = p.x[i] * (1.0f / 0.007f);
      my[i] = p.y[i] * (1.0f / 0.007f);
      mz[i] = p.z[i] * (1.0f / 0.007f);
      vx[i] = p.x[i] * (1.0f / 0.014f);
      vy[i] = p.y[i] * (1.0f / 0.014f);
      vz[i] = p.z[i] * (1.0f / 0.014f);
    }
    noise_.Noise3(n, seed, mx.data(), my.data(), mz.data(), mottle.data());
    noise_.Noise3(n, Octave(seed, 1), vx.data(), vy.data(), vz.data(), ridge.data());
    const Colour base = FlatAlbedo(look);
    for (int i = 0; i < n; ++i) {
      const float m = 1.0f + 0.45f * Detail(0.007f, p.resolution[i]) * (mottle[i] - 0.5f);
      const float vein = Detail(0.0015f, p.resolution[i]) *
                         PositivePart(1.0f - std::abs(ridge[i] - 0.5f) * (1.0f / 0.05f));
      albedo.Set(size_t(i), base * m + vein * kVein);
    }
  }

  // Fruit: a fine speckle of relative `contrast` in cells of `cell` m.
  void Speckle(const Points& p, const Look& look, uint32_t seed, float cell, float contrast,
               PointColours& albedo) const {
    const int n = p.n;
    alignas(64) std::array<float, kMaxBatch> sx, sy, sz, s;
    for (int i = 0; i < n; ++i) {
      sx[i] = p.x[i] / cell;
      sy[i] = p.y[i] / cell;
      sz[i] = p.z[i] / cell;
    }
    noise_.Noise3(n, seed, sx.data(), sy.data(), sz.data(), s.data());
    const Colour base = FlatAlbedo(look);
    for (int i = 0; i < n; ++i) {
      albedo.Set(size_t(i), base * (1.0f + contrast * Detail(cell, p.resolution[i]) * (s[i] - 0.5f)));
    }
  }

  // Pots: moulding rings around the vertical, and speckle.
  void Pot(const Points& p, const Look& look, uint32_t seed, PointColours& albedo) const {
    const int n = p.n;
    alignas(64) std::array<float, kMaxBatch> rz, zero, ring;
    for (int i = 0; i < n; ++i) {
      rz[i] = p.z[i] * (1.0f / 0.004f);
      zero[i] = 0.0f;
    }
    noise_.Noise2(n, seed, rz.data(), zero.data(), ring.data());
    Speckle(p, look, Octave(seed, 1), 0.002f, 0.35f, albedo);
    for (int i = 0; i < n; ++i) {
      const float m = 1.0f + 0.3f * Detail(0.004f, p.resolution[i]) * (ring[i] - 0.5f);
      albedo.Set(size_t(i), albedo.Get(size_t(i)) * m);
    }
  }

  std::array<Look, kNumClasses + 1> looks_ = MakeLooks();
  Lattice noise_;
};

// Hits waiting for their colour, one batch per class; a full batch is lit,
// textured and written to its targets.
class ShadingQueue {
 public:
  ShadingQueue(const Textures& textures, const Vec3f& o, float f, const Vec3f& sun, bool texture)
      : textures_(textures), o_(o), f_(f), sun_(sun), texture_(texture) {}

  // Queues the hit of lane k of `packet` on a primitive of class `cls`;
  // `axis` is the nearest point of a tube's axis (or a sphere's centre),
  // used by wood only.
  void Add(const RTCRayHit16& packet, int k, uint8_t cls, const Vec3f& axis, Target target) {
    Points& p = points_[std::min<size_t>(cls, kNumClasses)];
    if (p.n == 0) p.cls = cls;
    const int i = p.n++;
    p.dx[i] = packet.ray.dir_x[k];
    p.dy[i] = packet.ray.dir_y[k];
    p.dz[i] = packet.ray.dir_z[k];
    p.ax[i] = axis.x();
    p.ay[i] = axis.y();
    p.az[i] = axis.z();
    p.gx[i] = packet.hit.Ng_x[k];
    p.gy[i] = packet.hit.Ng_y[k];
    p.gz[i] = packet.hit.Ng_z[k];
    p.t[i] = packet.ray.tfar[k];
    p.target[i] = target;
    if (p.n == kMaxBatch) Flush(p);
  }

  // Shades what is queued; targets are complete only after this.
  void Flush() {
    for (Points& p : points_) Flush(p);
  }

 private:
  void Flush(Points& p) {
    if (p.n == 0) return;
    PointColours light, albedo;
    LightPoints(p, o_, f_, sun_, light);
    textures_.Albedo(p, texture_, albedo);
    alignas(64) std::array<int, kMaxBatch> r, g, b;  // for pixel targets
    for (int i = 0; i < p.n; ++i) {
      light.r[i] *= albedo.r[i];
      light.g[i] *= albedo.g[i];
      light.b[i] *= albedo.b[i];
      r[i] = ToByte(light.r[i]);
      g[i] = ToByte(light.g[i]);
      b[i] = ToByte(light.b[i]);
    }
    for (int i = 0; i < p.n; ++i) {
      if (Rgb8* out = p.target[i].pixel) {
        out->r = uint8_t(r[i]);
        out->g = uint8_t(g[i]);
        out->b = uint8_t(b[i]);
      }
      if (p.target[i].sum) *p.target[i].sum += light.Get(size_t(i));
    }
    p.n = 0;
  }

  const Textures& textures_;
  Vec3f o_;
  float f_;
  Vec3f sun_;
  bool texture_;
  std::array<Points, kNumClasses + 1> points_;  // by class; the last for unknown ids
};

// The backdrop of one view on a grid of every kStep-th pixel: pixels that
// see sky or the far ground interpolate it, for a sixteenth of the
// per-pixel cost. The sky changes over hundreds of pixels, and the far
// ground, beyond the scene's ground and the sensor's range, is mostly haze,
// its texture blurred rather than aliased. Pixels near the horizon look for
// the far rows themselves.
class BackgroundGrid {
 public:
  static constexpr int kStep = 8;
  // True when a pixel whose interpolated elevation sine is ez may see the
  // far rows (with a margin for the interpolation).
  static bool NearFarRows(float ez) { return ez > -0.005f && ez < kFarRowsTop + 0.005f; }

  template <class DirFn>
  void Build(const Textures& textures, int w, int h, const Vec3f& o, float f, const Vec3f& sun, DirFn dir) {
    Axis(w, u_);
    Axis(h, v_);
    nu_ = int(u_.nodes.size());
    for (auto* field : {&r_, &g_, &b_, &ez_}) field->resize(u_.nodes.size() * v_.nodes.size());
    for (size_t j = 0; j < v_.nodes.size(); ++j) {
      for (size_t i = 0; i < u_.nodes.size(); ++i) {
        const Vec3f d = dir(u_.nodes[i], v_.nodes[j]);
        const float ez = d.z() / d.norm();
        const Colour c = textures.Backdrop(o, d, f, sun);
        r_[j * nu_ + i] = c.r;
        g_[j * nu_ + i] = c.g;
        b_[j * nu_ + i] = c.b;
        ez_[j * nu_ + i] = ez;
      }
    }
  }
  // The interpolated background and elevation sine at pixel (u, v).
  Colour At(int u, int v, float* ez) const {
    const size_t k = size_t(v_.cell[size_t(v)]) * nu_ + size_t(u_.cell[size_t(u)]);
    const float a = u_.frac[size_t(u)], b = v_.frac[size_t(v)];
    auto bilinear = [&](const std::vector<float>& f) {
      return Lerp(Lerp(f[k], f[k + 1], a), Lerp(f[k + nu_], f[k + nu_ + 1], a), b);
    };
    *ez = bilinear(ez_);
    return {bilinear(r_), bilinear(g_), bilinear(b_)};
  }
  // The same for the pixels of the tile at (u0, v0), lane k at (u0 + k % kTileW, v0 + k / kTileW); a tile
  // lies in one grid cell.
  void Tile(int u0, int v0, LaneColours& colour, std::array<float, kPacket>& ez) const {
    static_assert(kStep % kTileW == 0 && kStep % kTileH == 0, "tiles must not straddle grid cells");
    const int w = int(u_.cell.size()), h = int(v_.cell.size());
    const size_t k00 = size_t(v_.cell[size_t(v0)]) * nu_ + size_t(u_.cell[size_t(u0)]);
    const size_t k10 = k00 + 1, k01 = k00 + nu_, k11 = k01 + 1;
    alignas(64) std::array<float, kPacket> a, b;
    for (int k = 0; k < kPacket; ++k) {
      a[k] = u_.frac[size_t(std::min(u0 + k % kTileW, w - 1))];
      b[k] = v_.frac[size_t(std::min(v0 + k / kTileW, h - 1))];
    }
    auto bilinear = [&](const std::vector<float>& f, float* out) {
      const float f00 = f[k00], f10 = f[k10], f01 = f[k01], f11 = f[k11];
      for (int k = 0; k < kPacket; ++k) out[k] = Lerp(Lerp(f00, f10, a[k]), Lerp(f01, f11, a[k]), b[k]);
    };
    bilinear(r_, colour.r.data());
    bilinear(g_, colour.g.data());
    bilinear(b_, colour.b.data());
    bilinear(ez_, ez.data());
  }

 private:
  // Grid nodes along one image axis (every kStep-th pixel and the last) and
  // each pixel's cell and fraction within it.
  struct Nodes {
    std::vector<int> nodes, cell;
    std::vector<float> frac;
  };
  static void Axis(int n, Nodes& a) {
    a.nodes.clear();
    for (int x = 0; x < n - 1; x += kStep) a.nodes.push_back(x);
    a.nodes.push_back(n - 1);
    if (a.nodes.size() < 2) a.nodes.push_back(n - 1);
    a.cell.resize(size_t(n));
    a.frac.resize(size_t(n));
    for (int x = 0; x < n; ++x) {
      const int c = std::min(x / kStep, int(a.nodes.size()) - 2);
      const int x0 = a.nodes[size_t(c)], x1 = a.nodes[size_t(c) + 1];
      a.cell[size_t(x)] = c;
      a.frac[size_t(x)] = x1 > x0 ? float(x - x0) / float(x1 - x0) : 0.0f;
    }
  }
  Nodes u_, v_;
  int nu_ = 0;
  std::vector<float> r_, g_, b_, ez_;  // node colours and elevation sines
};

// Writes the colours of the lanes whose pixel index is >= 0.
void StoreLanes(const LaneColours& c, const std::array<int, kPacket>& pixel, RgbImage& image) {
  alignas(64) std::array<uint8_t, kPacket> r, g, b;
  for (int k = 0; k < kPacket; ++k) {
    r[k] = ToByte(c.r[k]);
    g[k] = ToByte(c.g[k]);
    b[k] = ToByte(c.b[k]);
  }
  for (int k = 0; k < kPacket; ++k) {
    if (pixel[k] < 0) continue;
    Rgb8& out = image.data[size_t(pixel[k])];
    out.r = r[k];
    out.g = g[k];
    out.b = b[k];
  }
}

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

// A ray's hit: primitive and optical depth.
struct Hit {
  unsigned geom = RTC_INVALID_GEOMETRY_ID;
  unsigned prim = 0;
  float t = 0;
};

Hit HitOf(const RTCRayHit16& p, int k) { return Hit{p.hit.geomID[k], p.hit.primID[k], p.ray.tfar[k]}; }
Vec3f DirOf(const RTCRayHit16& p, int k) { return Vec3f(p.ray.dir_x[k], p.ray.dir_y[k], p.ray.dir_z[k]); }

// A packet of rays from o. Intersection changes only tfar and the hit, so
// the other fields are set once and each query sets directions (Aim).
void InitPacket(RTCRayHit16& p, const Vec3f& o) {
  for (int k = 0; k < kPacket; ++k) {
    p.ray.org_x[k] = o.x();
    p.ray.org_y[k] = o.y();
    p.ray.org_z[k] = o.z();
    p.ray.tnear[k] = 0.0f;
    p.ray.time[k] = 0.0f;
    p.ray.mask[k] = 0xFFFFFFFFu;
    p.ray.id[k] = unsigned(k);
    p.ray.flags[k] = 0;
  }
}

void Aim(RTCRayHit16& p, int k, const Vec3f& d) {
  p.ray.dir_x[k] = d.x();
  p.ray.dir_y[k] = d.y();
  p.ray.dir_z[k] = d.z();
  p.ray.tfar[k] = std::numeric_limits<float>::infinity();
  p.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
  p.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
}

// Checks the ranges that Visit declares, for params built in code.
struct RangeCheck {
  template <class T, class... Extra>
  void operator()([[maybe_unused]] const char* name, [[maybe_unused]] const T& value, const char*,
                  const Extra&... extra) {
    (Check(name, value, extra), ...);
  }
  template <class T>
  static void Check(const char* name, const T& value, const Range& r) {
    if constexpr (std::is_arithmetic_v<T>) {
      if (!(double(value) >= r.min && double(value) <= r.max)) {
        throw InputError(std::string("EmbreeRendererParams::") + name + " = " + FormatNumber(double(value)) +
                         ": must be in [" + FormatNumber(r.min) + ", " + FormatNumber(r.max) + "]");
      }
    }
  }
};

}  // namespace

void EmbreeRendererParams::Validate() const {
  EmbreeRendererParams copy = *this;
  RangeCheck check;
  copy.Visit(check);
}

struct EmbreeRenderer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  EmbreeRendererParams params;
  Textures textures;
  enum class Shape : uint8_t { kTube, kSphere, kMesh };
  // Labels of every primitive, indexed by [geomID][primID], and for tubes
  // and spheres their shape: segment ends (a, b) and larger radius, or
  // centre (a) and radius. Thin tests and wood grain use them.
  struct Geometry {
    Shape shape = Shape::kMesh;
    std::vector<uint8_t> cls;
    std::vector<uint16_t> instance;
    std::vector<Vec3f> a, b;
    std::vector<float> radius;
    std::vector<float> inv_length2;  // tubes: 1 / |b - a|^2, 0 for a zero-length segment
  };
  std::vector<Geometry> geometries;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void Check(const char* what) const {
    const RTCError err = rtcGetDeviceError(device);
    PB_CHECK(err == RTC_ERROR_NONE,
             std::string("Embree error ") + std::to_string(int(err)) + " in " + what);
  }

  // Commits `geom`, attaches it and records its per-primitive data.
  void Attach(RTCGeometry geom, Geometry data) {
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    Check("attaching a geometry");
    if (geometries.size() <= id) geometries.resize(id + 1);
    geometries[id] = std::move(data);
  }

  void AddTubes(const std::vector<Tube>& tubes) {
    size_t num_vertices = 0, num_segments = 0;
    for (const Tube& t : tubes) {
      if (t.points.size() < 2) continue;
      num_vertices += t.points.size();
      num_segments += t.points.size() - 1;
    }
    if (num_segments == 0) return;
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), num_vertices));
    auto* index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(unsigned), num_segments));
    // Neighbour flags make the shared joints of one tube render as one
    // smooth surface instead of overlapping end caps.
    auto* flags = static_cast<uint8_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR, sizeof(uint8_t), num_segments));
    Check("allocating tube buffers");
    Geometry g;
    g.shape = Shape::kTube;
    for (auto* v : {&g.a, &g.b}) v->reserve(num_segments);
    g.radius.reserve(num_segments);
    g.cls.reserve(num_segments);
    g.instance.reserve(num_segments);
    size_t v = 0, s = 0;
    for (const Tube& t : tubes) {
      const size_t n = t.points.size();
      if (n < 2) continue;
      for (size_t i = 0; i < n; ++i) {
        PB_CHECK(t.points[i].allFinite() && t.points[i].w() >= 0.0f,
                 "tube point must be finite with a non-negative radius");
        for (int k = 0; k < 4; ++k) vertices[4 * (v + i) + k] = t.points[i][k];
      }
      for (size_t i = 0; i + 1 < n; ++i, ++s) {
        index[s] = unsigned(v + i);
        flags[s] = uint8_t((i > 0 ? RTC_CURVE_FLAG_NEIGHBOR_LEFT : 0) |
                           (i + 2 < n ? RTC_CURVE_FLAG_NEIGHBOR_RIGHT : 0));
        g.cls.push_back(t.cls);
        g.instance.push_back(t.instance);
        g.a.push_back(t.points[i].head<3>());
        g.b.push_back(t.points[i + 1].head<3>());
        g.radius.push_back(std::max(t.points[i].w(), t.points[i + 1].w()));
        const float length2 = (g.b.back() - g.a.back()).squaredNorm();
        g.inv_length2.push_back(length2 > 0.0f ? 1.0f / length2 : 0.0f);
      }
      v += n;
    }
    Attach(geom, std::move(g));
  }

  void AddSpheres(const std::vector<Sphere>& spheres) {
    if (spheres.empty()) return;
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), spheres.size()));
    Check("allocating sphere buffers");
    Geometry g;
    g.shape = Shape::kSphere;
    for (size_t i = 0; i < spheres.size(); ++i) {
      const Sphere& sp = spheres[i];
      PB_CHECK(sp.center.allFinite() && std::isfinite(sp.radius) && sp.radius >= 0.0f,
               "sphere must be finite with a non-negative radius");
      vertices[4 * i + 0] = sp.center.x();
      vertices[4 * i + 1] = sp.center.y();
      vertices[4 * i + 2] = sp.center.z();
      vertices[4 * i + 3] = sp.radius;
      g.cls.push_back(sp.cls);
      g.instance.push_back(sp.instance);
      g.a.push_back(sp.center);
      g.radius.push_back(sp.radius);
    }
    Attach(geom, std::move(g));
  }

  // All meshes go into one triangle geometry; labels are per triangle.
  void AddMeshes(const std::vector<Mesh>& meshes) {
    size_t num_vertices = 0, num_triangles = 0;
    for (const Mesh& m : meshes) {
      num_vertices += m.vertices.size();
      num_triangles += m.triangles.size();
    }
    if (num_triangles == 0) return;
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), num_vertices));
    auto* index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), num_triangles));
    Check("allocating mesh buffers");
    Geometry g;
    size_t v = 0, t = 0;
    for (const Mesh& m : meshes) {
      for (size_t i = 0; i < m.vertices.size(); ++i) {
        PB_CHECK(m.vertices[i].allFinite(), "mesh vertex must be finite");
        for (int k = 0; k < 3; ++k) vertices[3 * (v + i) + k] = m.vertices[i][k];
      }
      for (const Eigen::Vector3i& tri : m.triangles) {
        for (int k = 0; k < 3; ++k) {
          PB_CHECK(tri[k] >= 0 && size_t(tri[k]) < m.vertices.size(),
                   "mesh triangle index out of range");
          index[3 * t + k] = unsigned(v + tri[k]);
        }
        ++t;
        g.cls.push_back(m.cls);
        g.instance.push_back(m.instance);
      }
      v += m.vertices.size();
    }
    Attach(geom, std::move(g));
  }

  // True when the hit primitive is a tube or sphere narrower than thin_px
  // in the image at the hit's depth.
  bool IsThin(const Hit& hit, const View& view) const {
    const Geometry& g = geometries[hit.geom];
    return g.shape != Shape::kMesh && hit.t > g.radius[hit.prim] * view.thin_per_radius;
  }

  // Queues the hit of lane k of `packet` for shading into `target`.
  void QueueHit(ShadingQueue& shading, const View& view, const RTCRayHit16& packet, int k, Target target) const {
    const Geometry& g = geometries[packet.hit.geomID[k]];
    const unsigned prim = packet.hit.primID[k];
    // The nearest point of the axis, for wood grain along it; meshes of a
    // wood class (posts) have their grain vertical, along a vertical axis.
    Vec3f axis = Vec3f::Zero();
    if (g.shape == Shape::kTube) {
      const Vec3f p = view.o + packet.ray.tfar[k] * DirOf(packet, k);
      const Vec3f ab = g.b[prim] - g.a[prim];
      axis = g.a[prim] + Clamp01((p - g.a[prim]).dot(ab) * g.inv_length2[prim]) * ab;
    } else if (g.shape == Shape::kSphere) {
      axis = g.a[prim];
    } else {
      axis.z() = view.o.z() + packet.ray.tfar[k] * packet.ray.dir_z[k];
    }
    shading.Add(packet, k, g.cls[prim], axis, target);
  }

  // What the ray of pixel (u, v) (or of a sub-sample of it) along d sees
  // when it hits nothing: the grid's backdrop, or the far rows.
  Colour Background(const View& view, const BackgroundGrid& background, int u, int v, const Vec3f& d) const {
    if (!params.texture) return kPlainSky;
    float ez = 0.0f;
    Colour c = background.At(u, v, &ez);
    if (BackgroundGrid::NearFarRows(ez)) textures.FarRows(d, &c);
    return c;
  }

  // Marks the pixels whose sub-samples may hit a thin tube or sphere: those
  // within the primitive's image radius + 1 px of its projected axis, in
  // steps of 1/2 px along it (the 1 px covers the 1/3 px sub-sample offset,
  // the 1/4 px between steps and the widening of images off the optical
  // axis). Only the part of a tube beyond the depth where it becomes thin
  // is walked, which also bounds the walk's length.
  void MarkThin(const View& view, std::vector<uint8_t>& mark) const {
    const int w = view.w, h = view.h;
    const float fx = float(view.camera.fx), fy = float(view.camera.fy);
    const float cx = float(view.camera.cx), cy = float(view.camera.cy);
    const Eigen::Matrix3f R_CW = view.R_WC.transpose();
    constexpr float kNearZ = 1e-3f;  // m; nearer is never thin
    constexpr float kReach = 1.0f;   // px beyond the image radius
    const float margin = 0.5f * float(params.thin_px) + kReach + 1.0f;
    const int max_steps = 4 * (w + h);
    mark.assign(size_t(w) * h, 0);
    auto mark_box = [&](float pu, float pv, float hu, float hv) {
      const int u0 = std::max(0, int(std::ceil(pu - hu))), u1 = std::min(w - 1, int(std::floor(pu + hu)));
      const int v0 = std::max(0, int(std::ceil(pv - hv))), v1 = std::min(h - 1, int(std::floor(pv + hv)));
      for (int v = v0; v <= v1; ++v) {
        if (u1 >= u0) std::memset(&mark[size_t(v) * w + u0], 1, size_t(u1 - u0 + 1));
      }
    };
    for (const Geometry& g : geometries) {
      if (g.shape == Shape::kMesh) continue;
      for (size_t i = 0; i < g.radius.size(); ++i) {
        const float r = g.radius[i];
        if (!(r > 0.0f)) continue;
        const float z_thin = std::max(r * view.thin_per_radius, kNearZ);
        if (g.shape == Shape::kSphere) {
          const Vec3f q = R_CW * (g.a[i] - view.o);
          if (q.z() <= z_thin) continue;
          const float pu = fx * q.x() / q.z() + cx, pv = fy * q.y() / q.z() + cy;
          if (pu < -margin || pu > float(w - 1) + margin || pv < -margin || pv > float(h - 1) + margin) continue;
          const float inv_z = 1.0f / (q.z() - r);  // a sphere's image is wider than r f / z
          mark_box(pu, pv, r * fx * inv_z + kReach, r * fy * inv_z + kReach);
          continue;
        }
        Vec3f q0 = R_CW * (g.a[i] - view.o), q1 = R_CW * (g.b[i] - view.o);
        if (q0.z() < z_thin && q1.z() < z_thin) continue;
        if (q0.z() < z_thin) q0 += (q1 - q0) * ((z_thin - q0.z()) / (q1.z() - q0.z()));
        if (q1.z() < z_thin) q1 += (q0 - q1) * ((z_thin - q1.z()) / (q0.z() - q1.z()));
        const float iz0 = 1.0f / q0.z(), iz1 = 1.0f / q1.z();
        const float au = fx * q0.x() * iz0 + cx, av = fy * q0.y() * iz0 + cy;
        const float du = fx * q1.x() * iz1 + cx - au, dv = fy * q1.y() * iz1 + cy - av;
        // Clip the image of the segment to the image plus margin
        // (Liang-Barsky); 1/z is linear along it, so is the image radius.
        float t0 = 0.0f, t1 = 1.0f;
        auto clip = [&](float p, float q) {
          if (p == 0.0f) return q >= 0.0f;
          const float s = q / p;
          if (p < 0.0f) {
            if (s > t1) return false;
            t0 = std::max(t0, s);
          } else {
            if (s < t0) return false;
            t1 = std::min(t1, s);
          }
          return true;
        };
        if (!(clip(-du, au + margin) && clip(du, float(w - 1) + margin - au) && clip(-dv, av + margin) &&
              clip(dv, float(h - 1) + margin - av)))
          continue;
        const float length = std::sqrt(du * du + dv * dv) * (t1 - t0);
        const int steps = std::min(max_steps, int(2.0f * length) + 1);
        for (int k = 0; k <= steps; ++k) {
          const float t = t0 + (t1 - t0) * float(k) / float(steps);
          const float inv_z = iz0 + t * (iz1 - iz0);
          mark_box(au + t * du, av + t * dv, r * fx * inv_z + kReach, r * fy * inv_z + kReach);
        }
      }
    }
  }

  // Casts the 8 sub-samples of each queued pixel, two pixels per packet, and
  // applies the rule of the header to labels, depth and colour (the frame's
  // colours of the centre rays must be complete).
  void Supersample(const View& view, const BackgroundGrid& background, const std::vector<int>& queue,
                   RenderedFrame& frame) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCRayHit16 packet;
    InitPacket(packet, view.o);
    alignas(64) std::array<int, kPacket> valid;  // Embree reads it as one vector
    std::array<float, kPacket> sub_x, sub_y;
    // Each pixel's colour sums its centre and its sub-samples.
    std::vector<Colour> sums(queue.size());
    for (size_t q = 0; q < queue.size(); ++q) sums[q] = FromRgb8(frame.rgb.data[size_t(queue[q])]);
    ShadingQueue shading(textures, view.o, view.f, view.sun, params.texture);
    for (size_t q0 = 0; q0 < queue.size(); q0 += 2) {
      const int pixels = int(std::min<size_t>(2, queue.size() - q0));
      for (int k = 0; k < kPacket; ++k) {
        const int j = k / kSubSamples;
        valid[k] = j < pixels ? -1 : 0;
        if (!valid[k]) {
          Aim(packet, k, view.R_WC.col(2));
          continue;
        }
        const int i = queue[q0 + j], u = i % view.w, v = i / view.w;
        const auto& off = kSubOffsets[k % kSubSamples];
        sub_x[k] = float((double(u) + off[0] - view.camera.cx) / view.camera.fx);
        sub_y[k] = float((double(v) + off[1] - view.camera.cy) / view.camera.fy);
        Aim(packet, k, view.Dir(sub_x[k], sub_y[k]));
      }
      rtcIntersect16(valid.data(), scene, &context, &packet);

      for (int j = 0; j < pixels; ++j) {
        const int i = queue[q0 + j], u = i % view.w, v = i / view.w;
        // Thin structures hit by the sub-samples, by class and instance.
        struct Candidate {
          uint8_t cls;
          uint16_t instance;
          int count;
          float t_min;   // nearest hit, for ties
          int lane;      // the hit that gives the depth: nearest the centre, then nearest
          float radius;  // of the primitive hit there
          bool blob;     // a sphere
        };
        std::array<Candidate, kSubSamples> candidates;
        int num_candidates = 0;
        Colour& sum = sums[q0 + size_t(j)];
        for (int s = 0; s < kSubSamples; ++s) {
          const int k = j * kSubSamples + s;
          const Hit hit = HitOf(packet, k);
          if (hit.geom == RTC_INVALID_GEOMETRY_ID) {
            // The sky is smooth: the pixel's own background serves.
            sum += Background(view, background, u, v, DirOf(packet, k));
            continue;
          }
          QueueHit(shading, view, packet, k, Target{nullptr, &sum});
          if (!IsThin(hit, view)) continue;
          const Geometry& g = geometries[hit.geom];
          const uint8_t cls = g.cls[hit.prim];
          const uint16_t instance = g.instance[hit.prim];
          Candidate* c = nullptr;
          for (int m = 0; m < num_candidates; ++m) {
            if (candidates[m].cls == cls && candidates[m].instance == instance) c = &candidates[m];
          }
          if (c == nullptr) {
            candidates[num_candidates++] =
                Candidate{cls, instance, 1, hit.t, k, g.radius[hit.prim], g.shape == Shape::kSphere};
            continue;
          }
          ++c->count;
          c->t_min = std::min(c->t_min, hit.t);
          const int ring = (c->lane % kSubSamples) < kNearRing ? 0 : 1, new_ring = s < kNearRing ? 0 : 1;
          if (new_ring < ring || (new_ring == ring && hit.t < packet.ray.tfar[c->lane])) {
            c->lane = k;
            c->radius = g.radius[hit.prim];
          }
        }
        const Candidate* best = nullptr;
        for (int m = 0; m < num_candidates; ++m) {
          const Candidate& c = candidates[m];
          if (!best || c.count > best->count || (c.count == best->count && c.t_min < best->t_min)) best = &c;
        }
        if (!best ||
            best->count < SamplesToTake(2.0f * best->radius * view.f_max / packet.ray.tfar[best->lane], best->blob)) {
          continue;
        }
        frame.semantic.data[size_t(i)] = best->cls;
        frame.instance.data[size_t(i)] = best->instance;
        // The depth of the point on the centre ray nearest the hit p = t ds
        // (camera frame): z = t (ds . dc) / (dc . dc).
        const float xc = view.ray_x[size_t(u)], yc = view.ray_y[size_t(v)];
        const float xs = sub_x[best->lane], ys = sub_y[best->lane];
        const float z = packet.ray.tfar[best->lane] * (xs * xc + ys * yc + 1.0f) / (xc * xc + yc * yc + 1.0f);
        frame.depth.data[size_t(i)] = (z >= view.min_depth && z <= view.max_depth) ? z : 0.0f;
      }
    }
    shading.Flush();
    for (size_t q = 0; q < queue.size(); ++q) {
      Store(sums[q] * (1.0f / float(kSubSamples + 1)), frame.rgb.data[size_t(queue[q])]);
    }
  }
};

void RenderedFrame::Reset(int w, int h) {
  depth.Assign(w, h, 0.0f);
  semantic.Assign(w, h, ToId(SemanticClass::kBackground));
  instance.Assign(w, h, uint16_t(0));
  rgb.Assign(w, h, Rgb8{});
}

EmbreeRenderer::EmbreeRenderer(const Scene& scene, const EmbreeRendererParams& params)
    : impl_(std::make_unique<Impl>()) {
  params.Validate();
  impl_->params = params;
  // One build thread: the BVH, and so every tie between primitives, is the
  // same on every run whatever the machine's core count.
  impl_->device = rtcNewDevice("threads=1");
  PB_CHECK(impl_->device != nullptr, "rtcNewDevice failed");
  impl_->scene = rtcNewScene(impl_->device);
  // Robust traversal: canes are a few pixels wide and rays graze them.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  impl_->AddTubes(scene.tubes);
  impl_->AddSpheres(scene.spheres);
  impl_->AddMeshes(scene.meshes);
  rtcCommitScene(impl_->scene);
  impl_->Check("committing the scene");
}

EmbreeRenderer::~EmbreeRenderer() = default;

RenderedFrame EmbreeRenderer::Render(const Pose& X_WC, const CameraIntrinsics& camera) const {
  RenderedFrame frame;
  Render(X_WC, camera, &frame);
  return frame;
}

void EmbreeRenderer::Render(const Pose& X_WC, const CameraIntrinsics& camera,
                            RenderedFrame* out) const {
  const int w = camera.width, h = camera.height;
  PB_CHECK(w > 0 && h > 0 && camera.fx > 0 && camera.fy > 0, "invalid camera intrinsics");
  PB_CHECK(out != nullptr, "no frame to render into");
  RenderedFrame& frame = *out;
  frame.Reset(w, h);

  View view;
  view.w = w;
  view.h = h;
  view.camera = camera;
  view.R_WC = X_WC.linear().cast<float>();
  view.o = X_WC.translation().cast<float>();
  // Camera-frame ray (x, y, 1) per column and row; with z = 1 the hit
  // distance t is the optical depth.
  view.ray_x.resize(size_t(w));
  view.ray_y.resize(size_t(h));
  for (int u = 0; u < w; ++u) view.ray_x[size_t(u)] = float((u - camera.cx) / camera.fx);
  for (int v = 0; v < h; ++v) view.ray_y[size_t(v)] = float((v - camera.cy) / camera.fy);
  view.min_depth = float(camera.min_depth);
  view.max_depth = float(camera.max_depth);
  view.f = float(std::sqrt(camera.fx * camera.fy));
  view.f_max = float(std::max(camera.fx, camera.fy));
  view.thin_per_radius = 2.0f * view.f_max / float(impl_->params.thin_px);
  view.sun = SunDirection();

  BackgroundGrid background;
  const bool textured = impl_->params.texture;
  if (textured) {
    background.Build(impl_->textures, w, h, view.o, view.f, view.sun, [&](int u, int v) {
      return view.Dir(view.ray_x[size_t(u)], view.ray_y[size_t(v)]);
    });
  }
  std::vector<uint8_t> near_thin;
  if (impl_->params.supersample) impl_->MarkThin(view, near_thin);
  std::vector<int> queue;  // pixels to supersample

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;

  RTCRayHit16 packet;
  InitPacket(packet, view.o);
  std::vector<Vec3f> column_dir(static_cast<size_t>(w)), row_dir(static_cast<size_t>(h));
  for (int u = 0; u < w; ++u) column_dir[size_t(u)] = view.R_WC.col(0) * view.ray_x[size_t(u)] + view.R_WC.col(2);
  for (int v = 0; v < h; ++v) row_dir[size_t(v)] = view.R_WC.col(1) * view.ray_y[size_t(v)];
  alignas(64) std::array<int, kPacket> valid;  // Embree reads it as one vector
  LaneColours sky;
  std::array<float, kPacket> sky_ez;
  std::array<int, kPacket> pixel, sky_pixel;
  ShadingQueue shading(impl_->textures, view.o, view.f, view.sun, textured);
  for (int v0 = 0; v0 < h; v0 += kTileH) {
    for (int u0 = 0; u0 < w; u0 += kTileW) {
      for (int k = 0; k < kPacket; ++k) {
        const int u = u0 + k % kTileW, v = v0 + k / kTileW;
        valid[k] = (u < w && v < h) ? -1 : 0;
        pixel[k] = valid[k] ? v * w + u : -1;
        // d = R_WC (x_u, y_v, 1), from per-column and per-row parts.
        Aim(packet, k, valid[k] ? Vec3f(column_dir[size_t(u)] + row_dir[size_t(v)]) : Vec3f(view.R_WC.col(2)));
      }
      rtcIntersect16(valid.data(), impl_->scene, &context, &packet);
      if (textured) background.Tile(u0, v0, sky, sky_ez);

      bool any_sky = false;
      for (int k = 0; k < kPacket; ++k) {
        sky_pixel[k] = -1;
        if (!valid[k]) continue;
        const size_t i = size_t(pixel[k]);
        const bool queued = !near_thin.empty() && near_thin[i];
        if (packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
          sky_pixel[k] = pixel[k];
          any_sky = true;
          if (!textured) {
            sky.Set(size_t(k), kPlainSky);
          } else if (BackgroundGrid::NearFarRows(sky_ez[k])) {
            Colour rows;
            if (impl_->textures.FarRows(DirOf(packet, k), &rows)) sky.Set(size_t(k), rows);
          }
          if (queued) queue.push_back(int(i));
          continue;
        }
        const Hit hit = HitOf(packet, k);
        const Impl::Geometry& g = impl_->geometries[hit.geom];
        frame.semantic.data[i] = g.cls[hit.prim];
        frame.instance.data[i] = g.instance[hit.prim];
        // Labels and colour show whatever the ray hits; depth only within
        // the sensor's range.
        if (hit.t >= view.min_depth && hit.t <= view.max_depth) frame.depth.data[i] = hit.t;
        impl_->QueueHit(shading, view, packet, k, Target{&frame.rgb.data[i], nullptr});
        // A centre ray on a thin structure keeps its pixel: sub-samples
        // could only add the structure's coverage to the colour.
        if (queued && !impl_->IsThin(hit, view)) queue.push_back(int(i));
      }
      if (any_sky) StoreLanes(sky, sky_pixel, frame.rgb);
    }
  }
  shading.Flush();
  impl_->Supersample(view, background, queue, frame);
}

}  // namespace pb::sim
