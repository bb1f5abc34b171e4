#include "pipeline/organ_graph.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>

#include "core/stats.h"
#include "pipeline/branch_tracing.h"
#include "pipeline/cane_nodes.h"
#include "pipeline/neighbors.h"
#include "pipeline/tube_fit.h"

namespace pb::pipeline {
namespace {

using agronomy::GraphOrgan;
using agronomy::GraphRegion;
using agronomy::PlantGraph;

constexpr SemanticClass kWoodOrder[] = {SemanticClass::kTrunk, SemanticClass::kCordon,
                                        SemanticClass::kArm, SemanticClass::kSpur,
                                        SemanticClass::kCane};

// The organ graph of REFERENCE section 1: trunk -> cordon, then VINUM's
// table 3 (cordon -> arm, spur, cane; arm -> spur, cane; spur -> cane).
bool MayAttach(SemanticClass child, SemanticClass parent) {
  return (child == SemanticClass::kCordon && parent == SemanticClass::kTrunk) ||
         IsTable3Parent(child, parent);
}

bool IsWood(SemanticClass c) {
  return std::find(std::begin(kWoodOrder), std::end(kWoodOrder), c) != std::end(kWoodOrder);
}

// Every woody point of every instance, with the organ it ended up in (-1
// until its organ is built), for the parent-contact queries.
struct PointStore {
  std::vector<Vec3f> points;
  std::vector<int> organ;
  std::vector<char> cell_labelled;  // per grid cell: holds a point with an organ

  void Label(const PointGrid& grid, uint32_t i, int organ_id) {
    organ[i] = organ_id;
    const uint32_t c = grid.CellOfPoint(i);
    if (c < cell_labelled.size()) cell_labelled[c] = 1;
  }
};

struct Contact {
  int organ = -1;
  std::vector<uint32_t> points;  // store indices of the child's touching points
};

// The already-built organ of an allowed parent class touching the most of
// the child's points `child` (store indices), if it touches at least
// `min_share` of them. `organ_cls`: the class of each built organ.
Contact BestContact(const PointStore& store, const PointGrid& grid,
                    const std::vector<uint32_t>& child, SemanticClass cls,
                    const std::vector<SemanticClass>& organ_cls, const GraphParams& params) {
  std::map<int, std::vector<uint32_t>> touching;
  std::vector<int> hit;
  for (uint32_t g : child) {
    hit.clear();
    grid.ForEachNeighborOf(
        g, params.attach_distance,
        [&](uint32_t j, float) {
          const int o = store.organ[j];
          if (o >= 0 && MayAttach(cls, organ_cls[o]) &&
              std::find(hit.begin(), hit.end(), o) == hit.end())
            hit.push_back(o);
        },
        [&](uint32_t c) { return !store.cell_labelled[c]; });
    for (int o : hit) touching[o].push_back(g);
  }
  Contact best;
  for (auto& [o, pts] : touching)
    if (pts.size() > best.points.size()) {
      best.organ = o;
      best.points = std::move(pts);
    }
  const double needed = std::max(1.0, params.attach_min_share * double(child.size()));
  if (double(best.points.size()) < needed) return {};
  return best;
}

// The child's points (store indices) within attach_distance of a point of
// organ `parent`: where the child touches it.
std::vector<Vec3> TouchingPoints(const PointStore& store, const PointGrid& grid,
                                 const std::vector<uint32_t>& child, int parent,
                                 const GraphParams& params) {
  std::vector<Vec3> out;
  for (uint32_t g : child) {
    bool touches = false;
    grid.ForEachNeighborOf(
        g, params.attach_distance, [&](uint32_t j, float) { touches |= store.organ[j] == parent; },
        [&](uint32_t c) { return touches || !store.cell_labelled[c]; });
    if (touches) out.push_back(store.points[g].cast<double>());
  }
  return out;
}

// Where a child starts on its parent (the child's axis is then extended from
// its first point to that point on the parent's axis, as organs start on
// their parent's axis, when it is within reach). Sets *attach_s; returns
// how far that moved the start of the axis' arc length (the part prepended
// minus any vertices dropped behind the base).
//  - Leaving the parent's side at a clear angle: the child's axis continued
//    back (a parabola through its first 3 cm, as canes bend upright right
//    after leaving) comes closest to the parent's axis there.
//  - Leaving at a shallow angle (that curve is ill-posed): from the collar of
//    the child's points touching the parent, whose centre (median projection
//    on the parent's axis) sits r_parent * tan(elevation) beyond the base.
//  - Continuing from the parent's end (a spur out of an arm's tip): the
//    collar's centre itself.
double AttachToParent(const GraphOrgan& parent, const std::vector<Vec3>& touching, double slice,
                      Polyline* axis, std::vector<double>* radius, double* attach_s) {
  const Polyline& pa = parent.axis;
  const Vec3 a0 = axis->points().front();
  if (pa.empty()) {
    *attach_s = 0.0;
    return 0.0;
  }
  const Vec3 t = (axis->PointAt(std::min(axis->length(), 0.01)) - a0).normalized();
  double d0;
  const double s0 = pa.Project(a0, &d0);
  const double r0 = pa.Interpolate(parent.radius, s0);
  // p(u) = c0 + c1 u + c2 u^2 through the axis' first 3 cm (u: arc length),
  // a straight line when too few vertices.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();  // rows: c0, c1, c2
  int used = 0;
  for (size_t i = 0; i < axis->points().size() && axis->arc_lengths()[i] <= 0.03; ++i, ++used) {
    const double u = axis->arc_lengths()[i];
    const Eigen::Vector3d m(1.0, u, u * u);
    A += m * m.transpose();
    B += m * axis->points()[i].transpose();
  }
  Eigen::Matrix3d C;
  if (used >= 4) {
    C = A.ldlt().solve(B);
  } else {
    C << a0.transpose(), t.transpose(), Eigen::RowVector3d::Zero();
  }
  const auto curve = [&](double u) { return Vec3(C.row(0) + u * C.row(1) + u * u * C.row(2)); };
  const double reach = 2.0 * r0 + slice;
  double back_u = 0.0, back_d = d0;
  for (double u = -reach / 200; u >= -reach; u -= reach / 200) {
    double d;
    pa.Project(curve(u), &d);
    if (d < back_d) {
      back_d = d;
      back_u = u;
    }
  }
  const Vec3 back_t = Vec3(C.row(1) + 2 * back_u * C.row(2)).normalized();
  const double back_s = pa.Project(curve(back_u));
  const double sin_e0 = back_t.dot(pa.TangentAt(back_s));
  if (std::abs(sin_e0) < std::sin(55.0 * M_PI / 180) && back_d < r0 && back_u > -reach) {
    *attach_s = back_s;
  } else if (!touching.empty()) {
    std::vector<double> s;
    for (const Vec3& p : touching) s.push_back(pa.Project(p));
    const double centre = Median(s);
    const double r = pa.Interpolate(parent.radius, centre);
    const bool at_end = centre < r || centre > pa.length() - r;
    const double sin_e = t.dot(pa.TangentAt(centre));
    const double cos_e = std::max(std::sqrt(std::max(0.0, 1.0 - sin_e * sin_e)), 0.5);  // <= 60 deg
    *attach_s = at_end ? centre : std::clamp(centre - r * sin_e / cos_e, 0.0, pa.length());
  } else {
    *attach_s = s0;
  }
  const Vec3 base = pa.PointAt(*attach_s);
  const double r_parent = pa.Interpolate(parent.radius, *attach_s);
  if ((a0 - base).norm() > 2.0 * r_parent + 2.0 * slice) return 0.0;
  return StartAxisAt(base, axis, radius);
}

// An organ under construction, with what a later refit needs.
struct Draft {
  GraphOrgan organ;
  std::vector<Vec3> touching;          // its points touching its parent
  std::vector<uint32_t> store_points;  // every point of the organ (store indices)
  std::vector<Vec3f> fit_points;       // points its axis and thickness are fitted on
  std::vector<int> fit_hints;          // rough-axis segment per fit point (-1: unknown)
  Polyline rough_axis;
  Polyline fit_axis;                   // the fitted axis, before it is joined to the parent
  int alias = -1;                      // merged into this organ (-1: alive)
};

// Fits the draft's axis, radii, parent attachment and diameter.
void FitDraft(Draft* d, const std::vector<Draft>& drafts, const GraphParams& params,
              double thickness_span) {
  TubeFitOptions tube;
  tube.slice_length = params.slice_length;
  TubeFit fit = FitTube(d->fit_points, d->rough_axis, d->fit_hints, tube);
  GraphOrgan& organ = d->organ;
  if (fit.axis.empty()) {
    organ.axis = fit.axis;
    return;
  }
  // The base is the end at the collar touching the parent (a short piece
  // lying along its parent can come out of the geodesic order reversed).
  if (!d->touching.empty()) {
    Vec3 collar = Vec3::Zero();
    for (const Vec3& p : d->touching) collar += p;
    collar /= double(d->touching.size());
    const auto& pts = fit.axis.points();
    if ((pts.back() - collar).norm() + 1e-4 < (pts.front() - collar).norm()) {
      const double length = fit.axis.length();
      ReverseAxis(&fit.axis, &fit.radius);
      for (AxisCoords& c : fit.coords) c.s = length - c.s;
    }
  }
  d->fit_axis = fit.axis;
  organ.axis = fit.axis;
  organ.radius = fit.radius;
  organ.attach_s = 0.0;
  double shift = 0.0;
  if (organ.parent >= 0)
    shift = AttachToParent(drafts[organ.parent].organ, d->touching, params.slice_length,
                           &organ.axis, &organ.radius, &organ.attach_s);
  organ.diameter = 2.0 * Median(organ.radius);
  if (organ.cls == SemanticClass::kCane) {
    // The rules' thickness: mean diameter over the basal span, from circle
    // fits of the cane points (axis coordinates shifted as the joining to
    // the parent moved the axis' start).
    const double span = std::min(thickness_span, organ.axis.length());
    const ThicknessEstimate est =
        EstimateThickness(fit.coords, -shift, span - shift, params.thickness_segments);
    if (est.diameter > 0) organ.diameter = est.diameter;
  }
}

// Reverses a path (points stay, the axis and hints run the other way).
void Reverse(WoodBranch* b) {
  std::vector<Vec3> pts = b->rough_axis.points();
  std::reverse(pts.begin(), pts.end());
  b->rough_axis = Polyline(pts);
  const int nseg = std::max(int(pts.size()) - 1, 1);
  for (int& h : b->hints) h = std::clamp(nseg - 1 - h, 0, nseg - 1);
}

// Whether an orphan (an organ without a parent: a piece of a spur or cane
// that something in front of it cut off, or its end cap) lies within the
// tube of organ `base`, continued straight beyond its tip by up to 5 cm:
// the 95th percentile of the orphan points' distances from that axis in
// units of the base's radius (the larger of its tip and median radius), or
// a negative value when above 1.5 (plus 2 mm of slack).
double InTubeDistance(const GraphOrgan& base, const std::vector<Vec3f>& orphan_points) {
  constexpr double kReach = 0.05;  // m; longest hidden stretch bridged
  if (base.axis.empty() || orphan_points.empty()) return -1;
  // Continued along the chord of its last 3 cm (steadier than the tip
  // tangent of a short piece).
  const double L = base.axis.length();
  const Vec3 dir = (base.axis.PointAt(L) - base.axis.PointAt(std::max(0.0, L - 0.03))).normalized();
  std::vector<Vec3> ext = base.axis.points();
  ext.push_back(ext.back() + kReach * dir);
  const Polyline axis(ext);
  const size_t step = std::max<size_t>(1, orphan_points.size() / 300);
  std::vector<double> dist;
  for (size_t i = 0; i < orphan_points.size(); i += step) {
    double d;
    axis.Project(orphan_points[i].cast<double>(), &d);
    dist.push_back(d);
  }
  std::sort(dist.begin(), dist.end());
  const double r = std::max(base.radius.back(), Median(base.radius));
  const double far = dist[dist.size() * 19 / 20];
  return far <= 1.5 * r + 0.002 ? far / r : -1;
}

// Every woody instance's points, then (canes) its node points, in instance
// order; `first` of an instance id is the store index of its first point.
PointStore MakeStore(const std::vector<Instance>& instances, std::vector<uint32_t>* first) {
  PointStore store;
  first->assign(instances.size(), 0);
  for (const Instance& inst : instances) {
    (*first)[inst.id] = uint32_t(store.points.size());
    if (!IsWood(inst.cls)) continue;
    store.points.insert(store.points.end(), inst.points.begin(), inst.points.end());
    store.points.insert(store.points.end(), inst.node_points.begin(), inst.node_points.end());
  }
  store.organ.assign(store.points.size(), -1);
  return store;
}

// The organ graph under construction: the point store with its grid and
// the drafts built so far (organ id = draft index).
struct GraphBuild {
  GraphBuild(const std::vector<Instance>& instances, const GraphParams& params,
             double thickness_span)
      : params(params),
        thickness_span(thickness_span),
        store(MakeStore(instances, &offset)),
        grid(store.points, params.attach_distance),
        drafts_of_instance(instances.size()) {
    store.cell_labelled.assign(grid.num_cells(), 0);
  }

  Contact ContactOf(const std::vector<uint32_t>& pts, SemanticClass cls) const {
    return BestContact(store, grid, pts, cls, draft_cls, params);
  }

  const GraphParams& params;
  const double thickness_span;
  std::vector<uint32_t> offset;  // per instance id: store index of its first point
  PointStore store;
  const PointGrid grid;  // over store.points
  std::vector<Draft> drafts;
  std::vector<SemanticClass> draft_cls;  // class of each draft, for the contact queries
  std::vector<std::vector<int>> drafts_of_instance;
};

// The parent of branch `b` of an instance of class `cls` whose root touches
// `contact` (points at store offset `off`); a cane met at a crossing is
// turned to start at its end touching a parent.
int BranchParent(const GraphBuild& g, size_t b, SemanticClass cls, const Contact& contact,
                 uint32_t off, WoodBranch* br) {
  if (b == 0) return contact.organ;
  if (cls == SemanticClass::kCane && br->from_root)
    return contact.organ;  // another cane leaving the same parent
  if (cls == SemanticClass::kCane) {
    // A cane away from the root: its base is the end touching a parent.
    const int end_zone = std::max(1, int(std::round(0.015 / g.params.slice_length)));
    const int nseg = std::max(int(br->rough_axis.points().size()) - 1, 1);
    std::vector<uint32_t> head, tail;
    for (size_t k = 0; k < br->points.size(); ++k) {
      if (br->hints[k] < end_zone) head.push_back(off + br->points[k]);
      if (br->hints[k] >= nseg - end_zone) tail.push_back(off + br->points[k]);
    }
    const Contact at_head = g.ContactOf(head, cls), at_tail = g.ContactOf(tail, cls);
    const bool tail_base =
        at_tail.points.size() > at_head.points.size() ||
        (at_head.organ < 0 && at_tail.organ < 0 &&
         br->rough_axis.points().back().z() < br->rough_axis.points().front().z());
    if (tail_base) Reverse(br);
    return tail_base ? at_tail.organ : at_head.organ;
  }
  std::vector<uint32_t> mine;
  for (uint32_t k : br->points) mine.push_back(off + k);
  const Contact own = g.ContactOf(mine, cls);
  return own.organ >= 0 ? own.organ : contact.organ;
}

// The draft's points: all of the branch for the contact queries; canes are
// fitted on cane points only, as node swellings would inflate the radius.
void SetDraftPoints(const Instance& inst, const std::vector<Vec3f>& wood, uint32_t off,
                    const WoodBranch& br, Draft* d) {
  for (size_t k = 0; k < br.points.size(); ++k) {
    d->store_points.push_back(off + br.points[k]);
    if (br.points[k] < inst.points.size()) {
      d->fit_points.push_back(wood[br.points[k]]);
      d->fit_hints.push_back(br.hints[k]);
    }
  }
  if (d->fit_points.size() < 10) {
    d->fit_points.clear();
    d->fit_hints = br.hints;
    for (uint32_t k : br.points) d->fit_points.push_back(wood[k]);
  }
}

// One organ per branch of the instance (its points traced from where it
// touches its parent), each fitted and its points labelled.
void AddInstanceOrgans(const Instance& inst, GraphBuild* g) {
  const SemanticClass cls = inst.cls;
  const GraphParams& params = g->params;
  std::vector<Vec3f> wood = inst.points;
  wood.insert(wood.end(), inst.node_points.begin(), inst.node_points.end());
  if (wood.empty()) return;
  const uint32_t off = g->offset[inst.id];
  std::vector<uint32_t> all(wood.size());
  for (size_t k = 0; k < wood.size(); ++k) all[k] = off + uint32_t(k);

  // The root end is where the instance touches its parent.
  const Contact contact = g->ContactOf(all, cls);
  std::vector<uint32_t> sources;
  for (uint32_t p : contact.points) sources.push_back(p - off);
  std::vector<WoodBranch> branches =
      TraceBranches(wood, sources, params.slice_length, params.branch_min_length);
  // Canes cross and touch; the root zone (canes leaving the parent
  // together) is two thirds of the shortest branch worth an organ.
  if (cls == SemanticClass::kCane)
    branches = PairCrossings(wood, branches, params.slice_length,
                             2 * params.branch_min_length / 3, params.crossing);

  for (size_t b = 0; b < branches.size(); ++b) {
    WoodBranch& br = branches[b];
    Draft d;
    d.organ.cls = cls;
    d.organ.parent = BranchParent(*g, b, cls, contact, off, &br);
    SetDraftPoints(inst, wood, off, br, &d);
    d.rough_axis = br.rough_axis;
    if (d.organ.parent >= 0)
      d.touching = TouchingPoints(g->store, g->grid, d.store_points, d.organ.parent, params);
    FitDraft(&d, g->drafts, params, g->thickness_span);
    if (d.organ.axis.empty()) continue;
    d.organ.id = int(g->drafts.size());
    for (uint32_t p : d.store_points) g->store.Label(g->grid, p, d.organ.id);
    g->drafts_of_instance[inst.id].push_back(d.organ.id);
    g->draft_cls.push_back(cls);
    g->drafts.push_back(std::move(d));
  }
}

// Orphans among the drafts from `class_begin` on lying within the tube of a
// parented organ (or of its continuation) are pieces of it, split off by
// something in front: merged into it, the best fitting (orphan, organ) pair
// first; repeated, as a merged organ may reach the next piece.
void MergeOrphans(size_t class_begin, GraphBuild* g) {
  std::vector<Draft>& drafts = g->drafts;
  while (true) {
    int best_o = -1, best_k = -1;
    double best_fit = std::numeric_limits<double>::infinity();
    for (size_t o = class_begin; o < drafts.size(); ++o) {
      if (drafts[o].organ.parent >= 0 || drafts[o].alias >= 0) continue;
      for (size_t k = class_begin; k < drafts.size(); ++k) {
        if (k == o || drafts[k].organ.parent < 0 || drafts[k].alias >= 0) continue;
        const double fit = InTubeDistance(drafts[k].organ, drafts[o].fit_points);
        if (fit >= 0 && fit < best_fit) {
          best_fit = fit;
          best_o = int(o);
          best_k = int(k);
        }
      }
    }
    if (best_o < 0) return;
    Draft& keep = drafts[best_k];
    Draft& gone = drafts[best_o];
    // Refit on both point sets, starting from the parented organ's axis
    // followed by the orphan's, its nearer end first.
    std::vector<Vec3> axis = keep.fit_axis.points();
    std::vector<Vec3> more = gone.fit_axis.points();
    if ((more.back() - axis.back()).norm() < (more.front() - axis.back()).norm())
      std::reverse(more.begin(), more.end());
    const Vec3 t = keep.fit_axis.TangentAt(keep.fit_axis.length());
    for (const Vec3& p : more)
      if ((p - axis.back()).dot(t) > 1e-3) axis.push_back(p);
    keep.rough_axis = Polyline(axis);
    keep.fit_points.insert(keep.fit_points.end(), gone.fit_points.begin(), gone.fit_points.end());
    keep.fit_hints.assign(keep.fit_points.size(), -1);
    keep.store_points.insert(keep.store_points.end(), gone.store_points.begin(),
                             gone.store_points.end());
    keep.touching = TouchingPoints(g->store, g->grid, keep.store_points, keep.organ.parent,
                                   g->params);
    FitDraft(&keep, drafts, g->params, g->thickness_span);
    for (uint32_t p : gone.store_points) g->store.Label(g->grid, p, best_k);
    gone.alias = best_k;
  }
}

// The draft a merged draft `id` lives on in.
int Survivor(const std::vector<Draft>& drafts, int id) {
  while (id >= 0 && drafts[id].alias >= 0) id = drafts[id].alias;
  return id;
}

// Live organs get consecutive ids; merged ones map to their survivor
// (*new_id: per draft, its organ id, -1 for merged drafts).
PlantGraph LiveOrgans(const std::vector<Draft>& drafts, std::vector<int>* new_id) {
  new_id->assign(drafts.size(), -1);
  PlantGraph graph;
  std::vector<GraphOrgan>& organs = graph.organs;
  for (size_t k = 0; k < drafts.size(); ++k) {
    if (drafts[k].alias >= 0) continue;
    (*new_id)[k] = int(organs.size());
    organs.push_back(drafts[k].organ);
    organs.back().id = (*new_id)[k];
  }
  for (GraphOrgan& o : organs)
    if (o.parent >= 0) o.parent = (*new_id)[Survivor(drafts, o.parent)];
  return graph;
}

// Nodes: on the cane whose region holds them (or the nearest cane axis),
// at the projection of their centroid; close ones on one cane merged.
void AddNodes(const std::vector<Instance>& instances, const GraphBuild& g,
              const std::vector<int>& new_id, PlantGraph* graph) {
  const GraphParams& params = g.params;
  std::vector<GraphOrgan>& organs = graph->organs;
  std::vector<CaneNode> candidates;
  std::vector<int> all_canes;
  for (const GraphOrgan& o : organs)
    if (o.cls == SemanticClass::kCane) all_canes.push_back(o.id);
  for (const Instance& inst : instances) {
    if (inst.cls != SemanticClass::kNode || double(inst.points.size()) < params.node_min_points)
      continue;
    CaneNode c;
    for (const Vec3f& p : inst.points) c.sum += p.cast<double>();
    c.n = inst.points.size();
    const Vec3 centroid = c.sum / double(c.n);
    std::vector<int> own;
    if (inst.cane_id >= 0)
      for (int d : g.drafts_of_instance[inst.cane_id]) {
        const int id = new_id[Survivor(g.drafts, d)];
        if (std::find(own.begin(), own.end(), id) == own.end()) own.push_back(id);
      }
    const std::vector<int>& pool = !own.empty() ? own : all_canes;
    double best_d = std::numeric_limits<double>::infinity();
    for (int o : pool) {
      double d;
      const double s = organs[o].axis.Project(centroid, &d);
      // A node not in a cane's region must at least sit on a nearby axis.
      const double limit = !own.empty() ? std::numeric_limits<double>::infinity()
                                        : 3.0 * organs[o].axis.Interpolate(organs[o].radius, s) +
                                              params.attach_distance;
      if (d < best_d && d <= limit) {
        best_d = d;
        c.cane = o;
        c.s = s;
      }
    }
    if (c.cane >= 0) candidates.push_back(c);
  }
  const std::vector<CaneNode> merged =
      MergeCaneNodes(std::move(candidates), organs, params.node_merge_distance);
  for (const CaneNode& c : merged) {
    GraphOrgan node;
    node.id = int(organs.size());
    node.cls = SemanticClass::kNode;
    node.parent = c.cane;
    node.attach_s = c.s;
    // The node's centre is on the cane axis; the centroid of its visible
    // points sits towards the cameras and towards the bud.
    node.position = organs[c.cane].axis.PointAt(c.s);
    organs.push_back(std::move(node));
  }
}

// Pruning regions: a spur with its canes, basal cane first.
void AddRegions(PlantGraph* graph) {
  const std::vector<GraphOrgan>& organs = graph->organs;
  for (const GraphOrgan& o : organs) {
    if (o.cls != SemanticClass::kSpur) continue;
    std::vector<int> canes;
    for (const GraphOrgan& c : organs)
      if (c.cls == SemanticClass::kCane && c.parent == o.id) canes.push_back(c.id);
    if (canes.empty()) continue;
    std::sort(canes.begin(), canes.end(), [&](int a, int b) {
      return organs[a].attach_s != organs[b].attach_s ? organs[a].attach_s < organs[b].attach_s
                                                      : a < b;
    });
    GraphRegion region;
    region.id = int(graph->regions.size());
    region.base_organ = o.id;
    region.canes = std::move(canes);
    region.anchor = o.axis.points().front();
    graph->regions.push_back(std::move(region));
  }
}

}  // namespace

PlantGraph BuildOrganGraph(const std::vector<Instance>& instances, const GraphParams& params,
                           double thickness_span) {
  GraphBuild g(instances, params, thickness_span);
  for (SemanticClass cls : kWoodOrder) {
    const size_t class_begin = g.drafts.size();
    for (const Instance& inst : instances)
      if (inst.cls == cls) AddInstanceOrgans(inst, &g);
    if (cls != SemanticClass::kTrunk) MergeOrphans(class_begin, &g);
  }
  std::vector<int> new_id;
  PlantGraph graph = LiveOrgans(g.drafts, &new_id);
  AddNodes(instances, g, new_id, &graph);
  AddRegions(&graph);
  graph.LinkChildren();
  return graph;
}

}  // namespace pb::pipeline
