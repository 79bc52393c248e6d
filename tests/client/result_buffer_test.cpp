#include "client/result_buffer.hpp"

#include <gtest/gtest.h>

namespace strider::client {
namespace {

using namespace std::chrono_literals;
using Clock = ResultBuffer::Clock;

const std::string kHash(64, 'a');

protocol::ResultItem item(std::uint64_t id, double fitness) {
  protocol::ResultItem r;
  r.individual_id = id;
  r.fitness = fitness;
  return r;
}

std::vector<std::uint64_t> ids(const protocol::ResultBatch& b) {
  std::vector<std::uint64_t> out;
  for (const auto& i : b.items) out.push_back(i.individual_id);
  return out;
}

TEST(ResultBuffer, SendsOnceThenResendsAfterTheTimeoutUntilAcknowledged) {
  ResultBuffer buf;
  const Clock::time_point t0{};
  buf.add(7, kHash, item(1, 0.5));
  buf.add(7, kHash, item(2, 1.5));
  EXPECT_TRUE(buf.has_unsent());
  auto batches = buf.take_due(t0, 10s, 4096);
  ASSERT_EQ(batches.size(), 1u);
  EXPECT_EQ(batches[0].lease_id, 7u);
  EXPECT_EQ(batches[0].model_hash, kHash);
  EXPECT_EQ(ids(batches[0]), (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(batches[0].items[1].fitness, 1.5);
  EXPECT_FALSE(buf.has_unsent());
  EXPECT_EQ(buf.next_resend(10s), t0 + 10s);
  EXPECT_TRUE(buf.take_due(t0 + 9s, 10s, 4096).empty());
  const std::uint64_t acked[] = {1};
  EXPECT_EQ(buf.acknowledge(7, acked), 1u);
  batches = buf.take_due(t0 + 10s, 10s, 4096);
  ASSERT_EQ(batches.size(), 1u);
  EXPECT_EQ(ids(batches[0]), (std::vector<std::uint64_t>{2}));
  const std::uint64_t rest[] = {2, 99};  // 99: unknown, ignored
  EXPECT_EQ(buf.acknowledge(7, rest), 1u);
  EXPECT_TRUE(buf.empty());
  EXPECT_EQ(buf.next_resend(10s), Clock::time_point::max());
}

TEST(ResultBuffer, EverythingUnacknowledgedIsDueAgainAfterAReconnect) {
  ResultBuffer buf;
  const Clock::time_point t0{};
  buf.add(1, kHash, item(10, 1));
  buf.add(2, kHash, item(20, 2));
  ASSERT_EQ(buf.take_due(t0, 10s, 4096).size(), 2u);
  EXPECT_EQ(buf.in_flight(), 2u);
  buf.mark_all_unsent();
  EXPECT_EQ(buf.in_flight(), 0u);
  const auto again = buf.take_due(t0 + 1ms, 10s, 4096);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(ids(again[0]), (std::vector<std::uint64_t>{10}));
  EXPECT_EQ(ids(again[1]), (std::vector<std::uint64_t>{20}));
}

TEST(ResultBuffer, RejectDropsTheSentResultsOfThatLeaseOnly) {
  ResultBuffer buf;
  const Clock::time_point t0{};
  buf.add(1, kHash, item(10, 1));
  buf.add(2, kHash, item(20, 2));
  buf.take_due(t0, 10s, 4096);
  buf.add(1, kHash, item(11, 3));  // not yet sent
  EXPECT_EQ(buf.reject(1), 1u);
  EXPECT_EQ(buf.size(), 2u);
  buf.mark_all_unsent();
  const auto rest = buf.take_due(t0 + 1s, 10s, 4096);
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(ids(rest[0]), (std::vector<std::uint64_t>{11}));
  EXPECT_EQ(ids(rest[1]), (std::vector<std::uint64_t>{20}));
  EXPECT_EQ(buf.reject(42), 0u);
}

TEST(ResultBuffer, SplitsBatchesAtTheLimit) {
  ResultBuffer buf;
  for (std::uint64_t i = 0; i < 5; ++i) buf.add(3, kHash, item(i, 0));
  const auto batches = buf.take_due(Clock::time_point{}, 10s, 2);
  ASSERT_EQ(batches.size(), 3u);
  EXPECT_EQ(ids(batches[2]), (std::vector<std::uint64_t>{4}));
}

TEST(ResultBuffer, ASecondResultForAnIndividualReplacesTheFirst) {
  ResultBuffer buf;
  buf.add(3, kHash, item(5, 1));
  buf.add(3, kHash, item(5, 2));
  EXPECT_EQ(buf.size(), 1u);
  const auto batches = buf.take_due(Clock::time_point{}, 10s, 10);
  ASSERT_EQ(batches.size(), 1u);
  EXPECT_EQ(batches[0].items[0].fitness, 2.0);
}

}  // namespace
}  // namespace strider::client
