// Small order statistics shared by the pipeline stages.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pb {

// The upper median (the element at size / 2 in sorted order); 0 for none.
inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

// Quantile q in [0,1] by linear interpolation between the sorted values;
// NaN when empty.
inline double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = q * double(values.size() - 1);
  const size_t lo = size_t(std::floor(pos));
  const size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (pos - double(lo)) * (values[hi] - values[lo]);
}

}  // namespace pb
