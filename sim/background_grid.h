// The Embree renderer's backdrop of one view, evaluated on a coarse grid of
// pixels and interpolated: where rays hit nothing, the sky and the far
// ground change slowly across the image.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "sim/render_types.h"
#include "sim/surface_shading.h"

namespace pb::sim::render {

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

  // The backdrop at every grid node of `view`.
  void Build(const Textures& textures, const View& view);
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
  void Tile(int u0, int v0, LaneColours& colour, std::array<float, kPacket>& ez) const;

 private:
  // Grid nodes along one image axis (every kStep-th pixel and the last) and
  // each pixel's cell and fraction within it.
  struct Nodes {
    std::vector<int> nodes, cell;
    std::vector<float> frac;
  };
  static void Axis(int n, Nodes& a);
  Nodes u_, v_;
  int nu_ = 0;
  std::vector<float> r_, g_, b_, ez_;  // node colours and elevation sines
};

}  // namespace pb::sim::render
