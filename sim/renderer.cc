// The Embree renderer's frame loop: centre rays in 4 x 4 packets, then the
// sub-samples of the pixels near thin structures. The scene, the thin
// structure rules, shading and backdrop live in the files included below.
#include "sim/renderer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "core/classes.h"
#include "core/error.h"
#include "sim/appearance.h"
#include "sim/background_grid.h"
#include "sim/embree_scene.h"
#include "sim/render_types.h"
#include "sim/shading_queue.h"
#include "sim/surface_shading.h"
#include "sim/thin_structures.h"

namespace pb::sim {

using namespace render;

namespace {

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

// The camera view of X_WC.
View MakeView(const Pose& X_WC, const CameraIntrinsics& camera, double thin_px) {
  const int w = camera.width, h = camera.height;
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
  view.thin_per_radius = 2.0f * view.f_max / float(thin_px);
  view.sun = SunDirection();
  return view;
}

}  // namespace

void EmbreeRendererParams::Validate() const {
  EmbreeRendererParams copy = *this;
  RangeCheck check;
  copy.Visit(check);
}

struct EmbreeRenderer::Impl {
  EmbreeRendererParams params;
  EmbreeScene scene;
  Textures textures;

  Impl(const Scene& s, const EmbreeRendererParams& p) : params(p), scene(s) {}

  // Queues the hit of lane k of `packet` for shading into `target`.
  void QueueHit(ShadingQueue& shading, const View& view, const RTCRayHit16& packet, int k, Target target) const {
    const PrimitiveSet& g = scene.geometries()[packet.hit.geomID[k]];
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
    shading.Add(g.cls[prim], DirOf(packet, k), Vec3f(packet.hit.Ng_x[k], packet.hit.Ng_y[k], packet.hit.Ng_z[k]),
                packet.ray.tfar[k], axis, target);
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

  // Casts the 8 sub-samples of each queued pixel, two pixels per packet, and
  // applies the rule of the header to labels, depth and colour (the frame's
  // colours of the centre rays must be complete).
  void Supersample(const View& view, const BackgroundGrid& background, const std::vector<int>& queue,
                   RenderedFrame& frame) const {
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
      scene.Intersect16(valid.data(), packet);

      for (int j = 0; j < pixels; ++j) {
        const int i = queue[q0 + j], u = i % view.w, v = i / view.w;
        ThinVote vote;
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
          const PrimitiveSet& g = scene.geometries()[hit.geom];
          if (IsThin(g, hit.prim, hit.t, view)) vote.Add(g, hit.prim, s, k, hit.t);
        }
        const ThinVote::Candidate* best = vote.Winner(view.f_max);
        if (!best) continue;
        frame.semantic.data[size_t(i)] = best->cls;
        frame.instance.data[size_t(i)] = best->instance;
        // The depth of the point on the centre ray nearest the hit p = t ds
        // (camera frame): z = t (ds . dc) / (dc . dc).
        const float xc = view.ray_x[size_t(u)], yc = view.ray_y[size_t(v)];
        const float xs = sub_x[best->lane], ys = sub_y[best->lane];
        const float z = best->t_lane * (xs * xc + ys * yc + 1.0f) / (xc * xc + yc * yc + 1.0f);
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

EmbreeRenderer::EmbreeRenderer(const Scene& scene, const EmbreeRendererParams& params) {
  params.Validate();
  impl_ = std::make_unique<Impl>(scene, params);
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
  const View view = MakeView(X_WC, camera, impl_->params.thin_px);

  BackgroundGrid background;
  const bool textured = impl_->params.texture;
  if (textured) background.Build(impl_->textures, view);
  std::vector<uint8_t> near_thin;
  if (impl_->params.supersample) MarkThin(view, impl_->scene.geometries(), impl_->params.thin_px, near_thin);
  std::vector<int> queue;  // pixels to supersample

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
      impl_->scene.Intersect16(valid.data(), packet);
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
        const PrimitiveSet& g = impl_->scene.geometries()[hit.geom];
        frame.semantic.data[i] = g.cls[hit.prim];
        frame.instance.data[i] = g.instance[hit.prim];
        // Labels and colour show whatever the ray hits; depth only within
        // the sensor's range.
        if (hit.t >= view.min_depth && hit.t <= view.max_depth) frame.depth.data[i] = hit.t;
        impl_->QueueHit(shading, view, packet, k, Target{&frame.rgb.data[i], nullptr});
        // A centre ray on a thin structure keeps its pixel: sub-samples
        // could only add the structure's coverage to the colour.
        if (queued && !IsThin(g, hit.prim, hit.t, view)) queue.push_back(int(i));
      }
      if (any_sky) StoreLanes(sky, sky_pixel, frame.rgb);
    }
  }
  shading.Flush();
  impl_->Supersample(view, background, queue, frame);
}

}  // namespace pb::sim
