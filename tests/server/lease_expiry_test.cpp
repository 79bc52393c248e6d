// Every order in which two holders of the same genomes can answer: a lease
// that expired and was issued again, a straggler's duplicate (side) lease,
// results in flight at once, and heartbeats before and after a deadline.
// The rule (docs/server.md): the first result of a genome is the one
// recorded, whichever lease carried it; every later one is acknowledged and
// dropped. Driven on the run's own fake clock, so no test waits.
#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "tests/server/run_driver.hpp"

namespace strider::server {
namespace {

using namespace testing;
using std::chrono::seconds;

constexpr std::size_t kPopulation = 4;
const auto kPastTheDeadline = seconds(6);  // RunDriver's leases last 5 s

// A run of one generation of 4 genomes, two connected clients, spot checks
// off, on a clock the test moves.
class LeaseExpiry : public ::testing::Test {
 protected:
  LeaseExpiry() : d(small_params(4, 2), 91, 0.0) {
    d.clock = [this] { return t; };
    a = d.client("a");
    b = d.client("b");
    d.connected = {a, b};
    EXPECT_TRUE(d.load());
  }
  // Writes what accept() says to record, then tells the run, as the
  // coordinator does once the write has committed.
  void commit(const BatchOutcome& o) {
    EXPECT_FALSE(o.reject) << *o.reject;
    if (!o.record.empty()) {
      const auto w = d.store->record_results(o.record).get();
      ASSERT_TRUE(w.ok()) << to_string(w.errors());
      d.rc->on_recorded(o.record);
    }
    d.drain();
  }
  BatchOutcome answer(std::int64_t client, const protocol::WorkLease& lease) {
    return d.rc->accept(client, FakeClient::evaluate(lease), t);
  }
  // `winner` answers `won` and the write commits; `loser`'s answer of
  // `lost` then records nothing but is acknowledged in full, so the winner's
  // results are the ones that stand.
  void first_answer_wins(std::int64_t winner, const protocol::WorkLease& won, std::int64_t loser,
                         const protocol::WorkLease& lost) {
    commit(answer(winner, won));
    const auto later = answer(loser, lost);
    EXPECT_FALSE(later.reject);
    EXPECT_TRUE(later.record.empty());
    EXPECT_EQ(later.ack_ids.size(), kPopulation);  // acknowledged, so it is not sent again
    commit(later);
    EXPECT_EQ(recorded_by(winner), 4);
    EXPECT_EQ(recorded_by(loser), 0);
  }
  std::int64_t recorded_by(std::int64_t client) {
    return d.sql_int("SELECT count(*) FROM individuals WHERE generation = 0 AND evaluated_by = " +
                     std::to_string(client));
  }
  // a's lease of the whole generation (`held`), expired, then issued again
  // to b (`again`); false if either was not issued.
  bool reissue() {
    return held_then(kPastTheDeadline, again, [&] {
      d.rc->expire(t);
      return d.rc->issue(b, 8, t);
    });
  }
  // a's lease (`held`), then after 2 s (older than min_straggler_age, 1 s)
  // b's duplicate of it (`side`); false if either was not issued.
  bool duplicate() {
    return held_then(seconds(2), side, [&] { return d.rc->issue_duplicates(b, 8, t); });
  }
  // a's lease of the whole generation into `held`; `after` later, b's lease
  // of the same genomes from `issue_b` into `to`.
  template <class IssueB>
  bool held_then(seconds after, protocol::WorkLease& to, IssueB issue_b) {
    const auto lease = d.rc->issue(a, 8, t);
    if (!lease) return false;
    t += after;
    const auto other = issue_b();
    if (!other) return false;
    EXPECT_EQ(ids(*other), ids(*lease));
    held = *lease;
    to = *other;
    return true;
  }
  static std::vector<std::uint64_t> ids(const protocol::WorkLease& l) {
    std::vector<std::uint64_t> v;
    for (const auto& item : l.items) v.push_back(item.individual_id);
    return v;
  }

  Clock::time_point t = Clock::now();
  RunDriver d;
  std::int64_t a = 0, b = 0;
  protocol::WorkLease held, again, side;
};

TEST_F(LeaseExpiry, AnExpiredLeasesLateResultsAreRecordedWhenNoOtherCame) {
  const auto lease = d.rc->issue(a, 8, t);
  ASSERT_TRUE(lease);
  ASSERT_EQ(lease->items.size(), kPopulation);
  t += kPastTheDeadline;
  d.rc->expire(t);
  EXPECT_TRUE(d.log.contains("1 lease(s) expired; their genomes are queued again")) << d.log.all();
  const auto late = answer(a, *lease);
  EXPECT_EQ(late.record.size(), kPopulation);
  EXPECT_EQ(late.ack_ids.size(), kPopulation);
  commit(late);
  EXPECT_EQ(recorded_by(a), 4);
  // Nothing is left to issue: the queued genomes are done.
  EXPECT_FALSE(d.rc->issue(b, 8, t));
}

TEST_F(LeaseExpiry, TheNewHolderFirstThenTheLateOneRecordsTheNewHoldersResults) {
  ASSERT_TRUE(reissue());
  first_answer_wins(b, again, a, held);
}

TEST_F(LeaseExpiry, TheLateOneFirstThenTheNewHolderRecordsTheLateResults) {
  ASSERT_TRUE(reissue());
  first_answer_wins(a, held, b, again);
}

TEST_F(LeaseExpiry, BothAnswersInFlightAtOnceRecordOnlyTheFirstAccepted) {
  ASSERT_TRUE(reissue());
  // The new holder's batch is accepted, its write not yet committed, when
  // the late batch arrives.
  const auto pending = answer(b, again);
  ASSERT_EQ(pending.record.size(), kPopulation);
  const auto late = answer(a, held);
  EXPECT_TRUE(late.record.empty());
  EXPECT_EQ(late.ack_ids.size(), kPopulation);
  commit(pending);
  commit(late);
  EXPECT_EQ(recorded_by(b), 4);
  EXPECT_EQ(recorded_by(a), 0);
}

TEST_F(LeaseExpiry, AHeartbeatBeforeTheDeadlineKeepsTheLeaseOneAfterItDoesNot) {
  const auto lease = d.rc->issue(a, 8, t);
  ASSERT_TRUE(lease);
  t += seconds(4);
  EXPECT_TRUE(d.rc->heartbeat(lease->lease_id, a, t));  // now due at 9 s
  EXPECT_FALSE(d.rc->heartbeat(lease->lease_id, b, t));  // not b's lease
  t += seconds(4);                                        // 8 s: past the first deadline only
  d.rc->expire(t);
  EXPECT_FALSE(d.rc->issue(b, 8, t)) << "a heartbeat lease expired early";
  t += seconds(2);  // 10 s
  d.rc->expire(t);
  EXPECT_FALSE(d.rc->heartbeat(lease->lease_id, a, t));  // too late: the genomes are queued again
  const auto next = d.rc->issue(b, 8, t);
  ASSERT_TRUE(next);
  EXPECT_EQ(ids(*next), ids(*lease));
}

TEST_F(LeaseExpiry, AStragglersDuplicateAnsweringFirstIsRecordedAndTheHolderDropped) {
  ASSERT_TRUE(duplicate());
  EXPECT_FALSE(d.rc->issue(b, 8, t));  // nothing queued: only the duplicate went out
  first_answer_wins(b, side, a, held);
}

TEST_F(LeaseExpiry, TheHolderAnsweringBeforeItsStragglersDuplicateIsRecorded) {
  ASSERT_TRUE(duplicate());
  first_answer_wins(a, held, b, side);
}

TEST_F(LeaseExpiry, AnExpiredDuplicateMayGoOutAgainButOnlyTheHoldersExpiryQueuesTheGenomes) {
  const auto lease = d.rc->issue(a, 8, t);  // due at 5 s
  ASSERT_TRUE(lease);
  t += seconds(2);
  ASSERT_TRUE(d.rc->issue_duplicates(b, 8, t));  // due at 7 s
  EXPECT_FALSE(d.rc->issue_duplicates(b, 8, t)) << "a second duplicate while the first is out";
  t += seconds(2);
  EXPECT_TRUE(d.rc->heartbeat(lease->lease_id, a, t));  // the holder's lease: due at 9 s
  t += seconds(4);                                       // 8 s
  d.rc->expire(t);
  EXPECT_FALSE(d.rc->issue(b, 8, t)) << "the holder's lease is still running";
  const auto dup = d.rc->issue_duplicates(b, 8, t);
  ASSERT_TRUE(dup) << "the expired duplicate's genomes are stragglers still";
  EXPECT_EQ(ids(*dup), ids(*lease));
  t += seconds(2);  // 10 s
  d.rc->expire(t);
  const auto next = d.rc->issue(b, 8, t);
  ASSERT_TRUE(next);
  EXPECT_EQ(ids(*next), ids(*lease));
}

}  // namespace
}  // namespace strider::server
