// Where a point lies relative to a tubular organ: its skeleton as an
// arc-length axis with radii. Scoring (is a cut inside the valid interval?)
// and reachability (which branch does the shear close on?) both ask it.
#pragma once

#include <vector>

#include "core/polyline.h"
#include "plants/plant_model.h"

namespace pb::plants {

struct OrganProjection {
  double s = 0.0;         // arc length of the nearest axis point (m)
  double distance = 0.0;  // from the axis (m)
  double radius = 0.0;    // the organ's radius there (m)
};

// `organ` needs a skeleton of at least two points.
inline OrganProjection ProjectOntoOrgan(const Organ& organ, const Vec3& p) {
  std::vector<Vec3> pts;
  std::vector<double> radius;
  for (const auto& q : organ.skeleton) {
    pts.emplace_back(q.head<3>());
    radius.push_back(q.w());
  }
  const Polyline axis(std::move(pts));
  OrganProjection out;
  out.s = axis.Project(p, &out.distance);
  out.radius = axis.Interpolate(radius, out.s);
  return out;
}

}  // namespace pb::plants
