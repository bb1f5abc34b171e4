#include "sim/depth_noise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/classes.h"
#include "core/error.h"
#include "sim/noise_field.h"

namespace pb::sim {
namespace {

enum Model { kIdeal = 0, kStereo, kTof, kKinect };

int ModelIndex(const std::string& name) {
  if (name == "ideal") return kIdeal;
  if (name == "stereo") return kStereo;
  if (name == "tof") return kTof;
  if (name == "kinect_nguyen") return kKinect;
  throw InputError("model = '" + name +
                   "': unknown depth model, expected one of: ideal, stereo, tof, kinect_nguyen");
}

// Quantises a disparity to multiples of `step` (0 = none).
float Quantise(float d, double step) {
  return step > 0 ? float(std::round(d * (1.0 / step)) * step) : d;
}

// Same organ (instance) and class: the unit whose width decides dropout.
// Misses (background, no organ) have no width.
uint32_t OrganKey(const RenderedFrame& f, size_t i) {
  const uint8_t cls = f.semantic.data[i];
  const uint16_t inst = f.instance.data[i];
  if (cls == ToId(SemanticClass::kBackground) && inst == 0) return 0;
  return (uint32_t(cls) << 16 | inst) + 1;
}

}  // namespace

void DepthNoiseParams::Validate() const {
  ModelIndex(model);
  if (thin_dropout && !(thin_none_px > thin_full_px)) {
    std::ostringstream os;
    os << "thin_none_px (" << thin_none_px << ") must be greater than thin_full_px ("
       << thin_full_px << ")";
    throw InputError(os.str());
  }
  if (!(baseline_m > 0)) throw InputError("baseline_m must be positive");
}

DepthNoiseModel::DepthNoiseModel(const DepthNoiseParams& params, const CameraIntrinsics& camera)
    : params_(params), camera_(camera), model_(ModelIndex(params.model)) {
  params_.Validate();
  camera_.Validate("camera");
  const size_t n = size_t(camera.width) * camera.height;
  if (model_ == kIdeal) return;
  // Nguyen's lateral sigma (px) by cos(theta); theta stops at 80 deg, where
  // the term diverges.
  for (size_t k = 0; k < lateral_px_.size(); ++k) {
    const double theta =
        std::min(std::acos(double(k) / double(lateral_px_.size() - 1)), 80.0 * std::numbers::pi / 180);
    lateral_px_[k] = float(0.8 + 0.035 * theta / (std::numbers::pi / 2 - theta));
  }
  noise_.resize(n);
  other_z_.resize(n);
  if (params_.correlation_px > 0) {
    blur_.resize(n);
    const int r = params_.correlation_px, w = camera.width;
    for (int u = 0; u < w; ++u)
      inv_h_.push_back(1.0f / std::sqrt(float(std::min(w - 1, u + r) - std::max(0, u - r) + 1)));
  }
  for (int u = 0; u < camera.width; ++u) ray_x_.push_back(float((u - camera.cx) / camera.fx));
  for (int v = 0; v < camera.height; ++v) ray_y_.push_back(float((v - camera.cy) / camera.fy));
  if (params_.thin_dropout) {
    key_.resize(n);
    run_h_.resize(n);
    run_v_.resize(n);
  }
}

void DepthNoiseModel::Apply(const RenderedFrame& truth, Rng& rng, DepthImage* depth) {
  const DepthImage& z = truth.depth;
  PB_CHECK(depth != nullptr && depth != &truth.depth, "depth output must be a separate image");
  PB_CHECK(z.width == camera_.width && z.height == camera_.height,
           "rendered frame does not match the depth model's camera");
  PB_CHECK(truth.semantic.width == z.width && truth.instance.width == z.width,
           "rendered frame images differ in size");
  DepthImage& out = *depth;
  out.width = z.width;
  out.height = z.height;
  if (model_ == kIdeal) {
    out.data = z.data;  // copy-assign reuses out's allocation
    return;
  }
  out.data.assign(z.data.size(), 0.0f);
  FillNoise(rng);
  MarkEdges(z);
  switch (model_) {
    case kStereo: Stereo(z, rng, out); break;
    case kTof: TimeOfFlight(z, rng, out); break;
    case kKinect: Kinect(z, rng, out); break;
    default: PB_CHECK(false, "unhandled depth model");
  }
  if (params_.occlusion_holes && model_ != kTof) OcclusionHoles(z, out);
  if (params_.thin_dropout) ThinDropout(truth, rng, out);
  Finish(out);
}

// Unit normals per pixel; with correlation_px = r, box sums over a
// (2r+1)^2 window divided by sqrt(window size), so the variance stays 1 and
// the calibrated std is unchanged while neighbours move together (as the
// matching window of a stereo ASIC makes them).
void DepthNoiseModel::FillNoise(Rng& rng) {
  for (float& x : noise_) x = noise::FastNormal(rng);
  const int r = params_.correlation_px;
  if (r <= 0) return;
  const int w = camera_.width, h = camera_.height;
  for (int v = 0; v < h; ++v) {
    const float* src = &noise_[size_t(v) * w];
    float* dst = &blur_[size_t(v) * w];
    float sum = 0;
    for (int u = 0; u < std::min(r, w); ++u) sum += src[u];
    for (int u = 0; u < w; ++u) {
      if (u + r < w) sum += src[u + r];
      if (u - r - 1 >= 0) sum -= src[u - r - 1];
      dst[u] = sum;
    }
  }
  // Vertical pass over columns, row-major sweeps for the cache.
  std::vector<float>& out = noise_;
  std::fill(out.begin(), out.end(), 0.0f);
  for (int v = 0; v < h; ++v) {
    const int lo = std::max(0, v - r), hi = std::min(h - 1, v + r);
    for (int s = lo; s <= hi; ++s) {
      const float* src = &blur_[size_t(s) * w];
      float* dst = &out[size_t(v) * w];
      for (int u = 0; u < w; ++u) dst[u] += src[u];
    }
    const float inv_v = 1.0f / std::sqrt(float(hi - lo + 1));
    float* dst = &out[size_t(v) * w];
    for (int u = 0; u < w; ++u) dst[u] *= inv_h_[u] * inv_v;
  }
}

// An edge pixel has a 4-neighbour whose depth differs by more than edge_jump
// (relative); other_z_ keeps the depth across the strongest such jump.
void DepthNoiseModel::MarkEdges(const DepthImage& z) {
  const int w = z.width, h = z.height;
  const float jump = float(params_.edge_jump);
  std::fill(other_z_.begin(), other_z_.end(), 0.0f);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float zi = z.at(u, v);
      if (zi <= 0) continue;
      float best = 0, best_z = 0;
      auto consider = [&](int uu, int vv) {
        if (!z.contains(uu, vv)) return;
        const float zn = z.at(uu, vv);
        if (zn <= 0) return;
        const float d = std::abs(zn - zi);
        if (d > jump * std::min(zi, zn) && d > best) {
          best = d;
          best_z = zn;
        }
      };
      consider(u - 1, v);
      consider(u + 1, v);
      consider(u, v - 1);
      consider(u, v + 1);
      other_z_[size_t(v) * w + u] = best_z;
    }
  }
}

// Noise enters on the disparity, where the matcher makes it; the depth error
// then has std z^2 s / (f B) to first order, the RMS formula.
void DepthNoiseModel::Stereo(const DepthImage& z, Rng& rng, DepthImage& out) {
  const float fB = float(camera_.fx * params_.baseline_m);
  const float sigma = float(params_.subpixel_px * params_.noise_scale);
  const float sigma_edge = float(std::hypot(params_.subpixel_px, params_.edge_noise_px) *
                                 params_.noise_scale);
  for (size_t i = 0; i < z.data.size(); ++i) {
    const float zi = z.data[i];
    if (zi <= 0) continue;
    float sd = sigma;
    if (other_z_[i] > 0) {
      // Edge speckle: the matching window straddles two depths.
      if (rng.Bernoulli(params_.edge_hole_prob)) continue;
      sd = sigma_edge;
    }
    const float d = Quantise(fB / zi + sd * noise_[i], params_.disparity_step_px);
    if (d > 0) out.data[i] = fB / d;
  }
}

// A ToF pixel measures range along its ray; at an edge it integrates light
// from both surfaces and reports a range between them (a flying pixel).
void DepthNoiseModel::TimeOfFlight(const DepthImage& z, Rng& rng, DepthImage& out) {
  const int w = z.width, h = z.height;
  for (int v = 0; v < h; ++v) {
    const float y2 = ray_y_[v] * ray_y_[v];
    for (int u = 0; u < w; ++u) {
      const size_t i = size_t(v) * w + u;
      float zi = z.data[i];
      if (zi <= 0) continue;
      const float ray = std::sqrt(1.0f + ray_x_[u] * ray_x_[u] + y2);  // range per unit z
      if (other_z_[i] > 0 && rng.Bernoulli(params_.flying_pixel_prob))
        zi += float(rng.Uniform()) * (other_z_[i] - zi);
      const float r = zi * ray;
      const float sigma = float((params_.tof_sigma_m + params_.tof_sigma_per_m * r) *
                                params_.noise_scale);
      out.data[i] = (r + sigma * noise_[i]) / ray;
    }
  }
}

void DepthNoiseModel::Kinect(const DepthImage& z, Rng& rng, DepthImage& out) {
  const int w = z.width, h = z.height;
  const float fB = float(camera_.fx * params_.baseline_m);
  const float jump = float(params_.edge_jump);
  const float scale = float(params_.noise_scale);
  auto point = [&](int u, int v, float zz) { return Vec3f(ray_x_[u] * zz, ray_y_[v] * zz, zz); };
  // Tangent along one image axis from the neighbours on the same surface.
  auto tangent = [&](int u, int v, int du, int dv, float zi, Vec3f* t) {
    const Vec3f p = point(u, v, zi);
    Vec3f a = p, b = p;
    bool ok_a = false, ok_b = false;
    if (z.contains(u - du, v - dv)) {
      const float zn = z.at(u - du, v - dv);
      if (zn > 0 && std::abs(zn - zi) <= jump * zi) a = point(u - du, v - dv, zn), ok_a = true;
    }
    if (z.contains(u + du, v + dv)) {
      const float zn = z.at(u + du, v + dv);
      if (zn > 0 && std::abs(zn - zi) <= jump * zi) b = point(u + du, v + dv, zn), ok_b = true;
    }
    if (!ok_a && !ok_b) return false;
    *t = b - a;
    return true;
  };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = size_t(v) * w + u;
      const float zi = z.data[i];
      if (zi <= 0) continue;
      if (other_z_[i] > 0 && rng.Bernoulli(params_.edge_hole_prob)) continue;
      float cos_theta = 1;  // incidence angle between the normal and the ray
      Vec3f tu, tv;
      if (tangent(u, v, 1, 0, zi, &tu) && tangent(u, v, 0, 1, zi, &tv)) {
        const Vec3f n = tu.cross(tv);
        const Vec3f ray = point(u, v, 1.0f);
        const float nn = n.norm() * ray.norm();
        if (nn > 0) cos_theta = std::min(1.0f, std::abs(n.dot(ray)) / nn);
      }
      const float sigma_l =
          scale * lateral_px_[size_t(cos_theta * (lateral_px_.size() - 1) + 0.5f)];
      // Lateral noise moves where the depth is sampled (edges wander).
      const uint64_t bits = rng.NextU64();  // both shifts from one draw
      const float nu = noise::FastNormal(bits), nv = noise::FastNormal(noise::Mix(bits));
      const int su = std::clamp(int(std::floor(u + sigma_l * nu + 0.5f)), 0, w - 1);
      const int sv = std::clamp(int(std::floor(v + sigma_l * nv + 0.5f)), 0, h - 1);
      const float zs = z.at(su, sv);
      if (zs <= 0) continue;
      const float sigma_z = scale * (0.0012f + 0.0019f * (zs - 0.4f) * (zs - 0.4f));
      const float zn = zs + sigma_z * noise_[i];
      if (zn <= 0) continue;
      const float d = Quantise(fB / zn, params_.disparity_step_px);
      if (d > 0) out.data[i] = fB / d;
    }
  }
}

// A pixel is lost when the second imager (at +x) sees a nearer surface in
// front of it: scanning right to left, its position in the second image,
// u - d, lies right of where some pixel further right already landed. Pixels
// landing left of the second image (u - d < -0.5) are outside its view.
void DepthNoiseModel::OcclusionHoles(const DepthImage& z, DepthImage& out) const {
  const int w = z.width, h = z.height;
  const float fB = float(camera_.fx * params_.baseline_m);
  for (int v = 0; v < h; ++v) {
    float min_x = std::numeric_limits<float>::infinity();
    for (int u = w - 1; u >= 0; --u) {
      const size_t i = size_t(v) * w + u;
      const float zi = z.data[i];
      if (zi <= 0) continue;
      const float x = float(u) - fB / zi;
      if (x > min_x + 1e-3f || x < -0.5f) out.data[i] = 0.0f;
      min_x = std::min(min_x, x);
    }
  }
}

// Width of an organ across a pixel from its horizontal and vertical run
// lengths (rh, rv): for a straight band of width W at any angle,
// rh rv / sqrt(rh^2 + rv^2) = W. Dropout probability is 1 at or below
// thin_full_px and 0 at or above thin_none_px (smoothstep between); the
// decision compares it with a coherent field, uniform at every pixel, so that
// an organ loses whole stretches instead of salt-and-pepper pixels.
void DepthNoiseModel::ThinDropout(const RenderedFrame& truth, Rng& rng, DepthImage& out) {
  const int w = out.width, h = out.height;
  for (size_t i = 0; i < key_.size(); ++i) key_[i] = OrganKey(truth, i);
  for (int v = 0; v < h; ++v) {
    const size_t row = size_t(v) * w;
    int start = 0;
    for (int u = 1; u <= w; ++u) {
      if (u < w && key_[row + u] == key_[row + start]) continue;
      const uint16_t len = uint16_t(std::min(u - start, 65535));
      for (int k = start; k < u; ++k) run_h_[row + k] = len;
      start = u;
    }
  }
  // Vertical runs in row-major sweeps: counts from above, then each run's
  // bottom pixel passes its total upward.
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = size_t(v) * w + u;
      run_v_[i] = (v > 0 && key_[i] == key_[i - w])
                      ? uint16_t(std::min(run_v_[i - w] + 1, 65535))
                      : uint16_t(1);
    }
  }
  for (int v = h - 2; v >= 0; --v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = size_t(v) * w + u;
      if (key_[i] == key_[i + w]) run_v_[i] = run_v_[i + w];
    }
  }

  const float cell = float(params_.thin_patch_px);
  const int nx = int(std::ceil(w / cell)) + 2, ny = int(std::ceil(h / cell)) + 2;
  lattice_.resize(size_t(nx) * ny);
  for (float& g : lattice_) g = float(rng.Normal());  // exact normals: few, and the CDF below needs them
  const float full = float(params_.thin_full_px), none = float(params_.thin_none_px);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = size_t(v) * w + u;
      if (out.data[i] <= 0 || key_[i] == 0) continue;
      const float rh = run_h_[i], rv = run_v_[i];
      if (std::min(rh, rv) >= 1.4143f * none) continue;  // width >= min(rh, rv) / sqrt(2)
      const float width = rh * rv / std::sqrt(rh * rh + rv * rv);
      if (width >= none) continue;
      float p = 1.0f;
      if (width > full) {
        const float t = (none - width) / (none - full);
        p = t * t * (3 - 2 * t);
      }
      // Bilinear Gaussian lattice, renormalised to unit variance so that
      // NormalCdf makes it exactly uniform: P(drop) = p.
      const float x = u / cell, y = v / cell;
      const int ix = int(x), iy = int(y);
      const float tx = x - ix, ty = y - iy;
      const float w00 = (1 - tx) * (1 - ty), w10 = tx * (1 - ty), w01 = (1 - tx) * ty, w11 = tx * ty;
      const float* l0 = &lattice_[size_t(iy) * nx + ix];
      const float* l1 = l0 + nx;
      const float g = (w00 * l0[0] + w10 * l0[1] + w01 * l1[0] + w11 * l1[1]) /
                      std::sqrt(w00 * w00 + w10 * w10 + w01 * w01 + w11 * w11);
      if (noise::NormalCdf(g) < p) out.data[i] = 0.0f;
    }
  }
}

void DepthNoiseModel::Finish(DepthImage& out) const {
  const float lo = float(camera_.min_depth), hi = float(camera_.max_depth);
  const float unit = float(params_.depth_unit_m), inv_unit = unit > 0 ? 1.0f / unit : 0.0f;
  for (float& zz : out.data) {
    if (zz == 0.0f) continue;
    if (unit > 0) zz = std::floor(zz * inv_unit + 0.5f) * unit;
    if (!(zz >= lo && zz <= hi)) zz = 0.0f;
  }
}

}  // namespace pb::sim
