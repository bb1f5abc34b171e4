// Fixed-radius neighbour queries on a hashed grid, and the voxel key packing
// shared with the fusion grid.
//
// Our own structure instead of a PCL kd-tree: every query of the pipeline has
// a fixed radius (cluster tolerance, attachment distance, geodesic graph) and
// the clouds are voxelised, so nearly uniform. A grid whose cell equals the
// radius answers such a query by scanning 27 cells with no tree descent, builds
// in one sort, and keeps PCL's slow-to-compile headers out of the pipeline.
// (HDBSCAN's queries have no fixed radius; hdbscan.cc says why it has a
// k-d tree.)
#pragma once

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "core/geometry.h"

namespace pb::pipeline {

// Integer cell coordinates: 21 bits per axis with an offset of 2^20, so cells
// in [-2^20, 2^20) on each axis (about +-1 km at 1 mm) pack into 64 bits.
inline constexpr int64_t kCellOffset = int64_t{1} << 20;
inline constexpr int64_t kCellMask = (int64_t{1} << 21) - 1;

inline bool CellInRange(int64_t x, int64_t y, int64_t z) {
  return x >= -kCellOffset && x < kCellOffset && y >= -kCellOffset && y < kCellOffset &&
         z >= -kCellOffset && z < kCellOffset;
}

// Packed key of an in-range cell; keys order cells by (x, y, z).
inline uint64_t PackCell(int64_t x, int64_t y, int64_t z) {
  return (uint64_t((x + kCellOffset) & kCellMask) << 42) |
         (uint64_t((y + kCellOffset) & kCellMask) << 21) | uint64_t((z + kCellOffset) & kCellMask);
}

// Cell of a point: floor(p / cell), i.e. floor(p * inv_cell).
inline void CellOf(const Vec3f& p, double inv_cell, int64_t* x, int64_t* y, int64_t* z) {
  *x = int64_t(std::floor(double(p.x()) * inv_cell));
  *y = int64_t(std::floor(double(p.y()) * inv_cell));
  *z = int64_t(std::floor(double(p.z()) * inv_cell));
}

// Cell key -> index, open addressing with linear probing, sized up front
// for at most a given number of keys. A grid query looks up 27 cells; with
// std::unordered_map those look-ups were most of the cost of a nearest-point
// query (registration asks millions of them).
class CellIndex {
 public:
  static constexpr uint32_t kNone = ~uint32_t{0};

  // Empties the index and makes room for `max_keys` keys.
  void Reset(size_t max_keys) {
    size_t capacity = 16;
    while (capacity < 2 * max_keys) capacity *= 2;
    shift_ = 64;
    for (size_t c = capacity; c > 1; c /= 2) --shift_;
    mask_ = capacity - 1;
    slots_.assign(capacity, Slot{kEmpty, kNone});
    size_ = 0;
    max_keys_ = max_keys;
  }
  // The index stored for `key`; if there is none, `value` is stored and
  // returned with inserted = true.
  uint32_t Insert(uint64_t key, uint32_t value, bool* inserted) {
    size_t s = Home(key);
    for (; slots_[s].key != kEmpty; s = (s + 1) & mask_)
      if (slots_[s].key == key) {
        *inserted = false;
        return slots_[s].value;
      }
    PB_CHECK(size_ < max_keys_, "cell index is full");
    slots_[s] = Slot{key, value};
    ++size_;
    *inserted = true;
    return value;
  }
  // The index stored for `key`, or kNone.
  uint32_t Find(uint64_t key) const {
    if (slots_.empty()) return kNone;
    for (size_t s = Home(key);; s = (s + 1) & mask_) {
      if (slots_[s].key == key) return slots_[s].value;
      if (slots_[s].key == kEmpty) return kNone;
    }
  }

 private:
  // PackCell uses 63 bits, so this is never a key.
  static constexpr uint64_t kEmpty = ~uint64_t{0};
  struct Slot {
    uint64_t key;
    uint32_t value;
  };
  size_t Home(uint64_t key) const { return size_t((key * 0x9E3779B97F4A7C15ull) >> shift_) & mask_; }

  std::vector<Slot> slots_;
  size_t mask_ = 0;
  int shift_ = 60;
  size_t size_ = 0;
  size_t max_keys_ = 0;
};

// A grid over a fixed set of points. Queries return indices into that set,
// which must outlive the grid (the grid keeps a pointer to it).
class PointGrid {
 public:
  // `cell` should be the largest query radius (queries scan the 27 cells
  // around the query point). Points outside the key range are left out.
  PointGrid(const std::vector<Vec3f>& points, double cell);

  size_t num_cells() const { return cell_begin_.size() - 1; }
  // Cell index of the grid's own point i (num_cells() if out of range).
  uint32_t CellOfPoint(uint32_t i) const {
    return cell_of_point_[i] == kNoCell ? uint32_t(num_cells()) : cell_of_point_[i];
  }
  double cell_size() const { return cell_; }
  size_t num_points() const { return points_->size(); }

  // Calls f(index, squared distance) for every point within `radius`
  // (radius <= cell size) of q.
  template <class F>
  void ForEachWithin(const Vec3f& q, double radius, F&& f) const {
    PB_CHECK(radius <= cell_ * (1.0 + 1e-9), "query radius exceeds the grid cell");
    int64_t cx, cy, cz;
    CellOf(q, inv_cell_, &cx, &cy, &cz);
    const float r2 = float(radius * radius);
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dz = -1; dz <= 1; ++dz) {
          if (!CellInRange(cx + dx, cy + dy, cz + dz)) continue;
          const uint32_t c = index_.Find(PackCell(cx + dx, cy + dy, cz + dz));
          if (c == CellIndex::kNone) continue;
          for (uint32_t k = cell_begin_[c]; k < cell_begin_[c + 1]; ++k) {
            const uint32_t i = order_[k];
            const float d2 = ((*points_)[i] - q).squaredNorm();
            if (d2 <= r2) f(i, d2);
          }
        }
  }

  // The grid point nearest to q within `radius` (radius <= cell size), or
  // -1; *d2 gets its squared distance. Ties go to the lower index, so the
  // answer does not depend on the scan order. q's own cell is scanned
  // first; a neighbouring cell is skipped when its box lies farther than the
  // best point so far, which on a surface sampled much finer than the
  // radius rules out most of the 26.
  int Nearest(const Vec3f& q, double radius, float* d2_out) const {
    PB_CHECK(radius <= cell_ * (1.0 + 1e-9), "query radius exceeds the grid cell");
    int64_t c[3];
    CellOf(q, inv_cell_, &c[0], &c[1], &c[2]);
    // Distance from q to its cell's lower and upper face, per axis.
    float below[3], above[3];
    for (int a = 0; a < 3; ++a) {
      below[a] = float(double(q[a]) - double(c[a]) * cell_);
      above[a] = float(cell_) - below[a];
    }
    int best = -1;
    float best_d2 = float(radius * radius);
    auto scan = [&](int64_t x, int64_t y, int64_t z) {
      if (!CellInRange(x, y, z)) return;
      const uint32_t cell = index_.Find(PackCell(x, y, z));
      if (cell == CellIndex::kNone) return;
      for (uint32_t k = cell_begin_[cell]; k < cell_begin_[cell + 1]; ++k) {
        const uint32_t i = order_[k];
        const float d2 = ((*points_)[i] - q).squaredNorm();
        if (d2 < best_d2 || (d2 == best_d2 && (best < 0 || int(i) < best))) best = int(i), best_d2 = d2;
      }
    };
    scan(c[0], c[1], c[2]);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int d[3] = {dx, dy, dz};
          float box2 = 0;
          for (int a = 0; a < 3; ++a) {
            const float gap = d[a] < 0 ? below[a] : d[a] > 0 ? above[a] : 0.0f;
            box2 += gap * gap;
          }
          if (box2 > best_d2) continue;
          scan(c[0] + dx, c[1] + dy, c[2] + dz);
        }
    *d2_out = best < 0 ? 0.0f : best_d2;
    return best;
  }

  // Calls f(j, squared distance) for every point j != i within `radius`
  // (radius <= cell size) of the grid's own point i, using the cell
  // neighbourhood table (no hash look-ups).
  // `skip_cell(c)` may rule out whole cells cheaply.
  template <class F, class Skip>
  void ForEachNeighborOf(uint32_t i, double radius, F&& f, Skip&& skip_cell) const {
    PB_CHECK(radius <= cell_ * (1.0 + 1e-9), "query radius exceeds the grid cell");
    const uint32_t c = cell_of_point_[i];
    if (c == kNoCell) return;
    const float r2 = float(radius * radius);
    const Vec3f& p = (*points_)[i];
    for (uint32_t k = near_begin_[c]; k < near_begin_[c + 1]; ++k) {
      const uint32_t n = near_[k];
      if (skip_cell(n)) continue;
      for (uint32_t b = cell_begin_[n]; b < cell_begin_[n + 1]; ++b) {
        const uint32_t j = order_[b];
        if (j == i) continue;
        const float d2 = ((*points_)[j] - p).squaredNorm();
        if (d2 <= r2) f(j, d2);
      }
    }
  }

  // Calls f(i, j, squared distance) once for every unordered pair of grid
  // points within `radius` (radius <= cell size): each cell is paired with
  // itself and with the neighbours that follow it in key order.
  template <class F>
  void ForEachUniquePairWithin(double radius, F&& f) const {
    PB_CHECK(radius <= cell_ * (1.0 + 1e-9), "query radius exceeds the grid cell");
    const float r2 = float(radius * radius);
    for (uint32_t c = 0; c + 1 < cell_begin_.size(); ++c)
      for (uint32_t k = near_begin_[c]; k < near_begin_[c + 1]; ++k) {
        const uint32_t n = near_[k];
        if (n < c) continue;
        for (uint32_t a = cell_begin_[c]; a < cell_begin_[c + 1]; ++a) {
          const uint32_t i = order_[a];
          const Vec3f& p = (*points_)[i];
          for (uint32_t b = (n == c ? a + 1 : cell_begin_[n]); b < cell_begin_[n + 1]; ++b) {
            const uint32_t j = order_[b];
            const float d2 = ((*points_)[j] - p).squaredNorm();
            if (d2 <= r2) f(i, j, d2);
          }
        }
      }
  }

 private:
  static constexpr uint32_t kNoCell = ~uint32_t{0};

  const std::vector<Vec3f>* points_;
  double cell_;
  double inv_cell_;
  std::vector<uint32_t> order_;       // point indices sorted by cell key
  std::vector<uint32_t> cell_begin_;  // cell c holds order_[cell_begin_[c] .. cell_begin_[c+1])
  std::vector<uint64_t> cell_key_;    // key of cell c
  CellIndex index_;                   // key -> cell
  std::vector<uint32_t> cell_of_point_;  // cell of each point (kNoCell: out of range)
  // Non-empty cells among the 27 around cell c (c included):
  // near_[near_begin_[c] .. near_begin_[c+1]).
  std::vector<uint32_t> near_begin_;
  std::vector<uint32_t> near_;
};

// Multi-source geodesic distances over the grid's points, along edges
// between points within its cell size (a Dijkstra): each point's distance
// from the nearest source set and that set's index in `sources` (infinity
// and -1 when unreached). Sources are at distance 0 and own themselves.
void Geodesic(const PointGrid& grid, const std::vector<std::vector<uint32_t>>& sources,
              std::vector<double>* dist, std::vector<int>* owner);

}  // namespace pb::pipeline
