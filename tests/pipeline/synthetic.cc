#include "tests/pipeline/synthetic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace pb::pipeline::testing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A tube segment is a cylinder between two axis points; the tube is the
// union of its segments and of balls at the vertices (a swept sphere).
struct Capsule {
  Vec3 a, b;
  double r;
  uint8_t cls;
};

// Radius of segment i of a tube: a tapering tube is a stack of short
// cylinders, each with the mean radius of its end vertices.
double SegmentRadius(const Tube& t, size_t i) {
  return t.radii.empty() ? t.radius : 0.5 * (t.radii[i] + t.radii[i + 1]);
}

std::vector<Capsule> Capsules(const Scene& scene) {
  std::vector<Capsule> out;
  for (const Tube& t : scene.tubes)
    for (size_t i = 0; i + 1 < t.axis.size(); ++i)
      out.push_back({t.axis[i], t.axis[i + 1], SegmentRadius(t, i), ToId(t.cls)});
  return out;
}

double DistanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - p).norm();
}

// True when p lies strictly inside a primitive other than the one it was
// sampled from (tube `skip_tube`, ball `skip_ball`).
bool Hidden(const Scene& scene, const Vec3& p, int skip_tube, int skip_ball) {
  for (size_t t = 0; t < scene.tubes.size(); ++t) {
    if (int(t) == skip_tube) continue;
    const Tube& tube = scene.tubes[t];
    for (size_t i = 0; i + 1 < tube.axis.size(); ++i)
      if (DistanceToSegment(p, tube.axis[i], tube.axis[i + 1]) < SegmentRadius(tube, i) - 1e-7)
        return true;
  }
  for (size_t b = 0; b < scene.balls.size(); ++b)
    if (int(b) != skip_ball && (p - scene.balls[b].centre).norm() < scene.balls[b].radius - 1e-7)
      return true;
  return false;
}

// Nearest positive ray parameter of o + t d hitting the sphere, or inf.
double HitSphere(const Vec3& o, const Vec3& d, const Vec3& c, double r) {
  const Vec3 w = o - c;
  const double A = d.squaredNorm(), B = w.dot(d), C = w.squaredNorm() - r * r;
  const double disc = B * B - A * C;
  if (disc < 0) return kInf;
  const double t = (-B - std::sqrt(disc)) / A;
  return t > 0 ? t : kInf;
}

// Nearest hit of the open cylinder between a and b (caps are the balls).
// Hit of the (two-sided) disc, or inf.
double HitDisc(const Vec3& o, const Vec3& d, const Disc& disc) {
  const double denom = d.dot(disc.normal);
  if (std::abs(denom) < 1e-12) return kInf;
  const double t = (disc.centre - o).dot(disc.normal) / denom;
  if (t <= 0 || (o + t * d - disc.centre).norm() > disc.radius) return kInf;
  return t;
}

double HitCylinder(const Vec3& o, const Vec3& d, const Capsule& c) {
  const Vec3 axis = c.b - c.a;
  const double len = axis.norm();
  const Vec3 n = axis / len;
  const Vec3 w = o - c.a;
  const Vec3 dp = d - d.dot(n) * n, wp = w - w.dot(n) * n;
  const double A = dp.squaredNorm(), B = dp.dot(wp), C = wp.squaredNorm() - c.r * c.r;
  if (A < 1e-18) return kInf;
  const double disc = B * B - A * C;
  if (disc < 0) return kInf;
  const double t = (-B - std::sqrt(disc)) / A;
  if (t <= 0) return kInf;
  const double h = (w + t * d).dot(n);
  return h >= 0 && h <= len ? t : kInf;
}

}  // namespace

std::vector<Vec3> BentAxis(const Vec3& start, const Vec3& dir, double straight,
                           double bend_radius, double rise, double step) {
  const Vec3 h = Vec3(dir.x(), dir.y(), 0).normalized();
  std::vector<Vec3> pts{start};
  const auto add_until = [&](double length, auto point_at) {
    const int n = std::max(1, int(std::ceil(length / step)));
    for (int k = 1; k <= n; ++k) pts.push_back(point_at(length * k / n));
  };
  add_until(straight, [&](double s) { return Vec3(start + s * h); });
  const Vec3 bend_start = pts.back();
  const Vec3 centre = bend_start + bend_radius * Vec3::UnitZ();
  add_until(0.5 * M_PI * bend_radius, [&](double s) {
    const double a = s / bend_radius;
    return Vec3(centre + bend_radius * (std::sin(a) * h - std::cos(a) * Vec3::UnitZ()));
  });
  const Vec3 rise_start = pts.back();
  add_until(rise, [&](double s) { return Vec3(rise_start + s * Vec3::UnitZ()); });
  return pts;
}

double ArcLengthOf(const std::vector<Vec3>& axis, const Vec3& p) {
  double best = kInf, best_s = 0, s = 0;
  for (size_t i = 0; i + 1 < axis.size(); ++i) {
    const Vec3 d = axis[i + 1] - axis[i];
    const double t = std::clamp((p - axis[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    const double dist = (axis[i] + t * d - p).norm();
    if (dist < best) {
      best = dist;
      best_s = s + t * d.norm();
    }
    s += d.norm();
  }
  return best_s;
}

Vec3 PointAlong(const std::vector<Vec3>& axis, double s) {
  for (size_t i = 0; i + 1 < axis.size(); ++i) {
    const double len = (axis[i + 1] - axis[i]).norm();
    if (s <= len || i + 2 == axis.size())
      return axis[i] + std::min(s / len, 1.0) * (axis[i + 1] - axis[i]);
    s -= len;
  }
  return axis.back();
}

SpurRegion MakeSpurRegion(const std::vector<double>& cane_diameters, double cane_rise) {
  SpurRegion region;
  const double cordon_r = 0.019, spur_r = 0.00575;
  region.scene.tubes.push_back(
      {{Vec3(-0.15, 0, 0.95), Vec3(0.15, 0, 0.95)}, cordon_r, SemanticClass::kCordon});
  region.scene.tubes.push_back(
      {{Vec3(-0.15, 0, 0.95 - cordon_r - 0.004), Vec3(0.15, 0, 0.95 - cordon_r - 0.004)}, 0.0012,
       SemanticClass::kWire});
  region.spur_axis = {Vec3(0, 0, 0.95), Vec3(0, 0, 0.95 + cordon_r + 0.05)};
  region.scene.tubes.push_back({region.spur_axis, spur_r, SemanticClass::kSpur});
  // Directions the canes leave in (seen from +y, all partly visible).
  const Vec3 dirs[] = {Vec3(1, 0.3, 0), Vec3(-1, 0.4, 0), Vec3(0.2, 1, 0)};
  for (size_t c = 0; c < cane_diameters.size(); ++c) {
    const double r = 0.5 * cane_diameters[c];
    const Vec3 start(0, 0, 0.95 + cordon_r + 0.008 + 0.018 * c);
    std::vector<Vec3> axis = BentAxis(start, dirs[c % 3], 0.012 + r, 0.02, cane_rise, 0.002);
    region.scene.tubes.push_back({axis, r, SemanticClass::kCane});
    std::vector<double> nodes;
    std::vector<Vec3> centres;
    const double length = ArcLengthOf(axis, axis.back());
    for (double s = 0.035 + 0.003 * c; s < length - 0.02; s += 0.05 + 0.004 * c) {
      const Vec3 centre = PointAlong(axis, s);
      nodes.push_back(s);
      centres.push_back(centre);
      region.scene.balls.push_back({centre, 1.3 * r, SemanticClass::kNode});
      // The bud, on the side facing the cameras.
      const Vec3 t = (PointAlong(axis, s + 0.001) - PointAlong(axis, s - 0.001)).normalized();
      Vec3 side = Vec3::UnitY() - Vec3::UnitY().dot(t) * t;
      side = side.norm() > 1e-6 ? side.normalized() : AnyPerpendicular(t);
      region.scene.balls.push_back({centre + 1.2 * r * side, 0.6 * r, SemanticClass::kNode});
    }
    region.cane_axes.push_back(axis);
    region.cane_diameters.push_back(cane_diameters[c]);
    region.node_s.push_back(nodes);
    region.node_centres.push_back(centres);
  }
  return region;
}

PepperPlant MakePepperPlant(const PepperPlantOptions& options) {
  PepperPlant plant;
  constexpr double kStep = 0.002, kFork = 0.26, kDeg = M_PI / 180;
  const auto unit = [](double azimuth, double elevation) {
    return Vec3(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                std::sin(elevation));
  };
  const auto add_stem = [&](std::vector<Vec3> axis, double r0, double r1, int parent,
                            double attach_s) {
    std::vector<double> radii;
    const double length = ArcLengthOf(axis, axis.back());
    for (const Vec3& p : axis) radii.push_back(r0 + (r1 - r0) * ArcLengthOf(axis, p) / length);
    plant.scene.tubes.push_back({axis, r0, SemanticClass::kStem, radii});
    plant.stem_axes.push_back(std::move(axis));
    plant.stem_radii.push_back(std::move(radii));
    plant.stem_parent.push_back(parent);
    plant.stem_attach_s.push_back(attach_s);
  };
  const auto straight = [&](const Vec3& from, const Vec3& dir, double length) {
    std::vector<Vec3> axis;
    const int n = int(std::ceil(length / kStep));
    for (int k = 0; k <= n; ++k) axis.push_back(from + length * k / n * dir);
    return axis;
  };
  add_stem(straight(Vec3::Zero(), Vec3::UnitZ(), kFork), 0.0045, 0.0025, -1, 0.0);
  const Vec3 fork(0, 0, kFork);
  for (double azimuth : {60.0, 240.0})
    add_stem(straight(fork, unit(azimuth * kDeg, 65 * kDeg), 0.09), 0.0024, 0.0016, 0, kFork);

  // A petiole: straight for 1.5 cm, then bending down at 8 rad/m; its blade
  // hangs from the tip, 30 degrees below the horizontal.
  const auto add_petiole = [&](int stem, double attach_s, double azimuth, double elevation,
                               double length, double radius) {
    std::vector<Vec3> axis{PointAlong(plant.stem_axes[stem], attach_s)};
    for (double s = kStep; s <= length + 1e-9; s += kStep) {
      const double e = elevation - 8.0 * std::max(0.0, s - 0.015);
      axis.push_back(axis.back() + kStep * unit(azimuth, e));
    }
    plant.scene.tubes.push_back({axis, radius, SemanticClass::kPetiole});
    const Vec3 h = unit(azimuth, 0), blade_dir = unit(azimuth, -30 * kDeg);
    const double blade_r = 0.03;
    plant.scene.discs.push_back({axis.back() + (blade_r - 0.002) * blade_dir,
                                 Vec3(Vec3::UnitZ() * std::cos(30 * kDeg) + h * std::sin(30 * kDeg)),
                                 blade_r, SemanticClass::kLeaf});
    plant.petiole_axes.push_back(std::move(axis));
    plant.petiole_radius.push_back(radius);
    plant.petiole_stem.push_back(stem);
    plant.petiole_attach_s.push_back(attach_s);
  };
  for (int k = 0; k < options.main_petioles; ++k) {
    add_petiole(0, 0.05 + 0.035 * k, 137.5 * k * kDeg, 40 * kDeg, 0.055 + 0.004 * k,
                0.0016 - 0.00008 * k);
    if (k == options.hidden_petiole)
      plant.scene.balls.push_back(
          {PointAlong(plant.petiole_axes.back(), 0.03), 0.007, SemanticClass::kLeaf});
  }
  add_petiole(1, 0.045, 150 * kDeg, 35 * kDeg, 0.04, 0.0011);

  if (options.fruit) {
    plant.fruit_centres.push_back(0.026 * unit(120 * kDeg, 0) + Vec3(0, 0, 0.175));
    plant.fruit_radii.push_back(0.022);
    plant.scene.balls.push_back({plant.fruit_centres.back(), 0.022, SemanticClass::kFruit});
  }
  return plant;
}

SemanticCloud SampleFacing(const Scene& scene, const Vec3& eye, double spacing) {
  SemanticCloud cloud;
  const auto keep = [&](const Vec3& p, const Vec3& normal, uint8_t cls, int tube, int ball) {
    if (normal.dot(eye - p) <= 0 || Hidden(scene, p, tube, ball)) return;
    SemanticPoint pt;
    pt.p = p.cast<float>();
    pt.cls = cls;
    cloud.push_back(pt);
  };
  for (size_t t = 0; t < scene.tubes.size(); ++t) {
    const Tube& tube = scene.tubes[t];
    double carry = 0;  // arc length already covered past the last sample
    for (size_t i = 0; i + 1 < tube.axis.size(); ++i) {
      const double r = SegmentRadius(tube, i);
      const int around = std::max(8, int(std::ceil(2 * M_PI * r / spacing)));
      const Vec3 d = tube.axis[i + 1] - tube.axis[i];
      const double len = d.norm();
      const Vec3 n = d / len;
      const Vec3 u = AnyPerpendicular(n), v = n.cross(u);
      double s = carry;
      for (; s < len; s += spacing) {
        const Vec3 c = tube.axis[i] + s * n;
        for (int k = 0; k < around; ++k) {
          const double a = 2 * M_PI * (k + 0.5 * (int(s / spacing) % 2)) / around;
          const Vec3 normal = std::cos(a) * u + std::sin(a) * v;
          keep(c + r * normal, normal, ToId(tube.cls), int(t), -1);
        }
      }
      carry = s - len;
    }
  }
  for (size_t b = 0; b < scene.balls.size(); ++b) {
    const Ball& ball = scene.balls[b];
    const int rings = std::max(4, int(std::ceil(M_PI * ball.radius / spacing)));
    for (int i = 0; i <= rings; ++i) {
      const double polar = M_PI * i / rings;
      const int around =
          std::max(1, int(std::ceil(2 * M_PI * ball.radius * std::sin(polar) / spacing)));
      for (int k = 0; k < around; ++k) {
        const double a = 2 * M_PI * k / around;
        const Vec3 normal(std::sin(polar) * std::cos(a), std::sin(polar) * std::sin(a),
                          std::cos(polar));
        keep(ball.centre + ball.radius * normal, normal, ToId(ball.cls), -1, int(b));
      }
    }
  }
  // Discs on a square grid; both faces, so the one towards the eye.
  for (const Disc& disc : scene.discs) {
    const Vec3 u = AnyPerpendicular(disc.normal), v = disc.normal.cross(u);
    const int n = int(std::ceil(disc.radius / spacing));
    for (int i = -n; i <= n; ++i)
      for (int k = -n; k <= n; ++k) {
        if (std::hypot(i * spacing, k * spacing) > disc.radius) continue;
        const Vec3 p = disc.centre + i * spacing * u + k * spacing * v;
        const Vec3 facing = disc.normal.dot(eye - p) >= 0 ? disc.normal : Vec3(-disc.normal);
        keep(p, facing, ToId(disc.cls), -1, -1);
      }
  }
  return cloud;
}

SensorFrame RenderFrame(const Scene& scene, const CameraIntrinsics& camera, const Pose& X_WC) {
  SensorFrame frame;
  frame.X_WC = X_WC;
  frame.depth = DepthImage(camera.width, camera.height, 0.0f);
  frame.segmentation = LabelImage(camera.width, camera.height, 0);
  frame.confidence = ConfidenceImage(camera.width, camera.height, 255);
  const Pose X_CW = X_WC.inverse();
  const Eigen::Matrix3d R_WC = X_WC.linear();
  const Vec3 eye = X_WC.translation();
  std::vector<double> zbuf(size_t(camera.width) * camera.height, kInf);

  // Rasterise each primitive over the pixels of its bounding sphere.
  const auto draw = [&](const Vec3& centre, double bound, uint8_t cls, auto hit) {
    const Vec3 c_C = X_CW * centre;
    if (c_C.z() <= bound) return;
    const Eigen::Vector2d px = camera.Project(c_C);
    const double rad = camera.fx * bound / (c_C.z() - bound) + 2;
    const int u0 = std::max(0, int(px.x() - rad)), u1 = std::min(camera.width - 1, int(px.x() + rad));
    const int v0 = std::max(0, int(px.y() - rad)), v1 = std::min(camera.height - 1, int(px.y() + rad));
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        const Vec3 d = R_WC * camera.Ray(u, v);  // unit z in the camera: t is depth
        const double t = hit(eye, d);
        double& z = zbuf[size_t(v) * camera.width + u];
        if (t < z) {
          z = t;
          frame.depth.at(u, v) = float(t);
          frame.segmentation.at(u, v) = cls;
        }
      }
  };
  for (const Capsule& c : Capsules(scene)) {
    const Vec3 mid = 0.5 * (c.a + c.b);
    const double bound = 0.5 * (c.b - c.a).norm() + c.r;
    draw(mid, bound, c.cls, [&](const Vec3& o, const Vec3& d) { return HitCylinder(o, d, c); });
    for (const Vec3& end : {c.a, c.b})
      draw(end, c.r, c.cls, [&](const Vec3& o, const Vec3& d) { return HitSphere(o, d, end, c.r); });
  }
  for (const Ball& b : scene.balls)
    draw(b.centre, b.radius, ToId(b.cls),
         [&](const Vec3& o, const Vec3& d) { return HitSphere(o, d, b.centre, b.radius); });
  for (const Disc& disc : scene.discs)
    draw(disc.centre, disc.radius, ToId(disc.cls),
         [&](const Vec3& o, const Vec3& d) { return HitDisc(o, d, disc); });
  return frame;
}

void AddSensorErrors(const CameraIntrinsics& camera, const SensorErrors& errors, SensorFrame* frame) {
  std::mt19937_64 gen(errors.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  DepthImage& depth = frame->depth;
  const int w = depth.width, h = depth.height;

  // Flying pixels, decided on the exact depth so that one does not seed the next.
  const DepthImage exact = depth;
  const auto behind = [&](int u, int v) {
    const float z = exact.at(u, v);
    return z > 0.0f ? double(z) : errors.background_depth;
  };
  for (int v = 1; v + 1 < h; ++v)
    for (int u = 1; u + 1 < w; ++u) {
      const double z = exact.at(u, v);
      if (!(z > 0.0)) continue;
      double far = z;
      for (const auto& [du, dv] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}})
        far = std::max(far, behind(u + du, v + dv));
      if (far > 1.03 * z && uniform(gen) < errors.flying_pixel_prob)
        depth.at(u, v) = float(z + uniform(gen) * (far - z));
    }
  // Range noise along the ray: depth changes by the range's change over the
  // ray's length per unit depth.
  if (errors.range_sigma > 0)
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        float& z = depth.at(u, v);
        if (z > 0.0f) z += float(errors.range_sigma * normal(gen) / camera.Ray(u, v).norm());
      }
  // Label blobs where `blob_on` is seen.
  const uint8_t on = ToId(errors.blob_on), to = ToId(errors.blob_class);
  std::vector<std::pair<int, int>> candidates;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (frame->segmentation.at(u, v) == on) candidates.emplace_back(u, v);
  const int r = errors.blob_radius_px;
  for (int k = 0; k < errors.label_blobs && !candidates.empty(); ++k) {
    const auto [cu, cv] = candidates[size_t(uniform(gen) * double(candidates.size())) % candidates.size()];
    for (int v = std::max(0, cv - r); v <= std::min(h - 1, cv + r); ++v)
      for (int u = std::max(0, cu - r); u <= std::min(w - 1, cu + r); ++u)
        if ((u - cu) * (u - cu) + (v - cv) * (v - cv) <= r * r && frame->segmentation.at(u, v) == on)
          frame->segmentation.at(u, v) = to;
  }
}

CameraIntrinsics VgaCamera() {
  CameraIntrinsics camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = camera.fy = 570;
  camera.cx = 319.5;
  camera.cy = 239.5;
  return camera;
}

DriftingScan MakeDriftingArc(const Scene& scene, const Vec3& target) {
  constexpr double kDeg = M_PI / 180.0;
  DriftingScan s;
  s.stream.camera = VgaCamera();
  for (int k = 0; k < 7; ++k) {
    const double a = (-24.0 + 8.0 * k) * kDeg;
    s.truth.push_back(LookAt(target + 0.4 * Vec3(std::sin(a), std::cos(a), 0.1), target));
    SensorFrame frame = RenderFrame(scene, s.stream.camera, s.truth.back());
    Pose drift = Pose::Identity();
    drift.translate(Vec3(0.001 * k, 0.0005 * k, 0));
    drift.rotate(Eigen::AngleAxisd(0.3 * k * kDeg, Vec3(0.2, 1, 0.1).normalized()));
    frame.X_WC = s.truth.back() * drift;
    frame.timestamp = k;
    s.stream.frames.push_back(std::move(frame));
  }
  return s;
}

}  // namespace pb::pipeline::testing
