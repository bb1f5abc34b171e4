// Max-probability fusion on a hashed voxel grid (the grapevine paper's point
// selection merge): one point per voxel; a new observation replaces the
// stored one only when its class probability is higher. The stored point is
// that observation whole: its class, probabilities and secondary flags. A hash map instead
// of pcl::VoxelGrid, which overflows its int32 index beyond ~2 m^3 at 1 mm.
#pragma once

#include <cstdint>
#include <unordered_map>

#include "core/config.h"
#include "core/semantic_cloud.h"

namespace pb::pipeline {

struct FusionParams {
  double voxel_size = 0.001;  // m

  template <class A>
  void Visit(A& a) {
    a("voxel_size", voxel_size, "fusion voxel edge (m)", Range{0.0002, 0.05});
  }
};

class VoxelFusion {
 public:
  explicit VoxelFusion(const FusionParams& params);
  void Add(const SemanticCloud& cloud);
  // The fused cloud, ordered by voxel key (deterministic).
  SemanticCloud Cloud() const;
  size_t size() const { return voxels_.size(); }

 private:
  double inv_size_;
  std::unordered_map<uint64_t, SemanticPoint> voxels_;
};

}  // namespace pb::pipeline
