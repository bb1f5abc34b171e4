#include "sim/mujoco_renderer.h"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/classes.h"
#include "core/error.h"
#include "sim/appearance.h"
#include "sim/mujoco_load.h"

namespace pb::sim {
namespace {

constexpr const char* kModelFile = "prunebench_scene.xml";
constexpr int kMaxPiecesPerSegment = 256;  // capsules for one steeply tapering segment
constexpr int kMaxSlices = 128;            // tessellation limits (cost grows with both)
constexpr int kMaxStacks = 64;

// Facets n around a circle of radius r so that none lies deeper than sag
// inside it: r (1 - cos(pi / n)) <= sag.
int FacetsFor(double r, double sag) {
  if (r <= sag) return 3;
  return int(std::ceil(std::numbers::pi / std::acos(1.0 - sag / r)));
}

// Three values for an MJCF attribute.
std::string Triple(const LinearRgb& c) {
  std::ostringstream os;
  os << c[0] << ' ' << c[1] << ' ' << c[2];
  return os.str();
}

// Near clip plane (m). OpenGL needs n > 0, and depth resolution near z is
// about z^2 / n * 2^-24: 1-10 mm keeps it below 0.1 mm out to 3 m while
// clipping almost nothing the sensor could still label.
double NearPlane(const CameraIntrinsics& k) { return std::clamp(k.min_depth, 1e-3, 1e-2); }

// Axis-aligned bounds of the scene, for the far clip plane.
struct Bounds {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  void Add(const Vec3f& p, float r) {
    lo = lo.cwiseMin((p.array() - r).matrix().cast<double>());
    hi = hi.cwiseMax((p.array() + r).matrix().cast<double>());
  }
  bool empty() const { return !(lo.x() <= hi.x()); }
};

// MJCF of the scene, with the class and instance of every geom in MuJoCo's
// geom order (all geoms live in the world body, in the order written).
struct Mjcf {
  std::string xml;
  std::vector<uint8_t> geom_cls;
  std::vector<uint16_t> geom_instance;
  std::vector<Eigen::Vector4d> geom_sphere;  // world bounding sphere [x, y, z, r]
  Bounds bounds;
};

class MjcfWriter {
 public:
  MjcfWriter(const MujocoRendererParams& params, const CameraIntrinsics& camera)
      : params_(params), camera_(camera) {
    geoms_.precision(9);  // float round trip
    assets_.precision(9);
  }

  Mjcf Write(const Scene& scene) {
    for (const Tube& t : scene.tubes) AddTube(t);
    for (const Sphere& s : scene.spheres) {
      PB_CHECK(s.center.allFinite() && std::isfinite(s.radius) && s.radius >= 0.0f,
               "sphere must be finite with a non-negative radius");
      AddSphere(s.center, s.radius, s.cls, s.instance);
    }
    for (const Mesh& m : scene.meshes) AddMesh(m);
    out_.bounds = bounds_;
    out_.xml = Document();
    return std::move(out_);
  }

 private:
  void Label(uint8_t cls, uint16_t instance, const Vec3f& centre, float radius) {
    out_.geom_sphere.emplace_back(centre.x(), centre.y(), centre.z(), radius);
    out_.geom_cls.push_back(cls);
    out_.geom_instance.push_back(instance);
    geoms_ << " material=\"c" << int(cls) << "\"/>\n";
    used_classes_[cls] = true;
  }

  static void Point(std::ostringstream& os, const Eigen::Vector3f& p) {
    os << p.x() << ' ' << p.y() << ' ' << p.z();
  }

  void AddSphere(const Vec3f& c, float r, uint8_t cls, uint16_t instance) {
    if (r <= 0.0f) return;  // invisible in Embree too
    max_sphere_radius_ = std::max(max_sphere_radius_, r);
    geoms_ << "<geom type=\"sphere\" pos=\"";
    Point(geoms_, c);
    geoms_ << "\" size=\"" << r << '"';
    Label(cls, instance, c, r);
    bounds_.Add(c, r);
  }

  void AddCapsule(const Vec3f& a, const Vec3f& b, float r, uint8_t cls, uint16_t instance) {
    if (r <= 0.0f) return;
    max_capsule_radius_ = std::max(max_capsule_radius_, r);
    geoms_ << "<geom type=\"capsule\" fromto=\"";
    Point(geoms_, a);
    geoms_ << ' ';
    Point(geoms_, b);
    geoms_ << "\" size=\"" << r << '"';
    Label(cls, instance, 0.5f * (a + b), 0.5f * (b - a).norm() + r);
    bounds_.Add(a, r);
    bounds_.Add(b, r);
  }

  // Each segment is a round cone (the swept sphere between its end points);
  // MuJoCo's nearest shape is a capsule. Runs of segments whose points stay
  // within max_axis_error of the run's chord and whose radii span at most
  // max_radius_step become one capsule of the mid-range radius; a single
  // segment that tapers more is cut into pieces of linearly interpolated
  // radius (see MujocoRendererParams for the resulting error).
  void AddTube(const Tube& t) {
    for (const auto& p : t.points) {
      PB_CHECK(p.allFinite() && p.w() >= 0.0f,
               "tube point must be finite with a non-negative radius");
    }
    const size_t n = t.points.size();
    if (n < 2) return;  // Embree skips these too
    for (size_t i = 0; i + 1 < n;) {
      size_t j = i + 1;
      while (j + 1 < n && FitsOneCapsule(t, i, j + 1)) ++j;
      EmitRun(t, i, j);
      i = j;
    }
  }

  // Whether points i..j lie within max_axis_error of the chord i-j and their
  // radii within max_radius_step of each other.
  bool FitsOneCapsule(const Tube& t, size_t i, size_t j) const {
    const Vec3f a = t.points[i].head<3>(), b = t.points[j].head<3>();
    const float len = (b - a).norm();
    if (len < 1e-7f) return false;
    const Vec3f dir = (b - a) / len;
    float r_lo = t.points[i].w(), r_hi = r_lo;
    for (size_t k = i + 1; k <= j; ++k) {
      const Vec3f p = t.points[k].head<3>() - a;
      const float along = p.dot(dir);
      if (along < 0.0f || along > len) return false;  // folds back
      if ((p - along * dir).norm() > params_.max_axis_error) return false;
      r_lo = std::min(r_lo, t.points[k].w());
      r_hi = std::max(r_hi, t.points[k].w());
    }
    return r_hi - r_lo <= params_.max_radius_step;
  }

  void EmitRun(const Tube& t, size_t i, size_t j) {
    const Vec3f a = t.points[i].head<3>(), b = t.points[j].head<3>();
    if (j > i + 1) {
      float r_lo = t.points[i].w(), r_hi = r_lo;
      for (size_t k = i + 1; k <= j; ++k) {
        r_lo = std::min(r_lo, t.points[k].w());
        r_hi = std::max(r_hi, t.points[k].w());
      }
      AddCapsule(a, b, 0.5f * (r_lo + r_hi), t.cls, t.instance);
      return;
    }
    const float ra = t.points[i].w(), rb = t.points[j].w();
    // A zero-length segment is the sphere of its larger end (MuJoCo rejects
    // a capsule without length).
    if ((b - a).norm() < 1e-7f) {
      AddSphere(a, std::max(ra, rb), t.cls, t.instance);
      return;
    }
    const int pieces = std::clamp(
        int(std::ceil(std::abs(rb - ra) / params_.max_radius_step - 1e-6)), 1,
        kMaxPiecesPerSegment);
    for (int k = 0; k < pieces; ++k) {
      const float s0 = float(k) / pieces, s1 = float(k + 1) / pieces;
      AddCapsule(a + s0 * (b - a), a + s1 * (b - a), ra + 0.5f * (s0 + s1) * (rb - ra), t.cls,
                 t.instance);
    }
  }

  void AddMesh(const Mesh& m) {
    if (m.triangles.empty()) return;
    PB_CHECK(!m.vertices.empty(), "mesh triangle index out of range");
    const int mesh = num_meshes_++;
    Bounds box;
    assets_ << "<mesh name=\"m" << mesh << "\" vertex=\"";
    for (const Vec3f& v : m.vertices) {
      PB_CHECK(v.allFinite(), "mesh vertex must be finite");
      Point(assets_, v);
      assets_ << ' ';
      bounds_.Add(v, 0.0f);
      box.Add(v, 0.0f);
    }
    // MuJoCo wants at least 4 vertices; an unused copy of the first is harmless.
    for (size_t k = m.vertices.size(); k < 4; ++k) {
      Point(assets_, m.vertices.front());
      assets_ << ' ';
    }
    assets_ << "\" face=\"";
    for (const Eigen::Vector3i& tri : m.triangles) {
      for (int k = 0; k < 3; ++k) {
        PB_CHECK(tri[k] >= 0 && size_t(tri[k]) < m.vertices.size(),
                 "mesh triangle index out of range");
        assets_ << tri[k] << ' ';
      }
    }
    assets_ << "\"/>\n";
    geoms_ << "<geom type=\"mesh\" mesh=\"m" << mesh << '"';
    Label(m.cls, m.instance, (0.5 * (box.lo + box.hi)).cast<float>(),
          float(0.5 * (box.hi - box.lo).norm()));
  }

  // Slices around the thickest capsule or sphere; stacks over the thickest
  // sphere. Slices step 2 pi / n in azimuth, stacks pi / n in latitude, so
  // the same sag needs half as many stacks (an even number).
  int Slices() const {
    const double r = std::max(max_capsule_radius_, max_sphere_radius_);
    return std::clamp(FacetsFor(r, params_.max_facet_sag), params_.min_slices, kMaxSlices);
  }
  int Stacks() const {
    const int n = FacetsFor(max_sphere_radius_, params_.max_facet_sag);
    return std::clamp(2 * ((n + 3) / 4), params_.min_stacks, kMaxStacks);
  }

  std::string Document() const {
    const Vec3 centre = bounds_.empty() ? Vec3::Zero() : Vec3(0.5 * (bounds_.lo + bounds_.hi));
    const double radius = bounds_.empty() ? 1.0 : 0.5 * (bounds_.hi - bounds_.lo).norm();
    const Vec3f sun = SunDirection();
    std::ostringstream os;
    os.precision(9);
    // convexhull off: hulls are only for collisions, and flat meshes (the
    // ground, leaves) have none. extent 1 makes znear/zfar metres.
    os << "<mujoco model=\"prunebench\">\n"
       << "<compiler convexhull=\"false\"/>\n"
       << "<statistic extent=\"1\" center=\"" << centre.x() << ' ' << centre.y() << ' '
       << centre.z() << "\"/>\n"
       << "<visual>\n"
       << "<global offwidth=\"" << camera_.width << "\" offheight=\"" << camera_.height
       << "\"/>\n"
       // No shadows, no multisampling (it blends labels across edges),
       // coarse but sufficient tessellation: REFERENCE.md section 6.
       << "<quality shadowsize=\"0\" offsamples=\"0\" numslices=\"" << Slices()
       << "\" numstacks=\"" << Stacks() << "\"/>\n"
       // The frustum is refitted per view; these only need to be valid.
       << "<map znear=\"" << NearPlane(camera_) << "\" zfar=\""
       << 4.0 * radius + camera_.max_depth << "\"/>\n"
       << "<headlight active=\"0\"/>\n"
       << "</visual>\n"
       << "<default><geom contype=\"0\" conaffinity=\"0\"/></default>\n"
       << "<asset>\n";
    for (int c = 0; c < 256; ++c) {
      if (!used_classes_[c]) continue;
      // The albedos of sim/appearance.h, as the Embree renderer's flat RGB.
      os << "<material name=\"c" << c << "\" rgba=\"" << Triple(ClassAlbedo(uint8_t(c)))
         << " 1\" specular=\"0\" shininess=\"0\" reflectance=\"0\"/>\n";
    }
    os << assets_.str() << "</asset>\n"
       << "<worldbody>\n"
       // The shared sun, and the sky hemisphere, which MuJoCo cannot light
       // with: bounce + (sky - bounce) (1 + n_z) / 2 is its mean as ambient
       // light plus half the sky-bounce difference straight from above,
       // exact on surfaces facing up or sideways, too bright by up to that
       // half on those facing down.
       << "<light directional=\"true\" castshadow=\"false\" dir=\"" << -sun.x() << ' '
       << -sun.y() << ' ' << -sun.z() << "\" ambient=\"" << Triple(kMeanSkyLight)
       << "\" diffuse=\"" << Triple(kSunLight) << "\" specular=\"0 0 0\"/>\n"
       << "<light directional=\"true\" castshadow=\"false\" dir=\"0 0 -1\" ambient=\"0 0 0\" "
       << "diffuse=\"" << Triple(kSkyFromAbove) << "\" specular=\"0 0 0\"/>\n"
       // The sensor: moved to X_WC before each render.
       << "<camera name=\"sensor\" pos=\"0 0 0\" ipd=\"0\" fovy=\"45\"/>\n"
       << geoms_.str() << "</worldbody>\n</mujoco>\n";
    return os.str();
  }

  const MujocoRendererParams& params_;
  const CameraIntrinsics& camera_;
  std::ostringstream geoms_, assets_;
  bool used_classes_[256] = {};
  int num_meshes_ = 0;
  float max_capsule_radius_ = 0.0f, max_sphere_radius_ = 0.0f;
  Bounds bounds_;
  Mjcf out_;
};

// The heap-allocated virtual file system (about 2 MB: never on the stack).
struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

}  // namespace

mjModel* LoadMjcf(const std::string& xml, const char* file_name) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  PB_CHECK(mj_makeEmptyFileVFS(vfs.get(), file_name, int(xml.size())) == 0,
           "mj_makeEmptyFileVFS failed");
  const int file = mj_findFileVFS(vfs.get(), file_name);
  PB_CHECK(file >= 0, "generated MJCF missing from the VFS");
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(file_name, vfs.get(), error, sizeof(error));
  PB_CHECK(m != nullptr, std::string("MuJoCo rejected the generated MJCF: ") + error);
  return m;
}


void MujocoRendererParams::Validate() const {
  auto fail = [](const std::string& field, double value, const std::string& why) {
    std::ostringstream os;
    os << "MujocoRendererParams::" << field << " = " << value << ": " << why;
    throw InputError(os.str());
  };
  if (!(max_axis_error >= 0.0) || !std::isfinite(max_axis_error)) {
    fail("max_axis_error", max_axis_error, "must be a finite value >= 0");
  }
  if (!(max_radius_step > 0.0) || !std::isfinite(max_radius_step)) {
    fail("max_radius_step", max_radius_step, "must be a finite, positive value");
  }
  if (!(max_facet_sag > 0.0) || !std::isfinite(max_facet_sag)) {
    fail("max_facet_sag", max_facet_sag, "must be a finite, positive value");
  }
  if (min_slices < 3 || min_slices > kMaxSlices) {
    fail("min_slices", min_slices, "must be in [3, " + std::to_string(kMaxSlices) + "]");
  }
  if (min_stacks < 2 || min_stacks > kMaxStacks || min_stacks % 2 != 0) {
    fail("min_stacks", min_stacks,
         "must be even and in [2, " + std::to_string(kMaxStacks) + "]");
  }
}

struct MujocoRenderer::Impl {
  CameraIntrinsics camera;
  Mjcf mjcf;
  Vec3 centre = Vec3::Zero();  // bounding sphere of the scene
  double radius = 1.0;

  mjModel* m = nullptr;
  mjData* d = nullptr;
  mjvScene scn;
  mjvOption opt;
  mjvCamera cam;
  mjrContext con;
  bool have_context = false;
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> gl_buffer;  // OSMesa's window; drawing goes to MuJoCo's FBO

  // Read-back buffers, rows bottom-up as OpenGL returns them.
  std::vector<unsigned char> rgb, ids;
  std::vector<float> window_depth;

  Impl() {
    mjv_defaultScene(&scn);
    mjv_defaultOption(&opt);
    mjv_defaultCamera(&cam);
    mjr_defaultContext(&con);
  }

  ~Impl() {
    // MuJoCo's GL objects belong to this context: free them while it is current.
    if (gl) OSMesaMakeCurrent(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, camera.width, camera.height);
    if (have_context) mjr_freeContext(&con);
    mjv_freeScene(&scn);
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
    if (gl) OSMesaDestroyContext(gl);
  }

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, camera.width, camera.height)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
  }

  // Places the MuJoCo camera at X_WC, fits the OpenGL frustum to the pinhole
  // and leaves out geoms outside it. MuJoCo cameras look down their -z with
  // y up, the optical frame down +z with y down: a half turn about x.
  void PlaceCamera(const Pose& X_WC, double* znear, double* zfar) {
    const Eigen::Matrix3d R_WM = X_WC.linear() * Eigen::Vector3d(1, -1, -1).asDiagonal();
    const Eigen::Quaterniond q(R_WM);
    const Vec3 eye = X_WC.translation();
    for (int k = 0; k < 3; ++k) m->cam_pos[k] = eye[k];
    m->cam_quat[0] = q.w();
    m->cam_quat[1] = q.x();
    m->cam_quat[2] = q.y();
    m->cam_quat[3] = q.z();
    m->cam_fovy[0] = 2.0 * std::atan(0.5 * camera.height / camera.fy) * 180.0 / std::numbers::pi;
    mj_camlight(m, d);
    mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &scn);
    PB_CHECK(d->warning[mjWARN_VGEOMFULL].number == 0, "mjvScene too small for the model");

    // Frustum edges at the pixel borders: OpenGL samples pixel centres at
    // +0.5, our pixel (u, v) is centred at integer coordinates.
    const double n = NearPlane(camera);
    const double f = std::max(2.0 * n, 1.01 * ((eye - centre).norm() + radius));
    const double left = n * (-0.5 - camera.cx) / camera.fx;
    const double right = n * (camera.width - 0.5 - camera.cx) / camera.fx;
    for (mjvGLCamera& c : scn.camera) {
      c.frustum_center = float(0.5 * (left + right));
      c.frustum_top = float(n * (camera.cy + 0.5) / camera.fy);
      c.frustum_bottom = float(n * (camera.cy + 0.5 - camera.height) / camera.fy);
      c.frustum_near = float(n);
      c.frustum_far = float(f);
    }
    *znear = n;
    *zfar = f;
    CullOutsideView(X_WC, n);
  }

  // Keeps the model geoms whose bounding sphere reaches into the view (and
  // no decor): MuJoCo 2.2.2 draws every geom, llvmpipe transforms all their
  // vertices on one thread, and a close-up sees a small part of a vine.
  void CullOutsideView(const Pose& X_WC, double znear) {
    // Inward normals of the four side planes through the optical centre, at
    // the outer pixel borders.
    const double left = (-0.5 - camera.cx) / camera.fx;
    const double right = (camera.width - 0.5 - camera.cx) / camera.fx;
    const double top = (-0.5 - camera.cy) / camera.fy;
    const double bottom = (camera.height - 0.5 - camera.cy) / camera.fy;
    const Vec3 sides[4] = {Vec3(1, 0, -left).normalized(), Vec3(-1, 0, right).normalized(),
                           Vec3(0, 1, -top).normalized(), Vec3(0, -1, bottom).normalized()};
    const Pose X_CW = X_WC.inverse();
    int kept = 0;
    for (int i = 0; i < scn.ngeom; ++i) {
      const mjvGeom& g = scn.geoms[i];
      bool visible = false;
      if (g.objtype == mjOBJ_GEOM && g.objid >= 0 && g.objid < m->ngeom) {
        const Eigen::Vector4d& sphere = mjcf.geom_sphere[g.objid];
        const double r = sphere.w();
        const Vec3 p_C = X_CW * Vec3(sphere.head<3>());
        visible = p_C.z() >= znear - r;
        for (const Vec3& side : sides) visible = visible && side.dot(p_C) >= -r;
      }
      if (!visible) continue;
      scn.geoms[kept] = g;
      scn.geoms[kept].segid = kept;  // id colours stay indices into scn.geoms
      ++kept;
    }
    scn.ngeom = kept;
  }
};

MujocoRenderer::MujocoRenderer(const Scene& scene, const CameraIntrinsics& camera,
                               const MujocoRendererParams& params)
    : impl_(std::make_unique<Impl>()) {
  params.Validate();
  camera.Validate("MujocoRenderer camera");
  // MuJoCo derives the horizontal extent from fovy and the aspect ratio.
  if (std::abs(camera.fx - camera.fy) > 1e-6 * camera.fy) {
    std::ostringstream os;
    os.precision(9);
    os << "MujocoRenderer camera: fx = " << camera.fx << ", fy = " << camera.fy
       << ": MuJoCo cannot represent non-square pixels (it has a single fovy); use fx = fy";
    throw InputError(os.str());
  }
  Impl& im = *impl_;
  im.camera = camera;
  im.mjcf = MjcfWriter(params, camera).Write(scene);
  if (!im.mjcf.bounds.empty()) {
    im.centre = 0.5 * (im.mjcf.bounds.lo + im.mjcf.bounds.hi);
    im.radius = 0.5 * (im.mjcf.bounds.hi - im.mjcf.bounds.lo).norm();
  }

  im.m = LoadMjcf(im.mjcf.xml, kModelFile);
  PB_CHECK(size_t(im.m->ngeom) == im.mjcf.geom_cls.size(), "MuJoCo geom count differs from MJCF");
  PB_CHECK(im.m->ngeom < (1 << 24) - 1, "too many geoms for 24-bit segmentation colours");
  im.d = mj_makeData(im.m);
  PB_CHECK(im.d != nullptr, "mj_makeData failed");
  mj_kinematics(im.m, im.d);  // static scene: geom poses once

  im.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!im.gl) throw std::runtime_error("OSMesaCreateContextExt failed: no software OpenGL");
  im.gl_buffer.resize(size_t(camera.width) * camera.height * 4);
  im.MakeCurrent();
  mjv_makeScene(im.m, &im.scn, im.m->ngeom + 16);
  mjr_makeContext(im.m, &im.con, mjFONTSCALE_100);
  im.have_context = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &im.con);
  PB_CHECK(im.con.currentBuffer == mjFB_OFFSCREEN, "MuJoCo offscreen buffer unavailable");
  PB_CHECK(im.con.offWidth == camera.width && im.con.offHeight == camera.height,
           "MuJoCo offscreen buffer has the wrong size");

  im.cam.type = mjCAMERA_FIXED;
  im.cam.fixedcamid = 0;
  // Geometry only: no shadows, reflections, sky, fog or haze; no culling,
  // since flat meshes are seen from both sides.
  im.scn.flags[mjRND_SHADOW] = 0;
  im.scn.flags[mjRND_REFLECTION] = 0;
  im.scn.flags[mjRND_SKYBOX] = 0;
  im.scn.flags[mjRND_FOG] = 0;
  im.scn.flags[mjRND_HAZE] = 0;
  im.scn.flags[mjRND_CULL_FACE] = 0;
}

MujocoRenderer::~MujocoRenderer() = default;

int MujocoRenderer::num_geoms() const { return impl_->m->ngeom; }
int MujocoRenderer::num_slices() const { return impl_->m->vis.quality.numslices; }
int MujocoRenderer::num_stacks() const { return impl_->m->vis.quality.numstacks; }
const std::string& MujocoRenderer::mjcf() const { return impl_->mjcf.xml; }

RenderedFrame MujocoRenderer::Render(const Pose& X_WC) {
  RenderedFrame frame;
  Render(X_WC, &frame);
  return frame;
}

void MujocoRenderer::Render(const Pose& X_WC, RenderedFrame* out) {
  PB_CHECK(out != nullptr, "no frame to render into");
  Impl& im = *impl_;
  const int w = im.camera.width, h = im.camera.height;
  const size_t num_pixels = size_t(w) * h;
  im.MakeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &im.con);
  double n = 0.0, f = 0.0;
  im.PlaceCamera(X_WC, &n, &f);
  const mjrRect viewport = {0, 0, w, h};

  // Lit pass for RGB, then the id-colour pass for labels and depth (the same
  // triangles, so both passes cover the same pixels).
  im.rgb.resize(3 * num_pixels);
  im.ids.resize(3 * num_pixels);
  im.window_depth.resize(num_pixels);
  im.scn.flags[mjRND_SEGMENT] = 0;
  im.scn.flags[mjRND_IDCOLOR] = 0;
  mjr_render(viewport, &im.scn, &im.con);
  mjr_readPixels(im.rgb.data(), nullptr, viewport, &im.con);
  im.scn.flags[mjRND_SEGMENT] = 1;
  im.scn.flags[mjRND_IDCOLOR] = 1;
  mjr_render(viewport, &im.scn, &im.con);
  mjr_readPixels(im.ids.data(), im.window_depth.data(), viewport, &im.con);

  // Segmentation ids are segid + 1, an index into scn.geoms; map them back
  // to model geoms and so to the primitives' labels.
  const int num_scene_geoms = im.scn.ngeom;
  std::vector<uint8_t> seg_cls(num_scene_geoms + 1, ToId(SemanticClass::kBackground));
  std::vector<uint16_t> seg_instance(num_scene_geoms + 1, 0);
  std::vector<bool> seg_valid(num_scene_geoms + 1, false);
  for (int i = 0; i < num_scene_geoms; ++i) {
    const mjvGeom& g = im.scn.geoms[i];
    if (g.objtype != mjOBJ_GEOM || g.objid < 0 || g.objid >= im.m->ngeom) continue;
    seg_cls[i + 1] = im.mjcf.geom_cls[g.objid];
    seg_instance[i + 1] = im.mjcf.geom_instance[g.objid];
    seg_valid[i + 1] = true;
  }

  RenderedFrame& frame = *out;
  frame.Reset(w, h);
  // Window depth d in [0, 1] back to optical z: z = n / (1 - d (1 - n/f)).
  const double depth_scale = 1.0 - n / f;
  const double min_depth = im.camera.min_depth, max_depth = im.camera.max_depth;
  const Rgb8 sky = ToRgb8(kFlatSky);
  for (int row = 0; row < h; ++row) {
    const int v = h - 1 - row;  // OpenGL rows run bottom-up
    for (int u = 0; u < w; ++u) {
      const size_t gl_px = size_t(row) * w + u;
      const unsigned char* c = &im.rgb[3 * gl_px];
      const unsigned char* id = &im.ids[3 * gl_px];
      const unsigned seg = unsigned(id[0]) | (unsigned(id[1]) << 8) | (unsigned(id[2]) << 16);
      if (seg == 0) {  // nothing hit: the plain sky of the Embree renderer without texture
        frame.rgb.at(u, v) = sky;
        continue;
      }
      frame.rgb.at(u, v) = Rgb8{c[0], c[1], c[2]};
      PB_CHECK(seg <= unsigned(num_scene_geoms) && seg_valid[seg],
               "segmentation colour names no scene geom");
      frame.semantic.at(u, v) = seg_cls[seg];
      frame.instance.at(u, v) = seg_instance[seg];
      const double z = n / (1.0 - double(im.window_depth[gl_px]) * depth_scale);
      if (z >= min_depth && z <= max_depth) frame.depth.at(u, v) = float(z);
    }
  }
}

}  // namespace pb::sim
