// The spot-check draw (seeded, per individual) and the trust policy that
// sets each client's check rate, without a server.
#include <gtest/gtest.h>

#include "server/coordinator/client_trust.hpp"
#include "server/coordinator/spot_check_draw.hpp"

namespace strider::server {
namespace {

TEST(SpotCheckDraw, DependsOnlyOnSeedGenerationAndIndex) {
  for (int g = 0; g < 20; ++g)
    for (int i = 0; i < 50; ++i)
      EXPECT_EQ(spot_check_drawn(77, g, i, 0.3), spot_check_drawn(77, g, i, 0.3)) << g << " " << i;
  // Another seed draws other individuals.
  int differ = 0;
  for (int i = 0; i < 1000; ++i) differ += spot_check_drawn(77, 3, i, 0.3) != spot_check_drawn(78, 3, i, 0.3);
  EXPECT_GT(differ, 200);
}

TEST(SpotCheckDraw, RateZeroNeverRateOneAlwaysAndTheFractionInBetween) {
  int drawn = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const int g = k / 1000, i = k % 1000;
    EXPECT_FALSE(spot_check_drawn(5, g, i, 0.0));
    ASSERT_TRUE(spot_check_drawn(5, g, i, 1.0));
    drawn += spot_check_drawn(5, g, i, 0.03);
  }
  // 3000 expected; a binomial standard deviation is about 54.
  EXPECT_NEAR(drawn, 3000, 300);
}

TEST(SpotCheckDraw, AHigherRateChecksASuperset) {
  // The same uniform number is compared with the rate: a client checked at
  // 1 % is checked on a subset of what 3 % would check.
  for (int i = 0; i < 5000; ++i) {
    if (spot_check_drawn(11, 2, i, 0.01)) {
      EXPECT_TRUE(spot_check_drawn(11, 2, i, 0.03)) << i;
    }
  }
}

TEST(ClientTrust, NewClientsAreCheckedAtEveryResultUntilTheyPassKChecks) {
  ClientTrust t;
  EXPECT_EQ(t.check_rate(4, 0.03), 1.0);
  for (int k = 1; k < ClientTrust::kChecksToTrust; ++k) {
    t.passed(4);
    EXPECT_EQ(t.check_rate(4, 0.03), 1.0) << k << " passed";
  }
  t.passed(4);
  EXPECT_EQ(t.check_rate(4, 0.03), 0.03);
  EXPECT_EQ(t.check_rate(5, 0.03), 1.0);  // per client
  EXPECT_EQ(t.passed_checks(4), ClientTrust::kChecksToTrust);
}

TEST(ClientTrust, AMismatchMakesAClientNewAgainAndFractionZeroDisablesChecks) {
  ClientTrust t;
  for (int k = 0; k < ClientTrust::kChecksToTrust; ++k) t.passed(1);
  ASSERT_EQ(t.check_rate(1, 0.1), 0.1);
  t.disputed(1);
  EXPECT_EQ(t.check_rate(1, 0.1), 1.0);
  EXPECT_EQ(t.check_rate(1, 0.0), 0.0);
  EXPECT_EQ(t.check_rate(2, 0.0), 0.0);
}

}  // namespace
}  // namespace strider::server
