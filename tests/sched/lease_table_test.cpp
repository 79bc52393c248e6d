#include "server/sched/lease_table.hpp"

#include <gtest/gtest.h>

namespace strider::sched {
namespace {

using std::chrono::seconds;

WorkItem item(ItemId id, std::string model = "m1", std::uint64_t run = 1) {
  return WorkItem{id, run, std::move(model), {0.5, double(id)}, 0};
}

class LeaseTableTest : public ::testing::Test {
 protected:
  LeaseTable table{seconds(30)};
  Clock::time_point t0{};
};

TEST_F(LeaseTableTest, IssuesInQueueOrderUpToMax) {
  for (ItemId i = 1; i <= 5; ++i) table.enqueue(item(i));
  auto lease = table.issue(7, 3, t0);
  ASSERT_TRUE(lease);
  EXPECT_EQ(lease->client, 7u);
  ASSERT_EQ(lease->items.size(), 3u);
  EXPECT_EQ(lease->items[0].id, 1u);
  EXPECT_EQ(lease->items[2].id, 3u);
  EXPECT_EQ(lease->deadline, t0 + seconds(30));
  EXPECT_EQ(table.queued(), 2u);
  EXPECT_EQ(table.holder(2), lease->id);
}

TEST_F(LeaseTableTest, NothingQueuedGivesNothing) {
  EXPECT_FALSE(table.issue(1, 10, t0));
}

TEST_F(LeaseTableTest, OneModelPerLease) {
  table.enqueue(item(1, "a"));
  table.enqueue(item(2, "b"));
  table.enqueue(item(3, "a"));
  auto lease = table.issue(1, 10, t0);
  ASSERT_EQ(lease->items.size(), 2u);
  EXPECT_EQ(lease->items[1].id, 3u);
  auto next = table.issue(1, 10, t0);
  ASSERT_EQ(next->items.size(), 1u);
  EXPECT_EQ(next->items[0].model_hash, "b");
}

TEST_F(LeaseTableTest, CompleteAcceptsOnceThenDuplicate) {
  table.enqueue(item(1));
  auto lease = table.issue(4, 1, t0);
  EXPECT_EQ(table.complete(lease->id, 4, 1), ResultVerdict::kAccepted);
  EXPECT_EQ(table.complete(lease->id, 4, 1), ResultVerdict::kDuplicate);
  EXPECT_TRUE(table.is_finished(1));
  EXPECT_EQ(table.leases_open(), 0u);
}

TEST_F(LeaseTableTest, RejectsUnknownLeaseWrongClientAndForeignItem) {
  table.enqueue(item(1));
  table.enqueue(item(2));
  auto lease = table.issue(4, 1, t0);
  EXPECT_EQ(table.complete(999, 4, 1), ResultVerdict::kUnknownLease);
  EXPECT_EQ(table.complete(lease->id, 5, 1), ResultVerdict::kWrongClient);
  EXPECT_EQ(table.complete(lease->id, 4, 2), ResultVerdict::kNotInLease);
  EXPECT_FALSE(table.is_finished(1));
  EXPECT_STREQ(to_string(ResultVerdict::kUnknownLease), "unknown lease");
}

TEST_F(LeaseTableTest, ExpiryRequeuesUnfinishedItemsAtTheFront) {
  for (ItemId i = 1; i <= 4; ++i) table.enqueue(item(i));
  auto lease = table.issue(1, 3, t0);
  ASSERT_EQ(table.complete(lease->id, 1, 2), ResultVerdict::kAccepted);
  EXPECT_TRUE(table.expire(t0 + seconds(29)).empty());
  auto reclaimed = table.expire(t0 + seconds(30));
  ASSERT_EQ(reclaimed.size(), 1u);
  EXPECT_EQ(table.queued(), 3u);  // 1 and 3 back, 4 never left
  auto again = table.issue(2, 10, t0 + seconds(31));
  ASSERT_EQ(again->items.size(), 3u);
  EXPECT_EQ(again->items[0].id, 1u);
  EXPECT_EQ(again->items[1].id, 3u);
  EXPECT_EQ(again->items[2].id, 4u);
}

TEST_F(LeaseTableTest, HeartbeatExtendsDeadline) {
  table.enqueue(item(1));
  auto lease = table.issue(1, 1, t0);
  EXPECT_TRUE(table.heartbeat(lease->id, 1, t0 + seconds(20)));
  EXPECT_FALSE(table.heartbeat(lease->id, 2, t0 + seconds(20)));
  EXPECT_TRUE(table.expire(t0 + seconds(45)).empty());
  EXPECT_EQ(table.expire(t0 + seconds(50)).size(), 1u);
  EXPECT_FALSE(table.heartbeat(lease->id, 1, t0 + seconds(51)));  // closed now
}

TEST_F(LeaseTableTest, LateResultFromExpiredLeaseStillCountsOnce) {
  table.enqueue(item(1));
  auto slow = table.issue(1, 1, t0);
  table.expire(t0 + seconds(31));
  auto fast = table.issue(2, 1, t0 + seconds(31));
  ASSERT_TRUE(fast);
  // The slow client delivers first: accepted; the fast one's is a duplicate.
  EXPECT_EQ(table.complete(slow->id, 1, 1), ResultVerdict::kAccepted);
  EXPECT_EQ(table.holder(1), 0u);
  EXPECT_EQ(table.complete(fast->id, 2, 1), ResultVerdict::kDuplicate);
}

TEST_F(LeaseTableTest, LeaseClosesWhenItsItemsFinishThroughAnotherLease) {
  table.enqueue(item(1));
  auto slow = table.issue(1, 1, t0);
  table.expire(t0 + seconds(31));
  auto fast = table.issue(2, 1, t0 + seconds(31));
  ASSERT_EQ(table.leases_open(), 1u);
  EXPECT_EQ(table.complete(slow->id, 1, 1), ResultVerdict::kAccepted);
  EXPECT_EQ(table.leases_open(), 0u);  // the fast lease has nothing left to do
  EXPECT_FALSE(table.heartbeat(fast->id, 2, t0 + seconds(32)));
}

TEST_F(LeaseTableTest, ReclaimNowRequeuesAtOnce) {
  for (ItemId i = 1; i <= 3; ++i) table.enqueue(item(i));
  auto lease = table.issue(1, 2, t0);
  EXPECT_TRUE(table.reclaim_now(lease->id));
  EXPECT_FALSE(table.reclaim_now(lease->id));
  EXPECT_EQ(table.queued(), 3u);
  auto next = table.issue(2, 3, t0);
  ASSERT_EQ(next->items.size(), 3u);
  EXPECT_EQ(next->items[0].id, 1u);
  EXPECT_EQ(table.complete(lease->id, 1, 2), ResultVerdict::kAccepted);  // late, still counts
}

TEST_F(LeaseTableTest, VerificationItemAvoidsExcludedClient) {
  WorkItem v = item(9);
  v.exclude_client = 3;
  table.enqueue(v);
  EXPECT_FALSE(table.issue(3, 5, t0));
  auto other = table.issue(4, 5, t0);
  ASSERT_TRUE(other);
  EXPECT_EQ(other->items[0].id, 9u);
}

TEST_F(LeaseTableTest, RestoredLeaseIsRequeuedButStillKnown) {
  LeaseTable restored(seconds(30), 1);
  restored.restore_expired_lease(41, 7, {item(1), item(2)});
  EXPECT_EQ(restored.next_lease_id(), 42u);
  EXPECT_EQ(restored.queued(), 2u);
  // The client that held it before the restart delivers one result.
  EXPECT_EQ(restored.complete(41, 7, 2), ResultVerdict::kAccepted);
  auto lease = restored.issue(8, 10, t0);
  ASSERT_EQ(lease->items.size(), 1u);
  EXPECT_EQ(lease->items[0].id, 1u);
  EXPECT_EQ(lease->id, 42u);
}

TEST_F(LeaseTableTest, DropRunStopsItsWork) {
  table.enqueue(item(1, "m", 1));
  table.enqueue(item(2, "m", 2));
  table.drop_run(1);
  auto lease = table.issue(1, 10, t0);
  ASSERT_EQ(lease->items.size(), 1u);
  EXPECT_EQ(lease->items[0].run_id, 2u);
}

TEST_F(LeaseTableTest, ForgetReleasesMemoryOfFinishedWork) {
  table.enqueue(item(1));
  auto lease = table.issue(1, 1, t0);
  table.complete(lease->id, 1, 1);
  table.forget({1});
  EXPECT_EQ(table.complete(lease->id, 1, 1), ResultVerdict::kUnknownLease);
}

}  // namespace
}  // namespace strider::sched
