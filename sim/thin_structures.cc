// Marking the pixels thin structures can reach, and the sub-sample vote.
#include "sim/thin_structures.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

namespace pb::sim::render {
namespace {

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

}  // namespace

// Marks the pixels whose sub-samples may hit a thin tube or sphere: those
// within the primitive's image radius + 1 px of its projected axis, in
// steps of 1/2 px along it (the 1 px covers the 1/3 px sub-sample offset,
// the 1/4 px between steps and the widening of images off the optical
// axis). Only the part of a tube beyond the depth where it becomes thin
// is walked, which also bounds the walk's length.
void MarkThin(const View& view, const std::vector<PrimitiveSet>& geometries, double thin_px,
              std::vector<uint8_t>& mark) {
  const int w = view.w, h = view.h;
  const float fx = float(view.camera.fx), fy = float(view.camera.fy);
  const float cx = float(view.camera.cx), cy = float(view.camera.cy);
  const Eigen::Matrix3f R_CW = view.R_WC.transpose();
  constexpr float kNearZ = 1e-3f;  // m; nearer is never thin
  constexpr float kReach = 1.0f;   // px beyond the image radius
  const float margin = 0.5f * float(thin_px) + kReach + 1.0f;
  const int max_steps = 4 * (w + h);
  mark.assign(size_t(w) * h, 0);
  auto mark_box = [&](float pu, float pv, float hu, float hv) {
    const int u0 = std::max(0, int(std::ceil(pu - hu))), u1 = std::min(w - 1, int(std::floor(pu + hu)));
    const int v0 = std::max(0, int(std::ceil(pv - hv))), v1 = std::min(h - 1, int(std::floor(pv + hv)));
    for (int v = v0; v <= v1; ++v) {
      if (u1 >= u0) std::memset(&mark[size_t(v) * w + u0], 1, size_t(u1 - u0 + 1));
    }
  };
  for (const PrimitiveSet& g : geometries) {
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

void ThinVote::Add(const PrimitiveSet& g, unsigned prim, int s, int lane, float t) {
  const uint8_t cls = g.cls[prim];
  const uint16_t instance = g.instance[prim];
  Candidate* c = nullptr;
  for (int m = 0; m < num_; ++m) {
    if (candidates_[m].cls == cls && candidates_[m].instance == instance) c = &candidates_[m];
  }
  if (c == nullptr) {
    candidates_[num_++] = Candidate{cls, instance, 1, t, lane, t, g.radius[prim], g.shape == Shape::kSphere};
    return;
  }
  ++c->count;
  c->t_min = std::min(c->t_min, t);
  const int ring = (c->lane % kSubSamples) < kNearRing ? 0 : 1, new_ring = s < kNearRing ? 0 : 1;
  if (new_ring < ring || (new_ring == ring && t < c->t_lane)) {
    c->lane = lane;
    c->t_lane = t;
    c->radius = g.radius[prim];
  }
}

const ThinVote::Candidate* ThinVote::Winner(float f_max) const {
  const Candidate* best = nullptr;
  for (int m = 0; m < num_; ++m) {
    const Candidate& c = candidates_[m];
    if (!best || c.count > best->count || (c.count == best->count && c.t_min < best->t_min)) best = &c;
  }
  if (!best || best->count < SamplesToTake(2.0f * best->radius * f_max / best->t_lane, best->blob)) {
    return nullptr;
  }
  return best;
}

}  // namespace pb::sim::render
