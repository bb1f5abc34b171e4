#include "pipeline/clustering.h"

#include <gtest/gtest.h>

#include "tests/pipeline/synthetic.h"

namespace pb::pipeline {
namespace {

using testing::Ball;
using testing::Scene;
using testing::Tube;

// Every surface point of the scene (all around: views from both sides).
SemanticCloud AllAround(const Scene& scene, double spacing) {
  SemanticCloud cloud;
  for (const Vec3& eye : {Vec3(0, 5, 1), Vec3(0, -5, 1), Vec3(5, 0, 1), Vec3(-5, 0, 1)}) {
    const SemanticCloud part = testing::SampleFacing(scene, eye, spacing);
    cloud.insert(cloud.end(), part.begin(), part.end());
  }
  return cloud;
}

TEST(Clustering, SeparatesTwoCylindersFiveMillimetresApart) {
  Scene scene;
  const double r = 0.003;
  scene.tubes.push_back({{Vec3(0, 0, 1.0), Vec3(0, 0, 1.1)}, r, SemanticClass::kSpur});
  scene.tubes.push_back({{Vec3(2 * r + 0.005, 0, 1.0), Vec3(2 * r + 0.005, 0, 1.1)}, r,
                         SemanticClass::kSpur});
  const std::vector<Instance> inst = ClusterInstances(AllAround(scene, 0.0007), {});
  ASSERT_EQ(inst.size(), 2u);
  for (const Instance& i : inst) {
    EXPECT_EQ(i.cls, SemanticClass::kSpur);
    EXPECT_GT(i.points.size(), 1000u);
  }
  // Ordered by the first point: the x = 0 cylinder has the lower points.
  EXPECT_LT(inst[0].points[0].x(), inst[1].points[0].x());
}

TEST(Clustering, JoinsACaneSplitByNodeBandsIntoOneCane) {
  Scene scene;
  const double r = 0.0035;
  scene.tubes.push_back({{Vec3(0, 0, 1.0), Vec3(0, 0, 1.25)}, r, SemanticClass::kCane});
  for (double z : {1.05, 1.11, 1.17, 1.23})
    scene.balls.push_back({Vec3(0, 0, z), 1.3 * r, SemanticClass::kNode});
  const SemanticCloud cloud = AllAround(scene, 0.0007);

  // The bands really split the cane surface: cane points alone are 5 pieces.
  std::vector<Vec3f> cane_only;
  for (const SemanticPoint& p : cloud)
    if (p.cls == ToId(SemanticClass::kCane)) cane_only.push_back(p.p);
  int pieces = 0;
  EuclideanComponents(cane_only, ClusterParams{}.tolerance, &pieces);
  ASSERT_EQ(pieces, 5);

  const std::vector<Instance> inst = ClusterInstances(cloud, {});
  ASSERT_EQ(inst.size(), 5u);
  EXPECT_EQ(inst[0].cls, SemanticClass::kCane);
  EXPECT_EQ(inst[0].points.size(), cane_only.size());
  size_t node_points = 0;
  for (size_t k = 1; k < inst.size(); ++k) {
    EXPECT_EQ(inst[k].cls, SemanticClass::kNode);
    EXPECT_EQ(inst[k].cane_id, inst[0].id);
    EXPECT_EQ(inst[k].id, int(k));
    node_points += inst[k].points.size();
  }
  EXPECT_EQ(inst[0].node_points.size(), node_points);
}

TEST(Clustering, DropsSmallClustersAndNonPlantClasses) {
  Scene scene;
  scene.tubes.push_back({{Vec3(0, 0, 1.0), Vec3(0, 0, 1.05)}, 0.004, SemanticClass::kSpur});
  scene.tubes.push_back({{Vec3(0.1, 0, 1.0), Vec3(0.1, 0, 1.05)}, 0.004, SemanticClass::kWire});
  SemanticCloud cloud = AllAround(scene, 0.0007);
  for (int k = 0; k < 5; ++k) {
    SemanticPoint p;
    p.p = Vec3f(0.3f + 0.001f * k, 0.0f, 1.0f);
    p.cls = ToId(SemanticClass::kSpur);
    cloud.push_back(p);
  }
  const std::vector<Instance> inst = ClusterInstances(cloud, {});
  ASSERT_EQ(inst.size(), 1u);
  EXPECT_EQ(inst[0].cls, SemanticClass::kSpur);
  EXPECT_LT(std::abs(inst[0].points[0].x()), 0.01f);
}

}  // namespace
}  // namespace pb::pipeline
