// The Vid2Cuts vine graph (vid2cuts-grapevine-ar sec. IV-D2 "plant structure"
// and the start of IV-D3 "postprocessing"), its first steps:
//  1. vertices spread uniformly over each class of a labelled cloud, node
//     points seeding vertices of their own so that every node is included;
//  2. edges within a class by distance, an edge a-b refused when a or b
//     already has an edge inside the cylinder around b - a (the paper's
//     criterion against triangles, its fig. 9a), shortest pairs first;
//  3. components bridged to one of the same wood age (stricter angles: a
//     branch keeps its direction) or to an older one (an offshoot leaves
//     laterally), with the paper's fig. 9b angles and angle thresholds that
//     depend on the bridge length (for older wood only the angle between
//     v_a and v_conn: an offshoot may leave its parent at any angle, the
//     paper gives none for v_a against v_b there);
//  4. the minimum spanning tree (Kruskal) of the largest component, rooted
//     at its lowest trunk vertex, as parent pointers and the order from the
//     root;
//  5. the X/H/Y crossing split, the paper's algorithm 1 (vine_crossings.h);
//  6. simplification: the vertices that represent nodes, cut wounds,
//     junctions, branch ends and class changes are kept, and of the others
//     those a Douglas-Peucker pass needs to keep each chain between kept
//     vertices within simplify_tolerance of the full chain ("some
//     non-essential vertices are kept such that the edges adhere more
//     closely to the actual shape"). Simplification only marks vertices
//     (`kept`): the tree keeps every vertex, so later steps still have the
//     points of the whole chain (vine_organs.h fits thickness on them).
//     On wood wider than the spacing the vertices form a ladder that the
//     tree combs into side steps: a side subtree no longer than
//     twig_length (from its junction, along the tree) is a twig, which
//     makes no junction and no branch end (ours).
// The vertex attributes (thickness, bud direction) are the organs' in
// vine_organs.h. Scale is taken as known (our clouds are metric; the paper
// scales by the wire distance).
//
// The paper gives no number for the spacing, distances or angles ("these
// weights and thresholds were determined experimentally"): every default
// below is ours, with its reason.
//
// Where our class table differs from the paper's (stem, two-year-old wood,
// one-year-old wood, node, wire):
//  - wood age by class: cane and node one-year, spur two-year, arm, cordon
//    and trunk older, ranked cane = node < spur < arm < cordon < trunk
//    (closer to the stem = older); "older" bridges go up that rank, so the
//    cordon bridges to the trunk, a cane to its spur or the cordon;
//  - node points are one-year wood for edges and bridges (nodes sit on
//    canes), so a cane and its nodes are one class in steps 2 and 3;
//  - the paper's per-wood-type weights are one pair of thresholds for
//    same-age and one for older bridges;
//  - wire, post and every non-grapevine class are left out;
//  - without a trunk vertex in the largest component the root is its lowest
//    vertex.
#pragma once

#include <cstdint>
#include <vector>

#include "core/classes.h"
#include "core/config.h"
#include "core/semantic_cloud.h"
#include "pipeline/vine_crossings.h"

namespace pb::pipeline {

// Bridge thresholds of one kind of connection. The largest angle allowed
// falls linearly from angle_near (at distance 0) to angle_far (at
// max_distance): the paper's "dynamic angle thresholds based on the distance
// between a and b".
struct VineBridgeParams {
  double max_distance = 0.05;  // m
  double angle_near_deg = 45.0;
  double angle_far_deg = 20.0;

  template <class A>
  void Visit(A& a) {
    a("max_distance", max_distance, "longest bridge between two components (m)", Range{0.0, 0.5});
    a("angle_near_deg", angle_near_deg, "largest fig. 9b angle for a bridge of length 0 (deg)",
      Range{0.0, 180.0});
    a("angle_far_deg", angle_far_deg, "largest fig. 9b angle for a bridge of max_distance (deg)",
      Range{0.0, 180.0});
  }
};

struct VineGraphParams {
  // Spacing of the vertices (m). Ours: 8 mm keeps several vertices across a
  // node interval (5 cm and more) and leaves a 3 cm gap between parallel
  // canes wider than the edge distance below.
  double vertex_spacing = 0.008;
  // Longest edge within a class (m). Ours: twice the spacing, the largest gap
  // between neighbouring vertices that sampling at that spacing leaves.
  double edge_distance = 0.016;
  // Radius of the cylinder around b - a in which an edge of a or b forbids
  // the edge a-b (m). Ours: half the spacing, so a vertex roughly between a
  // and b blocks the long edge, a side branch does not.
  double cylinder_radius = 0.004;
  // Radius over which a segment's local direction at a vertex is taken (m).
  // The paper takes the vector to one neighbour; on a branch wider than the
  // spacing the vertices form a ladder whose neighbours point sideways, so
  // ours averages the segment's vertices within 3 cm (a few spacings, less
  // than a node interval).
  double direction_radius = 0.03;
  // Same wood age: the paper asks for stricter angles, a branch continuing
  // in about the same direction across a gap (occlusion, a missed label).
  // Ours: 5 cm, 45 deg for touching ends down to 20 deg at 5 cm.
  VineBridgeParams same_age{0.05, 45.0, 20.0};
  // Onto older wood: an offshoot leaves laterally, so the angles are wider;
  // it should touch its parent, so the gap is short. Ours: 4 cm, 90 to 60 deg.
  VineBridgeParams to_older{0.04, 90.0, 60.0};
  // Step 5 (defaults in vine_crossings.h).
  VineCrossingParams crossing;
  // Step 6: largest distance of a dropped vertex from the simplified chain
  // (m). Ours: 5 mm. On a cane the vertices zigzag across its visible strip
  // by about its radius (they are centroids of surface patches), which is
  // no shape to follow; a bend departs from its chord by centimetres.
  double simplify_tolerance = 0.005;
  // Longest side subtree (m, along the tree from its junction) that is a
  // twig of the ladder rather than a branch. Ours: 1.2 cm, 1.5 spacings,
  // more than the side steps across a cane's visible strip (a diameter),
  // less than a bud's distance from the cane axis plus a spacing.
  double twig_length = 0.012;
  // Share of a vertex's members flagged as a cut wound for the vertex to
  // represent a wound (step 6 keeps it). Ours: half, a majority vote.
  double wound_share = 0.5;

  template <class A>
  void Visit(A& a) {
    a("vertex_spacing", vertex_spacing, "spacing of graph vertices over the cloud (m)", Range{0.001, 0.1});
    a("edge_distance", edge_distance, "longest edge between two vertices of one class (m)",
      Range{0.001, 0.2});
    a("cylinder_radius", cylinder_radius,
      "radius around b - a in which an edge of a or b forbids the edge a-b (m)", Range{0.0, 0.1});
    a("direction_radius", direction_radius,
      "radius of the segment vertices a local direction is averaged over (m)", Range{0.001, 0.2});
    a("same_age", same_age, "bridges between components of the same wood age");
    a("to_older", to_older, "bridges from a component onto older wood");
    a("crossing", crossing, "algorithm 1: splitting X/H/Y crossings in the spanning tree");
    a("simplify_tolerance", simplify_tolerance,
      "largest distance of a dropped vertex from the simplified chain (m)", Range{0.0, 0.1});
    a("twig_length", twig_length, "longest side subtree that is a twig, not a branch (m)",
      Range{0.0, 0.2});
    a("wound_share", wound_share, "share of wound-flagged members that makes a vertex a wound",
      Range{0.0, 1.0});
  }
  void Validate() const;
};

struct VineVertex {
  Vec3f p;                        // centroid of its member points, world frame
  SemanticClass cls;
  std::vector<uint32_t> members;  // indices into the input cloud
};

struct VineGraph {
  std::vector<VineVertex> vertices;  // by class id, then in seeding order
  // Step 2's edges and step 3's bridges, (lower, higher) vertex index.
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  std::vector<std::pair<uint32_t, uint32_t>> bridges;
  // Connected component of each vertex after bridging (0 = the largest).
  std::vector<int> component;
  int num_components = 0;
  // The spanning tree of component 0: the root (-1 when the graph is
  // empty), each vertex's parent (-1 for the root and outside the tree) and
  // the tree's vertices breadth first from the root.
  // After step 5 vertices a split cut off without a way back are outside
  // the tree too.
  int root = -1;
  std::vector<int> parent;
  std::vector<uint32_t> order;
  CrossingSplits splits;  // step 5
  // Step 6: 1 for the vertices the simplified graph keeps (tree vertices
  // only); a kept vertex's simplified parent is its nearest kept ancestor.
  std::vector<char> kept;
};

// Wood age rank of a grapevine class: 0 one-year (cane, node), 1 spur, 2 arm,
// 3 cordon, 4 trunk; -1 for a class the graph leaves out.
int WoodRank(SemanticClass c);

// Undirected adjacency of the tree (from the parent pointers), neighbours by
// index.
std::vector<std::vector<uint32_t>> TreeAdjacency(const VineGraph& g);
// Sets g->parent and g->order breadth first from g->root over `adj`
// (neighbours by index); vertices not reached get parent -1.
void RootTree(const std::vector<std::vector<uint32_t>>& adj, VineGraph* g);
// Each tree vertex's children, by index.
std::vector<std::vector<uint32_t>> TreeChildren(const VineGraph& g);
// Step 6 on g's tree: `kept` per vertex.
std::vector<char> SimplifyVineTree(const SemanticCloud& cloud, const VineGraph& g,
                                   const VineGraphParams& params);

VineGraph BuildVineGraph(const SemanticCloud& cloud, const VineGraphParams& params);

}  // namespace pb::pipeline
