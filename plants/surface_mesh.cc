#include "plants/surface_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pb::plants {
namespace {

// Closest point to p on triangle (a, b, c), by the Voronoi regions of its
// vertices, edges and face (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 ClosestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct Box {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -Vec3::Constant(std::numeric_limits<double>::infinity());
  void Add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Distance between boxes (0 when they overlap).
  double Gap(const Box& o) const {
    const Vec3 d = (o.lo - hi).cwiseMax(lo - o.hi).cwiseMax(0.0);
    return d.norm();
  }
};

}  // namespace

double SegmentDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a < 1e-18 && e < 1e-18) return r.norm();
  if (a < 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e < 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-18 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p0 + s * d1 - (q0 + t * d2)).norm();
}

double SurfaceMesh::Area() const {
  double area = 0;
  for (const auto& t : triangles)
    area += 0.5 * (vertices[size_t(t[1])] - vertices[size_t(t[0])])
                      .cross(vertices[size_t(t[2])] - vertices[size_t(t[0])])
                      .norm();
  return area;
}

double SegmentTriangleDistance(const Vec3& p0, const Vec3& p1, const Vec3& a, const Vec3& b,
                               const Vec3& c) {
  // Crossing the triangle's plane inside the triangle: they intersect.
  const Vec3 n = (b - a).cross(c - a);
  const double h0 = n.dot(p0 - a), h1 = n.dot(p1 - a);
  if (n.squaredNorm() > 0 && ((h0 <= 0 && h1 >= 0) || (h0 >= 0 && h1 <= 0)) && h0 != h1) {
    const Vec3 x = p0 + (h0 / (h0 - h1)) * (p1 - p0);
    if ((ClosestOnTriangle(x, a, b, c) - x).squaredNorm() < 1e-24) return 0.0;
  }
  // Otherwise the least distance is from an end of the segment to the face,
  // or between the segment and an edge.
  double d = std::min((ClosestOnTriangle(p0, a, b, c) - p0).norm(), (ClosestOnTriangle(p1, a, b, c) - p1).norm());
  d = std::min(d, SegmentDistance(p0, p1, a, b));
  d = std::min(d, SegmentDistance(p0, p1, b, c));
  d = std::min(d, SegmentDistance(p0, p1, c, a));
  return d;
}

double MeshTubeClearance(const SurfaceMesh& mesh, const std::vector<Eigen::Vector4d>& skeleton) {
  double best = std::numeric_limits<double>::infinity();
  if (mesh.empty() || skeleton.size() < 2) return best;
  Box mesh_box;
  for (const Vec3& v : mesh.vertices) mesh_box.Add(v);
  std::vector<Box> tri_boxes(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) tri_boxes[t].Add(mesh.vertices[size_t(mesh.triangles[t][k])]);
  for (size_t i = 0; i + 1 < skeleton.size(); ++i) {
    const Vec3 p0 = skeleton[i].head<3>(), p1 = skeleton[i + 1].head<3>();
    const double r = std::max(skeleton[i][3], skeleton[i + 1][3]);
    Box seg;
    seg.Add(p0);
    seg.Add(p1);
    // A pair farther apart than the best clearance so far (plus the radius) cannot improve it.
    if (seg.Gap(mesh_box) - r >= best) continue;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (seg.Gap(tri_boxes[t]) - r >= best) continue;
      const auto& tri = mesh.triangles[t];
      const Vec3 &a = mesh.vertices[size_t(tri[0])], &b = mesh.vertices[size_t(tri[1])],
                 &c = mesh.vertices[size_t(tri[2])];
      // The radius at the closest point lies between the two end radii; the
      // larger one is the conservative choice for a clearance.
      best = std::min(best, SegmentTriangleDistance(p0, p1, a, b, c) - r);
    }
  }
  return best;
}

}  // namespace pb::plants
