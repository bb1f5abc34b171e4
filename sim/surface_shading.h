// What a surface point of the Embree renderer looks like: the light of the
// sun and the sky hemisphere, the procedural albedo pattern of each class,
// and the backdrop (sky, far rows, far ground) where a ray hits nothing.
// Everything is a function of the world point (and a tube's axis), so a
// point has the same colour from every view (sim/renderer.h).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "core/classes.h"
#include "core/geometry.h"
#include "sim/render_types.h"
#include "sim/value_noise.h"

namespace pb::sim::render {

inline constexpr float kFarRowsTop = 0.06f;  // elevation sine above which no far row reaches

// Lights the hits of `p` seen from o: their points, the light on the side
// of each surface that faces the camera (a degenerate normal faces the
// camera) and the surface's resolution, for a camera of focal length f.
void LightPoints(Points& p, const Vec3f& o, float f, const Vec3f& sun, PointColours& light);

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

// The procedural patterns: functions of a world point (and of a tube's
// axis), at `resolution` pixels per metre on the surface; albedo.r[i] ...
// for point i of a batch of one class.
class Textures {
 public:
  Textures();

  const Look& LookOf(uint8_t cls) const { return looks_[std::min<size_t>(cls, kNumClasses)]; }

  // With `texture` false, the flat albedo.
  void Albedo(const Points& p, bool texture, PointColours& albedo) const;

  // What a ray along d from o sees when it hits nothing, but for the far
  // rows: below the horizon the ground plane z = 0 continues beyond the
  // scene's ground into haze, above it sky and clouds. A function of the
  // direction (and of the camera's height for the far ground), smooth enough
  // to interpolate between rays a few pixels apart.
  Colour Backdrop(const Vec3f& o, const Vec3f& d, float f, const Vec3f& sun) const;

  // Whether a ray along d meets the band of distant rows above the horizon,
  // whose top wanders with the azimuth, and if so their colour: foliage
  // with pixel-sized detail, so evaluated ray by ray.
  bool FarRows(const Vec3f& d, Colour* colour) const;

 private:
  // Wood and other tubular organs. The axis point a turns the point into
  // grain coordinates q = p - (1 - 1/stretch) a, which move 1/stretch as
  // fast as p along the axis and as fast around it: the grain runs along
  // the organ and stays continuous across bent joints.
  void Wood(const Points& p, const Look& l, uint32_t seed, PointColours& albedo) const;

  // Ground (horizontal): soil, darker and damper where tufts of grass grow,
  // and clods; a function of (x, y) only.
  void Ground(const Points& p, const Look& look, uint32_t seed, PointColours& albedo) const;

  // Leaves: mottle, and lighter veins where a coarser noise crosses its
  // middle value (a network of thin ridges).
  void Leaf(const Points& p, const Look& look, uint32_t seed, PointColours& albedo) const;

  // Fruit: a fine speckle of relative `contrast` in cells of `cell` m.
  void Speckle(const Points& p, const Look& look, uint32_t seed, float cell, float contrast,
               PointColours& albedo) const;

  // Pots: moulding rings around the vertical, and speckle.
  void Pot(const Points& p, const Look& look, uint32_t seed, PointColours& albedo) const;

  std::array<Look, kNumClasses + 1> looks_;
  Lattice noise_;
};

}  // namespace pb::sim::render
