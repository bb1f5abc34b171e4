// The Vid2Cuts crossing split (vid2cuts-grapevine-ar sec. IV-D3, algorithm 1
// "Split Crossing Branches", fig. 10) on the vine graph's spanning tree:
// where the points of two crossing canes merged, the tree joins them by
// edges that no branch has.
//  - X: a degree-4 vertex keeps its best-aligned pair of edges (the branch
//    running straight through), loses the other two, and their far ends are
//    joined (the other branch passes beside it);
//  - H: a degree-3 vertex with one straight pair (~pi) and the third edge
//    (the rung) at ~pi/2 to both, and another degree-3 vertex at most
//    h_search_dist = 3 steps along the rung: the rung between them goes;
//  - Y: a degree-3 vertex with two edges closer than pi/2 (branches parting),
//    and another degree-3 vertex at most y_search_dist = 7 steps along the
//    third edge (the merged stretch): the edge of the second vertex that
//    best continues one of the parting edges, and that parting edge, are
//    removed and their far ends joined (one branch bypasses the merge).
// Applied only to a tree with >= 4 degree-1 vertices (the paper's Require),
// one split at a time (degree-4 vertices first, then degree-3, each by
// index), until none is left or max_splits.
//
// Ours where the paper is silent:
//  - crossings are looked for on one-year wood only (cane and node
//    vertices): canes are what cross and merge (the paper's fig. 10), and on
//    wood wider than the spacing (trunk, cordon, two-year wood) the vertices
//    form a ladder whose many junctions the tree makes are no crossings;
//  - an edge's direction at a vertex is not the single edge (vertices on a
//    branch wider than the spacing zigzag) but the vector to the vertex
//    direction_steps along the branch (stopping at a junction or an end);
//  - H and Y ask the second vertex for the mirrored shape (an H's second
//    vertex is an H whose rung leads back; a Y's second vertex has its two
//    other edges closer than pi/2 too), and a Y's bypass must be straight
//    (~pi): a side branch leaving its parent a few steps from another one
//    is not a crossing;
//  - a split cuts the tree into pieces. A piece without the root re-attaches
//    through the shortest edge or bridge of the graph (BuildVineGraph's,
//    same component) that no split removed and that touches no vertex a
//    split changed, Kruskal-style; a piece without one leaves the tree
//    (parent -1, not in `order`). Parent pointers and the order are then
//    re-derived from the root.
#pragma once

#include "core/config.h"

namespace pb::pipeline {

struct VineGraph;

struct VineCrossingParams {
  bool enabled = true;
  // The paper's Require: fewer branch ends than this and nothing is split.
  int min_leaves = 4;
  int h_search_dist = 3;  // steps; the paper's
  int y_search_dist = 7;  // steps; the paper's
  // "~pi": an angle within this of 180 deg. Ours: 30 deg, a cane bends less
  // than that over the few centimetres of direction_steps, and vertices on
  // its surface scatter the direction by about half of it.
  double straight_tolerance_deg = 30.0;
  // "~pi/2": within this of 90 deg. Ours: 30 deg, the same scatter; a rung
  // leaves each cane between 60 and 120 deg.
  double right_tolerance_deg = 30.0;
  // Steps along the tree over which an edge's direction is taken. Ours: 2
  // (about 16 mm at the 8 mm spacing), shorter than the H search.
  int direction_steps = 2;
  // Guard against splits that undo each other. Ours: far more than a vine
  // has crossings.
  int max_splits = 200;

  template <class A>
  void Visit(A& a) {
    a("enabled", enabled, "split X/H/Y crossings in the spanning tree (algorithm 1)");
    a("min_leaves", min_leaves, "fewest degree-1 vertices of a tree that gets split", Range{0, 1e6});
    a("h_search_dist", h_search_dist, "steps along an H's rung to the second vertex", Range{1, 100});
    a("y_search_dist", y_search_dist, "steps along a Y's merged stretch to the second vertex",
      Range{1, 100});
    a("straight_tolerance_deg", straight_tolerance_deg, "an angle within this of 180 deg is ~pi (deg)",
      Range{0.0, 90.0});
    a("right_tolerance_deg", right_tolerance_deg, "an angle within this of 90 deg is ~pi/2 (deg)",
      Range{0.0, 90.0});
    a("direction_steps", direction_steps, "steps along the tree an edge's direction is taken over",
      Range{1, 50});
    a("max_splits", max_splits, "most splits per tree (a guard)", Range{0, 1e6});
  }
};

struct CrossingSplits {
  int x = 0, h = 0, y = 0;  // splits of each kind
  int dropped = 0;          // vertices left out of the tree afterwards
};

// Splits the crossings of graph->parent's tree, re-attaches or drops the
// pieces, and re-derives parent and order from graph->root.
CrossingSplits SplitVineCrossings(const VineCrossingParams& params, VineGraph* graph);

}  // namespace pb::pipeline
