// The grapevine paper's plant graph (VINUM, grapevine-winter-pruning-2d-3d
// sec. 2.4-2.6), built from its instances as written:
//  - one organ per instance (HDBSCAN's clusters; no splitting of branching
//    or crossing instances, no merging of pieces: that is our stack's);
//  - parents by its table 3: cordon -> arm, spur, cane; arm -> spur, cane;
//    spur -> cane; cane -> node. A child belongs to the parent organ with
//    the most of its points within 1 mm, if that is enough of them (the
//    paper: "the percentage of points of the child organ that are closer
//    than 1 mm to the parent organ"; it gives no percentage);
//  - nodes: the node clusters of each cane (clustering.h), at their centres;
//  - cane thickness: the 20-segment lateral-edge measure (lateral_thickness.h)
//    over the whole cane;
//  - pruning regions: a spur or an arm with its canes, the basal cane being
//    the cane closest to the cordon.
// The paper has no trunk class (its network has cordon, arm, spur, cane and
// node): trunk instances are left out and the cordon is the root.
//
// Where the paper is silent, ours: organ axes (needed to place cuts along a
// cane) are traced and tube-fitted as in our stack (branch_tracing.h,
// tube_fit.h), from the end touching the parent.
#pragma once

#include <vector>

#include "core/config.h"
#include "pipeline/clustering.h"
#include "pipeline/lateral_thickness.h"
#include "plants/agronomy/plant_graph.h"

namespace pb::pipeline {

struct VinumGraphParams {
  double attach_distance = 0.001;  // m; the paper's 1 mm
  // Share of a child's points that must lie that close to the parent. The
  // paper gives no percentage; ours. A cane touches its spur only in a ring
  // around its base: on the ideal default vines 3-27 of a cane's 6,000-15,000
  // fused points lie within 1 mm of its spur (0.03-0.25 %), and none where
  // the base is hidden behind another cane. 0.02 % keeps every visible base.
  double attach_min_share = 0.0002;
  double slice_length = 0.004;  // m; skeleton slices (ours)
  LateralThicknessParams thickness;

  template <class A>
  void Visit(A& a) {
    a("attach_distance", attach_distance, "child-to-parent point distance that counts as touching (m)",
      Range{0.0002, 0.05});
    a("attach_min_share", attach_min_share, "share of child points that must touch the parent",
      Range{0.0, 1.0});
    a("slice_length", slice_length, "skeleton slice length along an organ (m)", Range{0.001, 0.05});
    a("thickness", thickness, "the 20-segment lateral-edge cane thickness");
  }
};

// Table 3 of the paper: whether an organ of class `parent` may carry one of
// class `child` (cordon -> arm, spur, cane; arm -> spur, cane; spur -> cane).
bool IsTable3Parent(SemanticClass child, SemanticClass parent);

// Organs are ordered cordon, arm, spur, cane (each by instance id), then
// nodes by cane and attach_s; organ id = index. Organs whose skeleton cannot
// be traced (too few points) are left out.
agronomy::PlantGraph BuildVinumGraph(const std::vector<Instance>& instances,
                                     const VinumGraphParams& params);

}  // namespace pb::pipeline
