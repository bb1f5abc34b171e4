// A tubular organ's skeleton as an arc-length axis and its radii, for the
// generator tests.
#pragma once

#include <vector>

#include "core/polyline.h"
#include "plants/plant_model.h"

namespace pb::plants::testing {

inline Polyline Axis(const Organ& o) {
  std::vector<Vec3> p;
  for (const auto& q : o.skeleton) p.push_back(q.head<3>());
  return Polyline(std::move(p));
}

inline std::vector<double> Radii(const Organ& o) {
  std::vector<double> r;
  for (const auto& q : o.skeleton) r.push_back(q[3]);
  return r;
}

}  // namespace pb::plants::testing
