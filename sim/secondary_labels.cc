#include "sim/secondary_labels.h"

#include <algorithm>

#include "core/classes.h"
#include "core/error.h"

namespace pb::sim {
namespace {

// How far outside a drawn bud or cut face a pixel's point may lie and still
// count: the renderer places a thin structure's point up to ~0.45 mm off its
// surface (renderer.h), and depth is stored in float.
float Tolerance(double radius) { return float(0.1 * radius + 0.0002); }

struct Pending {
  size_t instance;
  SecondaryRegion region;
};

SecondaryRegion Ball(const Vec3& centre, double radius, uint8_t flag) {
  SecondaryRegion r;
  r.centre = centre.cast<float>();
  const float reach = float(radius) + Tolerance(radius);
  r.radius2 = reach * reach;
  r.flag = flag;
  return r;
}

}  // namespace

SecondaryTruth MakeSecondaryTruth(const plants::PlantModel& target) {
  const auto& organs = target.organs;
  SecondaryTruth t;
  t.whole.assign(organs.size() + 1, 0);
  auto instance_of = [&](int id) -> size_t {
    PB_CHECK(id >= 0 && size_t(id) < organs.size(), "organ id out of range");
    return size_t(id) + 1;
  };
  auto organ = [&](int id) -> const plants::Organ& { return organs[size_t(id)]; };

  std::vector<Pending> pending;
  for (const plants::Organ& o : organs) {
    if (o.dry) t.whole[instance_of(o.id)] |= kSecondaryDry;
    if (o.cls == SemanticClass::kNode && o.radius > 0.0) {
      if (o.parent >= 0 && organ(o.parent).dry) t.whole[instance_of(o.id)] |= kSecondaryDry;
      const Vec3 dir =
          o.bud_direction.norm() > 1e-9 ? Vec3(o.bud_direction.normalized()) : Vec3::Zero();
      if (o.basal) {
        // Drawn as a cane-class sphere on the parent cane (sim/scene.cc).
        if (o.parent >= 0)
          pending.push_back({instance_of(o.parent),
                             Ball(o.position + plants::kBasalBudOffsetScale * o.radius * dir, o.radius,
                                  kSecondaryBud)});
      } else if (dir.norm() > 0) {
        pending.push_back({instance_of(o.id),
                           Ball(o.position + plants::kBudOffsetScale * o.radius * dir,
                                plants::kBudRadiusScale * o.radius, kSecondaryBud)});
      }
    }
    if (o.wound && o.skeleton.size() >= 2) {
      const Eigen::Vector4d& end = o.skeleton.back();
      const Vec3 before = o.skeleton[o.skeleton.size() - 2].head<3>();
      const Vec3 along = end.head<3>() - before;
      SecondaryRegion cap = Ball(end.head<3>(), end[3], kSecondaryWound);
      if (along.norm() > 1e-12) {
        cap.axis = along.normalized().cast<float>();
        cap.min_along = -Tolerance(end[3]);
      }
      pending.push_back({instance_of(o.id), cap});
    }
  }
  // Grouped by instance for the per-pixel lookup.
  std::stable_sort(pending.begin(), pending.end(),
                   [](const Pending& a, const Pending& b) { return a.instance < b.instance; });
  t.first.assign(t.whole.size() + 1, 0);
  for (const Pending& p : pending) ++t.first[p.instance + 1];
  for (size_t i = 1; i < t.first.size(); ++i) t.first[i] += t.first[i - 1];
  t.regions.reserve(pending.size());
  for (const Pending& p : pending) t.regions.push_back(p.region);
  return t;
}

void LabelTrueSecondary(const SecondaryTruth& truth, const DepthImage& depth,
                        const InstanceImage& instance, const CameraIntrinsics& camera,
                        const Pose& X_WC, LabelImage* secondary) {
  const int w = camera.width, h = camera.height;
  PB_CHECK(secondary != nullptr, "no output image");
  PB_CHECK(depth.width == w && depth.height == h && instance.width == w && instance.height == h,
           "rendered frame does not match the camera");
  PB_CHECK(truth.first.size() == (truth.whole.empty() ? 0 : truth.whole.size() + 1),
           "malformed secondary truth table");
  secondary->Assign(w, h, 0);
  const size_t num_instances = truth.whole.size();
  if (num_instances == 0) return;
  const Eigen::Matrix3f R = X_WC.linear().cast<float>();
  const Vec3f t = X_WC.translation().cast<float>();
  const float inv_fx = float(1.0 / camera.fx), inv_fy = float(1.0 / camera.fy);
  const float cx = float(camera.cx), cy = float(camera.cy);
  for (int v = 0; v < h; ++v) {
    const uint16_t* irow = instance.data.data() + size_t(v) * w;
    const float* drow = depth.data.data() + size_t(v) * w;
    uint8_t* out = secondary->data.data() + size_t(v) * w;
    for (int u = 0; u < w; ++u) {
      const size_t id = irow[u];
      if (id == 0 || id >= num_instances) continue;
      uint8_t flags = truth.whole[id];
      const uint32_t b = truth.first[id], e = truth.first[id + 1];
      const float z = drow[u];
      if (b < e && z > 0.0f) {
        const Vec3f p = R * Vec3f((float(u) - cx) * inv_fx * z, (float(v) - cy) * inv_fy * z, z) + t;
        for (uint32_t k = b; k < e; ++k) {
          const SecondaryRegion& r = truth.regions[k];
          const Vec3f d = p - r.centre;
          if (d.squaredNorm() <= r.radius2 && d.dot(r.axis) >= r.min_along) flags |= r.flag;
        }
      }
      out[u] = flags;
    }
  }
}

}  // namespace pb::sim
