// Union-find over point indices, shared by the clusterings.
#pragma once

#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace pb::pipeline {

// Union-find with path halving; the smaller index becomes the root so that
// labels do not depend on the order pairs are visited.
struct DisjointSets {
  std::vector<uint32_t> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t Find(uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  // Joins the sets of a and b; false when they were one set already.
  bool Union(uint32_t a, uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return false;
    if (a < b) std::swap(a, b);
    parent[a] = b;
    return true;
  }
};

}  // namespace pb::pipeline
