// Shading a full batch of queued hits, and storing packet colours.
#include "sim/shading_queue.h"

namespace pb::sim::render {

void ShadingQueue::Flush(Points& p) {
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

}  // namespace pb::sim::render
