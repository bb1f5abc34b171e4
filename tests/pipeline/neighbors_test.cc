#include "pipeline/neighbors.h"

#include <gtest/gtest.h>

#include "core/rng.h"

namespace pb::pipeline {
namespace {

TEST(CellIndex, FindsWhatWasInsertedAndNothingElse) {
  CellIndex index;
  index.Reset(1000);
  bool inserted = false;
  for (uint32_t i = 0; i < 1000; ++i) {
    EXPECT_EQ(index.Insert(PackCell(int64_t(i) - 500, 3 * int64_t(i), -7), i, &inserted), i);
    EXPECT_TRUE(inserted);
  }
  // A second insert of a key returns the first value.
  EXPECT_EQ(index.Insert(PackCell(-500, 0, -7), 99999, &inserted), 0u);
  EXPECT_FALSE(inserted);
  for (uint32_t i = 0; i < 1000; ++i) EXPECT_EQ(index.Find(PackCell(int64_t(i) - 500, 3 * int64_t(i), -7)), i);
  EXPECT_EQ(index.Find(PackCell(0, 1, -7)), CellIndex::kNone);
  EXPECT_EQ(CellIndex().Find(PackCell(0, 0, 0)), CellIndex::kNone);
  // More keys than it was sized for is a bug, caught.
  CellIndex small;
  small.Reset(1);
  small.Insert(PackCell(0, 0, 0), 0, &inserted);
  EXPECT_ANY_THROW(small.Insert(PackCell(1, 0, 0), 1, &inserted));
}

// Nearest agrees with a brute-force search, ties to the lower index
// included, on a cloud with duplicate points and queries on cell faces.
TEST(PointGrid, NearestMatchesBruteForce) {
  Rng rng(3);
  std::vector<Vec3f> points;
  for (int i = 0; i < 3000; ++i)
    points.push_back(Vec3f(float(rng.Uniform(-0.05, 0.05)), float(rng.Uniform(-0.05, 0.05)),
                           float(rng.Uniform(0.30, 0.33))));
  for (int i = 0; i < 50; ++i) points.push_back(points[size_t(i) * 7]);  // exact duplicates
  const double radius = 0.004;
  const PointGrid grid(points, radius);
  for (int q = 0; q < 2000; ++q) {
    Vec3f query(float(rng.Uniform(-0.06, 0.06)), float(rng.Uniform(-0.06, 0.06)), float(rng.Uniform(0.29, 0.34)));
    if (q % 10 == 0) query.x() = float(0.004 * std::round(query.x() / 0.004));  // on a cell face
    if (q % 7 == 0) query = points[size_t(q) % points.size()];
    int expected = -1;
    float expected_d2 = float(radius * radius);
    for (size_t i = 0; i < points.size(); ++i) {
      const float d2 = (points[i] - query).squaredNorm();
      if (d2 < expected_d2 || (d2 == expected_d2 && expected < 0)) expected = int(i), expected_d2 = d2;
    }
    float d2 = -1;
    const int got = grid.Nearest(query, radius, &d2);
    ASSERT_EQ(got, expected) << "query " << q;
    if (got >= 0) {
      EXPECT_EQ(d2, expected_d2);
    }
  }
}

}  // namespace
}  // namespace pb::pipeline
