#include "sim/arm/collision_world.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>

#include "core/classes.h"
#include "core/error.h"

namespace pb::sim {
namespace {

constexpr btScalar kHullMargin = 1e-3;  // m; Bullet's hulls need a small margin for GJK

btTransform ToBt(const Pose& X) {
  const Eigen::Matrix3d& R = X.linear();
  const btMatrix3x3 basis(btScalar(R(0, 0)), btScalar(R(0, 1)), btScalar(R(0, 2)), btScalar(R(1, 0)),
                          btScalar(R(1, 1)), btScalar(R(1, 2)), btScalar(R(2, 0)), btScalar(R(2, 1)),
                          btScalar(R(2, 2)));
  const Vec3 t = X.translation();
  return btTransform(basis, btVector3(btScalar(t.x()), btScalar(t.y()), btScalar(t.z())));
}


btVector3 ToBt(const Vec3f& v) { return btVector3(v.x(), v.y(), v.z()); }

// The obstacle's label packed into the object's user index.
int PackLabel(uint8_t cls, uint16_t instance) { return int(cls) | (int(instance) << 8); }

// Keeps the first contact (penetration of the grown query shape) that the
// filter allows.
struct FirstContact : btCollisionWorld::ContactResultCallback {
  const std::vector<uint16_t>* skip = nullptr;  // instances exempt for this shape
  bool hit = false;
  int label = 0;

  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (hit) return false;
    if (!skip || skip->empty()) return true;
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    const uint16_t instance = uint16_t(obj->getUserIndex() >> 8);
    return instance == 0 || std::find(skip->begin(), skip->end(), instance) == skip->end();
  }
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override {
    if (cp.getDistance() >= 0) return 0;
    // The obstacle is whichever object is not the query's.
    const btCollisionObject* obstacle = b->getCollisionObject()->getUserIndex() >= 0 ? b->getCollisionObject()
                                                                                    : a->getCollisionObject();
    hit = true;
    label = obstacle->getUserIndex();
    return 0;
  }
};

// Whether the ball (c, r) meets any workspace ball.
bool InWorkspace(const Workspace& workspace, const Vec3f& c, float r) {
  if (workspace.empty()) return true;
  for (const Eigen::Vector4d& w : workspace)
    if ((c.cast<double>() - w.head<3>()).norm() <= w.w() + r) return true;
  return false;
}

}  // namespace

struct CollisionWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  std::unique_ptr<btCollisionWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;

  void Add(std::unique_ptr<btCollisionShape> shape, const btTransform& X, uint8_t cls, uint16_t instance) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    obj->setWorldTransform(X);
    obj->setUserIndex(PackLabel(cls, instance));
    obj->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
    // Static among static: the broadphase keeps no pairs between them (the
    // ground overlaps everything; thousands of pairs cost seconds to drop).
    world->addCollisionObject(obj.get(), btBroadphaseProxy::StaticFilter,
                              btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    shapes.push_back(std::move(shape));
    objects.push_back(std::move(obj));
  }

  // A capsule between two points (Bullet's capsules run along their y).
  void AddSegment(const Vec3f& a, const Vec3f& b, float radius, uint8_t cls, uint16_t instance) {
    if (radius <= 0.0f) return;
    const Vec3f axis = b - a;
    const float len = axis.norm();
    if (len < 1e-6f) {
      btTransform X = btTransform::getIdentity();
      X.setOrigin(ToBt(a));
      Add(std::make_unique<btSphereShape>(radius), X, cls, instance);
      return;
    }
    const Eigen::Quaternionf q = Eigen::Quaternionf::FromTwoVectors(Vec3f::UnitY(), axis / len);
    btTransform X(btQuaternion(q.x(), q.y(), q.z(), q.w()), ToBt(0.5f * (a + b)));
    Add(std::make_unique<btCapsuleShape>(radius, len), X, cls, instance);
  }
};

CollisionWorld::CollisionWorld(const Scene& scene, const Workspace& workspace) : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.world = std::make_unique<btCollisionWorld>(&im.dispatcher, &im.broadphase, &im.config);
  for (const Tube& t : scene.tubes)
    for (size_t k = 0; k + 1 < t.points.size(); ++k) {
      const Eigen::Vector4f &a = t.points[k], &b = t.points[k + 1];
      const float r = 0.5f * (a.w() + b.w());
      const Vec3f mid = 0.5f * (a.head<3>() + b.head<3>());
      if (InWorkspace(workspace, mid, 0.5f * (b.head<3>() - a.head<3>()).norm() + r))
        im.AddSegment(a.head<3>(), b.head<3>(), r, t.cls, t.instance);
    }
  for (const Sphere& s : scene.spheres)
    if (InWorkspace(workspace, s.center, s.radius)) im.AddSegment(s.center, s.center, s.radius, s.cls, s.instance);
  for (const Mesh& m : scene.meshes) {
    if (m.vertices.empty()) continue;
    Eigen::AlignedBox3f box;
    for (const Vec3f& v : m.vertices) box.extend(v);
    if (!InWorkspace(workspace, box.center(), 0.5f * box.diagonal().norm())) continue;
    // The ground plane (a flat quad) as a plane: cheaper than a hull that
    // every query overlaps.
    const bool flat = std::all_of(m.vertices.begin(), m.vertices.end(),
                                  [&](const Vec3f& v) { return v.z() == m.vertices.front().z(); });
    if (m.cls == ToId(SemanticClass::kGround) && m.vertices.size() == 4 && flat) {
      im.Add(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), m.vertices.front().z()),
             btTransform::getIdentity(), m.cls, m.instance);
      continue;
    }
    auto hull = std::make_unique<btConvexHullShape>();
    for (const Vec3f& v : m.vertices) hull->addPoint(ToBt(v), false);
    hull->recalcLocalAabb();
    hull->setMargin(kHullMargin);
    im.Add(std::move(hull), btTransform::getIdentity(), m.cls, m.instance);
  }
  im.world->updateAabbs();
}

CollisionWorld::~CollisionWorld() {
  for (auto& obj : impl_->objects) impl_->world->removeCollisionObject(obj.get());
}

size_t CollisionWorld::num_objects() const { return impl_->objects.size(); }

CollisionHit CollisionWorld::Check(const std::vector<ArmShape>& shapes, const Pose& X_WB, double clearance,
                                   const std::vector<uint16_t>& slot_instances) const {
  CollisionHit out;
  // The shear first: it is nearest to the plant, so most hits end the check there.
  for (auto it = shapes.rbegin(); it != shapes.rend(); ++it) {
    const ArmShape& s = *it;
    if (s.base) continue;
    // The shape grown by the clearance and tested for contact: Bullet's
    // broadphase looks only at overlapping boxes, so a distance threshold
    // alone would miss obstacles just outside the shape's own box. (A grown
    // box has sharp corners: up to (sqrt(3) - 1) clearance conservative there.)
    std::unique_ptr<btCollisionShape> shape;
    btTransform X = ToBt(X_WB * s.X_BS);
    const btScalar c = btScalar(clearance);
    if (s.kind == ArmShape::Kind::kBox) {
      shape = std::make_unique<btBoxShape>(btVector3(btScalar(s.half_extents.x()) + c,
                                                     btScalar(s.half_extents.y()) + c,
                                                     btScalar(s.half_extents.z()) + c));
    } else {
      shape = std::make_unique<btCapsuleShapeZ>(btScalar(s.radius) + c, btScalar(2 * s.half_length));
    }
    btCollisionObject query;
    query.setCollisionShape(shape.get());
    query.setWorldTransform(X);
    query.setUserIndex(-1);
    FirstContact cb;
    cb.skip = s.jaw ? &slot_instances : nullptr;
    impl_->world->contactTest(&query, cb);
    if (!cb.hit) continue;
    out.hit = true;
    out.cls = uint8_t(cb.label & 0xff);
    out.instance = uint16_t(cb.label >> 8);
    const bool neighbour = out.instance == 0 && IsPlantClass(FromId(out.cls));
    out.name = neighbour ? "neighbour" : std::string(ClassName(FromId(out.cls)));
    return out;
  }
  return out;
}

}  // namespace pb::sim
