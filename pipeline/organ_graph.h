// The estimated plant graph from organ instances: skeletons, thickness,
// parent-child attachment by proximity, nodes ordered along canes, and
// pruning regions (a spur with its canes).
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "pipeline/clustering.h"
#include "pipeline/crossings.h"
#include "pipeline/vine_graph.h"
#include "pipeline/vine_organs.h"
#include "pipeline/vinum_graph.h"
#include "plants/agronomy/plant_graph.h"

namespace pb::pipeline {

// The Vid2Cuts vine graph (graph.vid2cuts.*) and the organs read off it
// (graph.vid2cuts.organs.*).
struct Vid2CutsGraphParams {
  VineGraphParams vine;
  VineOrganParams organs;

  template <class A>
  void Visit(A& a) {
    vine.Visit(a);
    a("organs", organs, "organs, nodes and buds read off the vine graph");
  }
  void Validate() const { vine.Validate(); }
};

struct GraphParams {
  // prunebench: ours (below); vinum: the grapevine paper's (vinum_graph.h,
  // its keys under `vinum`); vid2cuts: the gentle-pruning paper's vine graph
  // (vine_graph.h, its keys under `vid2cuts`), built from the labelled cloud
  // without clustering.
  std::string method = "prunebench";
  double attach_distance = 0.003;  // m; a child point this close to a parent point counts
  // Share of the child's points that must be that close. A cane touches its
  // spur only at its base: about 0.3 % of the points of a 0.5 m cane.
  double attach_min_share = 0.001;
  double slice_length = 0.004;     // m; skeleton slice length along an organ
  int thickness_segments = 20;     // the grapevine paper's 20 segments per cane
  double node_min_points = 10;     // fewest points of a node
  double branch_min_length = 0.03;  // m; shorter side paths of an instance stay with it
  double node_merge_distance = 0.01;  // m; nodes closer than this along a cane are one node
  CrossingParams crossing;            // canes crossing or touching within one instance
  VinumGraphParams vinum;
  Vid2CutsGraphParams vid2cuts;

  template <class A>
  void Visit(A& a) {
    a("method", method,
      "organ graph: prunebench (ours), vinum (the grapevine paper's table 3) or vid2cuts (its vine graph)",
      Choices{"prunebench", "vinum", "vid2cuts"});
    a("attach_distance", attach_distance, "child-to-parent point distance that counts as touching (m)",
      Range{0.0002, 0.05});
    a("attach_min_share", attach_min_share, "share of child points near the parent to attach",
      Range{0.0, 1.0});
    a("slice_length", slice_length, "skeleton slice length (m)", Range{0.001, 0.05});
    a("thickness_segments", thickness_segments, "segments per cane for thickness", Range{1, 200});
    a("node_min_points", node_min_points, "fewest points of a node", Range{1, 100000});
    a("branch_min_length", branch_min_length,
      "side path of an instance (m) long enough to be an organ of its own", Range{0.001, 1.0});
    a("node_merge_distance", node_merge_distance,
      "nodes of one cane closer than this along it (m) are one node", Range{0.0, 0.1});
    a("crossing", crossing, "canes crossing or touching within one instance");
    a("vinum", vinum, "vinum: the grapevine paper's graph and thickness");
    a("vid2cuts", vid2cuts, "vid2cuts: the gentle-pruning paper's vine graph");
  }
};

// `thickness_span` is the rules' basal span over which cane thickness is averaged.
// Organs are ordered trunk, cordon, arm, spur, cane (each by instance id; an
// instance that branches gives one organ per branch), then nodes by cane and
// attach_s; organ id = index. Instances of other classes are ignored.
agronomy::PlantGraph BuildOrganGraph(const std::vector<Instance>& instances,
                                     const GraphParams& params, double thickness_span);

}  // namespace pb::pipeline
