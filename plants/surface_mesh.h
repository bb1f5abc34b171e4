// Triangle surfaces of plant organs that are not tubes (pepper leaf blades
// and fruit), and the distance queries that keep them clear of the stems:
// the generator uses them to place leaves and fruit, the tests to check it.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/geometry.h"

namespace pb::plants {

struct SurfaceMesh {
  std::vector<Vec3> vertices;              // world coordinates (m)
  std::vector<Eigen::Vector3i> triangles;  // vertex indices, counter-clockwise seen from the front
  bool empty() const { return triangles.empty(); }
  double Area() const;
};

// Least distance between segments [p0, p1] and [q0, q1].
double SegmentDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

// Least distance between segment [p0, p1] and triangle (a, b, c): zero when
// they intersect.
double SegmentTriangleDistance(const Vec3& p0, const Vec3& p1, const Vec3& a, const Vec3& b,
                               const Vec3& c);

// Least clearance between the mesh and a tube through [x, y, z, r] points:
// the distance from the surface to the tube's axis minus its radius there
// (negative where the mesh cuts into the tube). Bounding boxes skip far
// segment/triangle pairs; +inf when the mesh or the tube is empty.
double MeshTubeClearance(const SurfaceMesh& mesh, const std::vector<Eigen::Vector4d>& skeleton);

}  // namespace pb::plants
