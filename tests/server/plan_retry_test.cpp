// The coordinator's rule for a campaign whose next round cannot be planned,
// alone (no store, no network): a failed database read is tried again up to
// the attempt limit, a deterministic failure pauses at once, a success or a
// pause starts the count again, and campaigns are counted apart.
#include "server/coordinator/plan_retry.hpp"

#include <gtest/gtest.h>

namespace strider::server {
namespace {

TEST(PlanRetry, AFailedReadIsTriedAgainUpToTheLimitThenPauses) {
  PlanRetry retry(3);
  EXPECT_TRUE(retry.retry(7, /*read_failed=*/true));
  EXPECT_EQ(retry.failures(7), 1);
  EXPECT_TRUE(retry.retry(7, true));
  EXPECT_EQ(retry.failures(7), 2);
  EXPECT_FALSE(retry.retry(7, true));  // the third failed read in a row: pause
  EXPECT_EQ(retry.failures(7), 0);     // and a resumed campaign gets its attempts again
  EXPECT_TRUE(retry.retry(7, true));
}

TEST(PlanRetry, AFailureThatIsNotAReadPausesAtOnce) {
  PlanRetry retry(3);
  EXPECT_FALSE(retry.retry(7, /*read_failed=*/false));
  EXPECT_TRUE(retry.retry(7, true));
  EXPECT_FALSE(retry.retry(7, false));  // a read failed before, but this failure is deterministic
  EXPECT_EQ(retry.failures(7), 0);
}

TEST(PlanRetry, ASuccessfulPlanStartsTheCountAgain) {
  PlanRetry retry(3);
  EXPECT_TRUE(retry.retry(7, true));
  EXPECT_TRUE(retry.retry(7, true));
  retry.reset(7);
  EXPECT_TRUE(retry.retry(7, true));
  EXPECT_TRUE(retry.retry(7, true));
  EXPECT_FALSE(retry.retry(7, true));
}

TEST(PlanRetry, CampaignsAreCountedApart) {
  PlanRetry retry(2);
  EXPECT_TRUE(retry.retry(1, true));
  EXPECT_TRUE(retry.retry(2, true));
  EXPECT_FALSE(retry.retry(1, true));
  EXPECT_EQ(retry.failures(2), 1);
  EXPECT_FALSE(retry.retry(2, true));
}

TEST(PlanRetry, TheDefaultLimitAllowsSeveralPolls) {
  PlanRetry retry;
  EXPECT_EQ(retry.attempts(), kPlanReadAttempts);
  for (int i = 1; i < kPlanReadAttempts; ++i) EXPECT_TRUE(retry.retry(1, true)) << "read " << i;
  EXPECT_FALSE(retry.retry(1, true));
}

}  // namespace
}  // namespace strider::server
