// Colouring the Embree renderer's hits in batches: hits are queued by class
// and lit and textured together (sim/surface_shading.h), so that the
// per-point work runs as vector loops.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "core/classes.h"
#include "core/geometry.h"
#include "core/image.h"
#include "sim/render_types.h"
#include "sim/surface_shading.h"

namespace pb::sim::render {

// Hits waiting for their colour, one batch per class; a full batch is lit,
// textured and written to its targets.
class ShadingQueue {
 public:
  ShadingQueue(const Textures& textures, const Vec3f& o, float f, const Vec3f& sun, bool texture)
      : textures_(textures), o_(o), f_(f), sun_(sun), texture_(texture) {}

  // Queues the hit at optical depth t of the ray along d on a primitive of
  // class `cls` with geometric normal ng (unnormalised); `axis` is the
  // nearest point of a tube's axis (or a sphere's centre), used by wood
  // only. Inline: it runs for every hit.
  void Add(uint8_t cls, const Vec3f& d, const Vec3f& ng, float t, const Vec3f& axis, Target target) {
    Points& p = points_[std::min<size_t>(cls, kNumClasses)];
    if (p.n == 0) p.cls = cls;
    const int i = p.n++;
    p.dx[i] = d.x();
    p.dy[i] = d.y();
    p.dz[i] = d.z();
    p.ax[i] = axis.x();
    p.ay[i] = axis.y();
    p.az[i] = axis.z();
    p.gx[i] = ng.x();
    p.gy[i] = ng.y();
    p.gz[i] = ng.z();
    p.t[i] = t;
    p.target[i] = target;
    if (p.n == kMaxBatch) Flush(p);
  }

  // Shades what is queued; targets are complete only after this.
  void Flush() {
    for (Points& p : points_) Flush(p);
  }

 private:
  void Flush(Points& p);

  const Textures& textures_;
  Vec3f o_;
  float f_;
  Vec3f sun_;
  bool texture_;
  std::array<Points, kNumClasses + 1> points_;  // by class; the last for unknown ids
};

// Writes the colours of the lanes whose pixel index is >= 0.
void StoreLanes(const LaneColours& c, const std::array<int, kPacket>& pixel, RgbImage& image);

}  // namespace pb::sim::render
