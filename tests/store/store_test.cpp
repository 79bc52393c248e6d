#include "server/store/store.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <limits>

#include "server/opt/genetic_algorithm.hpp"
#include "common/objective/synthetic_objective.hpp"
#include "tests/store/run_setup.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::store {
namespace {

using opt::GeneticAlgorithm;

opt::GaParams tiny_params() { return testing::small_ga_params(10, 50); }

std::unique_ptr<Store> open_store(const std::string& path) {
  auto s = Store::open(path);
  EXPECT_TRUE(s.ok()) << to_string(s.errors());
  return std::move(s).value();
}

GeneticAlgorithm new_ga(std::uint64_t seed) {
  return std::move(GeneticAlgorithm::create(tiny_params(), opt::synthetic_genome_bounds(), seed)).value();
}

std::int64_t make_run(Store& store, const opt::Optimizer& ga, const std::string& objective = "sphere") {
  auto id = store.create_run(testing::objective_run("test run", 1, tiny_params(), objective), ga).get();
  EXPECT_TRUE(id.ok()) << to_string(id.errors());
  return id.value();
}

// Evaluates every pending individual, recording each in store and optimiser.
void evaluate_generation(Store& store, std::int64_t run, opt::Optimizer& ga, std::optional<std::int64_t> client = {}) {
  static const auto f = opt::SyntheticObjective::by_name("sphere").value();
  for (int i : ga.pending()) {
    const double fit = f.fitness(ga.ask()[static_cast<std::size_t>(i)].genes);
    EvaluationResult r{run, ga.generation(), i, fit, {}, client};
    r.metrics.distance_m = -fit;
    r.metrics.fell = false;
    auto w = store.record_result(r).get();
    ASSERT_TRUE(w.ok()) << to_string(w.errors());
    ASSERT_EQ(w.value(), 1);
    ASSERT_TRUE(ga.tell(i, fit).ok());
  }
}

void advance(Store& store, std::int64_t run, opt::Optimizer& ga) {
  const auto summary = ga.summary().value();
  ASSERT_TRUE(ga.advance().ok());
  auto w = store.advance_generation(run, summary, ga).get();
  ASSERT_TRUE(w.ok()) << to_string(w.errors());
  ASSERT_EQ(w.value(), 1);
}

TEST(Store, StatusAndBestQueriesOnASmallRun) {
  testing::TempDir dir;
  auto store = open_store(dir.file("s.db"));
  auto client = store->register_client("host-a", "gcc12-ode0.16").get().value();
  EXPECT_EQ(store->register_client("host-a", "gcc12-ode0.16").get().value(), client);
  auto ga = new_ga(3);
  const std::int64_t run = make_run(*store, ga);

  auto s0 = store->run_status(run).value();
  EXPECT_EQ(s0.name, "test run");
  EXPECT_EQ(s0.state, RunState::running);
  EXPECT_EQ(s0.generation, 0);
  EXPECT_EQ(s0.population, 10);
  EXPECT_EQ(s0.generation_evaluated, 0);
  EXPECT_FALSE(s0.best_fitness);
  EXPECT_FALSE(store->best_genome(run).value());

  evaluate_generation(*store, run, ga, client);
  advance(*store, run, ga);
  evaluate_generation(*store, run, ga, client);
  auto lease = store->issue_lease(run, 1, {0, 1}, client, 1000).get();
  ASSERT_TRUE(lease.ok());

  auto s = store->run_status(run).value();
  EXPECT_EQ(s.generation, 1);
  EXPECT_EQ(s.population, 10);
  EXPECT_EQ(s.generation_evaluated, 10);
  EXPECT_EQ(s.evaluations, 19);  // 10 + 9 (one elite carried)
  EXPECT_EQ(s.evaluations, ga.evaluations());
  EXPECT_EQ(s.best_fitness, ga.best()->fitness);
  EXPECT_EQ(s.leases_outstanding, 1);
  ASSERT_TRUE(s.last_best_fitness);
  EXPECT_LE(*s.last_best_fitness, *s.best_fitness);
  EXPECT_TRUE(s.last_mean_fitness);

  auto best = store->best_genome(run).value();
  ASSERT_TRUE(best);
  EXPECT_EQ(best->fitness, ga.best()->fitness);
  EXPECT_EQ(best->genes, ga.best()->genes);
  EXPECT_EQ(best->generation, ga.best()->generation);
  EXPECT_EQ(best->metrics.distance_m, -best->fitness);
  EXPECT_EQ(best->metrics.fell, false);
  EXPECT_EQ(best->evaluated_by, client);

  // Nothing verified yet; then verify two individuals of this run and one of
  // another species' run.
  EXPECT_TRUE(store->best_verified_per_species().value().empty());
  ASSERT_EQ(store->put_model("abc123", "Tyrannosaurus", "<model/>").get().value(), 1);
  ASSERT_EQ(store->put_model("abc123", "Tyrannosaurus", "<model/>").get().value(), 0);
  auto ga2 = new_ga(4);
  RunInfo info;
  info.name = "rex";
  info.model_hash = "abc123";
  info.ga_params = tiny_params().to_text();
  const std::int64_t rex = store->create_run(info, ga2).get().value();
  evaluate_generation(*store, rex, ga2, client);

  auto verifier = store->register_client("host-b", "gcc12-ode0.16").get().value();
  EXPECT_EQ(store->mark_verified(run, best->generation, best->index, verifier).get().value(), 1);
  const int other = best->index == 5 ? 6 : 5;
  EXPECT_EQ(store->mark_verified(run, 1, other, verifier).get().value(), 1);
  EXPECT_EQ(store->mark_verified(rex, 0, 2, verifier).get().value(), 1);
  auto per_species = store->best_verified_per_species().value();
  ASSERT_EQ(per_species.size(), 2u);
  EXPECT_EQ(per_species[0].species, "abc123");
  EXPECT_EQ(per_species[0].name, "Tyrannosaurus");
  EXPECT_EQ(per_species[0].best.run, rex);
  EXPECT_EQ(per_species[0].best.index, 2);
  EXPECT_EQ(per_species[1].species, "objective:sphere");
  EXPECT_EQ(per_species[1].name, "sphere");
  EXPECT_EQ(per_species[1].best.fitness, best->fitness);
  EXPECT_EQ(per_species[1].best.genes, best->genes);
  EXPECT_EQ(per_species[1].best.verified_by, verifier);
  EXPECT_EQ(per_species[1].best.status, "verified");
  // A rejected result no longer counts as verified.
  EXPECT_EQ(store->mark_rejected(run, best->generation, best->index, verifier).get().value(), 1);
  EXPECT_LT(store->best_verified_per_species().value()[1].best.fitness, best->fitness);
}

// Every reported metric (common/core/reported_metrics.hpp) is written by
// record_result and record_results and read back by individual() and the
// best-verified query, each in its own column.
TEST(Store, EveryReportedMetricRoundTrips) {
  testing::TempDir dir;
  auto store = open_store(dir.file("m.db"));
  const auto client = store->register_client("host-a", "fp").get().value();
  auto ga = new_ga(3);
  const std::int64_t run = make_run(*store, ga);
  auto result = [&](int index) {
    EvaluationResult r{run, 0, index, 1.0 + index, {}, client};
    r.metrics.fell = index % 2 == 0;
    r.metrics.distance_m = 10.0 + index;
    double v = 0.25 * index;
#define STRIDER_SET_METRIC(name) r.metrics.name = (v += 1.0);
    STRIDER_REPORTED_METRICS(STRIDER_SET_METRIC)
#undef STRIDER_SET_METRIC
    return r;
  };
  ASSERT_TRUE(store->record_result(result(0)).get().ok());
  ASSERT_TRUE(store->record_results({result(1), result(2)}).get().ok());
  ASSERT_EQ(store->mark_verified(run, 0, 2, client).get().value(), 1);
  for (int index : {0, 1, 2}) {
    const EvaluationResult want = result(index);
    const auto got = store->reader().value()->individual(run, 0, index).value();
    EXPECT_EQ(got.metrics.fell, want.metrics.fell) << index;
    EXPECT_EQ(got.metrics.distance_m, want.metrics.distance_m) << index;
#define STRIDER_EXPECT_METRIC(name) EXPECT_EQ(got.metrics.name, want.metrics.name) << #name << " of " << index;
    STRIDER_REPORTED_METRICS(STRIDER_EXPECT_METRIC)
#undef STRIDER_EXPECT_METRIC
  }
  const auto best = store->best_verified_per_species().value();
  ASSERT_EQ(best.size(), 1u);
  EXPECT_EQ(best[0].best.index, 2);
  EXPECT_EQ(best[0].best.metrics.cost_of_transport_j_kg_m, result(2).metrics.cost_of_transport_j_kg_m);
}

TEST(Store, RecordResultIsIdempotentAndChecksItsInput) {
  testing::TempDir dir;
  auto store = open_store(dir.file("s.db"));
  auto ga = new_ga(5);
  const std::int64_t run = make_run(*store, ga);
  EXPECT_EQ(store->record_result({run, 0, 3, -1.5, {}, {}}).get().value(), 1);
  EXPECT_EQ(store->record_result({run, 0, 3, -1.5, {}, {}}).get().value(), 0);
  auto missing = store->record_result({run, 0, 10, -1.0, {}, {}}).get();
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.errors()[0].str(), "store: run 1 generation 0 individual 10: no such individual");
  auto nan = store->record_result({run, 0, 4, std::numeric_limits<double>::quiet_NaN(), {}, {}}).get();
  ASSERT_FALSE(nan.ok());
  EXPECT_EQ(nan.errors()[0].str(), "store: run 1 generation 0 individual 4: fitness is not finite");
  EXPECT_EQ(store->run_status(run).value().evaluations, 1);
  ASSERT_TRUE(ga.tell(3, -1.5).ok());
  // A retried advance is a no-op; advancing from the wrong generation is an error.
  evaluate_generation(*store, run, ga);
  const auto summary = ga.summary().value();
  ASSERT_TRUE(ga.advance().ok());
  EXPECT_EQ(store->advance_generation(run, summary, ga).get().value(), 1);
  EXPECT_EQ(store->advance_generation(run, summary, ga).get().value(), 0);
}

// Child process: commits generation 0 fully and part of generation 1, reports
// through the pipe, then keeps writing until it is killed with SIGKILL.
[[noreturn]] void crashing_child(const std::string& path, int ready_fd) {
  auto store = Store::open(path);
  if (!store.ok()) _exit(2);
  auto ga = new_ga(7);
  const std::int64_t run = make_run(*store.value(), ga);
  evaluate_generation(*store.value(), run, ga);
  advance(*store.value(), run, ga);
  auto todo = ga.pending();
  static const auto f = opt::SyntheticObjective::by_name("sphere").value();
  for (std::size_t k = 0; k < 4; ++k) {
    const int i = todo[k];
    if (!store.value()->record_result({run, 1, i, f.fitness(ga.ask()[static_cast<std::size_t>(i)].genes), {}, {}}).get().ok())
      _exit(3);
  }
  const std::int64_t client = store.value()->register_client("c", "f").get().value();
  if (!store.value()->issue_lease(run, 1, {todo[4], todo[5]}, client, 0).get().ok()) _exit(4);
  const char ok = 'k';
  if (write(ready_fd, &ok, 1) != 1) _exit(5);
  // Uncommitted work in flight when the kill arrives.
  for (;;) (void)store.value()->set_run_state(run, RunState::running);
}

TEST(Store, KillNineKeepsCommittedRowsAndResumesExactly) {
  testing::TempDir dir;
  const std::string path = dir.file("s.db");
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    crashing_child(path, fds[1]);
  }
  close(fds[1]);
  char c = 0;
  ASSERT_EQ(read(fds[0], &c, 1), 1);
  close(fds[0]);
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));

  auto store = open_store(path);
  EXPECT_EQ(store->recovery().leases_expired, 1);
  EXPECT_EQ(store->recovery().individuals_reissued, 2);
  auto s = store->run_status(1).value();
  EXPECT_EQ(s.generation, 1);
  EXPECT_EQ(s.evaluations, 10 + 4);
  EXPECT_EQ(s.generation_evaluated, 1 + 4);  // elite + 4 results
  EXPECT_EQ(s.leases_outstanding, 0);

  // Resume, finish the run to generation 5 and compare with a run that never stopped.
  auto point = store->resume_point(1).value();
  EXPECT_EQ(point.generation, 1);
  EXPECT_EQ(point.results.size(), 4u);
  auto resumed = resume_optimizer(point);
  ASSERT_TRUE(resumed.ok()) << to_string(resumed.errors());
  std::unique_ptr<opt::Optimizer> ga = std::move(resumed).value();
  EXPECT_EQ(ga->pending().size(), 5u);  // including the two re-issued
  auto reference = new_ga(7);
  static const auto f = opt::SyntheticObjective::by_name("sphere").value();
  for (int g = 0; g < 5; ++g) {
    for (int i : reference.pending()) ASSERT_TRUE(reference.tell(i, f.fitness(reference.ask()[static_cast<std::size_t>(i)].genes)).ok());
    ASSERT_TRUE(reference.advance().ok());
  }
  for (int g = 1; g < 5; ++g) {
    evaluate_generation(*store, 1, *ga);
    advance(*store, 1, *ga);
  }
  EXPECT_EQ(ga->save_state(), reference.save_state());
  // Counters in the runs row agree with the rows themselves.
  auto reader = store->reader().value();
  auto st = reader->db().prepare("SELECT count(*) FROM individuals WHERE run = 1 AND carried = 0 AND fitness IS NOT NULL");
  ASSERT_TRUE(st.value().step().value());
  EXPECT_EQ(store->run_status(1).value().evaluations, st.value().column_int64(0));
}

TEST(Store, ResumeReissuesLeasesAndLateResultsAreStillAccepted) {
  testing::TempDir dir;
  const std::string path = dir.file("s.db");
  std::int64_t run = 0;
  {
    auto store = open_store(path);
    auto ga = new_ga(8);
    run = make_run(*store, ga);
    const auto client = store->register_client("c", "f").get().value();
    ASSERT_TRUE(store->issue_lease(run, 0, {0, 1, 2}, client, 5000).get().ok());
    ASSERT_TRUE(store->issue_lease(run, 0, {3}, client, 5000).get().ok());
    ASSERT_EQ(store->run_status(run).value().leases_outstanding, 2);
  }
  auto store = open_store(path);
  EXPECT_EQ(store->recovery().leases_expired, 2);
  EXPECT_EQ(store->recovery().individuals_reissued, 4);
  EXPECT_EQ(store->run_status(run).value().leases_outstanding, 0);
  auto reader = store->reader().value();
  auto st = reader->db().prepare("SELECT count(*) FROM individuals WHERE status = 'pending'");
  ASSERT_TRUE(st.value().step().value());
  EXPECT_EQ(st.value().column_int64(0), 10);
  // A result for an individual whose lease expired is still welcome.
  EXPECT_EQ(store->record_result({run, 0, 1, -2.0, {}, {}}).get().value(), 1);
  // Expiry by deadline during a run.
  const auto client = store->register_client("c", "f").get().value();
  ASSERT_TRUE(store->issue_lease(run, 0, {5, 6}, client, 100).get().ok());
  EXPECT_EQ(store->expire_leases(50).get().value(), 0);
  EXPECT_EQ(store->expire_leases(101).get().value(), 2);
}

}  // namespace
}  // namespace strider::store

namespace strider::store {
namespace {

TEST(Store, LiveStatsRoundTripAndOverwrite) {
  testing::TempDir dir;
  auto store = open_store(dir.file("live.db"));
  auto ga = new_ga(5);
  const std::int64_t run = make_run(*store, ga);
  auto reader = std::move(store->reader()).value();
  ASSERT_FALSE(reader->server_heartbeat().value().has_value());

  ServerHeartbeat hb;
  hb.pid = 1234;
  hb.listen = "127.0.0.1:7878";
  hb.started_ms = 10;
  hb.clients_connected = 3;
  hb.runs.push_back({run, 2500.5, 2, 4, 0});
  ASSERT_TRUE(store->update_live_stats(hb).get().ok());
  hb.clients_connected = 1;
  hb.runs[0].evaluations_per_s = 99;
  ASSERT_TRUE(store->update_live_stats(hb).get().ok());

  const auto got = reader->server_heartbeat().value();
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->pid, 1234);
  EXPECT_EQ(got->listen, "127.0.0.1:7878");
  EXPECT_EQ(got->clients_connected, 1);
  EXPECT_GT(got->updated_ms, 0);
  ASSERT_EQ(got->runs.size(), 1u);
  EXPECT_EQ(got->runs[0].run, run);
  EXPECT_EQ(got->runs[0].evaluations_per_s, 99);
  EXPECT_EQ(got->runs[0].clients_working, 2);
  EXPECT_EQ(got->runs[0].leases_outstanding, 4);
}

}  // namespace
}  // namespace strider::store
