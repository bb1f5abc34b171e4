// The estimated plant graph from the Vid2Cuts vine graph (vine_graph.h): the
// rooted tree cut into branches, each branch an organ the gentle-pruning
// rules (plants/agronomy/cane_pruning.h) read, with its nodes and buds.
//  - Branches: from the root each branch follows its chain; at a junction
//    it continues into the child of the same wood rank (vine_graph.h
//    WoodRank) whose direction, over direction_length, is most aligned
//    with the branch's own, among the children holding at least half the
//    vertices of the largest one (ours: the way on to the rest of the vine
//    is not left for a short aligned side step); the other children start child organs, whose
//    attach_s is where their fitted axis starts, projected on the parent's
//    axis. A branch of the parent's class whose tree (as far as it keeps
//    that wood rank) reaches less than min_branch_length beyond the
//    parent's surface is part of the parent (vertices on a branch wider
//    than the spacing form a ladder, and the tree combs it into short side
//    branches), as is a branch of one vertex; branches of another class
//    growing from it are the parent's children.
//    At the head (the root organ's end) the branches leaving the head's
//    first branch within head_fork_distance of the root's surface are the
//    root's children (ours: they fork from the head).
//  - The head (ours: the paper does not define it): the root's branch ends
//    at the first vertex of its chain where the branches leaving it hold at
//    at least half of the vertices off the chain, because that is where the
//    trunk's wood splits; the chain beyond (knot wood winding through the
//    head, up to 8 cm of it on rendered vines) is part of the root's organ
//    but not its axis, and the branches leaving it are the root's. The
//    root's fitted axis ends at its first point at the height of that
//    vertex (ours: the trunk is trained upright, and above that height the
//    tube's slices wind through the knot of the branches leaving the head,
//    which moved the head, where the rules measure sides from, by up to
//    4 cm along x on rendered vines).
//  - Two-year wood hanging on two-year wood hangs on the nearest older
//    ancestor instead (ours: a shoot grows from a bud of older wood, so two
//    two-year branches rose together from the older wood and the tree hung
//    one on the other where their points merge; the two-year wood of a
//    field_cane_pruned vine rises about 17 cm together from the head to
//    the wire, more than head_fork_distance).
//  - Class: the majority of the branch's member points among trunk,
//    cordon, arm, spur and cane (node points count as cane: nodes sit on
//    canes). wood_age: cane 1, spur 2 (Vid2Cuts' two-year-old wood), arm,
//    cordon and trunk 3 ("older"; the rules' AgeOf gives an unknown age the
//    same). The root's branch is the root organ (parent -1, normally the
//    trunk from its bottom up to the head).
//  - Axis: FitTube on the branch's member points (its whole tree of its
//    rank first, then without the side branches that became organs; bud
//    points left out: a bud sticks out of the tube) from its simplified chain
//    (VineGraph::kept vertices and its ends); the chain itself (radius from
//    the points' distance to it) where the fit fails. A child's axis starts
//    on its parent's axis (StartAxisAt). diameter: canes the mean over the
//    rules' basal thickness_span (EstimateThickness, as the organ graph
//    does); other wood twice the median radius.
//  - Nodes: node-class tree vertices connected by graph or tree edges form
//    one node each (at least node_min_points points), on the cane holding
//    most of its vertices (else the nearest cane axis); attach_s is the
//    projection of its points' centroid; position the cane's axis point
//    there (as the true graph and the organ graph place nodes: the visible
//    points' centroid leans towards the cameras and the bud); nodes of one
//    cane closer than node_merge_distance along it are one node.
//  - Basal buds: bud-flagged (kSecondaryBud) points of a cane that are not
//    node class, within basal_bud_span beyond the parent's surface (the
//    parent's radius from the attach point), grouped by gaps of
//    node_merge_distance along the cane: one node with basal = true each.
//  - Bud direction: every bud-flagged point of a cane goes to its nearest
//    node within bud_radius; the direction is from the axis point at
//    attach_s to their centroid, perpendicular to the axis, unit; zero when
//    the node has none.
//  - dry: at least dry_share of the organ's member points flagged dry.
//  - broken (canes): a snapped cane hangs down from its break, so within its
//    last broken_tip_length the axis turns by more than broken_angle_deg
//    between the chords of broken_window before and after some point; a
//    tip drooping over the wire bends gradually and turns less over one
//    window.
//  - Cut wounds are no PlantGraph field: the vine graph keeps their
//    vertices (vine_graph.h step 6), the organs do not carry them.
// Organs: wood breadth first from the root (parents before children), then
// nodes by cane and attach_s; organ id = index; children linked. Regions are
// left to the caller (agronomy::CaneSides).
//
// Every default below is ours (the paper gives no numbers), with its reason.
#pragma once

#include "core/config.h"
#include "core/semantic_cloud.h"
#include "pipeline/vine_graph.h"
#include "plants/agronomy/plant_graph.h"

namespace pb::pipeline {

struct VineOrganParams {
  // Length over which a branch's and a child's direction are compared at a
  // junction (m). Ours: 3 cm, a few vertex spacings, less than a node
  // interval.
  double direction_length = 0.03;
  // Ours: 2 cm; a ladder's side branch stays within the parent's surface,
  // a short renewal spur reaches farther.
  double min_branch_length = 0.02;
  // A branch leaving a child of the root that starts at the root's end (the
  // trunk's head; within this plus the root's radius of it) within this
  // beyond the root's surface there forks from
  // the head: its parent is the root. Ours: 3 cm. At the head (a knot of
  // old wood) the two-year wood, arms and canes all leave the trunk, and the
  // tree hangs all but one of them on the first centimetres of that one (on
  // a rendered field_cane_pruned vine up to 5 cm along it, with a 2.5 cm
  // trunk radius).
  double head_fork_distance = 0.03;
  // Tube fit slices and cane thickness segments: the organ graph's values
  // (4 mm slices; the grapevine paper's 20 segments).
  double slice_length = 0.004;
  int thickness_segments = 20;
  // Fewest points of a node. Ours: 5, a few millimetres of bud surface.
  int node_min_points = 5;
  // Ours: 1 cm, as the organ graph (node intervals are 5 cm and more).
  double node_merge_distance = 0.01;
  // Ours: 1.5 cm, a bud sits within a cane radius or two of its node.
  double bud_radius = 0.015;
  // Ours: 2.5 cm beyond the parent's surface; the basal buds sit within
  // about 1 cm of the cane's base, the first count node farther.
  double basal_bud_span = 0.025;
  // Ours: half, a majority vote.
  double dry_share = 0.5;
  // Ours: 60 deg within the last 10 cm over 2 cm chords; a snapped piece
  // hangs at about 70-110 deg to the cane and is 4-9 cm long.
  double broken_angle_deg = 60.0;
  double broken_tip_length = 0.1;
  double broken_window = 0.02;

  template <class A>
  void Visit(A& a) {
    a("direction_length", direction_length,
      "length over which directions are compared at a junction (m)", Range{0.001, 0.5});
    a("min_branch_length", min_branch_length,
      "a side branch of its parent's class reaching less than this beyond it is the parent's (m)",
      Range{0.0, 0.5});
    a("head_fork_distance", head_fork_distance,
      "a branch leaving the head's first branch this close beyond the trunk forks from the head (m)",
      Range{0.0, 0.5});
    a("slice_length", slice_length, "tube fit slice length (m)", Range{0.001, 0.05});
    a("thickness_segments", thickness_segments, "segments of a cane's basal thickness", Range{1, 200});
    a("node_min_points", node_min_points, "fewest points of a node", Range{1, 100000});
    a("node_merge_distance", node_merge_distance,
      "nodes of one cane closer than this along it are one node (m)", Range{0.0, 0.1});
    a("bud_radius", bud_radius, "bud points within this of a node are its bud (m)", Range{0.0, 0.1});
    a("basal_bud_span", basal_bud_span, "span beyond the parent's surface holding basal buds (m)",
      Range{0.0, 0.2});
    a("dry_share", dry_share, "share of dry-flagged points that makes an organ dry", Range{0.0, 1.0});
    a("broken_angle_deg", broken_angle_deg, "turn of a cane's tip that marks it broken (deg)",
      Range{0.0, 180.0});
    a("broken_tip_length", broken_tip_length, "tip length searched for a break (m)", Range{0.0, 2.0});
    a("broken_window", broken_window, "chord length either side of a break (m)", Range{0.001, 0.5});
  }
  void Validate() const;
};

// `thickness_span` is the rules' basal span (rules.thickness_span) over which
// a cane's diameter is averaged.
agronomy::PlantGraph VineGraphToPlantGraph(const SemanticCloud& cloud, const VineGraph& graph,
                                           const VineOrganParams& params, double thickness_span);

}  // namespace pb::pipeline
