// The backdrop grid of one view and its interpolation (background_grid.h).
#include "sim/background_grid.h"

#include <algorithm>

namespace pb::sim::render {

void BackgroundGrid::Build(const Textures& textures, const View& view) {
  Axis(view.w, u_);
  Axis(view.h, v_);
  nu_ = int(u_.nodes.size());
  for (auto* field : {&r_, &g_, &b_, &ez_}) field->resize(u_.nodes.size() * v_.nodes.size());
  for (size_t j = 0; j < v_.nodes.size(); ++j) {
    for (size_t i = 0; i < u_.nodes.size(); ++i) {
      const Vec3f d = view.Dir(view.ray_x[size_t(u_.nodes[i])], view.ray_y[size_t(v_.nodes[j])]);
      const float ez = d.z() / d.norm();
      const Colour c = textures.Backdrop(view.o, d, view.f, view.sun);
      r_[j * nu_ + i] = c.r;
      g_[j * nu_ + i] = c.g;
      b_[j * nu_ + i] = c.b;
      ez_[j * nu_ + i] = ez;
    }
  }
}

void BackgroundGrid::Tile(int u0, int v0, LaneColours& colour, std::array<float, kPacket>& ez) const {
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

void BackgroundGrid::Axis(int n, Nodes& a) {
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

}  // namespace pb::sim::render
