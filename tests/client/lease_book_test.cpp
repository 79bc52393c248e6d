#include "client/lease_book.hpp"

#include <gtest/gtest.h>

namespace strider::client {
namespace {

using namespace std::chrono_literals;
using Clock = LeaseBook::Clock;
const std::string kHash(64, 'b');

TEST(LeaseBook, CountsOutstandingGenomesAndForgetsFinishedLeases) {
  LeaseBook book;
  const Clock::time_point t0{};
  EXPECT_TRUE(book.add(1, kHash, 2, 1000ms, t0));
  EXPECT_TRUE(book.add(2, kHash, 3, 1000ms, t0));
  EXPECT_FALSE(book.add(2, kHash, 3, 1000ms, t0));  // duplicate id
  EXPECT_EQ(book.outstanding_genomes(), 5u);
  EXPECT_FALSE(book.genome_done(1));
  EXPECT_TRUE(book.genome_done(1));
  EXPECT_FALSE(book.contains(1));
  EXPECT_FALSE(book.genome_done(1));  // unknown now
  EXPECT_EQ(book.outstanding_genomes(), 3u);
  EXPECT_EQ(*book.model_hash(2), kHash);
}

TEST(LeaseBook, HeartbeatsAQuarterOfTheDeadlineAfterTheLastExtension) {
  LeaseBook book;
  const Clock::time_point t0{};
  book.add(1, kHash, 1, 1000ms, t0);
  EXPECT_EQ(book.next_heartbeat(), t0 + 250ms);
  EXPECT_TRUE(book.take_heartbeats(t0 + 249ms).empty());
  EXPECT_EQ(book.take_heartbeats(t0 + 250ms), (std::vector<std::uint64_t>{1}));
  EXPECT_EQ(book.next_heartbeat(), t0 + 500ms);
  EXPECT_TRUE(book.take_heartbeats(t0 + 300ms).empty());
}

TEST(LeaseBook, LeasesNearlyDueTravelInTheSameHeartbeat) {
  LeaseBook book;
  const Clock::time_point t0{};
  book.add(1, kHash, 1, 1000ms, t0);          // due at 250 ms
  book.add(2, kHash, 1, 1000ms, t0 + 100ms);  // due at 350 ms: within half an interval
  book.add(3, kHash, 1, 1000ms, t0 + 200ms);  // due at 450 ms: not yet
  EXPECT_EQ(book.take_heartbeats(t0 + 250ms), (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(book.take_heartbeats(t0 + 260ms, true), (std::vector<std::uint64_t>{1, 2, 3}));
}

TEST(LeaseBook, TinyDeadlinesStillGetAPositiveInterval) {
  EXPECT_EQ(LeaseBook::heartbeat_interval(1ms), Clock::duration(1ms));
  EXPECT_EQ(LeaseBook::heartbeat_interval(60000ms), Clock::duration(15000ms));
}

}  // namespace
}  // namespace strider::client

namespace strider::client {
namespace {

TEST(WorkRequestSize, AsksBeforeRunningDryAndNeverHoldsMoreThanTwoBatchesPerThread) {
  // 4 threads x batch 2: a batch ahead per thread is 8 genomes, the cap 16.
  EXPECT_EQ(work_request_size(0, 4, 2, UINT64_MAX), 8u);
  EXPECT_EQ(work_request_size(8, 4, 2, UINT64_MAX), 8u);  // one batch left: ask now
  EXPECT_EQ(work_request_size(9, 4, 2, UINT64_MAX), 0u);  // more than a batch ahead
  EXPECT_EQ(work_request_size(16, 4, 2, UINT64_MAX), 0u);
  EXPECT_EQ(work_request_size(3, 4, 2, UINT64_MAX), 8u);
  for (std::size_t outstanding = 0; outstanding <= 16; ++outstanding)
    EXPECT_LE(outstanding + work_request_size(outstanding, 4, 2, UINT64_MAX), 16u);
  EXPECT_EQ(work_request_size(0, 4, 2, 5), 5u);  // --max-evaluations budget
  EXPECT_EQ(work_request_size(0, 4, 2, 0), 0u);
}

}  // namespace
}  // namespace strider::client
