#include "pipeline/registration.h"

#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <unordered_map>

// PCL stays in this file: its headers are slow to compile and the public
// headers expose only our types.
#include <pcl/console/print.h>
#include <pcl/features/normal_3d.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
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
  }
  return "?";
}

void RegistrationParams::Validate() const {
  // Normals need neighbours: a radius within one voxel finds none.
  if (method == "frame_to_frame" && objective == "point_to_plane" && !(normal_radius > voxel_size)) {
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
  std::unordered_map<uint64_t, size_t> index;
  std::vector<Vec3> sum;
  std::vector<int> count;
  const double inv = 1.0 / voxel;
  for (const CameraPoint& p : cloud) {
    const int64_t x = int64_t(std::floor(p.p_C.x() * inv));
    const int64_t y = int64_t(std::floor(p.p_C.y() * inv));
    const int64_t z = int64_t(std::floor(p.p_C.z() * inv));
    if (!CellInRange(x, y, z)) continue;
    const auto [it, added] = index.try_emplace(PackCell(x, y, z), sum.size());
    if (added) sum.push_back(Vec3::Zero()), count.push_back(0);
    sum[it->second] += p.p_C;
    ++count[it->second];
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

// Reduces a frame's cloud; for point_to_plane also estimates normals and
// drops points whose neighbourhood is too thin for one.
IcpCloud PrepareCloud(const CameraCloud& cloud, const RegistrationParams& params) {
  IcpCloud out;
  out.p_C = VoxelCentroids(cloud, params.voxel_size);
  if (params.objective != "point_to_plane" || out.p_C.size() < kMinPoints) return out;
  const auto xyz = ToPcl(out.p_C, Pose::Identity());
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimate;
  estimate.setInputCloud(xyz);
  estimate.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  estimate.setRadiusSearch(params.normal_radius);
  pcl::PointCloud<pcl::Normal> normals;
  estimate.compute(normals);
  std::vector<Vec3> kept;
  for (size_t i = 0; i < out.p_C.size(); ++i) {
    const pcl::Normal& n = normals[i];
    if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z)) continue;
    kept.push_back(out.p_C[i]);
    out.n_C.push_back(Vec3(n.normal_x, n.normal_y, n.normal_z).normalized());
  }
  out.p_C = std::move(kept);
  return out;
}

// Share of `points` (placed by X) with a neighbour in `tree` within `radius`.
double MatchedShare(const pcl::KdTreeFLANN<pcl::PointXYZ>& tree, const std::vector<Vec3>& points,
                    const Pose& X, double radius) {
  if (points.empty()) return 0.0;
  std::vector<int> index(1);
  std::vector<float> d2(1);
  size_t matched = 0;
  for (const Vec3& p : points) {
    const Vec3 q = X * p;
    const pcl::PointXYZ query(float(q.x()), float(q.y()), float(q.z()));
    if (tree.nearestKSearch(query, 1, index, d2) == 1 && d2[0] <= radius * radius) ++matched;
  }
  return double(matched) / double(points.size());
}

// Runs the chosen ICP on source (already placed by the initial guess) and
// target; returns the correction T with target ~ T * source, or nothing if
// ICP did not converge.
template <class Icp, class Cloud>
std::optional<Pose> RunIcp(Icp& icp, const Cloud& source, const Cloud& target,
                           const RegistrationParams& params) {
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaxCorrespondenceDistance(params.max_correspondence_distance);
  icp.setMaximumIterations(params.max_iterations);
  // Stop once a step moves less than a micrometre (the epsilon is squared).
  icp.setTransformationEpsilon(1e-12);
  typename Cloud::element_type aligned;
  icp.align(aligned);
  if (!icp.hasConverged()) return std::nullopt;
  Pose T = Pose::Identity();
  T.matrix() = icp.getFinalTransformation().template cast<double>();
  return T;
}

struct Alignment {
  FrameUse use = FrameUse::kNotMatched;
  Pose X_target_source = Pose::Identity();
};

// Aligns `source` (its camera frame Cs) to `target` (camera frame Ct),
// starting from X_CtCs_init, the reported relative pose. Works in Ct.
Alignment AlignFrames(const IcpCloud& source, const IcpCloud& target,
                      const pcl::KdTreeFLANN<pcl::PointXYZ>& target_tree, const Pose& X_CtCs_init,
                      const RegistrationParams& params) {
  Alignment out;
  const double d = params.max_correspondence_distance;
  if (source.p_C.size() < kMinPoints) return out;
  // No overlap at the reported motion: skip ICP rather than let it wander.
  if (MatchedShare(target_tree, source.p_C, X_CtCs_init, d) * double(source.p_C.size()) < double(kMinPoints))
    return out;

  std::optional<Pose> correction;
  if (params.objective == "point_to_plane") {
    pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
    correction = RunIcp(icp, ToPclWithNormals(source, X_CtCs_init),
                        ToPclWithNormals(target, Pose::Identity()), params);
  } else if (params.objective == "point_to_point") {
    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    correction = RunIcp(icp, ToPcl(source.p_C, X_CtCs_init), ToPcl(target.p_C, Pose::Identity()), params);
  } else {
    PB_CHECK(params.objective == "gicp", "unknown ICP objective '" + params.objective + "'");
    pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    correction = RunIcp(icp, ToPcl(source.p_C, X_CtCs_init), ToPcl(target.p_C, Pose::Identity()), params);
  }
  out.use = FrameUse::kDiscarded;
  if (!correction || !correction->matrix().allFinite()) return out;
  const double turn_deg = RotationAngle(correction->linear(), Eigen::Matrix3d::Identity()) * 180.0 / M_PI;
  if (correction->translation().norm() > params.max_correction_m || turn_deg > params.max_correction_deg)
    return out;
  out.X_target_source = *correction * X_CtCs_init;
  const double fitness = MatchedShare(target_tree, source.p_C, out.X_target_source, d);
  out.use = fitness >= params.fitness_threshold ? FrameUse::kUsed : FrameUse::kNotMatched;
  return out;
}

// The target side of an alignment: the last used frame's reduced cloud and
// its kd-tree (for the matched share).
struct Target {
  IcpCloud cloud;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;

  explicit Target(IcpCloud c) : cloud(std::move(c)) {
    if (!cloud.p_C.empty()) tree.setInputCloud(ToPcl(cloud.p_C, Pose::Identity()));
  }
};

// A frame kept by the frame-to-frame pass, for the pose graph.
struct KeptFrame {
  size_t k = 0;
  std::shared_ptr<const Target> target;  // shared with the frame-to-frame pass
};

// Each frame aligned to the last used one. Poses are camera-to-world (X_WC);
// R_k is frame k's reported pose. For frame k after the last used frame l:
//   X_ClCk_init = R_l^-1 * R_k           (reported relative motion)
//   X_ClCk      = T_icp * X_ClCk_init    (T_icp: ICP's correction, in Cl)
//   X_WC[k]     = X_WC[l] * X_ClCk
// A frame that is not used keeps X_WC[l] * X_ClCk_init and is not fused.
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
  auto keep = [&](size_t k, std::shared_ptr<const Target> t, const Pose* X_ClCk) {
    if (kept) {
      if (X_ClCk && !kept->empty())
        edges->push_back({int(kept->size() - 1), int(kept->size()), *X_ClCk, params.edge_sigma_m,
                          params.edge_sigma_deg * M_PI / 180.0});
      kept->push_back({k, t});
    }
    last = k;
    target = std::move(t);
  };
  for (size_t k = 0; k < n; ++k) {
    const SensorFrame& frame = stream.frames[k];
    if (!last) {
      out.X_WC[k] = frame.X_WC;
      out.use[k] = frame.depth.empty() ? FrameUse::kNoDepth : FrameUse::kUsed;
      if (!frame.depth.empty()) keep(k, std::make_shared<const Target>(PrepareCloud(cloud_of(k), params)), nullptr);
      continue;
    }
    const Pose X_ClCk_init = stream.frames[*last].X_WC.inverse() * frame.X_WC;
    out.X_WC[k] = out.X_WC[*last] * X_ClCk_init;
    if (frame.depth.empty()) {
      out.use[k] = FrameUse::kNoDepth;
      continue;
    }
    auto source = std::make_shared<const Target>(PrepareCloud(cloud_of(k), params));
    // Nothing to align to (the last used frame saw almost no plant): this
    // frame is taken at its chained pose and becomes the reference.
    if (target->cloud.p_C.size() < kMinPoints) {
      out.use[k] = FrameUse::kUsed;
      keep(k, std::move(source), &X_ClCk_init);
      continue;
    }
    const Alignment a = AlignFrames(source->cloud, target->cloud, target->tree, X_ClCk_init, params);
    out.use[k] = a.use;
    if (a.use != FrameUse::kUsed) continue;
    out.X_WC[k] = out.X_WC[*last] * a.X_target_source;
    keep(k, std::move(source), &a.X_target_source);
  }
  return out;
}

// VINUM's registration: the frame-to-frame pass with its gates, loop
// closures between kept frames up to loop_closure_window kept frames apart
// whose cameras are within loop_closure_distance_m, and the pose graph of
// the kept frames. Frames that were not kept follow the kept frame before
// them.
Registration PoseGraphRegistration(const SensorStream& stream, const CameraCloudOf& cloud_of,
                                   const RegistrationParams& params) {
  std::vector<KeptFrame> kept;
  std::vector<PoseGraphEdge> edges;
  Registration out = FrameToFrame(stream, cloud_of, params, &kept, &edges);
  if (kept.size() < 3) return out;
  std::vector<Pose> initial;
  for (const KeptFrame& f : kept) initial.push_back(out.X_WC[f.k]);
  for (size_t i = 0; i < kept.size(); ++i) {
    for (size_t j = i >= size_t(params.loop_closure_window) ? i - size_t(params.loop_closure_window) : 0;
         j + 1 < i; ++j) {
      const Pose X_CjCi = initial[j].inverse() * initial[i];
      if (X_CjCi.translation().norm() > params.loop_closure_distance_m) continue;
      const Target& target = *kept[j].target;
      if (target.cloud.p_C.size() < kMinPoints) continue;
      const Alignment a = AlignFrames(kept[i].target->cloud, target.cloud, target.tree, X_CjCi, params);
      if (a.use != FrameUse::kUsed) continue;
      edges.push_back({int(j), int(i), a.X_target_source, params.edge_sigma_m,
                       params.edge_sigma_deg * M_PI / 180.0});
    }
  }
  const PoseGraphResult graph = OptimizePoseGraph(initial, edges, params.pose_graph);
  if (!graph.usable) return out;  // the frame-to-frame poses stand
  const std::vector<Pose> before = out.X_WC;
  size_t i = 0;
  for (size_t k = 0; k < out.X_WC.size(); ++k) {
    while (i + 1 < kept.size() && kept[i + 1].k <= k) ++i;
    if (kept[i].k > k) continue;  // before the first kept frame
    const size_t l = kept[i].k;
    out.X_WC[k] = graph.X_WC[i] * (before[l].inverse() * before[k]);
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
