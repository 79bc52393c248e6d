#pragma once
// A RunCoordinator driven directly, without sockets (tests/server): clients
// are ids, a lease is evaluated at once on the sphere objective (a liar adds
// `lie` to every fitness), results are written and told as the coordinator
// does, posted completions run on drain(). The run's clock is the test's
// when `clock` is set before load().
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "server/coordinator/run_coordinator.hpp"
#include "server/store/sqlite_db.hpp"
#include "tests/server/server_harness.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::server::testing {

class RunDriver {
 public:
  RunDriver(const opt::GaParams& params, std::uint64_t seed, double fraction) : params_(params), seed_(seed) {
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

  store::testing::TempDir dir;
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

}  // namespace strider::server::testing
