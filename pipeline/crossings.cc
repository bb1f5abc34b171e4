#include "pipeline/crossings.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <sstream>
#include <utility>

#include "core/error.h"
#include "pipeline/axis_frames.h"
#include "pipeline/neighbors.h"
#include "pipeline/tube_fit.h"

namespace pb::pipeline {

void CrossingParams::Validate() const {
  if (!(fit_end > fit_start)) {
    std::ostringstream os;
    os << "fit_end (" << fit_end << ") must be greater than fit_start (" << fit_start << ")";
    throw InputError(os.str());
  }
}

namespace {

struct Junction {
  int branch = -1;
  int pos = 0;
  bool root = false;
  std::vector<int> pieces;    // pieces meeting here
  std::vector<bool> outward;  // piece starts here (true) or ends here (false)
};

struct Piece {
  int branch;
  int lo, hi;  // rough-axis vertex range [lo, hi]
  int start_junction = -1, end_junction = -1;
};

// The branches cut at their junctions.
struct CrossingLayout {
  std::vector<Junction> junctions;
  std::vector<Piece> pieces;
  std::vector<std::vector<int>> pieces_of_branch;
  std::vector<std::vector<std::pair<uint32_t, int>>> piece_points;  // per piece: (point, hint)
};

// Junctions on each branch: its children's joining positions, those closer
// than `merge_gap` vertices taken as one. Sets the junction each child
// branch starts at.
std::vector<Junction> FindJunctions(const std::vector<WoodBranch>& branches, double slice,
                                    double root_zone, int merge_gap,
                                    std::vector<int>* junction_of_child) {
  const int nb = int(branches.size());
  std::vector<Junction> junctions;
  junction_of_child->assign(nb, -1);
  for (int b = 0; b < nb; ++b) {
    std::vector<std::pair<int, int>> kids;  // (pos, child)
    for (int c = 0; c < nb; ++c)
      if (branches[c].parent_branch == b) kids.emplace_back(branches[c].parent_pos, c);
    std::sort(kids.begin(), kids.end());
    for (size_t k = 0; k < kids.size(); ++k) {
      if (k == 0 || kids[k].first - kids[k - 1].first > merge_gap) {
        Junction j;
        j.branch = b;
        j.root = b == 0 && kids[k].first * slice < root_zone;
        junctions.push_back(j);
      }
      junctions.back().pos = kids[k].first;  // the last joining position of the group
      (*junction_of_child)[kids[k].second] = int(junctions.size()) - 1;
    }
  }
  return junctions;
}

// Pieces: each branch cut at its junctions, registered with the junctions
// they start or end at.
void CutPieces(const std::vector<WoodBranch>& branches, const std::vector<int>& junction_of_child,
               CrossingLayout* layout) {
  const int nb = int(branches.size());
  std::vector<Junction>& junctions = layout->junctions;
  std::vector<Piece>& pieces = layout->pieces;
  std::vector<std::vector<int>>& pieces_of_branch = layout->pieces_of_branch;
  pieces_of_branch.assign(nb, {});
  for (int b = 0; b < nb; ++b) {
    const int last = int(branches[b].rough_axis.points().size()) - 1;
    int lo = 0, start = junction_of_child[b];
    for (size_t j = 0; j < junctions.size(); ++j) {
      if (junctions[j].branch != b) continue;
      const int cut = std::clamp(junctions[j].pos, 0, last);
      if (cut > lo) {
        pieces_of_branch[b].push_back(int(pieces.size()));
        pieces.push_back({b, lo, cut, start, int(j)});
        lo = cut;
      } else if (!pieces_of_branch[b].empty()) {
        pieces[pieces_of_branch[b].back()].end_junction = int(j);
      }
      start = int(j);
    }
    pieces_of_branch[b].push_back(int(pieces.size()));
    pieces.push_back({b, lo, std::max(last, lo), start, -1});
  }
  for (size_t p = 0; p < pieces.size(); ++p) {
    if (pieces[p].start_junction >= 0) {
      junctions[pieces[p].start_junction].pieces.push_back(int(p));
      junctions[pieces[p].start_junction].outward.push_back(true);
    }
    if (pieces[p].end_junction >= 0) {
      junctions[pieces[p].end_junction].pieces.push_back(int(p));
      junctions[pieces[p].end_junction].outward.push_back(false);
    }
  }
}

// Each point goes to the piece whose vertex range holds its hint (a cut
// vertex to the piece before the cut).
void AssignPiecePoints(const std::vector<WoodBranch>& branches, CrossingLayout* layout) {
  layout->piece_points.assign(layout->pieces.size(), {});
  for (int b = 0; b < int(branches.size()); ++b) {
    const WoodBranch& br = branches[b];
    const std::vector<int>& own = layout->pieces_of_branch[b];
    for (size_t i = 0; i < br.points.size(); ++i) {
      const int h = br.hints[i];
      for (int p : own) {
        const Piece& P = layout->pieces[p];
        const bool first = p == own.front();
        if (h <= P.hi && (h > P.lo || (first && h == P.lo))) {
          layout->piece_points[p].emplace_back(br.points[i], h);
          break;
        }
      }
    }
  }
}

// Vertex window of a piece's tube fit beside a junction, counted from it.
struct FitWindow {
  int skip = 1;   // first vertex
  int reach = 3;  // last vertex
};

// Direction away from junction J (at `at`) of its k-th piece and the
// piece's radius there (0: not measured), from a tube fit over the window.
void PieceDirection(const std::vector<Vec3f>& points, const std::vector<WoodBranch>& branches,
                    const CrossingLayout& layout, const Junction& J, size_t k, const Vec3& at,
                    const FitWindow& window, double slice, Vec3* dir, double* rad) {
  const Piece& P = layout.pieces[J.pieces[k]];
  const WoodBranch& br = branches[P.branch];
  const auto& ax = br.rough_axis.points();
  const int skip = window.skip, reach = window.reach;
  // Vertex range [a, b] of the piece, counted from the junction.
  const int a = J.outward[k] ? std::min(P.lo + skip, P.hi) : std::max(P.hi - reach, P.lo);
  const int b = J.outward[k] ? std::min(P.lo + reach, P.hi) : std::max(P.hi - skip, P.lo);
  const int far = J.outward[k] ? b : a;
  Vec3 d = ax[far] - at;
  std::vector<Vec3f> local;
  std::vector<int> hints;
  for (const auto& [i, h] : layout.piece_points[J.pieces[k]])
    if (h >= a && h <= b) {
      local.push_back(points[i]);
      hints.push_back(h - a);
    }
  std::vector<Vec3> sub(ax.begin() + a, ax.begin() + b + 1);
  if (local.size() >= 30 && DistinctVertices(sub).size() >= 2) {
    TubeFitOptions options;
    options.slice_length = slice;
    const TubeFit fit = FitTube(local, Polyline(sub), hints, options);
    if (fit.measured_slices > 0 && !fit.axis.empty()) {
      // The lower quartile: slices where a crossing cane's points mix
      // in only ever come out too wide.
      std::vector<double> r = fit.radius;
      std::nth_element(r.begin(), r.begin() + r.size() / 4, r.end());
      *rad = r[r.size() / 4];
      const auto& fa = fit.axis.points();
      d = J.outward[k] ? Vec3(fa.back() - fa.front()) : Vec3(fa.front() - fa.back());
    }
  }
  *dir = d.norm() > 1e-9 ? Vec3(d.normalized()) : Vec3::Zero();
}

// The pairing of the pieces 0..n-1 with the most pairs whose cost is below
// -0.5, then the least total cost: per piece its partner (negative: none).
// Few pieces meet at a junction, so the pairings are enumerated.
std::vector<int> BestPairing(const std::vector<std::vector<double>>& cost) {
  const int np = int(cost.size());
  std::vector<int> partner(np, -1), best_partner(np, -1);
  int best_pairs = 0;
  double best_cost = 0.0;
  const std::function<void(int, int, double)> search = [&](int i, int pairs, double total) {
    while (i < np && partner[i] != -1) ++i;
    if (i >= np) {
      if (pairs > best_pairs || (pairs == best_pairs && total < best_cost)) {
        best_pairs = pairs;
        best_cost = total;
        best_partner = partner;
      }
      return;
    }
    partner[i] = -2;  // i stays unpaired
    search(i + 1, pairs, total);
    for (int b = i + 1; b < np; ++b) {
      if (partner[b] != -1 || cost[i][b] >= -0.5) continue;
      partner[i] = b;
      partner[b] = i;
      search(i + 1, pairs + 1, total + cost[i][b]);
      partner[b] = -1;
    }
    partner[i] = -1;
  };
  if (np <= 8) search(0, 0, 0.0);
  return best_partner;
}

// Pair the pieces at each junction away from the root: per piece a tube fit
// between params.fit_start and params.fit_end from the junction (nearer,
// the canes' points mix) gives the direction away from the junction and the
// radius. Per piece: its partner at its start and at its end (-1: none).
std::vector<std::array<int, 2>> LinkPieces(const std::vector<Vec3f>& points,
                                           const std::vector<WoodBranch>& branches,
                                           const CrossingLayout& layout, double slice,
                                           const CrossingParams& params) {
  FitWindow window;
  window.skip = std::max(1, int(std::round(params.fit_start / slice)));
  window.reach = std::max(window.skip + 2, int(std::round(params.fit_end / slice)));
  std::vector<std::array<int, 2>> link(layout.pieces.size(), {-1, -1});
  for (const Junction& J : layout.junctions) {
    if (J.root || J.pieces.size() < 2) continue;
    const auto& jax = branches[J.branch].rough_axis.points();
    const Vec3 at = jax[std::clamp(J.pos, 0, int(jax.size()) - 1)];
    std::vector<Vec3> dir(J.pieces.size(), Vec3::Zero());
    std::vector<double> rad(J.pieces.size(), 0.0);
    for (size_t k = 0; k < J.pieces.size(); ++k)
      PieceDirection(points, branches, layout, J, k, at, window, slice, &dir[k], &rad[k]);
    // Cost of a pair: cosine of the angle between the directions (-1:
    // straight on) plus twice the relative radius difference, at most 0.3
    // (a radius from mixed points is unreliable).
    const int np = int(dir.size());
    std::vector<std::vector<double>> cost(np, std::vector<double>(np, 0.0));
    for (int a = 0; a < np; ++a)
      for (int b = 0; b < np; ++b) {
        cost[a][b] = dir[a].dot(dir[b]);
        if (rad[a] > 0 && rad[b] > 0)
          cost[a][b] += std::min(0.3, 2.0 * std::abs(rad[a] - rad[b]) / std::max(rad[a], rad[b]));
      }
    const std::vector<int> partner = BestPairing(cost);
    for (int a = 0; a < np; ++a) {
      const int b = partner[a];
      if (b < 0) continue;
      link[J.pieces[a]][J.outward[a] ? 0 : 1] = J.pieces[b];
    }
  }
  return link;
}

// The path of the chain of linked pieces entered at `first` (at its start
// when `forward`), its pieces marked in *visited; it runs from the root when
// one of its ends sits there.
WoodBranch WalkChain(const std::vector<WoodBranch>& branches, const CrossingLayout& layout,
                     const std::vector<std::array<int, 2>>& link, double slice, int first,
                     bool forward, std::vector<bool>* visited) {
  const std::vector<Piece>& pieces = layout.pieces;
  struct Step {
    int piece;
    bool forward;
  };
  std::vector<Step> steps;
  int p = first;
  bool fwd = forward;
  while (p >= 0 && !(*visited)[p]) {
    (*visited)[p] = true;
    steps.push_back({p, fwd});
    const int next = link[p][fwd ? 1 : 0];
    if (next < 0) break;
    // Enter `next` at the end that links back to p.
    fwd = link[next][0] == p;
    p = next;
  }
  WoodBranch path;
  std::vector<Vec3> axis;
  std::vector<int> offset(steps.size());
  for (size_t k = 0; k < steps.size(); ++k) {
    const Piece& P = pieces[steps[k].piece];
    const auto& ax = branches[P.branch].rough_axis.points();
    offset[k] = int(axis.size());
    for (int v = 0; v <= P.hi - P.lo; ++v)
      axis.push_back(ax[steps[k].forward ? P.lo + v : P.hi - v]);
    path.length += (P.hi - P.lo) * slice;
  }
  for (size_t k = 0; k < steps.size(); ++k) {
    const Piece& P = pieces[steps[k].piece];
    for (const auto& [i, h] : layout.piece_points[steps[k].piece]) {
      path.points.push_back(i);
      path.hints.push_back(offset[k] + (steps[k].forward ? h - P.lo : P.hi - h));
    }
  }
  const std::vector<Vec3> distinct = DistinctVertices(axis);
  path.rough_axis = distinct.size() >= 2 ? Polyline(axis) : Polyline(distinct);
  const int nseg = std::max(int(axis.size()) - 1, 1);
  for (int& h : path.hints) h = std::clamp(h, 0, nseg - 1);
  // Which ends of the chain sit at the root (the root piece's start, or a
  // junction beside the root, where nothing was paired)?
  const auto at_root = [&](const Step& st, bool entry) {
    const Piece& P = pieces[st.piece];
    const bool start_side = entry == st.forward;
    const int j = start_side ? P.start_junction : P.end_junction;
    if (j >= 0) return layout.junctions[j].root;
    return start_side && st.piece == layout.pieces_of_branch[P.branch].front() &&
           branches[P.branch].from_root;
  };
  if (at_root(steps.front(), true)) {
    path.from_root = true;
  } else if (at_root(steps.back(), false)) {
    path.from_root = true;
    std::vector<Vec3> rev(axis.rbegin(), axis.rend());
    path.rough_axis = distinct.size() >= 2 ? Polyline(rev) : Polyline(distinct);
    for (int& h : path.hints) h = std::clamp(nseg - 1 - h, 0, nseg - 1);
  }
  return path;
}

// Walk the chains of linked pieces; the chain with the root piece first.
std::vector<WoodBranch> WalkChains(const std::vector<WoodBranch>& branches,
                                   const CrossingLayout& layout,
                                   const std::vector<std::array<int, 2>>& link, double slice) {
  const size_t np = layout.pieces.size();
  std::vector<bool> visited(np, false);
  std::vector<WoodBranch> out;
  // The root piece starts at the root, where nothing links: its chain first.
  out.push_back(
      WalkChain(branches, layout, link, slice, layout.pieces_of_branch[0].front(), true, &visited));
  for (size_t p = 0; p < np; ++p) {
    if (visited[p]) continue;
    // Back up to the start of p's chain, then walk it.
    int q = int(p);
    bool fwd = true;
    std::vector<bool> seen(np, false);
    while (true) {
      seen[q] = true;
      const int prev = link[q][fwd ? 0 : 1];
      if (prev < 0 || visited[prev] || seen[prev]) break;
      fwd = link[prev][1] == q;
      q = prev;
    }
    out.push_back(WalkChain(branches, layout, link, slice, q, fwd, &visited));
  }
  return out;
}

// Canes leaving the root together share its first slices: each point
// within `root_zone` of the root goes to the cane that reaches it first
// along the surface, by a Dijkstra from every cane's points beyond the
// root zone (each cane's surface leads back to its own base; the other
// cane only through where they touch).
void SplitRootZone(const std::vector<Vec3f>& points, double slice, double root_zone,
                   std::vector<WoodBranch>* paths) {
  std::vector<WoodBranch>& out = *paths;
  const int k1 = std::max(1, int(std::round(root_zone / slice)));
  std::vector<size_t> rooted;
  for (size_t p = 0; p < out.size(); ++p)
    if (out[p].from_root) rooted.push_back(p);
  if (rooted.size() <= 1) return;
  // The rooted paths' points, concatenated; each path's points beyond
  // the root zone are the sources of its own distance front.
  std::vector<Vec3f> pts;
  std::vector<std::vector<uint32_t>> sources(rooted.size());
  for (size_t g = 0; g < rooted.size(); ++g) {
    const WoodBranch& b = out[rooted[g]];
    for (size_t i = 0; i < b.points.size(); ++i) {
      if (b.hints[i] >= k1) sources[g].push_back(uint32_t(pts.size()));
      pts.push_back(points[b.points[i]]);
    }
  }
  const PointGrid grid(pts, 0.75 * slice);
  std::vector<double> dist;
  std::vector<int> owner;
  Geodesic(grid, sources, &dist, &owner);
  std::vector<std::vector<uint32_t>> new_points(out.size());
  std::vector<std::vector<int>> new_hints(out.size());
  size_t k = 0;
  for (size_t p : rooted)
    for (size_t i = 0; i < out[p].points.size(); ++i, ++k) {
      const int to = owner[k] >= 0 ? int(rooted[size_t(owner[k])]) : int(p);
      new_points[to].push_back(out[p].points[i]);
      new_hints[to].push_back(to == int(p) ? out[p].hints[i] : 0);
    }
  for (size_t p : rooted) {
    out[p].points = std::move(new_points[p]);
    out[p].hints = std::move(new_hints[p]);
  }
}

}  // namespace

std::vector<WoodBranch> PairCrossings(const std::vector<Vec3f>& points,
                                      const std::vector<WoodBranch>& branches, double slice,
                                      double root_zone, const CrossingParams& params) {
  if (branches.size() < 2) return branches;
  const int merge_gap = std::max(1, int(std::round(params.merge_distance / slice)));
  CrossingLayout layout;
  std::vector<int> junction_of_child;
  layout.junctions = FindJunctions(branches, slice, root_zone, merge_gap, &junction_of_child);
  CutPieces(branches, junction_of_child, &layout);
  AssignPiecePoints(branches, &layout);
  const std::vector<std::array<int, 2>> link = LinkPieces(points, branches, layout, slice, params);
  std::vector<WoodBranch> out = WalkChains(branches, layout, link, slice);
  SplitRootZone(points, slice, root_zone, &out);
  // Paths that are empty (pieces without points) are dropped.
  std::erase_if(out, [](const WoodBranch& b) { return b.points.empty(); });
  return out;
}

}  // namespace pb::pipeline
