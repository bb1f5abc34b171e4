#include "sim/renderer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "core/classes.h"
#include "core/error.h"

namespace pb::sim {
namespace {

// Packet shape: 4 x 4 neighbouring pixels traverse the BVH together (the
// native width with AVX-512; measured ~7 % faster than 4 x 2 packets).
constexpr int kTileW = 4;
constexpr int kTileH = 4;
constexpr int kPacket = kTileW * kTileH;
static_assert(kPacket == 16, "tiles feed rtcIntersect16");

// Lighting: one sun from above the robot side plus ambient sky light.
constexpr float kAmbient = 0.3f;
constexpr float kDiffuse = 0.7f;
constexpr std::array<float, 3> kSky = {0.70f, 0.80f, 0.92f};

Vec3f SunDirection() { return Vec3f(0.35f, 0.45f, 0.82f).normalized(); }

// Surface albedo (sRGB, 0..1): bark and wood tones rather than the label
// colours, so that RGB does not give away the classes.
std::array<float, 3> Albedo(uint8_t cls) {
  switch (FromId(cls)) {
    case SemanticClass::kTrunk: return {0.36f, 0.27f, 0.20f};
    case SemanticClass::kCordon: return {0.40f, 0.30f, 0.22f};
    case SemanticClass::kArm: return {0.42f, 0.31f, 0.22f};
    case SemanticClass::kSpur: return {0.45f, 0.33f, 0.23f};
    case SemanticClass::kCane: return {0.58f, 0.42f, 0.27f};
    case SemanticClass::kNode: return {0.50f, 0.36f, 0.24f};
    case SemanticClass::kWire: return {0.65f, 0.66f, 0.68f};
    case SemanticClass::kPost: return {0.45f, 0.40f, 0.33f};
    case SemanticClass::kStem: return {0.30f, 0.55f, 0.25f};
    case SemanticClass::kPetiole: return {0.45f, 0.65f, 0.30f};
    case SemanticClass::kLeaf: return {0.20f, 0.50f, 0.18f};
    case SemanticClass::kFruit: return {0.75f, 0.12f, 0.10f};
    case SemanticClass::kPot: return {0.25f, 0.22f, 0.22f};
    case SemanticClass::kGround: return {0.42f, 0.36f, 0.28f};
    default: return {0.5f, 0.5f, 0.5f};
  }
}

// Resizes and fills `image`, keeping its allocation when it is big enough.
template <class T>
void Reset(Image<T>& image, int w, int h, T fill) {
  image.width = w;
  image.height = h;
  image.data.assign(size_t(w) * h, fill);
}

uint8_t ToByte(float x) { return uint8_t(std::clamp(x, 0.0f, 1.0f) * 255.0f + 0.5f); }

}  // namespace

struct EmbreeRenderer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  // Labels of every primitive, indexed by [geomID][primID].
  struct Labels {
    std::vector<uint8_t> cls;
    std::vector<uint16_t> instance;
  };
  std::vector<Labels> labels;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void Check(const char* what) const {
    const RTCError err = rtcGetDeviceError(device);
    PB_CHECK(err == RTC_ERROR_NONE,
             std::string("Embree error ") + std::to_string(int(err)) + " in " + what);
  }

  // Commits `geom`, attaches it and records its per-primitive labels.
  void Attach(RTCGeometry geom, Labels primitive_labels) {
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    Check("attaching a geometry");
    if (labels.size() <= id) labels.resize(id + 1);
    labels[id] = std::move(primitive_labels);
  }

  void AddTubes(const std::vector<Tube>& tubes) {
    size_t num_vertices = 0, num_segments = 0;
    for (const Tube& t : tubes) {
      if (t.points.size() < 2) continue;
      num_vertices += t.points.size();
      num_segments += t.points.size() - 1;
    }
    if (num_segments == 0) return;
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), num_vertices));
    auto* index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(unsigned), num_segments));
    // Neighbour flags make the shared joints of one tube render as one
    // smooth surface instead of overlapping end caps.
    auto* flags = static_cast<uint8_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR, sizeof(uint8_t), num_segments));
    Check("allocating tube buffers");
    Labels l;
    l.cls.reserve(num_segments);
    l.instance.reserve(num_segments);
    size_t v = 0, s = 0;
    for (const Tube& t : tubes) {
      const size_t n = t.points.size();
      if (n < 2) continue;
      for (size_t i = 0; i < n; ++i) {
        PB_CHECK(t.points[i].allFinite() && t.points[i].w() >= 0.0f,
                 "tube point must be finite with a non-negative radius");
        for (int k = 0; k < 4; ++k) vertices[4 * (v + i) + k] = t.points[i][k];
      }
      for (size_t i = 0; i + 1 < n; ++i, ++s) {
        index[s] = unsigned(v + i);
        flags[s] = uint8_t((i > 0 ? RTC_CURVE_FLAG_NEIGHBOR_LEFT : 0) |
                           (i + 2 < n ? RTC_CURVE_FLAG_NEIGHBOR_RIGHT : 0));
        l.cls.push_back(t.cls);
        l.instance.push_back(t.instance);
      }
      v += n;
    }
    Attach(geom, std::move(l));
  }

  void AddSpheres(const std::vector<Sphere>& spheres) {
    if (spheres.empty()) return;
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), spheres.size()));
    Check("allocating sphere buffers");
    Labels l;
    for (size_t i = 0; i < spheres.size(); ++i) {
      const Sphere& sp = spheres[i];
      PB_CHECK(sp.center.allFinite() && std::isfinite(sp.radius) && sp.radius >= 0.0f,
               "sphere must be finite with a non-negative radius");
      vertices[4 * i + 0] = sp.center.x();
      vertices[4 * i + 1] = sp.center.y();
      vertices[4 * i + 2] = sp.center.z();
      vertices[4 * i + 3] = sp.radius;
      l.cls.push_back(sp.cls);
      l.instance.push_back(sp.instance);
    }
    Attach(geom, std::move(l));
  }

  // All meshes go into one triangle geometry; labels are per triangle.
  void AddMeshes(const std::vector<Mesh>& meshes) {
    size_t num_vertices = 0, num_triangles = 0;
    for (const Mesh& m : meshes) {
      num_vertices += m.vertices.size();
      num_triangles += m.triangles.size();
    }
    if (num_triangles == 0) return;
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), num_vertices));
    auto* index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), num_triangles));
    Check("allocating mesh buffers");
    Labels l;
    size_t v = 0, t = 0;
    for (const Mesh& m : meshes) {
      for (size_t i = 0; i < m.vertices.size(); ++i) {
        PB_CHECK(m.vertices[i].allFinite(), "mesh vertex must be finite");
        for (int k = 0; k < 3; ++k) vertices[3 * (v + i) + k] = m.vertices[i][k];
      }
      for (const Eigen::Vector3i& tri : m.triangles) {
        for (int k = 0; k < 3; ++k) {
          PB_CHECK(tri[k] >= 0 && size_t(tri[k]) < m.vertices.size(),
                   "mesh triangle index out of range");
          index[3 * t + k] = unsigned(v + tri[k]);
        }
        ++t;
        l.cls.push_back(m.cls);
        l.instance.push_back(m.instance);
      }
      v += m.vertices.size();
    }
    Attach(geom, std::move(l));
  }
};

EmbreeRenderer::EmbreeRenderer(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  // One build thread: the BVH, and so every tie between primitives, is the
  // same on every run whatever the machine's core count.
  impl_->device = rtcNewDevice("threads=1");
  PB_CHECK(impl_->device != nullptr, "rtcNewDevice failed");
  impl_->scene = rtcNewScene(impl_->device);
  // Robust traversal: canes are a few pixels wide and rays graze them.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  impl_->AddTubes(scene.tubes);
  impl_->AddSpheres(scene.spheres);
  impl_->AddMeshes(scene.meshes);
  rtcCommitScene(impl_->scene);
  impl_->Check("committing the scene");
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
  Reset(frame.depth, w, h, 0.0f);
  Reset(frame.semantic, w, h, ToId(SemanticClass::kBackground));
  Reset(frame.instance, w, h, uint16_t(0));
  Reset(frame.rgb, w, h, Rgb8{ToByte(kSky[0]), ToByte(kSky[1]), ToByte(kSky[2])});

  const Eigen::Matrix3f R_WC = X_WC.linear().cast<float>();
  const Vec3f o = X_WC.translation().cast<float>();
  // Camera-frame ray (x, y, 1) per column and row; with z = 1 the hit
  // distance t is the optical depth.
  std::vector<float> ray_x(w), ray_y(h);
  for (int u = 0; u < w; ++u) ray_x[u] = float((u - camera.cx) / camera.fx);
  for (int v = 0; v < h; ++v) ray_y[v] = float((v - camera.cy) / camera.fy);
  const Vec3f sun = SunDirection();
  const float min_depth = float(camera.min_depth), max_depth = float(camera.max_depth);

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;

  RTCRayHit16 packet;
  std::array<int, kPacket> valid;
  for (int v0 = 0; v0 < h; v0 += kTileH) {
    for (int u0 = 0; u0 < w; u0 += kTileW) {
      for (int k = 0; k < kPacket; ++k) {
        const int u = u0 + k % kTileW, v = v0 + k / kTileW;
        valid[k] = (u < w && v < h) ? -1 : 0;
        const Vec3f d = valid[k] ? Vec3f(R_WC.col(0) * ray_x[u] + R_WC.col(1) * ray_y[v] +
                                         R_WC.col(2))
                                 : Vec3f::UnitZ();
        packet.ray.org_x[k] = o.x();
        packet.ray.org_y[k] = o.y();
        packet.ray.org_z[k] = o.z();
        packet.ray.tnear[k] = 0.0f;
        packet.ray.dir_x[k] = d.x();
        packet.ray.dir_y[k] = d.y();
        packet.ray.dir_z[k] = d.z();
        packet.ray.time[k] = 0.0f;
        packet.ray.tfar[k] = std::numeric_limits<float>::infinity();
        packet.ray.mask[k] = 0xFFFFFFFFu;
        packet.ray.id[k] = unsigned(k);
        packet.ray.flags[k] = 0;
        packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid.data(), impl_->scene, &context, &packet);

      for (int k = 0; k < kPacket; ++k) {
        if (!valid[k] || packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
        const int u = u0 + k % kTileW, v = v0 + k / kTileW;
        const Impl::Labels& labels = impl_->labels[packet.hit.geomID[k]];
        const unsigned prim = packet.hit.primID[k];
        const uint8_t cls = labels.cls[prim];
        frame.semantic.at(u, v) = cls;
        frame.instance.at(u, v) = labels.instance[prim];
        // Labels and colour show whatever the ray hits; depth only within
        // the sensor's range.
        const float z = packet.ray.tfar[k];
        if (z >= min_depth && z <= max_depth) frame.depth.at(u, v) = z;

        Vec3f n(packet.hit.Ng_x[k], packet.hit.Ng_y[k], packet.hit.Ng_z[k]);
        const Vec3f d(packet.ray.dir_x[k], packet.ray.dir_y[k], packet.ray.dir_z[k]);
        const float len = n.norm();
        n = len > 0.0f ? Vec3f(n / len) : Vec3f(-d.normalized());
        if (n.dot(d) > 0.0f) n = -n;  // light the side facing the camera
        const float shade = kAmbient + kDiffuse * std::max(0.0f, n.dot(sun));
        const std::array<float, 3> a = Albedo(cls);
        frame.rgb.at(u, v) = Rgb8{ToByte(a[0] * shade), ToByte(a[1] * shade), ToByte(a[2] * shade)};
      }
    }
  }
}

}  // namespace pb::sim
