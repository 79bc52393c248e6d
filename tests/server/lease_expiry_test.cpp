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
struct Fixture {
  Fixture() : d(small_params(4, 2), 91, 0.0) {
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
  std::int64_t recorded_by(std::int64_t client) {
    return d.sql_int("SELECT count(*) FROM individuals WHERE generation = 0 AND evaluated_by = " +
                     std::to_string(client));
  }
  // a's lease of the whole generation, expired, then issued again to b.
  struct Reissued {
    protocol::WorkLease first, again;
  };
  std::optional<Reissued> reissued() {
    const auto first = d.rc->issue(a, 8, t);
    if (!first) return std::nullopt;
    t += kPastTheDeadline;
    d.rc->expire(t);
    const auto again = d.rc->issue(b, 8, t);
    if (!again) return std::nullopt;
    EXPECT_EQ(ids(*again), ids(*first));
    return Reissued{*first, *again};
  }
  // a's lease, then after 2 s (older than min_straggler_age, 1 s) b's
  // duplicate of it.
  struct Duplicated {
    protocol::WorkLease lease, side;
  };
  std::optional<Duplicated> duplicated() {
    const auto lease = d.rc->issue(a, 8, t);
    if (!lease) return std::nullopt;
    t += seconds(2);
    const auto side = d.rc->issue_duplicates(b, 8, t);
    if (!side) return std::nullopt;
    EXPECT_EQ(ids(*side), ids(*lease));
    return Duplicated{*lease, *side};
  }
  static std::vector<std::uint64_t> ids(const protocol::WorkLease& l) {
    std::vector<std::uint64_t> v;
    for (const auto& item : l.items) v.push_back(item.individual_id);
    return v;
  }

  Clock::time_point t = Clock::now();
  RunDriver d;
  std::int64_t a = 0, b = 0;
};

TEST(LeaseExpiry, AnExpiredLeasesLateResultsAreRecordedWhenNoOtherCame) {
  Fixture f;
  const auto lease = f.d.rc->issue(f.a, 8, f.t);
  ASSERT_TRUE(lease);
  ASSERT_EQ(lease->items.size(), kPopulation);
  f.t += kPastTheDeadline;
  f.d.rc->expire(f.t);
  EXPECT_TRUE(f.d.log.contains("1 lease(s) expired; their genomes are queued again")) << f.d.log.all();
  const auto late = f.answer(f.a, *lease);
  EXPECT_EQ(late.record.size(), kPopulation);
  EXPECT_EQ(late.ack_ids.size(), kPopulation);
  f.commit(late);
  EXPECT_EQ(f.recorded_by(f.a), 4);
  // Nothing is left to issue: the queued genomes are done.
  EXPECT_FALSE(f.d.rc->issue(f.b, 8, f.t));
}

TEST(LeaseExpiry, TheNewHolderFirstThenTheLateOneRecordsTheNewHoldersResults) {
  Fixture f;
  const auto r = f.reissued();
  ASSERT_TRUE(r);
  f.commit(f.answer(f.b, r->again));
  const auto late = f.answer(f.a, r->first);
  EXPECT_FALSE(late.reject);
  EXPECT_TRUE(late.record.empty());
  EXPECT_EQ(late.ack_ids.size(), kPopulation);  // acknowledged, so it is not sent again
  f.commit(late);
  EXPECT_EQ(f.recorded_by(f.b), 4);
  EXPECT_EQ(f.recorded_by(f.a), 0);
}

TEST(LeaseExpiry, TheLateOneFirstThenTheNewHolderRecordsTheLateResults) {
  Fixture f;
  const auto r = f.reissued();
  ASSERT_TRUE(r);
  f.commit(f.answer(f.a, r->first));
  const auto second = f.answer(f.b, r->again);
  EXPECT_TRUE(second.record.empty());
  EXPECT_EQ(second.ack_ids.size(), kPopulation);
  f.commit(second);
  EXPECT_EQ(f.recorded_by(f.a), 4);
  EXPECT_EQ(f.recorded_by(f.b), 0);
}

TEST(LeaseExpiry, BothAnswersInFlightAtOnceRecordOnlyTheFirstAccepted) {
  Fixture f;
  const auto r = f.reissued();
  ASSERT_TRUE(r);
  // The new holder's batch is accepted, its write not yet committed, when
  // the late batch arrives.
  const auto pending = f.answer(f.b, r->again);
  ASSERT_EQ(pending.record.size(), kPopulation);
  const auto late = f.answer(f.a, r->first);
  EXPECT_TRUE(late.record.empty());
  EXPECT_EQ(late.ack_ids.size(), kPopulation);
  f.commit(pending);
  f.commit(late);
  EXPECT_EQ(f.recorded_by(f.b), 4);
  EXPECT_EQ(f.recorded_by(f.a), 0);
}

TEST(LeaseExpiry, AHeartbeatBeforeTheDeadlineKeepsTheLeaseOneAfterItDoesNot) {
  Fixture f;
  const auto lease = f.d.rc->issue(f.a, 8, f.t);
  ASSERT_TRUE(lease);
  f.t += seconds(4);
  EXPECT_TRUE(f.d.rc->heartbeat(lease->lease_id, f.a, f.t));  // now due at 9 s
  EXPECT_FALSE(f.d.rc->heartbeat(lease->lease_id, f.b, f.t));  // not b's lease
  f.t += seconds(4);                                            // 8 s: past the first deadline only
  f.d.rc->expire(f.t);
  EXPECT_FALSE(f.d.rc->issue(f.b, 8, f.t)) << "a heartbeat lease expired early";
  f.t += seconds(2);  // 10 s
  f.d.rc->expire(f.t);
  EXPECT_FALSE(f.d.rc->heartbeat(lease->lease_id, f.a, f.t));  // too late: the genomes are queued again
  const auto again = f.d.rc->issue(f.b, 8, f.t);
  ASSERT_TRUE(again);
  EXPECT_EQ(Fixture::ids(*again), Fixture::ids(*lease));
}

TEST(LeaseExpiry, AStragglersDuplicateAnsweringFirstIsRecordedAndTheHolderDropped) {
  Fixture f;
  const auto r = f.duplicated();
  ASSERT_TRUE(r);
  EXPECT_FALSE(f.d.rc->issue(f.b, 8, f.t));  // nothing queued: only the duplicate went out
  f.commit(f.answer(f.b, r->side));
  const auto holder = f.answer(f.a, r->lease);
  EXPECT_TRUE(holder.record.empty());
  EXPECT_EQ(holder.ack_ids.size(), kPopulation);
  f.commit(holder);
  EXPECT_EQ(f.recorded_by(f.b), 4);
  EXPECT_EQ(f.recorded_by(f.a), 0);
}

TEST(LeaseExpiry, TheHolderAnsweringBeforeItsStragglersDuplicateIsRecorded) {
  Fixture f;
  const auto r = f.duplicated();
  ASSERT_TRUE(r);
  f.commit(f.answer(f.a, r->lease));
  const auto duplicate = f.answer(f.b, r->side);
  EXPECT_TRUE(duplicate.record.empty());
  EXPECT_EQ(duplicate.ack_ids.size(), kPopulation);
  f.commit(duplicate);
  EXPECT_EQ(f.recorded_by(f.a), 4);
  EXPECT_EQ(f.recorded_by(f.b), 0);
}

TEST(LeaseExpiry, AnExpiredDuplicateMayGoOutAgainButOnlyTheHoldersExpiryQueuesTheGenomes) {
  Fixture f;
  const auto lease = f.d.rc->issue(f.a, 8, f.t);  // due at 5 s
  ASSERT_TRUE(lease);
  f.t += seconds(2);
  ASSERT_TRUE(f.d.rc->issue_duplicates(f.b, 8, f.t));  // due at 7 s
  EXPECT_FALSE(f.d.rc->issue_duplicates(f.b, 8, f.t)) << "a second duplicate while the first is out";
  f.t += seconds(2);
  EXPECT_TRUE(f.d.rc->heartbeat(lease->lease_id, f.a, f.t));  // the holder's lease: due at 9 s
  f.t += seconds(4);                                           // 8 s
  f.d.rc->expire(f.t);
  EXPECT_FALSE(f.d.rc->issue(f.b, 8, f.t)) << "the holder's lease is still running";
  const auto side = f.d.rc->issue_duplicates(f.b, 8, f.t);
  ASSERT_TRUE(side) << "the expired duplicate's genomes are stragglers still";
  EXPECT_EQ(Fixture::ids(*side), Fixture::ids(*lease));
  f.t += seconds(2);  // 10 s
  f.d.rc->expire(f.t);
  const auto again = f.d.rc->issue(f.b, 8, f.t);
  ASSERT_TRUE(again);
  EXPECT_EQ(Fixture::ids(*again), Fixture::ids(*lease));
}

}  // namespace
}  // namespace strider::server
