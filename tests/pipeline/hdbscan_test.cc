#include "pipeline/hdbscan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include "core/rng.h"

namespace pb::pipeline {
namespace {

std::vector<Vec3f> OnXAxis(const std::vector<float>& xs) {
  std::vector<Vec3f> out;
  for (float x : xs) out.emplace_back(x, 0.0f, 0.0f);
  return out;
}

HdbscanParams Params(int min_points, int min_cluster_size = 0) {
  HdbscanParams p;
  p.min_points = min_points;
  p.min_cluster_size = min_cluster_size;
  return p;
}

// x = 0 1 2 | 10 11 12 | 30, min_points 2 (the point and its nearest other).
// Core distances: 1 for the six grouped points, 18 for x = 30.
// Mutual-reachability MST: four edges of 1 inside the groups, 2-10 with
// max(1, 1, 8) = 8, 12-30 with max(1, 18, 18) = 18; total 30.
// Condensed tree (min cluster size 2): at lambda 1/18 the point 30 falls out
// of the root; at 1/8 the root splits into {0,1,2} and {10,11,12}, both of
// 3 points: clusters born at 1/8 whose points all leave at lambda 1,
// stability (1 - 1/8) * 3 = 2.625 each. They have no child clusters, so both
// are selected; the root may not be. Point 30 left the root: noise.
TEST(Hdbscan, HandCheckedTwoGroupsAndAnOutlier) {
  const std::vector<Vec3f> pts = OnXAxis({0, 1, 2, 10, 11, 12, 30});
  const std::vector<float> core = CoreDistances(pts, 2);
  EXPECT_EQ(core, (std::vector<float>{1, 1, 1, 1, 1, 1, 18}));
  const std::vector<WeightedEdge> mst = MutualReachabilityTree(pts, core);
  ASSERT_EQ(mst.size(), 6u);
  std::vector<float> w;
  for (const WeightedEdge& e : mst) w.push_back(e.weight);
  EXPECT_EQ(w, (std::vector<float>{1, 1, 1, 1, 8, 18}));
  // Ties go by (a, b): 0-1, 1-2, 3-4, 4-5; then 2-3 and 5-6.
  EXPECT_EQ(mst[0].a, 0u);
  EXPECT_EQ(mst[0].b, 1u);
  EXPECT_EQ(mst[4].a, 2u);
  EXPECT_EQ(mst[4].b, 3u);
  EXPECT_EQ(mst[5].a, 5u);
  EXPECT_EQ(mst[5].b, 6u);
  EXPECT_EQ(Hdbscan(pts, Params(2)), (std::vector<int>{0, 0, 0, 1, 1, 1, -1}));
}

// Excess of mass keeps a parent over its children when it lived longer.
// x = 0 1 | 2.5 3.5 | 20 21, min_points 2: every core distance is 1.
// MST: three edges of 1 inside the pairs, 1-2.5 of 1.5, 3.5-20 of 16.5.
// The root splits at lambda 1/16.5 into A = {0, 1, 2.5, 3.5} and
// B = {20, 21}. A splits at 1/1.5 into two pairs whose points leave at 1:
//   stability(A) = (1/1.5 - 1/16.5) * 4 = 2.42
//   stability(pair) = (1 - 1/1.5) * 2 = 0.67, two pairs 1.33 < 2.42
// so A is selected as one cluster, and B (stability 1.88) beside it.
TEST(Hdbscan, HandCheckedParentOutlivesItsChildren) {
  EXPECT_EQ(Hdbscan(OnXAxis({0, 1, 2.5, 3.5, 20, 21}), Params(2)),
            (std::vector<int>{0, 0, 0, 0, 1, 1}));
}

// The same shape with the pairs far apart: x = 0 1 | 10 11 | 40 41.
// A = {0, 1, 10, 11} is born at 1/29 and splits at 1/9:
//   stability(A) = (1/9 - 1/29) * 4 = 0.31
//   stability(pair) = (1 - 1/9) * 2 = 1.78, two pairs 3.56 > 0.31
// so the pairs are selected: three clusters, numbered by lowest index.
TEST(Hdbscan, HandCheckedChildrenOutliveTheirParent) {
  EXPECT_EQ(Hdbscan(OnXAxis({0, 1, 10, 11, 40, 41}), Params(2)),
            (std::vector<int>{0, 0, 1, 1, 2, 2}));
}

// min_cluster_size apart from min_points. x = 0 1 | 10 11 | 40 41 with a
// minimum of 3: at lambda 1/29, 40 and 41 (2 points) fall out of the root;
// at 1/9 the root's last four points fall out as two pairs of 2. The root
// never splits into clusters, and not being allowed, all is noise. Allowed,
// it is the one cluster under the reference's rule: a point that left it
// before its last fall-out (1/9) is noise, so 40 and 41 stay noise.
TEST(Hdbscan, MinClusterSizeAndSingleCluster) {
  const std::vector<Vec3f> pts = OnXAxis({0, 1, 10, 11, 40, 41});
  EXPECT_EQ(Hdbscan(pts, Params(2, 3)), std::vector<int>(6, -1));
  HdbscanParams single = Params(2, 3);
  single.allow_single_cluster = true;
  EXPECT_EQ(Hdbscan(pts, single), (std::vector<int>{0, 0, 0, 0, -1, -1}));
}

// No cluster can reach min_points in a cloud smaller than that (the core
// distance's k is clamped to the cloud), and empty or one-point clouds work.
TEST(Hdbscan, CloudsSmallerThanMinPointsAreNoise) {
  EXPECT_EQ(Hdbscan(OnXAxis({0, 1, 2, 3, 4}), Params(10)), std::vector<int>(5, -1));
  EXPECT_EQ(CoreDistances(OnXAxis({0, 1, 3}), 10), (std::vector<float>{3, 2, 3}));
  EXPECT_TRUE(Hdbscan({}, Params(10)).empty());
  EXPECT_EQ(Hdbscan(OnXAxis({0}), Params(10)), std::vector<int>{-1});
}

std::vector<Vec3f> Blob(const Vec3f& centre, double sigma, int n, Rng& rng) {
  std::vector<Vec3f> out;
  for (int k = 0; k < n; ++k)
    out.push_back(centre + Vec3f(float(rng.Normal(0, sigma)), float(rng.Normal(0, sigma)),
                                 float(rng.Normal(0, sigma))));
  return out;
}

// Share of the points [begin, end) with label `l`.
double ShareWithLabel(const std::vector<int>& labels, size_t begin, size_t end, int l) {
  return double(std::count(labels.begin() + begin, labels.begin() + end, l)) / double(end - begin);
}

int NumClusters(const std::vector<int>& labels) {
  return labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end()) + 1;
}

TEST(Hdbscan, TwoSeparatedBlobsAndScatteredOutliers) {
  Rng rng(1);
  std::vector<Vec3f> pts = Blob(Vec3f(0, 0, 1), 0.01, 500, rng);
  const std::vector<Vec3f> b = Blob(Vec3f(0.2f, 0, 1), 0.01, 500, rng);
  pts.insert(pts.end(), b.begin(), b.end());
  // Ten outliers on a 0.6 m circle around the pair, 0.37 m from each other.
  for (int k = 0; k < 10; ++k) {
    const double a = 2 * M_PI * k / 10;
    pts.emplace_back(float(0.1 + 0.6 * std::cos(a)), float(0.6 * std::sin(a)), 1.0f);
  }
  const std::vector<int> labels = Hdbscan(pts, Params(10));
  EXPECT_EQ(NumClusters(labels), 2);
  EXPECT_GT(ShareWithLabel(labels, 0, 500, 0), 0.95);
  EXPECT_GT(ShareWithLabel(labels, 500, 1000, 1), 0.95);
  EXPECT_EQ(ShareWithLabel(labels, 0, 500, 1), 0.0);
  EXPECT_EQ(ShareWithLabel(labels, 1000, 1010, -1), 1.0);
}

// A dense blob (5 mm) touching a sparse one (20 mm) whose tail reaches into
// it: one distance threshold cannot cut both, HDBSCAN finds both cores.
TEST(Hdbscan, TwoTouchingBlobsOfDifferentDensity) {
  Rng rng(2);
  const Vec3f dense_c(0, 0, 1), sparse_c(0.05f, 0, 1);
  std::vector<Vec3f> pts = Blob(dense_c, 0.005, 1000, rng);
  const std::vector<Vec3f> sparse = Blob(sparse_c, 0.02, 1000, rng);
  pts.insert(pts.end(), sparse.begin(), sparse.end());
  const std::vector<int> labels = Hdbscan(pts, Params(10));
  ASSERT_EQ(NumClusters(labels), 2);
  // Within one sigma of each centre (away from the other), one label each.
  std::map<int, int> dense_core, sparse_core;
  int n_dense = 0, n_sparse = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    if ((pts[i] - dense_c).norm() < 0.005f) ++dense_core[labels[i]], ++n_dense;
    if ((pts[i] - sparse_c).norm() < 0.02f && (pts[i] - dense_c).norm() > 0.025f)
      ++sparse_core[labels[i]], ++n_sparse;
  }
  EXPECT_GT(dense_core[0], 0.95 * n_dense);
  EXPECT_GT(sparse_core[1], 0.8 * n_sparse);
}

// O(n^2) Prim on the complete mutual-reachability graph with the same
// (weight, a, b) order, so its tree is the unique one.
std::vector<WeightedEdge> BrutePrim(const std::vector<Vec3f>& pts, const std::vector<float>& core) {
  const uint32_t n = uint32_t(pts.size());
  std::vector<char> in(n, 0);
  std::vector<WeightedEdge> key(n, WeightedEdge{std::numeric_limits<float>::infinity(), ~0u, ~0u});
  std::vector<WeightedEdge> out;
  uint32_t cur = 0;
  in[0] = 1;
  for (uint32_t step = 1; step < n; ++step) {
    for (uint32_t j = 0; j < n; ++j) {
      if (in[j]) continue;
      const WeightedEdge k{MutualReachability(pts, core, cur, j), std::min(cur, j), std::max(cur, j)};
      if (k < key[j]) key[j] = k;
    }
    uint32_t next = ~0u;
    for (uint32_t j = 0; j < n; ++j)
      if (!in[j] && (next == ~0u || key[j] < key[next])) next = j;
    in[next] = 1;
    out.push_back(key[next]);
    cur = next;
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<float> BruteCore(const std::vector<Vec3f>& pts, int k) {
  std::vector<float> core;
  for (const Vec3f& p : pts) {
    std::vector<float> d2;
    for (const Vec3f& q : pts) d2.push_back(SquaredDistance(q, p));
    std::sort(d2.begin(), d2.end());
    core.push_back(std::sqrt(d2[std::min<size_t>(k, pts.size()) - 1]));
  }
  return core;
}

// Random clouds, some on a coarse lattice (many equal distances, duplicate
// points): the same core distances and the same tree as the exact Prim.
TEST(Hdbscan, SpanningTreeEqualsBruteForcePrim) {
  Rng rng(7);
  for (int trial = 0; trial < 24; ++trial) {
    const int n = rng.UniformInt(2, 400);
    const bool lattice = trial % 3 == 0;
    std::vector<Vec3f> pts;
    for (int i = 0; i < n; ++i) {
      if (lattice)
        pts.emplace_back(float(rng.UniformInt(0, 6)), float(rng.UniformInt(0, 6)),
                         float(rng.UniformInt(0, 2)));
      else
        pts.emplace_back(float(rng.Uniform(0, 1)), float(rng.Uniform(0, 0.5)),
                         float(rng.Normal(0, 0.05)));
    }
    const int k = std::vector<int>{1, 2, 5, 10}[trial % 4];
    const std::vector<float> core = CoreDistances(pts, k);
    ASSERT_EQ(core, BruteCore(pts, k)) << "trial " << trial;
    const std::vector<WeightedEdge> fast = MutualReachabilityTree(pts, core);
    const std::vector<WeightedEdge> brute = BrutePrim(pts, core);
    ASSERT_EQ(fast.size(), brute.size());
    double w_fast = 0, w_brute = 0;
    for (size_t e = 0; e < fast.size(); ++e) {
      w_fast += fast[e].weight;
      w_brute += brute[e].weight;
      EXPECT_EQ(fast[e].a, brute[e].a) << "trial " << trial << " edge " << e;
      EXPECT_EQ(fast[e].b, brute[e].b) << "trial " << trial << " edge " << e;
    }
    EXPECT_EQ(w_fast, w_brute) << "trial " << trial;
  }
}

// Duplicate points (an unvoxelised cloud) make most weights equal: the
// index-pair bound keeps this from scanning all pairs, and each stack of
// copies is one cluster.
TEST(Hdbscan, ManyDuplicatePoints) {
  std::vector<Vec3f> pts;
  for (int i = 0; i < 60000; ++i) pts.emplace_back(0.01f * float(i % 3), 0.0f, 1.0f);
  const std::vector<int> labels = Hdbscan(pts, Params(10));
  for (int i = 0; i < 60000; ++i) ASSERT_EQ(labels[i], i % 3);
}

// Same input, same labels; a shuffled input gives the same partition, and
// labels still go by the lowest index.
TEST(Hdbscan, DeterministicAndIndependentOfInputOrder) {
  Rng rng(5);
  std::vector<Vec3f> pts;
  for (int c = 0; c < 4; ++c) {
    const std::vector<Vec3f> b = Blob(Vec3f(0.05f * c, 0.02f * (c % 2), 1), 0.006, 300, rng);
    pts.insert(pts.end(), b.begin(), b.end());
  }
  const std::vector<int> labels = Hdbscan(pts, Params(8));
  EXPECT_GE(NumClusters(labels), 2);
  EXPECT_EQ(Hdbscan(pts, Params(8)), labels);

  std::vector<uint32_t> perm(pts.size());
  std::iota(perm.begin(), perm.end(), 0u);
  for (size_t i = perm.size(); i > 1; --i) std::swap(perm[i - 1], perm[rng.UniformInt(0, int(i) - 1)]);
  std::vector<Vec3f> shuffled(pts.size());
  for (size_t i = 0; i < perm.size(); ++i) shuffled[i] = pts[perm[i]];
  const std::vector<int> shuffled_labels = Hdbscan(shuffled, Params(8));
  // Same partition: a one-to-one map between labels, noise to noise.
  std::map<int, int> map;
  std::set<int> seen;
  for (size_t i = 0; i < perm.size(); ++i) {
    const int a = labels[perm[i]], b = shuffled_labels[i];
    ASSERT_EQ(a < 0, b < 0);
    if (a < 0) continue;
    const auto [it, inserted] = map.emplace(a, b);
    ASSERT_EQ(it->second, b);
    if (inserted) {
      ASSERT_TRUE(seen.insert(b).second);
    }
  }
  // Labels in order of first appearance.
  int next = 0;
  for (int l : shuffled_labels) {
    ASSERT_LE(l, next);
    if (l == next) ++next;
  }
}

std::string ErrorOf(const std::string& yaml) {
  try {
    (void)ReadConfigNode<HdbscanParams>(YAML::Load(yaml), "exp.yaml", "hdbscan");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(HdbscanParams, BadValuesAreRejectedNamingTheKey) {
  std::string msg = ErrorOf("min_points: 1\n");
  EXPECT_NE(msg.find("hdbscan.min_points"), std::string::npos) << msg;
  msg = ErrorOf("min_cluster_size: -3\n");
  EXPECT_NE(msg.find("hdbscan.min_cluster_size"), std::string::npos) << msg;
  msg = ErrorOf("min_cluster_size: 1\n");
  EXPECT_NE(msg.find("min_cluster_size (1)"), std::string::npos) << msg;
  msg = ErrorOf("min_pts: 5\n");
  EXPECT_NE(msg.find("min_points"), std::string::npos) << msg;
  EXPECT_EQ(ErrorOf("min_points: 15\n"), "");
  EXPECT_THROW(Hdbscan(OnXAxis({0, 1}), Params(2, 1)), InputError);
}

}  // namespace
}  // namespace pb::pipeline
