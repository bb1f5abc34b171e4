#include "pipeline/registration.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

// PCL stays in this file: its headers are slow to compile and the public
// headers expose only our types.
#include <Eigen/Eigenvalues>
#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/correspondence_estimation.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>

#include "core/error.h"
#include "pipeline/neighbors.h"

namespace pb::pipeline {

std::string_view FrameUseName(FrameUse u) {
  switch (u) {
    case FrameUse::kUsed: return "used";
    case FrameUse::kNoDepth: return "no_depth";
    case FrameUse::kNotMatched: return "not_matched";
    case FrameUse::kDiscarded: return "discarded";
    case FrameUse::kNotKeyframe: return "not_keyframe";
  }
  return "?";
}

void RegistrationParams::Validate() const {
  // Normals need neighbours: a radius within one voxel finds none.
  if (method != "none" && objective == "point_to_plane" && !(normal_radius > voxel_size)) {
    std::ostringstream os;
    os << "normal_radius (" << normal_radius << ") must be greater than voxel_size (" << voxel_size
       << ") for the point_to_plane objective";
    throw InputError(os.str());
  }
}

namespace {

// Fewer points than this, in a frame's reduced cloud or matched at the
// initial guess, give ICP nothing to stand on.
constexpr size_t kMinPoints = 30;

// A frame's cloud reduced for ICP, in its own camera frame C.
struct IcpCloud {
  std::vector<Vec3> p_C;
  std::vector<Vec3> n_C;  // unit normals (point_to_plane only), else empty
};

// Centroid of each voxel, in the order voxels are first seen (deterministic).
// A hash map rather than pcl::VoxelGrid, whose int32 indices overflow on
// large boxes (REFERENCE.md section 7).
std::vector<Vec3> VoxelCentroids(const CameraCloud& cloud, double voxel) {
  CellIndex index;
  index.Reset(cloud.size());
  std::vector<Vec3> sum;
  std::vector<int> count;
  const double inv = 1.0 / voxel;
  for (const CameraPoint& p : cloud) {
    const int64_t x = int64_t(std::floor(p.p_C.x() * inv));
    const int64_t y = int64_t(std::floor(p.p_C.y() * inv));
    const int64_t z = int64_t(std::floor(p.p_C.z() * inv));
    if (!CellInRange(x, y, z)) continue;
    bool added = false;
    const uint32_t v = index.Insert(PackCell(x, y, z), uint32_t(sum.size()), &added);
    if (added) sum.push_back(Vec3::Zero()), count.push_back(0);
    sum[v] += p.p_C;
    ++count[v];
  }
  for (size_t i = 0; i < sum.size(); ++i) sum[i] /= count[i];
  return sum;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const std::vector<Vec3>& points, const Pose& X) {
  auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  out->reserve(points.size());
  for (const Vec3& p : points) {
    const Vec3 q = X * p;
    out->push_back(pcl::PointXYZ(float(q.x()), float(q.y()), float(q.z())));
  }
  return out;
}

pcl::PointCloud<pcl::PointNormal>::Ptr ToPclWithNormals(const IcpCloud& cloud, const Pose& X) {
  auto out = std::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  out->reserve(cloud.p_C.size());
  for (size_t i = 0; i < cloud.p_C.size(); ++i) {
    const Vec3 q = X * cloud.p_C[i];
    const Vec3 n = X.linear() * cloud.n_C[i];
    pcl::PointNormal pn;
    pn.x = float(q.x()), pn.y = float(q.y()), pn.z = float(q.z());
    pn.normal_x = float(n.x()), pn.normal_y = float(n.y()), pn.normal_z = float(n.z());
    out->push_back(pn);
  }
  return out;
}

std::vector<Vec3f> ToFloat(const std::vector<Vec3>& points) {
  std::vector<Vec3f> out(points.size());
  for (size_t i = 0; i < points.size(); ++i) out[i] = points[i].cast<float>();
  return out;
}

// Unit normal of each point from the covariance of its neighbours within
// `radius` (the eigenvector of the smallest eigenvalue), turned towards the
// camera at the origin; NaN where fewer than three points are in reach, as
// PCL's NormalEstimation gives. On our hashed grid rather than PCL's kd-tree:
// a fixed-radius query there costs a few hash look-ups.
std::vector<Vec3> EstimateNormals(const std::vector<Vec3>& points, double radius) {
  const std::vector<Vec3f> p_f = ToFloat(points);
  const PointGrid grid(p_f, radius);
  std::vector<Vec3> normals(points.size(), Vec3::Constant(std::nan("")));
  for (uint32_t i = 0; i < points.size(); ++i) {
    // Moments of the offsets from point i: millimetres, so float keeps
    // their covariance exact enough (no large means to cancel).
    float m[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // sums of x y z xx xy xz yy yz zz
    int count = 1;  // point i itself, offset zero
    grid.ForEachNeighborOf(
        i, radius,
        [&](uint32_t j, float) {
          const float x = p_f[j].x() - p_f[i].x(), y = p_f[j].y() - p_f[i].y(), z = p_f[j].z() - p_f[i].z();
          m[0] += x, m[1] += y, m[2] += z;
          m[3] += x * x, m[4] += x * y, m[5] += x * z, m[6] += y * y, m[7] += y * z, m[8] += z * z;
          ++count;
        },
        [](uint32_t) { return false; });
    if (count < 3) continue;
    Eigen::Matrix3d second;
    second << m[3], m[4], m[5], m[4], m[6], m[7], m[5], m[7], m[8];
    const Vec3 mean = Vec3(m[0], m[1], m[2]) / count;
    const Eigen::Matrix3d covariance = second / count - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(covariance);
    Vec3 n = solver.eigenvectors().col(0);
    if (n.dot(points[i]) > 0) n = -n;  // the camera sits at the origin
    normals[i] = n;
  }
  return normals;
}

// Reduces a frame's cloud; for point_to_plane also estimates normals and
// drops points whose neighbourhood is too thin for one.
IcpCloud PrepareCloud(const CameraCloud& cloud, const RegistrationParams& params) {
  IcpCloud out;
  out.p_C = VoxelCentroids(cloud, params.voxel_size);
  if (params.objective != "point_to_plane" || out.p_C.size() < kMinPoints) return out;
  const std::vector<Vec3> normals = EstimateNormals(out.p_C, params.normal_radius);
  std::vector<Vec3> kept;
  for (size_t i = 0; i < out.p_C.size(); ++i) {
    if (!normals[i].allFinite()) continue;
    kept.push_back(out.p_C[i]);
    out.n_C.push_back(normals[i].normalized());
  }
  out.p_C = std::move(kept);
  return out;
}

// At most `most` of the cloud's points, every ceil(n / most)-th (all with
// most = 0). The reduced cloud is in image scan order, so the stride sample
// spreads evenly over the view.
IcpCloud StrideSample(const IcpCloud& cloud, int most) {
  const size_t n = cloud.p_C.size();
  if (most <= 0 || n <= size_t(most)) return cloud;
  const size_t step = (n + size_t(most) - 1) / size_t(most);
  IcpCloud out;
  for (size_t i = 0; i < n; i += step) {
    out.p_C.push_back(cloud.p_C[i]);
    if (!cloud.n_C.empty()) out.n_C.push_back(cloud.n_C[i]);
  }
  return out;
}

// A frame's reduced cloud in both roles, built once: as a target (every
// point, a grid for nearest-point queries within the correspondence
// distance, the PCL cloud ICP reads) and as a source (the stride sample ICP
// moves and whose matched share is the fitness).
struct Target {
  IcpCloud cloud;
  std::vector<Vec3f> p_f;  // cloud.p_C in float, indexed by the grid
  PointGrid grid;
  IcpCloud sample;
  // The PCL clouds ICP reads: with normals for point_to_plane, else plain.
  pcl::PointCloud<pcl::PointNormal>::Ptr with_normals, sample_with_normals;
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz, sample_xyz;

  Target(IcpCloud c, const RegistrationParams& params)
      : cloud(std::move(c)),
        p_f(ToFloat(cloud.p_C)),
        grid(p_f, params.max_correspondence_distance),
        sample(StrideSample(cloud, params.sample_points)) {
    // (A cloud too small for normals has none, and is never aligned.)
    if (params.objective == "point_to_plane") {
      if (cloud.n_C.size() != cloud.p_C.size()) return;
      with_normals = ToPclWithNormals(cloud, Pose::Identity());
      sample_with_normals = ToPclWithNormals(sample, Pose::Identity());
    } else {
      xyz = ToPcl(cloud.p_C, Pose::Identity());
      sample_xyz = ToPcl(sample.p_C, Pose::Identity());
    }
  }
  Target(const Target&) = delete;  // the grid points into p_f
  Target& operator=(const Target&) = delete;

  // The nearest target point within `radius` of q (-1 if none).
  int Nearest(const Vec3f& q, double radius, float* d2) const { return grid.Nearest(q, radius, d2); }

};

// PCL's ICP loop (its transformation estimation and convergence test) with
// our data association: each source point's nearest target point within the
// correspondence distance, from the target's grid. PCL's own estimator asks
// its kd-tree once per point, and each of those calls opens an OpenMP region
// in FLANN; that overhead was most of the registration time here.
template <class P>
class GridCorrespondences : public pcl::registration::CorrespondenceEstimationBase<P, P, float> {
 public:
  using Base = pcl::registration::CorrespondenceEstimationBase<P, P, float>;
  explicit GridCorrespondences(const Target* target) : target_(target) { this->corr_name_ = "GridCorrespondences"; }

  void determineCorrespondences(pcl::Correspondences& out, double max_distance) override {
    out.clear();
    if (!this->input_) return;
    out.reserve(this->input_->size());
    for (size_t i = 0; i < this->input_->size(); ++i) {
      const P& p = (*this->input_)[i];
      float d2 = 0;
      const int j = target_->Nearest(Vec3f(p.x, p.y, p.z), max_distance, &d2);
      if (j >= 0) out.emplace_back(int(i), j, d2);
    }
  }
  // ICP here never asks for reciprocal correspondences.
  void determineReciprocalCorrespondences(pcl::Correspondences& out, double max_distance) override {
    determineCorrespondences(out, max_distance);
  }
  typename Base::Ptr clone() const override { return std::make_shared<GridCorrespondences>(*this); }

 private:
  const Target* target_;
};

// Share of `points` (placed by X) with a target point within `radius`.
double MatchedShare(const Target& target, const std::vector<Vec3>& points, const Pose& X, double radius) {
  if (points.empty()) return 0.0;
  size_t matched = 0;
  float d2 = 0;
  for (const Vec3& p : points)
    if (target.Nearest((X * p).cast<float>(), radius, &d2) >= 0) ++matched;
  return double(matched) / double(points.size());
}

// Runs the chosen ICP from the initial guess X_init (target ~ X_init *
// source); returns its final pose, or nothing if ICP did not converge.
template <class Icp, class Cloud>
std::optional<Pose> RunIcp(Icp& icp, const Cloud& source, const Cloud& target, const Pose& X_init,
                           const RegistrationParams& params) {
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaxCorrespondenceDistance(params.max_correspondence_distance);
  icp.setMaximumIterations(params.max_iterations);
  // Stop once a step moves less than 10 um (the epsilon is squared) and
  // turns less than 1e-4 rad (the rotation epsilon is its cosine): well
  // below the 0.5 mm and 0.1 deg registration must reach. Without the
  // rotation epsilon PCL derives it from the translation one (1 - eps),
  // which almost no step meets, and ICP runs all its iterations.
  icp.setTransformationEpsilon(1e-10);
  icp.setTransformationRotationEpsilon(std::cos(1e-4));
  typename Cloud::element_type aligned;
  icp.align(aligned, X_init.matrix().cast<float>());
  if (!icp.hasConverged()) return std::nullopt;
  Pose X = Pose::Identity();
  X.matrix() = icp.getFinalTransformation().template cast<double>();
  return X;
}

// ICP with our correspondences (GridCorrespondences) for the objectives
// that need nothing but nearest points; the target's kd-tree PCL would
// build is never used, so it is not built (force_no_recompute).
template <class Icp, class P>
std::optional<Pose> RunGridIcp(Icp& icp, const typename pcl::PointCloud<P>::Ptr& source,
                               const typename pcl::PointCloud<P>::Ptr& target, const Target& grid_target,
                               const Pose& X_init, const RegistrationParams& params) {
  icp.setCorrespondenceEstimation(std::make_shared<GridCorrespondences<P>>(&grid_target));
  icp.setSearchMethodTarget(std::make_shared<pcl::search::KdTree<P>>(), true);
  return RunIcp(icp, source, target, X_init, params);
}

struct Alignment {
  FrameUse use = FrameUse::kNotMatched;
  Pose X_target_source = Pose::Identity();
};

// Aligns `source` (its camera frame Cs) to `target` (camera frame Ct),
// starting from X_CtCs_init, the reported relative pose. Works in Ct.
Alignment AlignFrames(const Target& source, const Target& target, const Pose& X_CtCs_init,
                      const RegistrationParams& params) {
  Alignment out;
  const double d = params.max_correspondence_distance;
  const std::vector<Vec3>& points = source.sample.p_C;
  const double n = double(source.cloud.p_C.size());
  if (n < kMinPoints) return out;
  // No overlap at the reported motion: skip ICP rather than let it wander.
  if (MatchedShare(target, points, X_CtCs_init, d) * n < double(kMinPoints)) return out;

  std::optional<Pose> X;
  if (params.objective == "point_to_plane") {
    pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
    X = RunGridIcp<decltype(icp), pcl::PointNormal>(icp, source.sample_with_normals, target.with_normals, target,
                                                    X_CtCs_init, params);
  } else if (params.objective == "point_to_point") {
    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    X = RunGridIcp<decltype(icp), pcl::PointXYZ>(icp, source.sample_xyz, target.xyz, target, X_CtCs_init, params);
  } else {
    PB_CHECK(params.objective == "gicp", "unknown ICP objective '" + params.objective + "'");
    // GICP needs each point's neighbourhood covariance, from PCL's
    // kd-trees over the whole source: on the sparser sample those
    // neighbourhoods widen and GICP stopped 1 mm / 0.2 deg short.
    pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    X = RunIcp(icp, source.xyz, target.xyz, X_CtCs_init, params);
  }
  out.use = FrameUse::kDiscarded;
  if (!X || !X->matrix().allFinite()) return out;
  const Pose correction = *X * X_CtCs_init.inverse();  // ICP's change to the reported motion, in Ct
  const double turn_deg = RotationAngle(correction.linear(), Eigen::Matrix3d::Identity()) * 180.0 / M_PI;
  if (correction.translation().norm() > params.max_correction_m || turn_deg > params.max_correction_deg)
    return out;
  out.X_target_source = *X;
  const double fitness = MatchedShare(target, points, out.X_target_source, d);
  out.use = fitness >= params.fitness_threshold ? FrameUse::kUsed : FrameUse::kNotMatched;
  return out;
}

// A frame kept by the frame-to-frame pass, for the pose graph.
struct KeptFrame {
  size_t k = 0;
  int scan = 0;                          // which scan of the stream it belongs to
  std::shared_ptr<const Target> target;  // shared with the frame-to-frame pass
};

// Each frame aligned to the last used one. Poses are camera-to-world (X_WC);
// R_k is frame k's reported pose. For frame k after the last used frame l:
//   X_ClCk_init = R_l^-1 * R_k           (reported relative motion)
//   X_ClCk      = T_icp * X_ClCk_init    (T_icp: ICP's correction, in Cl)
//   X_WC[k]     = X_WC[l] * X_ClCk
// A frame that is not used keeps X_WC[l] * X_ClCk_init and is not fused.
// A frame whose reported camera is more than new_scan_distance_m from the
// last used frame's starts a new scan, at its reported pose, as the first
// frame does: a robot that scans several pruning regions in one stream
// registers each region's scan on its own, as VINUM does.
// With `kept`, the used frames and their reduced clouds are kept and each
// alignment becomes an edge between them in `edges` (vertex = index in kept).
Registration FrameToFrame(const SensorStream& stream, const CameraCloudOf& cloud_of,
                          const RegistrationParams& params, std::vector<KeptFrame>* kept = nullptr,
                          std::vector<PoseGraphEdge>* edges = nullptr) {
  Registration out;
  const size_t n = stream.frames.size();
  out.X_WC.resize(n);
  out.use.resize(n);
  std::optional<size_t> last;
  std::shared_ptr<const Target> target;
  int scan = -1;
  auto keep = [&](size_t k, std::shared_ptr<const Target> t, const Pose* X_ClCk) {
    if (kept) {
      if (X_ClCk && !kept->empty())
        edges->push_back({int(kept->size() - 1), int(kept->size()), *X_ClCk, params.edge_sigma_m,
                          params.edge_sigma_deg * M_PI / 180.0});
      kept->push_back({k, scan, t});
    }
    last = k;
    target = std::move(t);
  };
  for (size_t k = 0; k < n; ++k) {
    const SensorFrame& frame = stream.frames[k];
    const bool new_scan =
        !last || (frame.X_WC.translation() - stream.frames[*last].X_WC.translation()).norm() >
                     params.new_scan_distance_m;
    if (new_scan) {
      out.X_WC[k] = frame.X_WC;
      out.use[k] = frame.depth.empty() ? FrameUse::kNoDepth : FrameUse::kUsed;
      if (frame.depth.empty()) continue;
      ++scan;
      keep(k, std::make_shared<const Target>(PrepareCloud(cloud_of(k), params), params), nullptr);
      continue;
    }
    const Pose X_ClCk_init = stream.frames[*last].X_WC.inverse() * frame.X_WC;
    out.X_WC[k] = out.X_WC[*last] * X_ClCk_init;
    if (frame.depth.empty()) {
      out.use[k] = FrameUse::kNoDepth;
      continue;
    }
    auto source = std::make_shared<const Target>(PrepareCloud(cloud_of(k), params), params);
    // Nothing to align to (the last used frame saw almost no plant): this
    // frame is taken at its chained pose and becomes the reference.
    if (target->cloud.p_C.size() < kMinPoints) {
      out.use[k] = FrameUse::kUsed;
      keep(k, std::move(source), &X_ClCk_init);
      continue;
    }
    const Alignment a = AlignFrames(*source, *target, X_ClCk_init, params);
    out.use[k] = a.use;
    if (a.use != FrameUse::kUsed) continue;
    out.X_WC[k] = out.X_WC[*last] * a.X_target_source;
    keep(k, std::move(source), &a.X_target_source);
  }
  return out;
}

// Loop closures of kept frame i: up to loop_closure_window earlier kept
// frames of its scan (its predecessor, already linked, left out) whose
// cameras are within loop_closure_distance_m, nearest first; each one ICP
// aligns i to becomes an edge. Nearest by distance rather than the last few
// by index, so that a scan returning to its start (VINUM's closed loop)
// links its end to its beginning.
void AddLoopClosures(const std::vector<KeptFrame>& kept, const std::vector<Pose>& X_WC, size_t i,
                     const RegistrationParams& params, std::vector<PoseGraphEdge>* edges) {
  std::vector<std::pair<double, size_t>> near;
  for (size_t j = 0; j + 1 < i; ++j) {
    if (kept[j].scan != kept[i].scan || kept[j].target->cloud.p_C.size() < kMinPoints) continue;
    const double d = (X_WC[j].translation() - X_WC[i].translation()).norm();
    if (d <= params.loop_closure_distance_m) near.emplace_back(d, j);
  }
  std::sort(near.begin(), near.end());
  if (near.size() > size_t(params.loop_closure_window)) near.resize(size_t(params.loop_closure_window));
  for (const auto& [d, j] : near) {
    const Alignment a = AlignFrames(*kept[i].target, *kept[j].target, X_WC[j].inverse() * X_WC[i], params);
    if (a.use != FrameUse::kUsed) continue;
    edges->push_back({int(j), int(i), a.X_target_source, params.edge_sigma_m, params.edge_sigma_deg * M_PI / 180.0});
  }
}

// VINUM's registration: the frame-to-frame pass with its gates, loop
// closures (AddLoopClosures), and per scan the pose graph of its kept
// frames, its first frame held. Frames that were not kept follow the kept
// frame before them.
Registration PoseGraphRegistration(const SensorStream& stream, const CameraCloudOf& cloud_of,
                                   const RegistrationParams& params) {
  std::vector<KeptFrame> kept;
  std::vector<PoseGraphEdge> edges;
  Registration out = FrameToFrame(stream, cloud_of, params, &kept, &edges);
  std::vector<Pose> initial;
  for (const KeptFrame& f : kept) initial.push_back(out.X_WC[f.k]);
  for (size_t i = 0; i < kept.size(); ++i) AddLoopClosures(kept, initial, i, params, &edges);

  std::vector<Pose> optimised = initial;
  for (int scan = 0; !kept.empty() && scan <= kept.back().scan; ++scan) {
    std::vector<int> vertex(kept.size(), -1);  // kept index -> vertex of this scan's graph
    std::vector<Pose> scan_initial;
    std::vector<size_t> members;
    for (size_t i = 0; i < kept.size(); ++i)
      if (kept[i].scan == scan) vertex[i] = int(scan_initial.size()), scan_initial.push_back(initial[i]), members.push_back(i);
    if (scan_initial.size() < 3) continue;
    std::vector<PoseGraphEdge> scan_edges;
    for (PoseGraphEdge e : edges) {
      if (vertex[size_t(e.from)] < 0 || vertex[size_t(e.to)] < 0) continue;
      e.from = vertex[size_t(e.from)], e.to = vertex[size_t(e.to)];
      scan_edges.push_back(e);
    }
    const PoseGraphResult graph = OptimizePoseGraph(scan_initial, scan_edges, params.pose_graph);
    if (!graph.usable) continue;  // this scan's frame-to-frame poses stand
    for (size_t m = 0; m < members.size(); ++m) optimised[members[m]] = graph.X_WC[m];
  }
  const std::vector<Pose> before = out.X_WC;
  size_t i = 0;
  for (size_t k = 0; k < out.X_WC.size() && !kept.empty(); ++k) {
    while (i + 1 < kept.size() && kept[i + 1].k <= k) ++i;
    if (kept[i].k > k) continue;  // before the first kept frame
    const size_t l = kept[i].k;
    out.X_WC[k] = optimised[i] * (before[l].inverse() * before[k]);
  }
  return out;
}

}  // namespace

Registration RegisterFrames(const SensorStream& stream, const CameraCloudOf& cloud_of,
                            const RegistrationParams& params) {
  // A failed alignment is recorded per frame (not matched, discarded); PCL's
  // own console message for it would only repeat that on stderr.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  if (params.method == "frame_to_frame") return FrameToFrame(stream, cloud_of, params);
  if (params.method == "pose_graph") return PoseGraphRegistration(stream, cloud_of, params);
  PB_CHECK(params.method == "none", "registration method '" + params.method + "' is not implemented");
  Registration out;
  out.X_WC.reserve(stream.frames.size());
  out.use.reserve(stream.frames.size());
  for (const SensorFrame& frame : stream.frames) {
    out.X_WC.push_back(frame.X_WC);
    out.use.push_back(frame.depth.empty() ? FrameUse::kNoDepth : FrameUse::kUsed);
  }
  return out;
}

}  // namespace pb::pipeline
