// A RunCoordinator driven directly, without sockets: clients are ids, a
// lease is evaluated at once (a liar adds 1 to every fitness), results are
// written and told as the coordinator would. Spot checks catch a liar that
// worked alone for generations, the run is rewound, and it ends bit for bit
// as the direct GA run of its seed; with honest clients only it prints what
// the checks cost.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <mutex>
#include <set>
#include <thread>

#include "tests/server/run_driver.hpp"

namespace strider::server {
namespace {

using namespace testing;
using store::testing::TempDir;

// Loads the run; then only the liar is connected, adding 1 to every
// fitness, until generation 2 begins (at most 200 leases).
::testing::AssertionResult liar_alone_into_generation_2(RunDriver& d, std::int64_t liar) {
  if (!d.load()) return ::testing::AssertionFailure() << "the run did not load";
  d.connected = {liar};
  for (int k = 0; k < 200 && d.rc->generation() < 2; ++k) d.serve(liar, 1.0);
  if (d.rc->generation() == 2) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "in generation " << d.rc->generation() << "\n" << d.log.all();
}

TEST(RunRewind, LiarAloneForGenerationsIsCaughtAndTheRunRewoundToItsSeed) {
  const auto params = small_params(10, 5);
  RunDriver d(params, 61, store::kDefaultSpotCheckFraction);
  const auto liar = d.client("liar"), a = d.client("a"), b = d.client("b");
  ASSERT_TRUE(liar_alone_into_generation_2(d, liar));
  EXPECT_TRUE(d.log.contains("left unverified: no other client connected")) << d.log.all();
  d.connected = {liar, a, b};
  d.serve_until_done(liar);
  EXPECT_EQ(d.flagged, std::set<std::int64_t>{liar});
  EXPECT_TRUE(d.log.contains("to generation 0 to evaluate again the results of flagged client")) << d.log.all();
  d.expect_direct_run();
  EXPECT_EQ(d.sql_int("SELECT count(*) FROM individuals WHERE evaluated_by = " + std::to_string(liar)), 0);
}

TEST(RunRewind, AFlaggedClientsResultsAreRewoundWhenTheRunIsLoaded) {
  // The flag was committed but the server died before the rewind (or the
  // run was paused when the client was caught): loading the run repairs it.
  const auto params = small_params(10, 5);
  RunDriver d(params, 65, store::kDefaultSpotCheckFraction);
  const auto liar = d.client("liar"), a = d.client("a"), b = d.client("b");
  ASSERT_TRUE(liar_alone_into_generation_2(d, liar));
  ASSERT_TRUE(d.store->flag_client(liar, "caught elsewhere").get().ok());
  d.rc.reset();
  d.flagged = {liar};
  ASSERT_TRUE(d.load());
  d.rc->discard_client(liar, *d.reader, true);  // as Coordinator::load_run does
  EXPECT_EQ(d.rc->generation(), 0) << d.log.all();
  // An honest client's run is not touched by it.
  d.rc->discard_client(a, *d.reader, true);
  EXPECT_FALSE(d.log.contains("flagged client " + std::to_string(a))) << d.log.all();
  d.connected = {a, b};
  d.serve_until_done(liar);
  d.expect_direct_run();
}

TEST(RunRewind, LiarJoiningTrustedClientsIsCaughtOnItsFirstCheckedResult) {
  const auto params = small_params(12, 6);
  RunDriver d(params, 62, store::kDefaultSpotCheckFraction);
  const auto liar = d.client("liar"), a = d.client("a"), b = d.client("b");
  ASSERT_TRUE(d.load());
  d.connected = {a, b};
  for (int k = 0; k < 200 && d.rc->generation() < 2; ++k) {
    d.serve(a, 0.0);
    d.serve(b, 0.0);
  }
  ASSERT_GE(d.rc->generation(), 2);
  d.connected.insert(liar);
  d.serve_until_done(liar);
  EXPECT_EQ(d.flagged, std::set<std::int64_t>{liar});
  d.expect_direct_run();
}

TEST(RunRewind, HonestClientsAreSpotCheckedWithoutChangingTheRun) {
  // Population 100 x 30 generations, three honest clients, default rate:
  // prints the cost in evaluations (docs/server.md "Verification").
  const auto params = small_params(100, 30);
  RunDriver d(params, 63, store::kDefaultSpotCheckFraction);
  d.connected = {d.client("a"), d.client("b"), d.client("c")};
  ASSERT_TRUE(d.load());
  d.serve_until_done(0);
  EXPECT_TRUE(d.flagged.empty());
  d.expect_direct_run();
  const auto evaluations = d.store->run_status(d.run).value().evaluations;
  const auto checked = d.sql_int("SELECT count(*) FROM individuals WHERE status = 'verified'");
  std::printf("spot-check cost: %lld re-evaluations for %lld evaluations (%.1f %%), %lld spot checks drawn, "
              "%lld results verified\n",
              static_cast<long long>(d.rc->reevaluations()), static_cast<long long>(evaluations),
              100.0 * static_cast<double>(d.rc->reevaluations()) / static_cast<double>(evaluations),
              static_cast<long long>(d.rc->spot_checks_drawn()), static_cast<long long>(checked));
  EXPECT_GT(d.rc->spot_checks_drawn(), 0);
  EXPECT_LT(d.rc->reevaluations(), evaluations / 10);
}

TEST(RunRewind, FractionZeroChecksNothingButTheBests) {
  const auto params = small_params(20, 4);
  RunDriver d(params, 64, 0.0);
  d.connected = {d.client("a"), d.client("b")};
  ASSERT_TRUE(d.load());
  d.serve_until_done(0);
  EXPECT_EQ(d.rc->spot_checks_drawn(), 0);
  d.expect_direct_run();
}

// Writes the coordinator used to drop (a lease, a verdict, closing leases)
// fail through a trigger the test adds: the failure is logged and the run
// hands out no more work.
// With the run's time injected: a generation's best that no connected client
// takes for verification holds the generation back exactly the
// verification wait of that clock (60 s here, which real time never
// reaches in this test), then is left unverified.
TEST(RunWaits, AnUntakenVerificationHoldsTheGenerationExactlyTheWaitOnTheRunsClock) {
  RunDriver d(small_params(8, 3), 67, 0.0);
  Clock::time_point t = Clock::time_point{} + std::chrono::hours(1);
  d.clock = [&t] { return t; };
  d.verification_wait = std::chrono::seconds(60);
  const auto a = d.client("a"), b = d.client("b");
  d.connected = {a, b};  // b is connected but never asks for work
  ASSERT_TRUE(d.load());
  for (int k = 0; k < 50 && d.serve(a, 0.0);) ++k;
  // Store completions arrive on the writer thread: drain for a while, or
  // until the generation advances.
  const auto settle = [&](std::chrono::milliseconds at_most) {
    const auto end = std::chrono::steady_clock::now() + at_most;
    while (d.rc->generation() == 0 && std::chrono::steady_clock::now() < end) {
      d.drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  };
  settle(std::chrono::milliseconds(30));
  ASSERT_EQ(d.rc->generation(), 0) << d.log.all();
  t += std::chrono::milliseconds(59999);
  d.rc->expire(t);
  settle(std::chrono::milliseconds(30));
  EXPECT_EQ(d.rc->generation(), 0) << "advanced before the wait was over\n" << d.log.all();
  t += std::chrono::milliseconds(2);
  d.rc->expire(t);
  settle(std::chrono::milliseconds(2000));
  EXPECT_EQ(d.rc->generation(), 1) << d.log.all();
  EXPECT_TRUE(d.log.contains("left unverified: no other client took the verification within 60000 ms")) << d.log.all();
}

TEST(RunWrites, AFailedWriteIsLoggedAndStopsTheRunsWork) {
  struct Case {
    std::string name, trigger;
  };
  for (const Case& c : std::initializer_list<Case>{
           {"lease", "CREATE TRIGGER fail BEFORE INSERT ON leases BEGIN SELECT RAISE(ABORT, 'injected'); END"},
           {"verification",
            "CREATE TRIGGER fail BEFORE UPDATE OF status ON individuals WHEN NEW.status = 'verified' "
            "BEGIN SELECT RAISE(ABORT, 'injected'); END"},
           {"closing", "CREATE TRIGGER fail BEFORE UPDATE OF state ON leases BEGIN SELECT RAISE(ABORT, 'injected'); END"},
       }) {
    SCOPED_TRACE(c.name);
    RunDriver d(small_params(10, 5), 66, store::kDefaultSpotCheckFraction);
    const auto a = d.client("a"), b = d.client("b");
    {
      auto db = std::move(store::SqliteDb::open(d.path, false, store::Durability::full, false)).value();
      ASSERT_TRUE(db.exec(c.trigger).ok());
    }
    ASSERT_TRUE(d.load());
    d.connected = {a, b};
    const auto end = Clock::now() + std::chrono::seconds(20);
    while (!d.rc->write_failed() && Clock::now() < end) {
      d.serve(a, 0.0);
      d.serve(b, 0.0);
      (void)d.store->set_run_state(d.run, store::RunState::running).get();  // what was queued before is done
      d.drain();
    }
    ASSERT_TRUE(d.rc->write_failed()) << d.log.all();
    EXPECT_TRUE(d.log.contains("could not be stored")) << d.log.all();
    EXPECT_TRUE(d.log.contains("injected")) << d.log.all();
    EXPECT_TRUE(d.log.contains("no more work is handed out for this run")) << d.log.all();
    const auto now = Clock::now();
    EXPECT_FALSE(d.rc->issue(a, 8, now));
    EXPECT_FALSE(d.rc->issue_verification(b, 8, now));
    EXPECT_FALSE(d.rc->issue_duplicates(b, 8, now));
  }
}

}  // namespace
}  // namespace strider::server
