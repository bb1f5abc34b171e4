// Small order statistics shared by the pipeline stages.
#pragma once

#include <algorithm>
#include <vector>

namespace pb {

// The upper median (the element at size / 2 in sorted order); 0 for none.
inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

}  // namespace pb
