#include "pipeline/neighbors.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>

namespace pb::pipeline {

PointGrid::PointGrid(const std::vector<Vec3f>& points, double cell)
    : points_(&points), cell_(cell), inv_cell_(1.0 / cell) {
  PB_CHECK(cell > 0, "grid cell must be positive");
  std::vector<std::pair<uint64_t, uint32_t>> keyed;
  keyed.reserve(points.size());
  for (uint32_t i = 0; i < points.size(); ++i) {
    int64_t x, y, z;
    CellOf(points[i], inv_cell_, &x, &y, &z);
    if (!CellInRange(x, y, z)) continue;
    keyed.emplace_back(PackCell(x, y, z), i);
  }
  std::sort(keyed.begin(), keyed.end());
  order_.resize(keyed.size());
  cell_begin_.reserve(keyed.size() / 4 + 2);
  for (size_t k = 0; k < keyed.size(); ++k) {
    order_[k] = keyed[k].second;
    if (k == 0 || keyed[k].first != keyed[k - 1].first) {
      cell_begin_.push_back(uint32_t(k));
      cell_key_.push_back(keyed[k].first);
    }
  }
  cell_begin_.push_back(uint32_t(keyed.size()));
  index_.Reset(cell_key_.size());
  bool inserted = false;
  for (uint32_t c = 0; c < cell_key_.size(); ++c) index_.Insert(cell_key_[c], c, &inserted);
  cell_of_point_.assign(points.size(), kNoCell);
  for (uint32_t c = 0; c + 1 < cell_begin_.size(); ++c)
    for (uint32_t k = cell_begin_[c]; k < cell_begin_[c + 1]; ++k) cell_of_point_[order_[k]] = c;

  // The neighbourhood table: 27 look-ups per cell, once.
  near_begin_.reserve(cell_key_.size() + 1);
  near_begin_.push_back(0);
  for (uint32_t c = 0; c < cell_key_.size(); ++c) {
    const uint64_t key = cell_key_[c];
    const int64_t cx = int64_t((key >> 42) & kCellMask) - kCellOffset;
    const int64_t cy = int64_t((key >> 21) & kCellMask) - kCellOffset;
    const int64_t cz = int64_t(key & kCellMask) - kCellOffset;
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dz = -1; dz <= 1; ++dz) {
          if (!CellInRange(cx + dx, cy + dy, cz + dz)) continue;
          const uint32_t n = index_.Find(PackCell(cx + dx, cy + dy, cz + dz));
          if (n != CellIndex::kNone) near_.push_back(n);
        }
    near_begin_.push_back(uint32_t(near_.size()));
  }
}

void Geodesic(const PointGrid& grid, const std::vector<std::vector<uint32_t>>& sources,
              std::vector<double>* dist, std::vector<int>* owner) {
  dist->assign(grid.num_points(), std::numeric_limits<double>::infinity());
  owner->assign(grid.num_points(), -1);
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (size_t g = 0; g < sources.size(); ++g)
    for (uint32_t i : sources[g]) {
      (*dist)[i] = 0.0;
      (*owner)[i] = int(g);
      queue.emplace(0.0, i);
    }
  const double radius = grid.cell_size();
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > (*dist)[i]) continue;
    grid.ForEachNeighborOf(
        i, radius,
        [&](uint32_t j, float d2) {
          const double nd = d + std::sqrt(double(d2));
          if (nd < (*dist)[j]) {
            (*dist)[j] = nd;
            (*owner)[j] = (*owner)[i];
            queue.emplace(nd, j);
          }
        },
        [](uint32_t) { return false; });
  }
}

}  // namespace pb::pipeline
