#include "client/backoff.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace strider::client {
namespace {

using std::chrono::milliseconds;

BackoffParams params() { return BackoffParams{milliseconds(100), milliseconds(1000), 2.0, 0.25}; }

TEST(Backoff, GrowsExponentiallyWithinJitterAndIsCapped) {
  Backoff b(params(), 7);
  const std::vector<long> nominal = {100, 200, 400, 800, 1000, 1000, 1000, 1000};
  for (std::size_t i = 0; i < nominal.size(); ++i) {
    EXPECT_EQ(b.nominal_delay().count(), nominal[i]) << "attempt " << i;
    const milliseconds d = b.next_delay();
    EXPECT_LE(d.count(), nominal[i]) << "attempt " << i;
    EXPECT_GE(d.count(), nominal[i] * 3 / 4) << "attempt " << i;  // jitter 0.25
  }
  EXPECT_EQ(b.failures(), nominal.size());
}

TEST(Backoff, ExplicitTimeScheduleNeverPassesTheCap) {
  // Attempt times on an explicit clock: gaps grow, then stay at most the cap.
  Backoff b(params(), 11);
  std::chrono::steady_clock::time_point t{};
  milliseconds previous_nominal(0);
  for (int i = 0; i < 50; ++i) {
    const auto before = t;
    const auto nominal = b.nominal_delay();
    t += b.next_delay();
    EXPECT_GE(nominal, previous_nominal);
    EXPECT_LE(t - before, milliseconds(1000));
    previous_nominal = nominal;
  }
  EXPECT_EQ(previous_nominal, milliseconds(1000));
}

TEST(Backoff, ResetStartsAgainFromTheInitialDelay) {
  Backoff b(params(), 3);
  for (int i = 0; i < 6; ++i) b.next_delay();
  EXPECT_EQ(b.nominal_delay(), milliseconds(1000));
  b.reset();
  EXPECT_EQ(b.failures(), 0u);
  EXPECT_EQ(b.nominal_delay(), milliseconds(100));
  EXPECT_LE(b.next_delay(), milliseconds(100));
}

TEST(Backoff, JitterIsSeededAndSpreadsClients) {
  Backoff a(params(), 42), same(params(), 42), other(params(), 43);
  std::vector<long> da, dsame, dother;
  for (int i = 0; i < 8; ++i) {
    da.push_back(a.next_delay().count());
    dsame.push_back(same.next_delay().count());
    dother.push_back(other.next_delay().count());
  }
  EXPECT_EQ(da, dsame);
  EXPECT_NE(da, dother);
}

TEST(Backoff, NoJitterGivesTheNominalDelays) {
  Backoff b(BackoffParams{milliseconds(50), milliseconds(300), 3.0, 0.0}, 1);
  EXPECT_EQ(b.next_delay(), milliseconds(50));
  EXPECT_EQ(b.next_delay(), milliseconds(150));
  EXPECT_EQ(b.next_delay(), milliseconds(300));
  EXPECT_EQ(b.next_delay(), milliseconds(300));
}

}  // namespace
}  // namespace strider::client
