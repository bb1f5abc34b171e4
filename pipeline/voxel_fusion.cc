#include "pipeline/voxel_fusion.h"

#include <algorithm>

#include "core/error.h"
#include "pipeline/neighbors.h"

namespace pb::pipeline {

VoxelFusion::VoxelFusion(const FusionParams& params) : inv_size_(1.0 / params.voxel_size) {
  PB_CHECK(params.voxel_size > 0, "voxel size must be positive");
}

void VoxelFusion::Add(const SemanticCloud& cloud) {
  for (const SemanticPoint& pt : cloud) {
    int64_t x, y, z;
    CellOf(pt.p, inv_size_, &x, &y, &z);
    if (!CellInRange(x, y, z)) continue;
    // The stored point is the observation itself, not the voxel centre, so
    // the fused cloud keeps exact surface points; only a strictly more
    // confident observation replaces it (ties keep the first).
    const auto [it, inserted] = voxels_.try_emplace(PackCell(x, y, z), pt);
    if (!inserted && pt.prob > it->second.prob) it->second = pt;
  }
}

SemanticCloud VoxelFusion::Cloud() const {
  std::vector<std::pair<uint64_t, const SemanticPoint*>> keyed;
  keyed.reserve(voxels_.size());
  for (const auto& [key, pt] : voxels_) keyed.emplace_back(key, &pt);
  std::sort(keyed.begin(), keyed.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  SemanticCloud out;
  out.reserve(keyed.size());
  for (const auto& kp : keyed) out.push_back(*kp.second);
  return out;
}

}  // namespace pb::pipeline
