#include "core/rng.h"

#include <cmath>

#include <gtest/gtest.h>

namespace pb {
namespace {

TEST(Rng, SameSeedSameStream) {
  Rng a(123), b(123);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(Rng, StreamsDependOnRootEpisodeAndComponent) {
  const uint64_t base = DeriveSeed(1, 0, "plant");
  EXPECT_NE(base, DeriveSeed(2, 0, "plant"));
  EXPECT_NE(base, DeriveSeed(1, 1, "plant"));
  EXPECT_NE(base, DeriveSeed(1, 0, "camera"));
  EXPECT_EQ(base, DeriveSeed(1, 0, "plant"));
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(7);
  double sum = 0, sum2 = 0, nsum = 0, nsum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
    const double g = r.Normal(2.0, 3.0);
    nsum += g;
    nsum2 += g * g;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sum2 / n - 0.25, 1.0 / 12.0, 0.003);
  const double mean = nsum / n;
  EXPECT_NEAR(mean, 2.0, 0.03);
  EXPECT_NEAR(std::sqrt(nsum2 / n - mean * mean), 3.0, 0.03);
}

TEST(Rng, UniformIntCoversInclusiveRange) {
  Rng r(3);
  int seen[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4000; ++i) {
    const int k = r.UniformInt(1, 3);
    ASSERT_GE(k, 1);
    ASSERT_LE(k, 3);
    ++seen[k];
  }
  EXPECT_GT(seen[1], 1000);
  EXPECT_GT(seen[3], 1000);
}

}  // namespace
}  // namespace pb
