// Thin structures of the Embree renderer (the sampling rule at the top of
// sim/renderer.h): which tubes and spheres are thin in a view, which pixels
// their images can reach, and which thin structure a supersampled pixel's
// sub-samples give the pixel to.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "sim/embree_scene.h"
#include "sim/render_types.h"

namespace pb::sim::render {

// Sub-samples of a supersampled pixel besides its centre ray: the 3 x 3 grid
// at -1/3, 0, +1/3 px, the four nearest the centre first (the depth of a
// thin structure comes from the first of its hits in this order).
inline constexpr int kSubSamples = 8;
inline constexpr float kThird = 1.0f / 3.0f;
inline constexpr std::array<std::array<float, 2>, kSubSamples> kSubOffsets = {{
    {-kThird, 0.0f}, {kThird, 0.0f}, {0.0f, -kThird}, {0.0f, kThird},
    {-kThird, -kThird}, {kThird, -kThird}, {-kThird, kThird}, {kThird, kThird}}};
inline constexpr int kNearRing = 4;  // kSubOffsets[0..3] are 1/3 px from the centre, the rest sqrt(2)/3
static_assert(kPacket == 2 * kSubSamples, "two supersampled pixels per packet");

// True when primitive `prim` of `g`, hit at optical depth t, is a tube or
// sphere narrower than thin_px in the image.
inline bool IsThin(const PrimitiveSet& g, unsigned prim, float t, const View& view) {
  return g.shape != Shape::kMesh && t > g.radius[prim] * view.thin_per_radius;
}

// Marks the pixels of `view` whose sub-samples may hit a thin tube or
// sphere of `geometries` (mark: w x h, 1 where marked).
void MarkThin(const View& view, const std::vector<PrimitiveSet>& geometries, double thin_px,
              std::vector<uint8_t>& mark);

// The thin structures hit by one pixel's sub-samples, by class and
// instance, and the one that takes the pixel.
class ThinVote {
 public:
  struct Candidate {
    uint8_t cls;
    uint16_t instance;
    int count;
    float t_min;   // nearest hit, for ties
    int lane;      // the hit that gives the depth: nearest the centre, then nearest
    float t_lane;  // its optical depth
    float radius;  // of the primitive hit there
    bool blob;     // a sphere
  };

  // Sub-sample s (kSubOffsets[s], in packet lane `lane`) hit primitive
  // `prim` of `g` at optical depth t.
  void Add(const PrimitiveSet& g, unsigned prim, int s, int lane, float t);
  // The structure that takes the pixel, or nullptr when none has the
  // samples it needs at its width (f_max: the larger focal length, px).
  const Candidate* Winner(float f_max) const;

 private:
  std::array<Candidate, kSubSamples> candidates_;
  int num_ = 0;
};

}  // namespace pb::sim::render
