#include "pipeline/petioles.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <tuple>
#include <utility>

#include <Eigen/Dense>

#include "core/stats.h"
#include "pipeline/branch_tracing.h"
#include "pipeline/neighbors.h"
#include "pipeline/tube_fit.h"

namespace pb::pipeline {
namespace {

using agronomy::GraphOrgan;

constexpr double kInf = std::numeric_limits<double>::infinity();
// Chord over which the direction at an end of a petiole is taken: long
// enough to average the fit's wiggle, short enough for a curving petiole.
constexpr double kEndChord = 0.01;
// Side paths of a petiole shorter than this stay with it: they are bumps,
// not a second petiole.
constexpr double kPetioleSidePath = 0.01;

// A tube fitted on a set of points, base (where known) first.
struct Piece {
  std::vector<Vec3f> points;      // all points of the piece
  std::vector<Vec3f> fit_points;  // those the axis is fitted on (its main path)
  Polyline axis;
  std::vector<double> radius;  // per axis vertex
  bool rooted = false;         // starts on a stem (touching it, or just off it)
  bool merged = false;         // joined to another piece
  bool unjoinable = false;     // a join onto it failed: no further tries
};

void Reverse(Piece* p) { ReverseAxis(&p->axis, &p->radius); }

// Fits the main path of `points` (traced from `sources`, or from the lowest
// point when there are none): TraceBranches orders the points along the
// surface, FitTube turns the longest path into an axis with radii. Side
// paths (a bump, the start of a touching organ) are left out of the fit.
Piece FitPiece(std::vector<Vec3f> points, const std::vector<uint32_t>& sources, double slice) {
  Piece piece;
  piece.points = std::move(points);
  const std::vector<WoodBranch> branches =
      TraceBranches(piece.points, sources, slice, kPetioleSidePath);
  if (branches.empty()) return piece;
  const WoodBranch& main = branches[0];
  for (uint32_t i : main.points) piece.fit_points.push_back(piece.points[i]);
  TubeFitOptions options;
  options.slice_length = slice;
  const TubeFit fit = FitTube(piece.fit_points, main.rough_axis, main.hints, options);
  if (fit.axis.empty()) return piece;
  piece.axis = fit.axis;
  piece.radius = fit.radius;
  // The base is the end nearer the sources (a short piece can come out of
  // the geodesic order reversed).
  if (!sources.empty()) {
    Vec3 root = Vec3::Zero();
    for (uint32_t i : sources) root += piece.points[i].cast<double>();
    root /= double(sources.size());
    const auto& pts = piece.axis.points();
    if ((pts.back() - root).norm() < (pts.front() - root).norm()) Reverse(&piece);
  }
  return piece;
}

// Unit direction into the axis at its front (back = false) or back end.
Vec3 EndDirection(const Polyline& axis, bool back) {
  const double L = axis.length();
  const Vec3 end = back ? axis.points().back() : axis.points().front();
  const Vec3 inner = axis.PointAt(back ? std::max(0.0, L - kEndChord) : std::min(L, kEndChord));
  return (inner - end).normalized();
}

// How piece `o` continues petiole `r` beyond r's tip: the gap from the tip
// to o's nearer end, or inf unless that end lies ahead of the tip (within 5
// mm behind it, where fits overlap, and inside a cone of about 27 degrees
// plus 4 mm around the tip's direction, as petioles curve) and o runs on in
// about the same direction (within 45 degrees). Sets *from_back when o's
// nearer end is the back of its axis.
double ContinuationGap(const Piece& r, const Piece& o, double max_gap, bool* from_back) {
  const Vec3 tip = r.axis.points().back();
  const Vec3 t = -EndDirection(r.axis, true);
  double best = kInf;
  for (const bool back : {false, true}) {
    const Vec3 e = back ? o.axis.points().back() : o.axis.points().front();
    const Vec3 v = e - tip;
    const double along = v.dot(t), lateral = (v - along * t).norm();
    if (v.norm() > max_gap || along < -0.005 || lateral > 0.004 + 0.5 * std::max(along, 0.0) ||
        EndDirection(o.axis, back).dot(t) < std::cos(M_PI / 4))
      continue;
    if (v.norm() < best) {
      best = v.norm();
      *from_back = back;
    }
  }
  return best;
}

// Refits petiole `r` on its points and those of `o`, which continues it
// from o's front (or back, `from_back`): the rough axis is r's axis
// followed by o's. False (and r unchanged) when the fit fails.
bool MergeInto(Piece* r, Piece* o, bool from_back, double slice) {
  if (from_back) Reverse(o);
  std::vector<Vec3> rough = r->axis.points();
  const Vec3 tip = rough.back();
  const Vec3 t = -EndDirection(r->axis, true);
  for (const Vec3& p : o->axis.points())
    if ((p - tip).dot(t) > 1e-3) rough.push_back(p);
  std::vector<Vec3f> fit_points = r->fit_points;
  fit_points.insert(fit_points.end(), o->fit_points.begin(), o->fit_points.end());
  TubeFitOptions options;
  options.slice_length = slice;
  const TubeFit fit = FitTube(fit_points, Polyline(rough), {}, options);
  if (fit.axis.empty()) return false;
  // FitTube keeps the rough axis' direction; a refit that turned round
  // would put the base at the far end.
  const Vec3 base = r->axis.points().front();
  r->axis = fit.axis;
  r->radius = fit.radius;
  if ((r->axis.points().back() - base).norm() < (r->axis.points().front() - base).norm()) Reverse(r);
  r->fit_points = std::move(fit_points);
  r->points.insert(r->points.end(), o->points.begin(), o->points.end());
  o->merged = true;
  return true;
}

// The stem organ an axis end `p` lies at: the least distance from p to a
// stem's surface (its axis distance minus its radius there). Sets *gap to
// that distance (negative inside the stem).
int NearestStem(const std::vector<GraphOrgan>& stems, const Vec3& p, double* gap) {
  int best = -1;
  *gap = kInf;
  for (const GraphOrgan& stem : stems) {
    double d;
    const double s = stem.axis.Project(p, &d);
    const double g = d - stem.axis.Interpolate(stem.radius, s);
    if (g < *gap) {
      *gap = g;
      best = stem.id;
    }
  }
  return best;
}

// How far the axis gets beyond the stem's surface.
double Reach(const GraphOrgan& stem, const Polyline& axis) {
  double reach = -kInf;
  for (const Vec3& p : axis.points()) {
    double d;
    const double s = stem.axis.Project(p, &d);
    reach = std::max(reach, d - stem.axis.Interpolate(stem.radius, s));
  }
  return reach;
}

// Where a petiole starts on its stem, and its axis started there (the
// deleafing rules measure along the petiole from the stem axis). A petiole
// grows out of the stem at its angle, so its basal direction continued back
// into the stem comes closest to the stem axis at the start; projecting the
// basal end straight onto the axis instead would put the start r tan(e)
// too high for a petiole rising at e (2.9 mm at r = 5 mm, e = 30 deg). When
// that line misses the axis by more than the stem's radius (a petiole
// leaving nearly along the stem, or a crooked stub), the perpendicular foot
// of the basal end is taken. Returns the arc length along the stem.
double AttachPetiole(const GraphOrgan& stem, Polyline* axis, std::vector<double>* radius) {
  const Polyline& sa = stem.axis;
  const Vec3 a0 = axis->points().front();
  const Vec3 t = -EndDirection(*axis, false);  // pointing back into the stem
  double d0;
  const double s0 = sa.Project(a0, &d0);
  const double r0 = sa.Interpolate(stem.radius, s0);
  double attach_s = s0;
  const double sin_angle = t.cross(sa.TangentAt(s0)).norm();
  if (sin_angle > std::sin(20.0 * M_PI / 180)) {
    const double reach = 2.0 * d0 / sin_angle;
    double best_u = 0.0, best_d = d0;
    for (int k = 1; k <= 200; ++k) {
      const double u = reach * k / 200;
      double d;
      sa.Project(a0 + u * t, &d);
      if (d < best_d) {
        best_d = d;
        best_u = u;
      }
    }
    if (best_d <= r0 && best_u < reach) attach_s = sa.Project(a0 + best_u * t);
  }
  StartAxisAt(sa.PointAt(attach_s), axis, radius);
  return attach_s;
}

// Least-squares sphere (algebraic, about the centroid for conditioning).
// Only the camera-facing side of a fruit is seen, so its centroid sits
// towards the cameras; the sphere's centre does not. Falls back to the
// centroid and the rms distance from it when the fit is ill-posed.
void FitSphere(const std::vector<Vec3f>& points, Vec3* centre, double* radius) {
  Vec3 mean = Vec3::Zero();
  for (const Vec3f& p : points) mean += p.cast<double>();
  mean /= double(points.size());
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  double spread2 = 0.0, far = 0.0;
  for (const Vec3f& p : points) {
    const Vec3 q = p.cast<double>() - mean;
    const Eigen::Vector4d row(2 * q.x(), 2 * q.y(), 2 * q.z(), 1.0);
    A += row * row.transpose();
    b += row * q.squaredNorm();
    spread2 += q.squaredNorm();
    far = std::max(far, q.norm());
  }
  const Eigen::Vector4d x = A.ldlt().solve(b);
  const Vec3 c = x.head<3>();
  const double r2 = x(3) + c.squaredNorm();
  if (std::isfinite(r2) && r2 > 0 && std::sqrt(r2) < 2.0 * far && c.norm() < 2.0 * far) {
    *centre = mean + c;
    *radius = std::sqrt(r2);
  } else {
    *centre = mean;
    *radius = std::sqrt(spread2 / double(points.size()));
  }
}

// Leaves are left out: no rule reads them (they only hide and touch
// petioles), and they hold most of the points, so clustering them would
// take most of the stage's time.
bool IsClusteredOrgan(uint8_t cls) {
  const SemanticClass c = FromId(cls);
  return c == SemanticClass::kStem || c == SemanticClass::kFruit;
}

// Stem organs from the stem instances, lowest instance first: per instance
// its branches (TraceBranches from the lowest point, as a stem grows up
// from the pot), each fitted as a tube; a branch starts on the axis of the
// branch it leaves, a piece that something in front split off (or a fork
// branch whose junction is hidden) on the nearest lower stem within
// stem_gap.
std::vector<GraphOrgan> BuildStems(std::vector<const Instance*> stems, const PepperPathParams& params) {
  std::map<const Instance*, float> lowest;  // each instance's lowest point, found once
  for (const Instance* i : stems) {
    float z = std::numeric_limits<float>::infinity();
    for (const Vec3f& p : i->points) z = std::min(z, p.z());
    lowest[i] = z;
  }
  std::stable_sort(stems.begin(), stems.end(),
                   [&](const Instance* a, const Instance* b) { return lowest.at(a) < lowest.at(b); });
  std::vector<GraphOrgan> organs;
  TubeFitOptions options;
  options.slice_length = params.stem_slice_length;
  for (const Instance* inst : stems) {
    const std::vector<WoodBranch> branches =
        TraceBranches(inst->points, {}, params.stem_slice_length, params.stem_branch_min_length);
    std::vector<int> organ_of_branch(branches.size(), -1);
    for (size_t b = 0; b < branches.size(); ++b) {
      const WoodBranch& br = branches[b];
      std::vector<Vec3f> pts;
      for (uint32_t i : br.points) pts.push_back(inst->points[i]);
      const TubeFit fit = FitTube(pts, br.rough_axis, br.hints, options);
      if (fit.axis.empty()) continue;
      GraphOrgan organ;
      organ.cls = SemanticClass::kStem;
      organ.axis = fit.axis;
      organ.radius = fit.radius;
      const Vec3 front = organ.axis.points().front();
      if (b > 0 && br.parent_branch >= 0) {
        organ.parent = organ_of_branch[size_t(br.parent_branch)];
      } else {
        // The instance's first branch, or a part the trace could not connect.
        double best = params.stem_gap;
        for (size_t o = 0; o < organs.size(); ++o) {
          double d;
          organs[o].axis.Project(front, &d);
          if (d <= best) {
            best = d;
            organ.parent = int(o);
          }
        }
      }
      if (organ.parent >= 0) {
        const Polyline& pa = organs[size_t(organ.parent)].axis;
        organ.attach_s = pa.Project(front);
        StartAxisAt(pa.PointAt(organ.attach_s), &organ.axis, &organ.radius);
      }
      organ.diameter = 2.0 * Median(organ.radius);
      organ.id = int(organs.size());
      organ_of_branch[b] = organ.id;
      organs.push_back(std::move(organ));
    }
  }
  return organs;
}

// Petiole pieces from the petiole points: Euclidean components (of at least
// petiole_min_points), split between the roots they hold, fitted; the
// rooted ones first (in root order), then the pieces without a root.
std::vector<Piece> PetiolePieces(const std::vector<Vec3f>& points,
                                 const std::vector<Vec3f>& stem_points, double tolerance,
                                 const PepperPathParams& params) {
  int nc = 0;
  const std::vector<int> comp = EuclideanComponents(points, tolerance, &nc);
  std::vector<int> comp_size(size_t(nc), 0);
  for (int c : comp)
    if (c >= 0) ++comp_size[size_t(c)];
  const auto kept = [&](uint32_t i) {
    return comp[i] >= 0 && comp_size[size_t(comp[i])] >= params.petiole_min_points;
  };

  // The pruning regions: petiole points touching stem points, grouped by
  // radius search within each component (a group never joins two
  // components: those are different petioles).
  std::vector<uint32_t> touching;
  {
    const PointGrid stem_grid(stem_points, params.attach_distance);
    for (uint32_t i = 0; i < points.size(); ++i) {
      if (!kept(i)) continue;
      bool touches = false;
      stem_grid.ForEachWithin(points[i], params.attach_distance, [&](uint32_t, float) { touches = true; });
      if (touches) touching.push_back(i);
    }
  }
  std::vector<std::vector<uint32_t>> roots;
  {
    std::vector<Vec3f> pts(touching.size());
    for (size_t k = 0; k < touching.size(); ++k) pts[k] = points[touching[k]];
    int ng = 0;
    const std::vector<int> group = EuclideanComponents(pts, params.root_tolerance, &ng);
    std::map<std::pair<int, int>, size_t> index;  // (component, group) -> root
    for (size_t k = 0; k < touching.size(); ++k) {
      if (group[k] < 0) continue;
      const auto [it, added] = index.try_emplace({comp[touching[k]], group[k]}, roots.size());
      if (added) roots.emplace_back();
      roots[it->second].push_back(touching[k]);
    }
    std::erase_if(roots, [&](const auto& r) { return int(r.size()) < params.root_min_points; });
  }

  // A component with several roots: a root is at an end of its petiole, so
  // it reaches (nearly, 90 %) as far along the surface as the farthest
  // reaching root of the component; a petiole brushing the stem again
  // half-way along reaches less from there and gives no second root.
  const PointGrid grid(points, tolerance);
  std::vector<double> dist;
  std::vector<int> owner;
  std::vector<double> reach(roots.size(), 0.0);
  std::map<int, std::vector<size_t>> roots_of_comp;
  for (size_t r = 0; r < roots.size(); ++r) roots_of_comp[comp[roots[r].front()]].push_back(r);
  std::vector<char> keep_root(roots.size(), 1);
  for (const auto& [c, rs] : roots_of_comp) {
    if (rs.size() < 2) continue;
    double best = 0.0;
    for (size_t r : rs) {
      Geodesic(grid, {roots[r]}, &dist, &owner);
      for (double d : dist)
        if (d < kInf) reach[r] = std::max(reach[r], d);
      best = std::max(best, reach[r]);
    }
    for (size_t r : rs) keep_root[r] = reach[r] >= 0.9 * best;
  }
  std::vector<std::vector<uint32_t>> sources;
  for (size_t r = 0; r < roots.size(); ++r)
    if (keep_root[r]) sources.push_back(roots[r]);

  // Each point goes to the root that reaches it first along the surface.
  Geodesic(grid, sources, &dist, &owner);
  std::vector<std::vector<uint32_t>> members(sources.size());
  std::map<int, std::vector<uint32_t>> orphans;  // rootless components
  for (uint32_t i = 0; i < points.size(); ++i) {
    if (!kept(i)) continue;
    if (owner[i] >= 0)
      members[size_t(owner[i])].push_back(i);
    else
      orphans[comp[i]].push_back(i);
  }
  std::vector<Piece> pieces;
  for (size_t g = 0; g < sources.size(); ++g) {
    std::vector<Vec3f> pts;
    std::vector<uint32_t> local_sources;
    for (uint32_t i : members[g]) {
      if (owner[i] == int(g) && dist[i] == 0.0) local_sources.push_back(uint32_t(pts.size()));
      pts.push_back(points[i]);
    }
    pieces.push_back(FitPiece(std::move(pts), local_sources, params.slice_length));
    pieces.back().rooted = true;
  }
  for (auto& [c, idx] : orphans) {
    std::vector<Vec3f> pts;
    for (uint32_t i : idx) pts.push_back(points[i]);
    pieces.push_back(FitPiece(std::move(pts), {}, params.slice_length));
  }
  return pieces;
}

}  // namespace

PepperGraph BuildPepperGraph(const SemanticCloud& cloud, const ClusterParams& cluster,
                             const PepperPathParams& params) {
  // Stems and fruits are instances as the grapevine's organs are; petioles
  // get their own treatment below.
  SemanticCloud others;
  std::vector<Vec3f> petiole_points;
  for (const SemanticPoint& p : cloud) {
    if (p.cls == ToId(SemanticClass::kPetiole))
      petiole_points.push_back(p.p);
    else if (IsClusteredOrgan(p.cls))
      others.push_back(p);
  }
  const std::vector<Instance> clustered = ClusterInstances(others, cluster);
  std::vector<const Instance*> stem_instances;
  std::vector<Vec3f> stem_points;
  for (const Instance& inst : clustered)
    if (inst.cls == SemanticClass::kStem) {
      stem_instances.push_back(&inst);
      stem_points.insert(stem_points.end(), inst.points.begin(), inst.points.end());
    }

  PepperGraph out;
  std::vector<GraphOrgan>& organs = out.graph.organs;
  organs = BuildStems(stem_instances, params);
  const std::vector<GraphOrgan>& stems = organs;  // only stems until the petioles are added

  // Petioles: rooted pieces, then rootless pieces continuing them joined
  // on (best fitting pair first, again after each join, as a joined
  // petiole may reach the next piece), then rootless pieces starting just
  // off a stem (their base hidden) attached too.
  std::vector<Piece> pieces = PetiolePieces(petiole_points, stem_points, cluster.tolerance, params);
  for (bool joined = true; joined;) {
    joined = false;
    double best = kInf;
    size_t best_r = 0, best_o = 0;
    bool best_back = false;
    for (size_t r = 0; r < pieces.size(); ++r) {
      if (!pieces[r].rooted || pieces[r].merged || pieces[r].axis.empty()) continue;
      for (size_t o = 0; o < pieces.size(); ++o) {
        if (pieces[o].rooted || pieces[o].merged || pieces[o].unjoinable || pieces[o].axis.empty())
          continue;
        bool back = false;
        const double gap = ContinuationGap(pieces[r], pieces[o], params.piece_gap, &back);
        if (gap < best) {
          best = gap;
          best_r = r;
          best_o = o;
          best_back = back;
        }
      }
    }
    if (best == kInf) break;
    if (!MergeInto(&pieces[best_r], &pieces[best_o], best_back, params.slice_length))
      pieces[best_o].unjoinable = true;
    joined = true;
  }
  for (Piece& p : pieces) {
    if (p.rooted || p.merged || p.axis.empty() || stems.empty()) continue;
    double best = params.base_gap;
    int best_end = -1;
    for (const bool back : {false, true}) {
      const Vec3 e = back ? p.axis.points().back() : p.axis.points().front();
      double gap;
      const GraphOrgan& stem = stems[size_t(NearestStem(stems, e, &gap))];
      const Vec3 foot = stem.axis.PointAt(stem.axis.Project(e));
      const Vec3 out_dir = (e - foot).norm() > 1e-9 ? Vec3((e - foot).normalized()) : Vec3::Zero();
      if (gap <= best && EndDirection(p.axis, back).dot(out_dir) >= 0.3) {
        best = gap;
        best_end = back ? 1 : 0;
      }
    }
    if (best_end < 0) continue;
    if (best_end == 1) Reverse(&p);
    p.rooted = true;
  }

  // Rooted petioles onto the stem at their base, with their piece.
  std::vector<std::pair<GraphOrgan, size_t>> petioles;
  for (size_t k = 0; k < pieces.size() && !stems.empty(); ++k) {
    Piece& p = pieces[k];
    if (!p.rooted || p.merged || p.axis.empty()) continue;
    double gap;
    GraphOrgan organ;
    organ.cls = SemanticClass::kPetiole;
    organ.parent = NearestStem(stems, p.axis.points().front(), &gap);
    if (Reach(stems[size_t(organ.parent)], p.axis) < params.min_reach) continue;
    organ.axis = p.axis;
    organ.radius = p.radius;
    organ.attach_s = AttachPetiole(stems[size_t(organ.parent)], &organ.axis, &organ.radius);
    organ.diameter = 2.0 * Median(p.radius);
    petioles.emplace_back(std::move(organ), k);
  }
  // Petioles by attachment height (then position, for a strict order).
  const auto key = [](const std::pair<GraphOrgan, size_t>& petiole) {
    const Vec3& a = petiole.first.axis.points().front();
    return std::make_tuple(a.z(), a.x(), a.y());
  };
  std::stable_sort(petioles.begin(), petioles.end(),
                   [&](const auto& a, const auto& b) { return key(a) < key(b); });
  std::vector<size_t> placed;  // the pieces of the graph's petioles, in its order
  for (auto& [organ, k] : petioles) {
    organs.push_back(std::move(organ));
    placed.push_back(k);
  }

  // Fruits: position and diameter from a sphere fit.
  for (const Instance& inst : clustered) {
    if (inst.cls != SemanticClass::kFruit || int(inst.points.size()) < params.fruit_min_points) continue;
    GraphOrgan fruit;
    fruit.cls = SemanticClass::kFruit;
    double r;
    FitSphere(inst.points, &fruit.position, &r);
    fruit.diameter = 2.0 * r;
    organs.push_back(std::move(fruit));
  }
  for (size_t i = 0; i < organs.size(); ++i) organs[i].id = int(i);
  out.graph.LinkChildren();

  // Instances: stems, the graph's petioles, unplaced petiole pieces, fruits.
  const auto add = [&](SemanticClass cls, std::vector<Vec3f> points) {
    Instance inst;
    inst.id = int(out.instances.size());
    inst.cls = cls;
    inst.points = std::move(points);
    out.instances.push_back(std::move(inst));
  };
  for (const Instance* s : stem_instances) add(SemanticClass::kStem, s->points);
  std::vector<char> is_placed(pieces.size(), 0);
  for (size_t k : placed) {
    is_placed[k] = 1;
    add(SemanticClass::kPetiole, pieces[k].points);
  }
  for (size_t k = 0; k < pieces.size(); ++k)
    if (!is_placed[k] && !pieces[k].merged) add(SemanticClass::kPetiole, pieces[k].points);
  for (const Instance& inst : clustered)
    if (inst.cls == SemanticClass::kFruit) add(SemanticClass::kFruit, inst.points);
  return out;
}

}  // namespace pb::pipeline
