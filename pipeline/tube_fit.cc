#include "pipeline/tube_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "core/stats.h"
#include "pipeline/circle_fit.h"

namespace pb::pipeline {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

// A rough axis that doubles back (a vertex where it turns by more than 90
// degrees) would fold the fit: drops such vertices. Returns whether it did.
bool DropFoldingVertices(Polyline* axis) {
  std::vector<Vec3> v = DistinctVertices(axis->points());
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
  if (!changed || v.size() < 2) return false;
  *axis = Polyline(v);
  return true;
}

// The points in the current axis' coordinates, binned into slices along it.
struct SliceBins {
  std::vector<AxisCoords> coords;
  double smin = kInf, smax = -kInf;
  std::vector<std::vector<uint32_t>> bins;  // per slice: its points
  std::vector<int> bin_of;                  // per point: its slice
};

SliceBins BinAlongAxis(const AxisFrames& frames, const std::vector<Vec3f>& points,
                       const std::vector<int>& hint, double slice) {
  SliceBins sb;
  sb.coords.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    sb.coords[i] = frames.Local(points[i].cast<double>(), hint[i]);
    sb.smin = std::min(sb.smin, sb.coords[i].s);
    sb.smax = std::max(sb.smax, sb.coords[i].s);
  }
  const int nb = std::max(1, int(std::ceil((sb.smax - sb.smin) / slice)));
  sb.bins.resize(nb);
  sb.bin_of.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    sb.bin_of[i] = std::clamp(int((sb.coords[i].s - sb.smin) / slice), 0, nb - 1);
    sb.bins[sb.bin_of[i]].push_back(uint32_t(i));
  }
  return sb;
}

struct Slice {
  double s = 0;
  std::vector<Vec2> xy;
  CircleFit fit;
};

// Per slice with enough points: its mean arc length, cross-section points
// and free circle fit. *r_med: the median radius of the good fits.
std::vector<Slice> FitSlices(const SliceBins& sb, int min_slice_points, double* r_med) {
  const int nb = int(sb.bins.size());
  std::vector<Slice> slices(nb);
  std::vector<double> good_radii;
  for (int b = 0; b < nb; ++b) {
    Slice& sl = slices[b];
    if (int(sb.bins[b].size()) < min_slice_points) continue;
    double ssum = 0;
    for (uint32_t i : sb.bins[b]) {
      sl.xy.emplace_back(sb.coords[i].x, sb.coords[i].y);
      ssum += sb.coords[i].s;
    }
    sl.s = ssum / sb.bins[b].size();
    sl.fit = FitCircle(sl.xy);
    if (sl.fit.ok) good_radii.push_back(sl.fit.radius);
  }
  *r_med = Median(good_radii);
  return slices;
}

// The axis vertices of a pass: one per slice that gives a centre.
struct SliceCentres {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  std::vector<bool> measured;      // radius from a free circle fit
  std::vector<int> vertex_of_bin;  // per slice (-1: none)
};

// Per slice: a free circle fit, or the centre with the median radius.
SliceCentres CentresOf(const AxisFrames& frames, const std::vector<Slice>& slices, double r_med) {
  const int nb = int(slices.size());
  SliceCentres out;
  out.vertex_of_bin.assign(nb, -1);
  for (int b = 0; b < nb; ++b) {
    const Slice& sl = slices[b];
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
    out.vertex_of_bin[b] = int(out.centres.size());
    out.centres.push_back(frames.World(sl.s, c.x(), c.y()));
    out.radii.push_back(r);
    out.measured.push_back(free_ok);
  }
  return out;
}

// A centre far off the line of its neighbours is a bad fit: replace it.
std::vector<Vec3> ReplaceJumps(const std::vector<Vec3>& centres, double jump) {
  std::vector<Vec3> fixed_centres = centres;
  for (size_t i = 1; i + 1 < centres.size(); ++i) {
    const Vec3 mid = 0.5 * (centres[i - 1] + centres[i + 1]);
    if ((centres[i] - mid).norm() > jump) fixed_centres[i] = mid;
  }
  return fixed_centres;
}

// Extend the axis `v` to the points' extent along it, an unmeasured copy
// of the end radius for each vertex added. *pre: a vertex was prepended.
std::vector<Vec3> ExtendToPoints(const std::vector<Vec3>& v, const std::vector<Slice>& slices,
                                 const SliceBins& sb, SliceCentres* sc, bool* pre) {
  const std::vector<int>& vertex_of_bin = sc->vertex_of_bin;
  const int nb = int(vertex_of_bin.size());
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
  *pre = s_first - sb.smin > 1e-5;
  const bool post = sb.smax - s_last > 1e-5;
  if (*pre) ext.push_back(v.front() - t0 * (s_first - sb.smin));
  ext.insert(ext.end(), v.begin(), v.end());
  if (post) ext.push_back(v.back() + t1 * (sb.smax - s_last));
  if (*pre) {
    sc->radii.insert(sc->radii.begin(), sc->radii.front());
    sc->measured.insert(sc->measured.begin(), false);
  }
  if (post) {
    sc->radii.push_back(sc->radii.back());
    sc->measured.push_back(false);
  }
  return ext;
}

// One refinement pass: the axis through the slices' centres, smoothed and
// extended to the points, with its radii and the next pass' hints. Returns
// false, changing nothing, when the pass gives no usable axis.
bool RefinePass(const std::vector<Vec3f>& points, const TubeFitOptions& options, Polyline* axis,
                std::vector<int>* hint, std::vector<double>* radius, std::vector<bool>* measured,
                int* measured_slices) {
  const double slice = options.slice_length;
  const AxisFrames frames(*axis);
  const SliceBins sb = BinAlongAxis(frames, points, *hint, slice);
  double r_med;
  const std::vector<Slice> slices = FitSlices(sb, options.min_slice_points, &r_med);
  SliceCentres sc = CentresOf(frames, slices, r_med);
  if (sc.centres.size() < 2) return false;
  const std::vector<Vec3> v = Smooth121(ReplaceJumps(sc.centres, std::max(slice, r_med)));
  bool pre;
  const std::vector<Vec3> ext = ExtendToPoints(v, slices, sb, &sc, &pre);
  const std::vector<Vec3> distinct = DistinctVertices(ext);
  if (distinct.size() != ext.size() || distinct.size() < 2) return false;
  *axis = Polyline(ext);
  *radius = sc.radii;
  *measured = sc.measured;
  *measured_slices = int(std::count(sc.measured.begin(), sc.measured.end(), true));

  // Next pass' hints: the vertex of each point's slice (or the nearest before).
  std::vector<int>& vertex_of_bin = sc.vertex_of_bin;
  int last = 0;
  for (int b = 0; b < int(vertex_of_bin.size()); ++b) {
    if (vertex_of_bin[b] >= 0) last = vertex_of_bin[b] + (pre ? 1 : 0);
    vertex_of_bin[b] = last;
  }
  const int nseg = int(ext.size()) - 1;
  for (size_t i = 0; i < points.size(); ++i)
    (*hint)[i] = std::clamp(vertex_of_bin[sb.bin_of[i]], 0, nseg - 1);
  return true;
}

// Unmeasured radii from measured neighbours, then a median of five.
std::vector<double> SmoothRadii(size_t nv, std::vector<double> radius, std::vector<bool> measured) {
  if (radius.size() != nv) {
    radius.assign(nv, 0.0);
    measured.assign(nv, false);
  }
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
  std::vector<double> out(nv);
  for (size_t i = 0; i < nv; ++i) {
    std::vector<double> win;
    for (size_t j = (i >= 2 ? i - 2 : 0); j < std::min(nv, i + 3); ++j) win.push_back(r[j]);
    out[i] = Median(win);
  }
  return out;
}

}  // namespace

TubeFit FitTube(const std::vector<Vec3f>& points, const Polyline& rough_axis,
                const std::vector<int>& hints, const TubeFitOptions& options) {
  TubeFit fit;
  Polyline axis = rough_axis;
  if (DistinctVertices(axis.points()).size() < 2 || points.empty()) {
    std::vector<uint32_t> all(points.size());
    std::iota(all.begin(), all.end(), 0u);
    if (points.empty()) return fit;
    axis = PrincipalLine(points, all, rough_axis.points().empty()
                                          ? Vec3(points[0].cast<double>())
                                          : rough_axis.points()[0]);
  }
  // Hints index the rough axis' segments: dropping vertices voids them.
  const bool hints_valid = !DropFoldingVertices(&axis);
  std::vector<int> hint = hints_valid ? hints : std::vector<int>();
  hint.resize(points.size(), -1);
  std::vector<double> radius;
  std::vector<bool> measured;
  for (int pass = 0; pass < options.iterations; ++pass)
    if (!RefinePass(points, options, &axis, &hint, &radius, &measured, &fit.measured_slices))
      break;

  fit.axis = axis;
  fit.radius = SmoothRadii(axis.points().size(), radius, measured);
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
