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

#include "server/coordinator/run_coordinator.hpp"
#include "server/store/sqlite_db.hpp"
#include "tests/server/server_harness.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::server {
namespace {

using namespace testing;
using store::testing::TempDir;

class Driver {
 public:
  Driver(const opt::GaParams& params, std::uint64_t seed, double fraction) : params_(params), seed_(seed) {
    run = create_run(path, params, seed, "sphere", fraction);
    store = std::move(store::Store::open(path)).value();
    reader = std::move(store->reader()).value();
  }
  std::int64_t client(const std::string& name) { return store->register_client(name, "fp").get().value(); }
  bool load() {
    RunOptions options;
    options.lease_duration = std::chrono::milliseconds(5000);
    options.verification_wait = verification_wait;
    RunHooks h;
    h.log = log.sink();
    h.post = [this](std::function<void()> fn) {
      std::lock_guard lock(mutex_);
      posted_.push_back(std::move(fn));
    };
    h.is_flagged = [this](std::int64_t c) { return flagged.count(c) != 0; };
    h.is_connected = [this](std::int64_t c) { return connected.count(c) != 0; };
    h.verifier_available = [this](const std::set<std::int64_t>& excluded) {
      for (std::int64_t c : connected)
        if (!excluded.count(c) && !flagged.count(c)) return true;
      return false;
    };
    h.finished = [this](std::int64_t) { finished = true; };
    h.flag = [this](std::int64_t c, const std::string&) {  // as Coordinator::flag does
      flagged.insert(c);
      connected.erase(c);
      rc->discard_client(c, *reader);
    };
    h.trust = &trust;
    h.now = clock;
    auto loaded = RunCoordinator::load(*store, *reader, run, options, std::move(h), time());
    if (!loaded.ok()) ADD_FAILURE() << to_string(loaded.errors());
    else rc = std::move(loaded).value();
    return rc != nullptr;
  }
  // One WorkRequest of `c` served as the coordinator does: verifications,
  // then queued genomes, then straggler duplicates. False: no work.
  bool serve(std::int64_t c, double lie) {
    const auto now = time();
    auto lease = rc->issue_verification(c, 8, now);
    if (!lease) lease = rc->issue(c, 8, now);
    if (!lease) lease = rc->issue_duplicates(c, 8, now);
    if (!lease) return false;
    const auto out = rc->accept(c, FakeClient::evaluate(*lease, lie), now);
    EXPECT_FALSE(out.reject) << *out.reject;
    if (!out.record.empty()) {
      const auto w = store->record_results(out.record).get();
      EXPECT_TRUE(w.ok()) << to_string(w.errors());
      rc->on_recorded(out.record);
    }
    drain();
    return true;
  }
  void drain() {
    std::vector<std::function<void()>> fns;
    {
      std::lock_guard lock(mutex_);
      fns.swap(posted_);
    }
    for (auto& fn : fns) fn();
  }
  // Round robin over the connected clients until the run is done (bounded).
  void serve_until_done(std::int64_t liar) {
    const auto end = Clock::now() + std::chrono::seconds(60);
    while (!finished && Clock::now() < end) {
      bool any = false;
      const std::set<std::int64_t> now_connected = connected;
      for (std::int64_t c : now_connected)
        if (!flagged.count(c) && !finished && !rc->finishing()) any |= serve(c, c == liar ? 1.0 : 0.0);
      rc->expire(Clock::now());
      drain();
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    // Everything queued before is committed once this is.
    (void)store->set_run_state(run, store::RunState::done).get();
    ASSERT_TRUE(finished) << log.all();
  }
  std::int64_t sql_int(const std::string& sql) {
    auto db = std::move(store::SqliteDb::open(path, false, store::Durability::full, true)).value();
    auto st = std::move(db.prepare(sql)).value();
    EXPECT_TRUE(st.step().value());
    return st.column_int64(0);
  }
  // Bit for bit the direct run: final optimiser state, counters, and every
  // stored fitness is the sphere's value of its genome.
  void expect_direct_run() {
    const auto reference = reference_run(params_, seed_);
    auto point = reader->resume_point(run).value();
    EXPECT_TRUE(point.optimiser_state == reference.save_state()) << "final optimiser state differs\n" << log.all();
    EXPECT_EQ(store->run_status(run).value().evaluations, reference.evaluations());
    const auto f = opt::SyntheticObjective::by_name("sphere").value();
    for (int g = 0; g <= reference.generation(); ++g) {
      const auto results = reader->generation_results(run, g);
      ASSERT_TRUE(results.ok());
      for (const auto& r : results.value()) {
        const auto ind = reader->individual(run, g, r.index).value();
        EXPECT_EQ(r.fitness, f.fitness(ind.genes)) << "generation " << g << " index " << r.index;
      }
    }
  }

  // The run's clock and its verification wait: a test may set them before load().
  std::function<Clock::time_point()> clock;
  std::chrono::milliseconds verification_wait{200};
  Clock::time_point time() const { return clock ? clock() : Clock::now(); }

  TempDir dir;
  std::string path = dir.file("rc.db");
  std::int64_t run = 0;
  std::unique_ptr<store::Store> store;
  std::unique_ptr<store::StoreReader> reader;
  std::unique_ptr<RunCoordinator> rc;
  ClientTrust trust;
  std::set<std::int64_t> connected, flagged;
  bool finished = false;
  LogCapture log;

 private:
  opt::GaParams params_;
  std::uint64_t seed_;
  std::mutex mutex_;
  std::vector<std::function<void()>> posted_;
};

TEST(RunRewind, LiarAloneForGenerationsIsCaughtAndTheRunRewoundToItsSeed) {
  const auto params = small_params(10, 5);
  Driver d(params, 61, store::kDefaultSpotCheckFraction);
  const auto liar = d.client("liar"), a = d.client("a"), b = d.client("b");
  ASSERT_TRUE(d.load());
  d.connected = {liar};
  for (int k = 0; k < 200 && d.rc->generation() < 2; ++k) d.serve(liar, 1.0);
  ASSERT_EQ(d.rc->generation(), 2) << d.log.all();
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
  Driver d(params, 65, store::kDefaultSpotCheckFraction);
  const auto liar = d.client("liar"), a = d.client("a"), b = d.client("b");
  ASSERT_TRUE(d.load());
  d.connected = {liar};
  for (int k = 0; k < 200 && d.rc->generation() < 2; ++k) d.serve(liar, 1.0);
  ASSERT_EQ(d.rc->generation(), 2);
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
  Driver d(params, 62, store::kDefaultSpotCheckFraction);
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
  Driver d(params, 63, store::kDefaultSpotCheckFraction);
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
  Driver d(params, 64, 0.0);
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
  Driver d(small_params(8, 3), 67, 0.0);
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
    Driver d(small_params(10, 5), 66, store::kDefaultSpotCheckFraction);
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
