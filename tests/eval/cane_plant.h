// A hand-made plant for the scoring tests: one straight cane 10 cm up the
// z axis (4 mm radius) with spur cuts at the given arc lengths, each valid
// over +-half_interval.
#pragma once

#include <vector>

#include "plants/plant_model.h"

namespace pb::eval::testing {

inline plants::PlantModel VerticalCane(const std::vector<double>& cut_s, double half_interval = 0.005) {
  plants::PlantModel p;
  plants::Organ cane;
  cane.id = 0;
  cane.cls = SemanticClass::kCane;
  for (int i = 0; i <= 10; ++i) cane.skeleton.push_back({0, 0, 0.01 * i, 0.004});
  p.organs.push_back(cane);
  for (size_t k = 0; k < cut_s.size(); ++k) {
    agronomy::Cut c;
    c.id = int(k);
    c.organ = 0;
    c.type = agronomy::CutType::kSpur;
    c.s = cut_s[k];
    c.position = {0, 0, c.s};
    c.valid_s0 = c.s - half_interval;
    c.valid_s1 = c.s + half_interval;
    p.cuts.push_back(c);
  }
  return p;
}

}  // namespace pb::eval::testing
