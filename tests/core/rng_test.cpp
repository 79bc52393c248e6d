#include "common/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace strider {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
}

TEST(Rng, DifferentSeedsDiffer) {
  Rng a(1), b(2);
  EXPECT_NE(a.next_u64(), b.next_u64());
}

TEST(Rng, StateRoundTripIncludesSpareNormal) {
  Rng a(7);
  a.normal();  // leaves a cached spare
  ASSERT_TRUE(a.has_spare_normal());
  Rng b = Rng::from_state(a.state());
  b.set_spare_normal(a.has_spare_normal(), a.spare_normal());
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.normal(), b.normal());
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(3);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.01);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.02);
}

TEST(Rng, BelowStaysInRange) {
  Rng r(9);
  for (int i = 0; i < 10000; ++i) ASSERT_LT(r.below(7), 7u);
}

}  // namespace strider
