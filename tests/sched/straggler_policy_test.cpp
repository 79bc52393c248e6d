// When a leased genome is a straggler: its holder gone, or older than
// max(4 x the mean turnaround, the minimum age).
#include "server/sched/straggler_policy.hpp"

#include <gtest/gtest.h>

namespace strider::sched {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

TEST(StragglerPolicy, BeforeAnyResultTheMinimumAgeDecides) {
  const StragglerPolicy p(seconds(1));
  EXPECT_EQ(p.mean_turnaround_s(), 0);
  EXPECT_EQ(p.age_limit(), seconds(1));
  const Clock::time_point t0{};
  EXPECT_FALSE(p.is_straggler(t0, t0 + milliseconds(999), false));
  EXPECT_TRUE(p.is_straggler(t0, t0 + seconds(1), false));
}

TEST(StragglerPolicy, AGoneHolderMakesAnyLeaseAStraggler) {
  const StragglerPolicy p(seconds(1));
  const Clock::time_point t0{};
  EXPECT_TRUE(p.is_straggler(t0, t0, true));
}

TEST(StragglerPolicy, TheFirstTurnaroundSeedsTheMeanThenItMovesByOneTwentieth) {
  StragglerPolicy p(seconds(1));
  p.observe_turnaround(seconds(2));
  EXPECT_DOUBLE_EQ(p.mean_turnaround_s(), 2.0);
  EXPECT_EQ(p.age_limit(), seconds(8));  // 4 x 2 s, above the 1 s minimum
  p.observe_turnaround(seconds(12));
  EXPECT_DOUBLE_EQ(p.mean_turnaround_s(), 0.95 * 2 + 0.05 * 12);  // 2.5 s
  EXPECT_EQ(p.age_limit(), seconds(10));
  const Clock::time_point t0{};
  EXPECT_FALSE(p.is_straggler(t0, t0 + seconds(9), false));
  EXPECT_TRUE(p.is_straggler(t0, t0 + seconds(10), false));
}

TEST(StragglerPolicy, FastTurnaroundsNeverGoBelowTheMinimumAge) {
  StragglerPolicy p(seconds(1));
  p.observe_turnaround(milliseconds(10));
  EXPECT_EQ(p.age_limit(), seconds(1));
}

}  // namespace
}  // namespace strider::sched
