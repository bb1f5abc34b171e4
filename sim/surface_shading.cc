// Lighting, the per-class albedo patterns and the backdrop (surface_shading.h).
#include "sim/surface_shading.h"

#include <Eigen/Core>

#include <cmath>

namespace pb::sim::render {
namespace {

// Lighting (sim/appearance.h): a sun from above the robot side and a sky
// hemisphere, bluish from above and the brownish bounce of the ground from
// below.
constexpr Colour kSun = FromLinear(kSunLight);
constexpr Colour kSky = FromLinear(kSkyLight);
constexpr Colour kBounce = FromLinear(kBounceLight);

// Background colours: sky from the horizon haze to the zenith, clouds, the
// foliage of distant rows, and the haze that swallows the far ground.
constexpr Colour kHorizon{0.78f, 0.84f, 0.90f};
constexpr Colour kZenith{0.38f, 0.56f, 0.86f};
constexpr Colour kCloud{0.93f, 0.94f, 0.96f};
constexpr Colour kFarRows{0.17f, 0.25f, 0.12f};
constexpr Colour kHaze{0.66f, 0.69f, 0.70f};
constexpr Colour kGrass{0.30f, 0.42f, 0.17f};
constexpr Colour kVein{0.12f, 0.13f, 0.05f};
constexpr float kFarGround = 150.0f;  // m; the ground plane beyond the scene's ends in haze here

// Seeds of the octaves of one pattern (a seed's low 14 bits shift the lattice).
constexpr uint32_t Octave(uint32_t seed, uint32_t k) { return seed + k * 0x2F1Bu; }

// Weight of a pattern with cells of `cell` m on a surface where a pixel
// covers 1 / `resolution` m: 1 when the pixel resolves a cell, fading to 0
// when a cell is half a pixel, so that unresolved detail blurs out instead
// of aliasing.
float Detail(float cell, float resolution) { return Clamp01(2.0f * cell * resolution - 1.0f); }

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

}  // namespace

// Vector loops: square roots go through Eigen, whose vector sqrt has no
// errno check (which keeps the compiler from vectorising std::sqrt), and
// the normal's choices are blends rather than selects.
void LightPoints(Points& p, const Vec3f& o, float f, const Vec3f& sun, PointColours& light) {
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

Textures::Textures() : looks_(MakeLooks()) {}

// With `texture` false, the flat albedo.
void Textures::Albedo(const Points& p, bool texture, PointColours& albedo) const {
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
Colour Textures::Backdrop(const Vec3f& o, const Vec3f& d, float f, const Vec3f& sun) const {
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
bool Textures::FarRows(const Vec3f& d, Colour* colour) const {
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

// Wood and other tubular organs. The axis point a turns the point into
// grain coordinates q = p - (1 - 1/stretch) a, which move 1/stretch as
// fast as p along the axis and as fast around it: the grain runs along
// the organ and stays continuous across bent joints.
void Textures::Wood(const Points& p, const Look& l, uint32_t seed, PointColours& albedo) const {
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
void Textures::Ground(const Points& p, const Look& look, uint32_t seed, PointColours& albedo) const {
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
void Textures::Leaf(const Points& p, const Look& look, uint32_t seed, PointColours& albedo) const {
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
void Textures::Speckle(const Points& p, const Look& look, uint32_t seed, float cell, float contrast,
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
void Textures::Pot(const Points& p, const Look& look, uint32_t seed, PointColours& albedo) const {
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
}  // namespace pb::sim::render
