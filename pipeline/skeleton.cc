#include "pipeline/skeleton.h"

#include <algorithm>
#include <array>
#include <tuple>
#include <functional>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <unordered_map>

#include <Eigen/Eigenvalues>

#include "core/error.h"
#include "core/stats.h"
#include "pipeline/circle_fit.h"
#include "pipeline/neighbors.h"

namespace pb::pipeline {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Drops consecutive (near-)duplicate vertices so every segment has a direction.
std::vector<Vec3> Distinct(const std::vector<Vec3>& in) {
  std::vector<Vec3> out;
  for (const Vec3& p : in)
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
  return out;
}

// One pass of [1 2 1] / 4 smoothing; the end vertices stay.
std::vector<Vec3> Smooth121(const std::vector<Vec3>& v) {
  std::vector<Vec3> out = v;
  for (size_t i = 1; i + 1 < v.size(); ++i) out[i] = 0.25 * (v[i - 1] + 2.0 * v[i] + v[i + 1]);
  return out;
}

// Line through the points' principal direction, spanning their extent,
// oriented from `from` towards the far end.
Polyline PrincipalLine(const std::vector<Vec3f>& pts, const std::vector<uint32_t>& idx,
                       const Vec3& from) {
  Vec3 mean = Vec3::Zero();
  for (uint32_t i : idx) mean += pts[i].cast<double>();
  mean /= double(std::max<size_t>(idx.size(), 1));
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (uint32_t i : idx) {
    const Vec3 d = pts[i].cast<double>() - mean;
    C += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  Vec3 dir = eig.eigenvectors().col(2);
  if (dir.dot(mean - from) < 0) dir = -dir;
  double lo = 0, hi = 0;
  for (uint32_t i : idx) {
    const double t = (pts[i].cast<double>() - mean).dot(dir);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  if (hi - lo < 1e-6) hi = lo + 1e-6;
  return Polyline({mean + lo * dir, mean + hi * dir});
}

struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent[a] = b;
  }
};

}  // namespace

// ---------------------------------------------------------------- frames

AxisFrames::AxisFrames(const Polyline& axis) : points_(Distinct(axis.points())) {
  PB_CHECK(points_.size() >= 2, "an axis needs two distinct points");
  const size_t n = points_.size() - 1;
  s_.assign(points_.size(), 0.0);
  tangent_.resize(n);
  u_.resize(n);
  v_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3 d = points_[i + 1] - points_[i];
    s_[i + 1] = s_[i] + d.norm();
    tangent_[i] = d.normalized();
    // Parallel transport of the previous frame, so x, y do not twist.
    Vec3 u = i == 0 ? AnyPerpendicular(tangent_[0]) : u_[i - 1];
    u -= u.dot(tangent_[i]) * tangent_[i];
    if (u.norm() < 1e-9) u = AnyPerpendicular(tangent_[i]);
    u_[i] = u.normalized();
    v_[i] = tangent_[i].cross(u_[i]);
  }
}

double AxisFrames::SegmentDistance2(const Vec3& p, int i, double* t) const {
  const Vec3 d = points_[i + 1] - points_[i];
  double tt = (p - points_[i]).dot(d) / d.squaredNorm();
  // The end segments extend beyond the ends.
  if (i > 0) tt = std::max(tt, 0.0);
  if (i + 1 < num_segments()) tt = std::min(tt, 1.0);
  *t = tt;
  return (points_[i] + tt * d - p).squaredNorm();
}

AxisCoords AxisFrames::Local(const Vec3& p, int hint) const {
  const int n = num_segments();
  int best = -1;
  double best_d2 = kInf, best_t = 0;
  const auto scan = [&](int a, int b) {
    for (int i = a; i <= b; ++i) {
      double t;
      const double d2 = SegmentDistance2(p, i, &t);
      if (d2 < best_d2) {
        best_d2 = d2;
        best = i;
        best_t = t;
      }
    }
  };
  if (hint < 0 || hint >= n) {
    scan(0, n - 1);
  } else {
    // Search around the hint and widen while the best is at the window's edge.
    int lo = std::max(0, hint - 2), hi = std::min(n - 1, hint + 2);
    scan(lo, hi);
    while (best == lo && lo > 0) {
      const int nlo = std::max(0, lo - 4);
      scan(nlo, lo - 1);
      lo = nlo;
    }
    while (best == hi && hi < n - 1) {
      const int nhi = std::min(n - 1, hi + 4);
      scan(hi + 1, nhi);
      hi = nhi;
    }
  }
  const Vec3 d = points_[best + 1] - points_[best];
  const Vec3 q = p - (points_[best] + best_t * d);
  AxisCoords c;
  c.s = s_[best] + best_t * d.norm();
  c.x = q.dot(u_[best]);
  c.y = q.dot(v_[best]);
  c.segment = best;
  return c;
}

int AxisFrames::SegmentAt(double s) const {
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const int k = int(it - s_.begin()) - 1;
  return std::clamp(k, 0, num_segments() - 1);
}

Vec3 AxisFrames::World(double s, double x, double y) const {
  const int i = SegmentAt(s);
  return points_[i] + (s - s_[i]) * tangent_[i] + x * u_[i] + y * v_[i];
}

// ---------------------------------------------------------------- branches

std::vector<WoodBranch> TraceBranches(const std::vector<Vec3f>& points,
                                      const std::vector<uint32_t>& sources, double slice,
                                      double min_branch_length) {
  const size_t n = points.size();
  if (n == 0) return {};

  // Graph nodes: centroids of a voxel grid of half a slice.
  const double inv_g = 2.0 / slice;
  std::unordered_map<uint64_t, int> node_of_key;
  std::vector<int> node_of(n);
  std::vector<Vec3> sum;
  std::vector<int> count;
  for (size_t i = 0; i < n; ++i) {
    int64_t x, y, z;
    CellOf(points[i], inv_g, &x, &y, &z);
    const auto [it, inserted] = node_of_key.try_emplace(PackCell(x, y, z), int(sum.size()));
    if (inserted) {
      sum.push_back(Vec3::Zero());
      count.push_back(0);
    }
    node_of[i] = it->second;
    sum[it->second] += points[i].cast<double>();
    ++count[it->second];
  }
  const int m = int(sum.size());
  std::vector<Vec3f> nodes(m);
  for (int k = 0; k < m; ++k) nodes[k] = (sum[k] / count[k]).cast<float>();

  // Radius graph and Dijkstra from the sources.
  const double radius = 1.5 * slice;
  std::vector<std::vector<std::pair<int, float>>> adj(m);
  {
    const PointGrid grid(nodes, radius);
    grid.ForEachUniquePairWithin(radius, [&](uint32_t i, uint32_t j, float d2) {
      adj[i].emplace_back(int(j), std::sqrt(d2));
      adj[j].emplace_back(int(i), std::sqrt(d2));
    });
  }
  std::vector<double> dist(m, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  const auto run = [&]() {
    while (!queue.empty()) {
      const auto [d, k] = queue.top();
      queue.pop();
      if (d > dist[k]) continue;
      for (const auto& [j, w] : adj[k])
        if (d + w < dist[j]) {
          dist[j] = d + w;
          queue.emplace(dist[j], j);
        }
    }
  };
  const auto lowest_unreached = [&]() {
    int best = -1;
    for (int k = 0; k < m; ++k)
      if (dist[k] == kInf && (best < 0 || nodes[k].z() < nodes[best].z())) best = k;
    return best;
  };
  // Sources in separate patches: roots are the patches at an end of the
  // organ, from which it reaches (nearly) farthest, not a touch half-way
  // along (a cane brushing its spur again higher up).
  std::vector<char> is_source(m, 0);  // a root of the trace
  std::vector<int> source_nodes;
  for (uint32_t i : sources)
    if (i < n) source_nodes.push_back(node_of[i]);
  std::sort(source_nodes.begin(), source_nodes.end());
  source_nodes.erase(std::unique(source_nodes.begin(), source_nodes.end()), source_nodes.end());
  if (!source_nodes.empty()) {
    std::vector<int> patch_of(m, -1);
    std::vector<std::vector<int>> patches;
    for (int k : source_nodes) patch_of[k] = -2;
    for (int k : source_nodes) {
      if (patch_of[k] != -2) continue;
      patches.emplace_back();
      std::vector<int> stack{k};
      patch_of[k] = int(patches.size()) - 1;
      while (!stack.empty()) {
        const int a = stack.back();
        stack.pop_back();
        patches.back().push_back(a);
        for (const auto& [j, w] : adj[a])
          if (patch_of[j] == -2) {
            patch_of[j] = patch_of[k];
            stack.push_back(j);
          }
      }
    }
    std::vector<double> reach(patches.size(), 0.0);
    if (patches.size() > 1) {
      for (size_t p = 0; p < patches.size(); ++p) {
        std::fill(dist.begin(), dist.end(), kInf);
        for (int k : patches[p]) {
          dist[k] = 0.0;
          queue.emplace(0.0, k);
        }
        run();
        for (double d : dist)
          if (d != kInf) reach[p] = std::max(reach[p], d);
      }
      std::fill(dist.begin(), dist.end(), kInf);
    }
    // Patches that reach nearly as far are ends too: bases of several canes
    // that touch one another near the parent.
    const double best_reach = *std::max_element(reach.begin(), reach.end());
    for (size_t p = 0; p < patches.size(); ++p) {
      if (reach[p] < 0.9 * best_reach) continue;
      for (int k : patches[p]) {
        dist[k] = 0.0;
        is_source[k] = 1;
        queue.emplace(0.0, k);
      }
    }
  }
  if (queue.empty()) {
    const int k = lowest_unreached();
    dist[k] = 0.0;
    is_source[k] = 1;
    queue.emplace(0.0, k);
  }
  run();
  // Pieces the radius graph does not connect start their own trees.
  for (int k = lowest_unreached(); k >= 0; k = lowest_unreached()) {
    dist[k] = 0.0;
    queue.emplace(0.0, k);
    run();
  }

  // Slices of geodesic distance, split into connected pieces ("components").
  std::vector<int> bin(m);
  for (int k = 0; k < m; ++k) bin[k] = int(std::floor(dist[k] / slice));
  DisjointSets sets(m);
  for (int k = 0; k < m; ++k)
    for (const auto& [j, w] : adj[k])
      if (bin[j] == bin[k]) sets.Union(k, j);
  std::vector<int> comp(m, -1), comp_of_root(m, -1);
  int nc = 0;
  for (int k = 0; k < m; ++k) {
    const int r = sets.Find(k);
    if (comp_of_root[r] < 0) comp_of_root[r] = nc++;
    comp[k] = comp_of_root[r];
  }
  std::vector<int> comp_bin(nc, 0);
  std::vector<char> comp_source(nc, 0);
  std::vector<double> dmax(nc, 0.0), dmin(nc, kInf);
  std::vector<Vec3> csum(nc, Vec3::Zero());
  std::vector<int> cpoints(nc, 0);
  for (int k = 0; k < m; ++k) {
    const int c = comp[k];
    comp_bin[c] = bin[k];
    dmax[c] = std::max(dmax[c], dist[k]);
    dmin[c] = std::min(dmin[c], dist[k]);
    csum[c] += sum[k];
    cpoints[c] += count[k];
    comp_source[c] |= is_source[k];
  }

  // Each piece's parent: the linked piece of the nearest lower slice that
  // shares the most graph edges with it.
  std::vector<std::unordered_map<int, int>> links(nc);
  for (int k = 0; k < m; ++k)
    for (const auto& [j, w] : adj[k])
      if (bin[j] < bin[k]) ++links[comp[k]][comp[j]];
  std::vector<int> parent(nc, -1);
  for (int c = 0; c < nc; ++c) {
    int best = -1, best_bin = -1, best_count = 0;
    for (const auto& [p, cnt] : links[c]) {
      const bool better = comp_bin[p] > best_bin ||
                          (comp_bin[p] == best_bin &&
                           (cnt > best_count || (cnt == best_count && p < best)));
      if (better) {
        best = p;
        best_bin = comp_bin[p];
        best_count = cnt;
      }
    }
    parent[c] = best;
  }

  // Branches: repeatedly the farthest unassigned piece, traced back to an
  // assigned piece (the junction) or a root.
  std::vector<int> order(nc);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return dmax[a] != dmax[b] ? dmax[a] > dmax[b] : a < b;
  });
  std::vector<int> assigned(nc, -1), axis_pos(nc, 0);
  struct Build {
    std::vector<int> path;  // base to tip
    int parent_branch = -1;
    int parent_pos = 0;
    double length = 0.0;
    bool from_root = false;
  };
  std::vector<Build> builds;
  for (int c : order) {
    if (assigned[c] >= 0) continue;
    std::vector<int> path;
    int x = c;
    while (x >= 0 && assigned[x] < 0) {
      path.push_back(x);
      x = parent[x];
    }
    const int junction = x;
    const double base_d = junction >= 0 ? dmax[junction] : dmin[path.back()];
    const double length = dmax[c] - base_d;
    if (builds.empty() || length >= min_branch_length) {
      std::reverse(path.begin(), path.end());
      const int b = int(builds.size());
      for (size_t k = 0; k < path.size(); ++k) {
        assigned[path[k]] = b;
        axis_pos[path[k]] = int(k);
      }
      builds.push_back({path, junction >= 0 ? assigned[junction] : -1,
                        junction >= 0 ? axis_pos[junction] : 0, length,
                        junction < 0 && comp_source[path.front()]});
    } else {
      const int b = junction >= 0 ? assigned[junction] : 0;
      const int pos = junction >= 0 ? axis_pos[junction] : 0;
      for (int p : path) {
        assigned[p] = b;
        axis_pos[p] = pos;
      }
    }
  }

  std::vector<WoodBranch> out(builds.size());
  for (size_t i = 0; i < n; ++i) out[assigned[comp[node_of[i]]]].points.push_back(uint32_t(i));
  for (size_t b = 0; b < builds.size(); ++b) {
    WoodBranch& br = out[b];
    br.parent_branch = builds[b].parent_branch;
    br.parent_pos = builds[b].parent_pos;
    br.from_root = b == 0 || builds[b].from_root;
    br.length = builds[b].length;
    // One rough-axis vertex per piece of the path (kept so that a point's
    // hint is also its position along the path).
    std::vector<Vec3> centres;
    for (int c : builds[b].path) centres.push_back(csum[c] / cpoints[c]);
    centres = Smooth121(Smooth121(centres));
    if (Distinct(centres).size() >= 2) {
      br.rough_axis = Polyline(centres);
    } else {
      const Vec3 from = centres.empty() ? Vec3(points[br.points.front()].cast<double>()) : centres[0];
      br.rough_axis = PrincipalLine(points, br.points, from);
    }
    const int nseg = int(br.rough_axis.points().size()) - 1;
    br.hints.resize(br.points.size());
    for (size_t k = 0; k < br.points.size(); ++k)
      br.hints[k] = std::clamp(axis_pos[comp[node_of[br.points[k]]]], 0, std::max(nseg - 1, 0));
  }
  return out;
}

std::vector<WoodBranch> PairCrossings(const std::vector<Vec3f>& points,
                                      const std::vector<WoodBranch>& branches, double slice,
                                      double root_zone) {
  if (branches.size() < 2) return branches;
  const int nb = int(branches.size());

  // Junctions on each branch: its children's joining positions, those
  // closer than 3 cm taken as one (where two canes cross at a shallow angle
  // their points mix over a few centimetres, and the side paths of the
  // crossing leave at different places).
  const int merge_gap = std::max(1, int(std::round(0.03 / slice)));
  struct Junction {
    int branch = -1;
    int pos = 0;
    bool root = false;
    std::vector<int> pieces;  // pieces meeting here
    std::vector<bool> outward;  // piece starts here (true) or ends here (false)
  };
  std::vector<Junction> junctions;
  std::vector<int> junction_of_child(nb, -1);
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
      junction_of_child[kids[k].second] = int(junctions.size()) - 1;
    }
  }

  // Pieces: each branch cut at its junctions.
  struct Piece {
    int branch;
    int lo, hi;  // rough-axis vertex range [lo, hi]
    int start_junction = -1, end_junction = -1;
  };
  std::vector<Piece> pieces;
  std::vector<std::vector<int>> pieces_of_branch(nb);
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

  // Each point goes to the piece whose vertex range holds its hint (a cut
  // vertex to the piece before the cut).
  std::vector<std::vector<std::pair<uint32_t, int>>> piece_points(pieces.size());  // (point, hint)
  for (int b = 0; b < nb; ++b) {
    const WoodBranch& br = branches[b];
    for (size_t i = 0; i < br.points.size(); ++i) {
      const int h = br.hints[i];
      for (int p : pieces_of_branch[b]) {
        const Piece& P = pieces[p];
        const bool first = p == pieces_of_branch[b].front();
        if (h <= P.hi && (h > P.lo || (first && h == P.lo))) {
          piece_points[p].emplace_back(br.points[i], h);
          break;
        }
      }
    }
  }
  // Pair the pieces at each junction: per piece a tube fit over 1.2 to
  // 4 cm from the junction (nearer, the canes' points mix) gives the
  // direction away from the junction and the radius.
  const int skip = std::max(1, int(std::round(0.012 / slice)));
  const int reach = std::max(skip + 2, int(std::round(0.04 / slice)));
  std::vector<std::array<int, 2>> link(pieces.size(), {-1, -1});  // partner at start / end
  for (size_t j = 0; j < junctions.size(); ++j) {
    const Junction& J = junctions[j];
    if (J.root || J.pieces.size() < 2) continue;
    const auto& jax = branches[J.branch].rough_axis.points();
    const Vec3 at = jax[std::clamp(J.pos, 0, int(jax.size()) - 1)];
    std::vector<Vec3> dir(J.pieces.size(), Vec3::Zero());
    std::vector<double> rad(J.pieces.size(), 0.0);
    for (size_t k = 0; k < J.pieces.size(); ++k) {
      const Piece& P = pieces[J.pieces[k]];
      const WoodBranch& br = branches[P.branch];
      const auto& ax = br.rough_axis.points();
      // Vertex range [a, b] of the piece, counted from the junction.
      const int a = J.outward[k] ? std::min(P.lo + skip, P.hi) : std::max(P.hi - reach, P.lo);
      const int b = J.outward[k] ? std::min(P.lo + reach, P.hi) : std::max(P.hi - skip, P.lo);
      const int far = J.outward[k] ? b : a;
      Vec3 d = ax[far] - at;
      std::vector<Vec3f> local;
      std::vector<int> hints;
      for (const auto& [i, h] : piece_points[J.pieces[k]])
        if (h >= a && h <= b) {
          local.push_back(points[i]);
          hints.push_back(h - a);
        }
      std::vector<Vec3> sub(ax.begin() + a, ax.begin() + b + 1);
      if (local.size() >= 30 && Distinct(sub).size() >= 2) {
        TubeFitOptions options;
        options.slice_length = slice;
        const TubeFit fit = FitTube(local, Polyline(sub), hints, options);
        if (fit.measured_slices > 0 && !fit.axis.empty()) {
          // The lower quartile: slices where a crossing cane's points mix
          // in only ever come out too wide.
          std::vector<double> r = fit.radius;
          std::nth_element(r.begin(), r.begin() + r.size() / 4, r.end());
          rad[k] = r[r.size() / 4];
          const auto& fa = fit.axis.points();
          d = J.outward[k] ? Vec3(fa.back() - fa.front()) : Vec3(fa.front() - fa.back());
        }
      }
      dir[k] = d.norm() > 1e-9 ? Vec3(d.normalized()) : Vec3::Zero();
    }
    // Cost of a pair: cosine of the angle between the directions (-1:
    // straight on) plus twice the relative radius difference, at most 0.3
    // (a radius from mixed points is unreliable); acceptable below -0.5. The pairing with the most acceptable pairs, then the
    // least total cost, wins (few pieces meet: enumerate).
    const int np = int(dir.size());
    std::vector<std::vector<double>> cost(np, std::vector<double>(np, 0.0));
    for (int a = 0; a < np; ++a)
      for (int b = 0; b < np; ++b) {
        cost[a][b] = dir[a].dot(dir[b]);
        if (rad[a] > 0 && rad[b] > 0)
          cost[a][b] += std::min(0.3, 2.0 * std::abs(rad[a] - rad[b]) / std::max(rad[a], rad[b]));
      }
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
    for (int a = 0; a < np; ++a) {
      const int b = best_partner[a];
      if (b < 0) continue;
      link[J.pieces[a]][J.outward[a] ? 0 : 1] = J.pieces[b];
    }
  }

  // Walk the chains of linked pieces; the chain with the root piece first.
  std::vector<bool> visited(pieces.size(), false);
  std::vector<WoodBranch> out;
  const auto walk = [&](int first, bool forward) {
    // forward: enter `first` at its start.
    struct Step {
      int piece;
      bool forward;
    };
    std::vector<Step> steps;
    int p = first;
    bool fwd = forward;
    while (p >= 0 && !visited[p]) {
      visited[p] = true;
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
      for (const auto& [i, h] : piece_points[steps[k].piece]) {
        path.points.push_back(i);
        path.hints.push_back(offset[k] + (steps[k].forward ? h - P.lo : P.hi - h));
      }
    }
    const std::vector<Vec3> distinct = Distinct(axis);
    path.rough_axis = distinct.size() >= 2 ? Polyline(axis) : Polyline(distinct);
    const int nseg = std::max(int(axis.size()) - 1, 1);
    for (int& h : path.hints) h = std::clamp(h, 0, nseg - 1);
    // Which ends of the chain sit at the root (the root piece's start, or a
    // junction beside the root, where nothing was paired)?
    const auto at_root = [&](const Step& st, bool entry) {
      const Piece& P = pieces[st.piece];
      const bool start_side = entry == st.forward;
      const int j = start_side ? P.start_junction : P.end_junction;
      if (j >= 0) return junctions[j].root;
      return start_side && st.piece == pieces_of_branch[P.branch].front() &&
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
    out.push_back(std::move(path));
  };
  // The root piece starts at the root, where nothing links: its chain first.
  walk(pieces_of_branch[0].front(), true);
  for (size_t p = 0; p < pieces.size(); ++p) {
    if (visited[p]) continue;
    // Back up to the start of p's chain, then walk it.
    int q = int(p);
    bool fwd = true;
    std::vector<bool> seen(pieces.size(), false);
    while (true) {
      seen[q] = true;
      const int prev = link[q][fwd ? 0 : 1];
      if (prev < 0 || visited[prev] || seen[prev]) break;
      fwd = link[prev][1] == q;
      q = prev;
    }
    walk(q, fwd);
  }
  // Canes leaving the root together share its first slices: each point
  // within `root_zone` of the root goes to the cane that reaches it first
  // along the surface, by a Dijkstra from every cane's points beyond the
  // root zone (each cane's surface leads back to its own base; the other
  // cane only through where they touch).
  {
    const int k1 = std::max(1, int(std::round(root_zone / slice)));
    std::vector<size_t> rooted;
    for (size_t p = 0; p < out.size(); ++p)
      if (out[p].from_root) rooted.push_back(p);
    if (rooted.size() > 1) {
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
  }
  // Paths that are empty (pieces without points) are dropped.
  std::erase_if(out, [](const WoodBranch& b) { return b.points.empty(); });
  return out;
}

// ---------------------------------------------------------------- tube fit

namespace {

// Centre of a circular arc seen from one side when no circle fit is
// possible: the arc's centroid lies 2r/pi towards the viewer (bulge side)
// from the centre for a half circle; r is half the chord.
void HalfCylinderCentre(const std::vector<Vec2>& xy, Vec2* centre, double* radius) {
  Vec2 mean = Vec2::Zero();
  for (const Vec2& p : xy) mean += p;
  mean /= double(xy.size());
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const Vec2& p : xy) C += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(C);
  const Vec2 e1 = eig.eigenvectors().col(1);
  double lo = kInf, hi = -kInf;
  for (const Vec2& p : xy) {
    lo = std::min(lo, (p - mean).dot(e1));
    hi = std::max(hi, (p - mean).dot(e1));
  }
  *radius = 0.5 * (hi - lo);
  const Vec2 chord_mid = mean + 0.5 * (lo + hi) * e1;
  // The chord's ends lie on the concave side of the centroid.
  Vec2 lo_pt = Vec2::Zero(), hi_pt = Vec2::Zero();
  for (const Vec2& p : xy) {
    const double t = (p - mean).dot(e1);
    if (t == lo) lo_pt = p;
    if (t == hi) hi_pt = p;
  }
  Vec2 bulge = mean - 0.5 * (lo_pt + hi_pt);
  bulge -= bulge.dot(e1) * e1;
  if (bulge.norm() < 1e-12) {
    *centre = chord_mid;
    return;
  }
  *centre = mean - bulge.normalized() * (2.0 * *radius / M_PI);
}

}  // namespace

TubeFit FitTube(const std::vector<Vec3f>& points, const Polyline& rough_axis,
                const std::vector<int>& hints, const TubeFitOptions& options) {
  TubeFit fit;
  const double slice = options.slice_length;
  Polyline axis = rough_axis;
  bool hints_valid = true;
  if (Distinct(axis.points()).size() < 2 || points.empty()) {
    std::vector<uint32_t> all(points.size());
    std::iota(all.begin(), all.end(), 0u);
    if (points.empty()) return fit;
    axis = PrincipalLine(points, all, rough_axis.points().empty()
                                          ? Vec3(points[0].cast<double>())
                                          : rough_axis.points()[0]);
  }
  // A rough axis that doubles back (a vertex where it turns by more than
  // 90 degrees) would fold the fit: drop such vertices.
  {
    std::vector<Vec3> v = Distinct(axis.points());
    bool changed = false;
    for (size_t i = 1; i + 1 < v.size();) {
      if ((v[i] - v[i - 1]).dot(v[i + 1] - v[i]) < 0) {
        v.erase(v.begin() + i);
        changed = true;
        if (i > 1) --i;
      } else {
        ++i;
      }
    }
    if (changed && v.size() >= 2) {
      axis = Polyline(v);
      hints_valid = false;
    }
  }
  std::vector<int> hint = hints_valid ? hints : std::vector<int>();
  hint.resize(points.size(), -1);
  std::vector<double> radius;
  std::vector<bool> measured;

  for (int pass = 0; pass < options.iterations; ++pass) {
    const AxisFrames frames(axis);
    std::vector<AxisCoords> coords(points.size());
    double smin = kInf, smax = -kInf;
    for (size_t i = 0; i < points.size(); ++i) {
      coords[i] = frames.Local(points[i].cast<double>(), hint[i]);
      smin = std::min(smin, coords[i].s);
      smax = std::max(smax, coords[i].s);
    }
    const int nb = std::max(1, int(std::ceil((smax - smin) / slice)));
    std::vector<std::vector<uint32_t>> bins(nb);
    std::vector<int> bin_of(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      bin_of[i] = std::clamp(int((coords[i].s - smin) / slice), 0, nb - 1);
      bins[bin_of[i]].push_back(uint32_t(i));
    }

    // Per slice: a free circle fit, or the centre with the median radius.
    struct Slice {
      double s = 0;
      std::vector<Vec2> xy;
      CircleFit fit;
    };
    std::vector<Slice> slices(nb);
    std::vector<double> good_radii;
    for (int b = 0; b < nb; ++b) {
      Slice& sl = slices[b];
      if (int(bins[b].size()) < options.min_slice_points) continue;
      double ssum = 0;
      for (uint32_t i : bins[b]) {
        sl.xy.emplace_back(coords[i].x, coords[i].y);
        ssum += coords[i].s;
      }
      sl.s = ssum / bins[b].size();
      sl.fit = FitCircle(sl.xy);
      if (sl.fit.ok) good_radii.push_back(sl.fit.radius);
    }
    const double r_med = Median(good_radii);

    std::vector<Vec3> centres;
    std::vector<double> radii;
    std::vector<bool> meas;
    std::vector<int> vertex_of_bin(nb, -1);
    for (int b = 0; b < nb; ++b) {
      Slice& sl = slices[b];
      if (sl.xy.empty()) continue;
      // A free fit whose radius is far from the others' is not trusted.
      bool free_ok = sl.fit.ok && (r_med <= 0 || (sl.fit.radius > 0.5 * r_med &&
                                                  sl.fit.radius < 2.0 * r_med));
      Vec2 c;
      double r;
      if (free_ok) {
        c = sl.fit.centre;
        r = sl.fit.radius;
      } else if (r_med > 0) {
        const CircleFit fixed = FitCircleFixedRadius(sl.xy, r_med, Vec2::Zero());
        if (!fixed.ok || fixed.centre.norm() > 2.0 * r_med) continue;
        c = fixed.centre;
        r = r_med;
      } else {
        HalfCylinderCentre(sl.xy, &c, &r);
      }
      vertex_of_bin[b] = int(centres.size());
      centres.push_back(frames.World(sl.s, c.x(), c.y()));
      radii.push_back(r);
      meas.push_back(free_ok);
    }
    if (centres.size() < 2) break;

    // A centre far off the line of its neighbours is a bad fit: replace it.
    std::vector<Vec3> fixed_centres = centres;
    const double jump = std::max(slice, r_med);
    for (size_t i = 1; i + 1 < centres.size(); ++i) {
      const Vec3 mid = 0.5 * (centres[i - 1] + centres[i + 1]);
      if ((centres[i] - mid).norm() > jump) fixed_centres[i] = mid;
    }
    std::vector<Vec3> v = Smooth121(fixed_centres);

    // Extend the axis to the points' extent along it.
    const int first_bin = int(std::find_if(vertex_of_bin.begin(), vertex_of_bin.end(),
                                           [](int k) { return k >= 0; }) -
                              vertex_of_bin.begin());
    std::vector<Vec3> ext;
    const Vec3 t0 = (v[1] - v[0]).normalized();
    const Vec3 t1 = (v[v.size() - 1] - v[v.size() - 2]).normalized();
    const double s_first = slices[first_bin].s;
    double s_last = 0;
    for (int b = nb - 1; b >= 0; --b)
      if (vertex_of_bin[b] >= 0) {
        s_last = slices[b].s;
        break;
      }
    const bool pre = s_first - smin > 1e-5, post = smax - s_last > 1e-5;
    if (pre) ext.push_back(v.front() - t0 * (s_first - smin));
    ext.insert(ext.end(), v.begin(), v.end());
    if (post) ext.push_back(v.back() + t1 * (smax - s_last));
    if (pre) {
      radii.insert(radii.begin(), radii.front());
      meas.insert(meas.begin(), false);
    }
    if (post) {
      radii.push_back(radii.back());
      meas.push_back(false);
    }
    const std::vector<Vec3> distinct = Distinct(ext);
    if (distinct.size() != ext.size() || distinct.size() < 2) break;
    axis = Polyline(ext);
    radius = radii;
    measured = meas;
    fit.measured_slices = int(std::count(meas.begin(), meas.end(), true));

    // Next pass' hints: the vertex of each point's slice (or the nearest before).
    int last = 0;
    for (int b = 0; b < nb; ++b) {
      if (vertex_of_bin[b] >= 0) last = vertex_of_bin[b] + (pre ? 1 : 0);
      vertex_of_bin[b] = last;
    }
    const int nseg = int(ext.size()) - 1;
    for (size_t i = 0; i < points.size(); ++i)
      hint[i] = std::clamp(vertex_of_bin[bin_of[i]], 0, nseg - 1);
  }

  fit.axis = axis;
  const size_t nv = axis.points().size();
  if (radius.size() != nv) {
    radius.assign(nv, 0.0);
    measured.assign(nv, false);
  }
  // Unmeasured radii from measured neighbours, then a median of five.
  std::vector<double> good;
  for (size_t i = 0; i < nv; ++i)
    if (measured[i]) good.push_back(radius[i]);
  const double global = Median(good);
  std::vector<double> r = radius;
  for (size_t i = 0; i < nv; ++i) {
    if (measured[i]) continue;
    std::vector<double> near;
    for (size_t j = (i >= 3 ? i - 3 : 0); j < std::min(nv, i + 4); ++j)
      if (measured[j]) near.push_back(radius[j]);
    r[i] = !near.empty() ? Median(near) : (global > 0 ? global : radius[i]);
  }
  fit.radius.resize(nv);
  for (size_t i = 0; i < nv; ++i) {
    std::vector<double> win;
    for (size_t j = (i >= 2 ? i - 2 : 0); j < std::min(nv, i + 3); ++j) win.push_back(r[j]);
    fit.radius[i] = Median(win);
  }

  const AxisFrames frames(axis);
  fit.coords.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    fit.coords[i] = frames.Local(points[i].cast<double>(), hint[i]);
  return fit;
}

void ReverseAxis(Polyline* axis, std::vector<double>* radius) {
  const auto& pts = axis->points();
  *axis = Polyline(std::vector<Vec3>(pts.rbegin(), pts.rend()));
  std::reverse(radius->begin(), radius->end());
}

double StartAxisAt(const Vec3& base, Polyline* axis, std::vector<double>* radius) {
  std::vector<Vec3> pts = axis->points();
  std::vector<double> r = *radius;
  size_t first = 0;
  while (first + 2 < pts.size() && (pts[first] - base).dot(pts[first + 1] - pts[first]) <= 0)
    ++first;
  const double dropped = axis->arc_lengths()[first];
  pts.erase(pts.begin(), pts.begin() + first);
  r.erase(r.begin(), r.begin() + first);
  const double gap = (pts.front() - base).norm();
  if (gap > 1e-6) {
    pts.insert(pts.begin(), base);
    r.insert(r.begin(), r.front());
  }
  *axis = Polyline(pts);
  *radius = r;
  return gap - dropped;
}

// ---------------------------------------------------------------- thickness

ThicknessEstimate EstimateThickness(const std::vector<AxisCoords>& coords, double s0, double s1,
                                    int segments) {
  ThicknessEstimate est;
  const double span = s1 - s0;
  if (!(span > 0) || segments < 1) return est;
  const double seg = span / segments;
  std::vector<std::vector<Vec2>> parts(segments);
  for (const AxisCoords& c : coords) {
    if (c.s < s0 || c.s >= s1) continue;
    const int k = std::clamp(int((c.s - s0) / seg), 0, segments - 1);
    parts[k].emplace_back(c.x, c.y);
  }
  CircleFitOptions options;
  options.min_points = 10;
  std::vector<double> ds, ss;
  for (int k = 0; k < segments; ++k) {
    const CircleFit f = FitCircle(parts[k], options);
    if (!f.ok) continue;
    ds.push_back(2.0 * f.radius);
    ss.push_back(s0 + (k + 0.5) * seg);
  }
  if (ds.empty()) return est;

  // Parts far from the median (a neighbouring organ, a bad fit) are dropped.
  const double med = Median(ds);
  std::vector<double> dev(ds.size());
  for (size_t i = 0; i < ds.size(); ++i) dev[i] = std::abs(ds[i] - med);
  const double limit = std::max(3.0 * 1.4826 * Median(dev), 0.02 * med);
  for (size_t i = 0; i < ds.size(); ++i)
    if (std::abs(ds[i] - med) <= limit) {
      est.segment_s.push_back(ss[i]);
      est.segment_diameter.push_back(ds[i]);
    }
  const auto& kd = est.segment_diameter;
  const auto& ks = est.segment_s;
  const size_t n = kd.size();
  const double mean = std::accumulate(kd.begin(), kd.end(), 0.0) / n;
  const double lo_s = *std::min_element(ks.begin(), ks.end());
  const double hi_s = *std::max_element(ks.begin(), ks.end());
  if (n >= 4 && hi_s - lo_s >= 0.4 * span) {
    // Least-squares line d = a + b s, averaged over [s0, s1].
    const double ms = std::accumulate(ks.begin(), ks.end(), 0.0) / n;
    double sxx = 0, sxy = 0;
    for (size_t i = 0; i < n; ++i) {
      sxx += (ks[i] - ms) * (ks[i] - ms);
      sxy += (ks[i] - ms) * (kd[i] - mean);
    }
    const double b = sxx > 0 ? sxy / sxx : 0.0;
    const double line_mean = mean + b * (0.5 * (s0 + s1) - ms);
    est.diameter = std::clamp(line_mean, *std::min_element(kd.begin(), kd.end()),
                              *std::max_element(kd.begin(), kd.end()));
  } else {
    est.diameter = mean;
  }
  return est;
}

}  // namespace pb::pipeline
