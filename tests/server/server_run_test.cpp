// Whole runs through the server with scripted clients: the result equals the
// GeneticAlgorithm (or CMA-ES, whose restarts change the population) run
// directly; lease expiry, restarts (in-process and a
// child process killed with SIGKILL), verification of a lying client, and
// pause/resume/cancel from the database.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <set>

#include "server/coordinator/wire_ids.hpp"
#include "server/opt/cmaes.hpp"
#include "server/store/sqlite_db.hpp"
#include "tests/server/server_harness.hpp"
#include "tests/support/child_process.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::server {
namespace {

using namespace testing;
using store::testing::TempDir;

// The finished run in the database equals the direct run.
void expect_same_as_reference(const std::string& path, std::int64_t run, const opt::GaParams& params,
                              std::uint64_t seed) {
  const auto reference = reference_run(params, seed);
  auto reader = std::move(store::StoreReader::open(path)).value();
  auto status = reader->run_status(run).value();
  EXPECT_EQ(status.state, store::RunState::done);
  EXPECT_EQ(status.generation, reference.generation());
  auto point = reader->resume_point(run).value();
  EXPECT_TRUE(point.optimiser_state == reference.save_state()) << "final optimiser state differs";
  auto best = reader->best_genome(run).value();
  ASSERT_TRUE(best.has_value());
  EXPECT_EQ(best->fitness, reference.best()->fitness);
  EXPECT_EQ(best->genes, reference.best()->genes);
  EXPECT_EQ(best->generation, reference.best()->generation);
  EXPECT_EQ(best->index, reference.best()->index);
  EXPECT_EQ(status.evaluations, reference.evaluations());
}

std::int64_t sql_int(const std::string& path, const std::string& sql) {
  auto db = std::move(store::SqliteDb::open(path, false, store::Durability::full, true)).value();
  auto st = std::move(db.prepare(sql)).value();
  EXPECT_TRUE(st.step().value());
  return st.column_int64(0);
}

void sql_exec(const std::string& path, const std::string& sql) {
  auto db = std::move(store::SqliteDb::open(path, false, store::Durability::full, false)).value();
  ASSERT_TRUE(db.exec(sql).ok());
}

// Each test's database (`path`) in a directory of its own.
class ServerRun : public ::testing::Test {
 protected:
  // A GA run of `params` from `seed` in a new database `file`.
  std::int64_t start(const std::string& file, const opt::GaParams& params, std::uint64_t seed) {
    path = dir.file(file);
    return create_run(path, params, seed);
  }
  TempDir dir;
  std::string path;
};

// Whether the handshake as `name` was accepted.
bool joined(FakeClient& c, const std::string& name) {
  const auto r = c.handshake("", name);
  return r && r->ok;
}

// A handshaken client and how it serves: the fitness it adds to every
// result (a lie) and the most genomes it asks for.
struct Serving {
  FakeClient& client;
  double lie = 0.0;
  std::uint32_t max = 4;
};

// Every client serves on a thread of its own until the run is done.
void serve_until_done(const std::string& path, std::int64_t run, std::initializer_list<Serving> clients) {
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  for (const Serving& s : clients)
    threads.emplace_back([&stop, s] { s.client.work([&] { return stop.load(); }, s.lie, s.max); });
  EXPECT_TRUE(eventually([&] { return run_state(path, run) == store::RunState::done; }));
  stop = true;
  for (auto& t : threads) t.join();
}

TEST_F(ServerRun, OneClientMatchesTheDirectRun) {
  const auto params = small_params(20, 5);
  const auto run = start("run.db", params, 21);
  InProcessServer server(path);
  ASSERT_TRUE(server.error.empty()) << server.error;
  FakeClient c(server.port);
  ASSERT_TRUE(c.handshake("", "solo")->ok);
  serve_until_done(path, run, {{c}});
  expect_same_as_reference(path, run, params, 21);
  // Alone, nobody could verify the best: it stays unverified.
  EXPECT_EQ(sql_int(path, "SELECT count(*) FROM individuals WHERE status = 'verified'"), 0);
  EXPECT_TRUE(server.log.contains("left unverified: no other client connected")) << server.log.all();
  // Live statistics were written.
  auto reader = std::move(store::StoreReader::open(path)).value();
  EXPECT_TRUE(eventually([&] { return reader->server_heartbeat().value().has_value(); }));
  EXPECT_EQ(reader->server_heartbeat().value()->listen, "127.0.0.1:" + std::to_string(server.port));
  EXPECT_EQ(sql_int(path, "SELECT count(*) FROM leases WHERE state = 'outstanding'"), 0);
}

TEST_F(ServerRun, TwoClientsVerifyTheBestAndMatchTheDirectRun) {
  const auto params = small_params(20, 5);
  const auto run = start("run2.db", params, 22);
  InProcessServer server(path);
  FakeClient a(server.port), b(server.port);
  ASSERT_TRUE(joined(a, "a") && joined(b, "b"));
  serve_until_done(path, run, {{a, 0.0, 3}, {b, 0.0, 2}});
  expect_same_as_reference(path, run, params, 22);
  auto reader = std::move(store::StoreReader::open(path)).value();
  auto best = reader->best_genome(run).value();
  EXPECT_EQ(best->status, "verified");
  ASSERT_TRUE(best->verified_by && best->evaluated_by);
  EXPECT_NE(*best->verified_by, *best->evaluated_by);
  auto species = reader->best_verified_per_species().value();
  ASSERT_EQ(species.size(), 1u);
  EXPECT_EQ(species[0].best.fitness, best->fitness);
}

TEST_F(ServerRun, CmaesRestartsChangeThePopulationAndMatchTheDirectRun) {
  // tol_x so large that it holds after every update: each generation ends
  // its restart, so the server sees generations of 16, 32 and 64 genomes.
  opt::CmaesParams params;
  params.max_generations = 10;
  params.max_restarts = 2;
  params.tol_x = 1e10;
  path = dir.file("cmaes.db");
  std::int64_t run = 0;
  {
    auto store = std::move(store::Store::open(path)).value();
    auto es = opt::Cmaes::create(params, opt::synthetic_genome_bounds(), 23).value();
    store::RunInfo info;
    info.name = "cmaes";
    info.objective = "sphere";
    info.seed = 23;
    info.ga_params = params.to_text();
    run = store->create_run(info, es).get().value();
  }
  auto reference = opt::Cmaes::create(params, opt::synthetic_genome_bounds(), 23).value();
  const auto sphere = opt::SyntheticObjective::by_name("sphere").value();
  std::vector<std::size_t> sizes;
  for (;;) {
    sizes.push_back(reference.ask().size());
    for (int i : reference.pending())
      (void)reference.tell(i, sphere.fitness(reference.ask()[static_cast<std::size_t>(i)].genes));
    if (reference.done()) break;
    ASSERT_TRUE(reference.advance().ok());
  }
  ASSERT_EQ(sizes, (std::vector<std::size_t>{16, 32, 64}));

  InProcessServer server(path);
  ASSERT_TRUE(server.error.empty()) << server.error;
  FakeClient a(server.port), b(server.port);
  ASSERT_TRUE(joined(a, "a") && joined(b, "b"));
  serve_until_done(path, run, {{a, 0.0, 5}, {b, 0.0, 3}});
  for (int g = 0; g < 3; ++g)
    EXPECT_EQ(sql_int(path, "SELECT count(*) FROM individuals WHERE run = " + std::to_string(run) +
                                " AND generation = " + std::to_string(g) + " AND fitness IS NOT NULL"),
              static_cast<std::int64_t>(sizes[static_cast<std::size_t>(g)]))
        << "generation " << g;
  auto reader = std::move(store::StoreReader::open(path)).value();
  auto status = reader->run_status(run).value();
  EXPECT_EQ(status.generation, 2);
  EXPECT_EQ(status.population, 64);
  EXPECT_EQ(status.evaluations, 16 + 32 + 64);
  EXPECT_TRUE(reader->resume_point(run).value().optimiser_state == reference.save_state())
      << "final optimiser state differs";
  auto best = reader->best_genome(run).value();
  ASSERT_TRUE(best.has_value());
  EXPECT_EQ(best->fitness, reference.best()->fitness);
  EXPECT_EQ(best->genes, reference.best()->genes);
}

TEST_F(ServerRun, ExpiredLeaseIsReissuedToAnotherClientAndTheLateResultStillAcknowledged) {
  const auto run = start("expiry.db", small_params(4, 3), 5);
  auto o = test_options();
  o.coordinator.run.lease_duration = std::chrono::milliseconds(300);
  o.coordinator.run.duplicate_stragglers = false;
  InProcessServer server(path, o);
  FakeClient slow(server.port), other(server.port);
  ASSERT_TRUE(joined(slow, "slow") && joined(other, "other"));
  auto first = slow.lease(4);
  ASSERT_TRUE(first.has_value());
  ASSERT_EQ(first->items.size(), 4u);  // generation 0: all four
  EXPECT_EQ(first->deadline_ms, 300u);
  // The slow client goes silent; after the deadline the other one gets the same genomes.
  auto second = other.lease(4);
  ASSERT_TRUE(second.has_value()) << other.last_unexpected;
  ASSERT_EQ(second->items.size(), 4u);
  EXPECT_NE(second->lease_id, first->lease_id);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(second->items[i].individual_id, first->items[i].individual_id);
  EXPECT_TRUE(server.log.contains("run " + std::to_string(run) + ": 1 lease(s) expired; their genomes are queued again"));
  EXPECT_TRUE(eventually([&] {
    return sql_int(path, "SELECT count(*) FROM leases WHERE state = 'expired' AND id = " + std::to_string(first->lease_id)) == 1;
  }));
  // The late result of the slow client is still accepted (first wins) ...
  slow.send(FakeClient::evaluate(*first));
  auto ack = slow.receive_as<protocol::ResultAck>();
  ASSERT_TRUE(ack.has_value()) << slow.last_unexpected;
  EXPECT_EQ(ack->individual_ids.size(), 4u);
  // ... and the other client's identical answer is a duplicate, acknowledged again.
  other.send(FakeClient::evaluate(*second));
  ack = other.receive_as<protocol::ResultAck>();
  ASSERT_TRUE(ack.has_value()) << other.last_unexpected;
  EXPECT_EQ(ack->individual_ids.size(), 4u);
  EXPECT_EQ(sql_int(path, "SELECT evaluations FROM runs WHERE id = " + std::to_string(run)), 4);
}

// The coordinator's clock (CoordinatorOptions::now) decides deadlines: a
// lease of an hour expires when that clock says so, not on real time.
TEST_F(ServerRun, ALeaseExpiresOnTheCoordinatorsClock) {
  start("clock.db", small_params(4, 3), 5);
  auto o = test_options();
  o.coordinator.run.lease_duration = std::chrono::hours(1);
  o.coordinator.run.duplicate_stragglers = false;
  std::atomic<std::int64_t> ahead_s{0};
  o.coordinator.now = [&ahead_s] { return Clock::now() + std::chrono::seconds(ahead_s.load()); };
  InProcessServer server(path, o);
  FakeClient slow(server.port), other(server.port);
  ASSERT_TRUE(joined(slow, "slow") && joined(other, "other"));
  const auto first = slow.lease(4);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->deadline_ms, 3600000u);
  EXPECT_FALSE(other.lease(4, 3).has_value()) << "the hour-long lease expired on real time";
  ahead_s = 2 * 3600;  // two hours later, on the coordinator's clock
  const auto second = other.lease(4);
  ASSERT_TRUE(second.has_value()) << other.last_unexpected;
  ASSERT_EQ(second->items.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(second->items[i].individual_id, first->items[i].individual_id);
}

TEST_F(ServerRun, StragglerGenomesAreDuplicatedToAnIdleClient) {
  start("straggler.db", small_params(4, 3), 6);
  auto o = test_options();
  o.coordinator.run.min_straggler_age = std::chrono::milliseconds(100);
  InProcessServer server(path, o);
  FakeClient slow(server.port), idle(server.port);
  ASSERT_TRUE(joined(slow, "slow") && joined(idle, "idle"));
  auto first = slow.lease(4);
  ASSERT_TRUE(first.has_value());
  auto dup = idle.lease(4);  // long before the 5 s deadline
  ASSERT_TRUE(dup.has_value()) << idle.last_unexpected;
  EXPECT_TRUE(is_side_lease(dup->lease_id));
  ASSERT_EQ(dup->items.size(), 4u);
  EXPECT_EQ(dup->items[0].individual_id, first->items[0].individual_id);
  idle.send(FakeClient::evaluate(*dup));
  ASSERT_TRUE(idle.receive_as<protocol::ResultAck>().has_value()) << idle.last_unexpected;
  slow.send(FakeClient::evaluate(*first));  // the loser: acknowledged, not counted twice
  ASSERT_TRUE(slow.receive_as<protocol::ResultAck>().has_value()) << slow.last_unexpected;
  EXPECT_EQ(sql_int(path, "SELECT evaluations FROM runs"), 4);
}

TEST_F(ServerRun, RestartReissuesOutstandingLeasesAndAcceptsTheirLateResults) {
  const auto params = small_params(20, 4);
  const auto run = start("restart.db", params, 31);
  protocol::WorkLease held;
  {
    InProcessServer server(path);
    FakeClient c(server.port);
    ASSERT_TRUE(c.handshake("", "steady")->ok);
    auto l = c.lease(4);
    ASSERT_TRUE(l.has_value());
    c.send(FakeClient::evaluate(*l));
    ASSERT_TRUE(c.receive_as<protocol::ResultAck>().has_value());
    auto h = c.lease(4);
    ASSERT_TRUE(h.has_value());
    held = *h;
    // Wait until the lease row is committed, then stop abruptly.
    ASSERT_TRUE(eventually([&] { return sql_int(path, "SELECT count(*) FROM leases WHERE id = " + std::to_string(held.lease_id)) == 1; }));
    server.halt();
  }
  InProcessServer server(path);
  FakeClient c(server.port);
  ASSERT_TRUE(c.handshake("", "steady")->ok);  // same name and build: same client id
  c.send(FakeClient::evaluate(held));
  auto ack = c.receive_as<protocol::ResultAck>();
  ASSERT_TRUE(ack.has_value()) << c.last_unexpected << "\n" << server.log.all();
  EXPECT_EQ(ack->individual_ids.size(), 4u);
  serve_until_done(path, run, {{c}});
  expect_same_as_reference(path, run, params, 31);
}

TEST_F(ServerRun, LyingClientIsFlaggedAndItsResultsDiscarded) {
  const auto params = small_params(20, 5);
  const auto run = start("liar.db", params, 41);
  InProcessServer server(path);
  FakeClient liar(server.port), h1(server.port), h2(server.port);
  ASSERT_TRUE(joined(liar, "liar") && joined(h1, "honest-1") && joined(h2, "honest-2"));
  serve_until_done(path, run, {{liar, 100.0, 4}, {h1, 0.0, 2}, {h2, 0.0, 3}});
  auto reader = std::move(store::StoreReader::open(path)).value();
  auto flagged = reader->flagged_clients().value();
  ASSERT_EQ(flagged.size(), 1u) << server.log.all();
  EXPECT_EQ(flagged[0].name, "liar");
  EXPECT_NE(flagged[0].reason.find("not reproduced"), std::string::npos) << flagged[0].reason;
  EXPECT_TRUE(server.log.contains("client " + std::to_string(flagged[0].id) + " flagged: fitness of run "));
  // None of its results survive, and the run is exactly the honest one.
  EXPECT_EQ(sql_int(path, "SELECT count(*) FROM individuals WHERE fitness IS NOT NULL AND evaluated_by = " +
                              std::to_string(flagged[0].id)),
            0);
  expect_same_as_reference(path, run, params, 41);
  // It cannot come back.
  FakeClient again(server.port);
  auto refused = again.handshake("", "liar");
  ASSERT_TRUE(refused.has_value());
  EXPECT_FALSE(refused->ok);
  EXPECT_EQ(refused->reason, "client 'liar' is flagged: " + flagged[0].reason);
}

TEST_F(ServerRun, PauseResumeAndCancelArePickedUpFromTheDatabase) {
  const auto run = start("pause.db", small_params(20, 50), 51);
  const std::string R = std::to_string(run);
  InProcessServer server(path);
  FakeClient c(server.port);
  ASSERT_TRUE(c.handshake("", "pauser")->ok);
  auto held = c.lease(4);
  ASSERT_TRUE(held.has_value());
  sql_exec(path, "UPDATE runs SET state = 'paused' WHERE id = " + R);
  ASSERT_TRUE(eventually([&] { return server.log.contains("run " + R + " is no longer running"); }));
  c.send(FakeClient::evaluate(*held));
  auto reject = c.receive_as<protocol::ResultReject>();
  ASSERT_TRUE(reject.has_value()) << c.last_unexpected;
  EXPECT_EQ(reject->reason, "run " + R + " is not running (paused, cancelled or done); results for lease " +
                                std::to_string(held->lease_id) + " are not recorded");
  EXPECT_FALSE(c.lease(4, 2).has_value());  // NoWork twice
  EXPECT_EQ(c.last_unexpected, "");
  sql_exec(path, "UPDATE runs SET state = 'running' WHERE id = " + R);
  auto resumed = c.lease(4);
  ASSERT_TRUE(resumed.has_value());
  EXPECT_EQ(resumed->items[0].individual_id, held->items[0].individual_id);  // never evaluated: out again
  sql_exec(path, "UPDATE runs SET state = 'cancelled' WHERE id = " + R);
  ASSERT_TRUE(eventually([&] { return server.on_io([&] { return server.server().coordinator().active_runs(); }) == 0; }));
  EXPECT_FALSE(c.lease(4, 2).has_value());
  EXPECT_EQ(run_state(path, run), store::RunState::cancelled);
}

// strider-server as a child process (tests/support); its stdout is read for
// the "listening on" line.
struct ChildServer {
  std::unique_ptr<strider::testing::ChildProcess> process;
  unsigned short port = 0;
  ChildServer(const std::string& db, const std::string& stdout_file, const std::string& log_file) {
    process = strider::testing::ChildProcess::spawn({STRIDER_SERVER_EXE, "--db", db, "--listen", "127.0.0.1:0", "--lease-seconds",
                                            "2", "--verification-seconds", "1"},
                                           {stdout_file, log_file, ""});
    const std::string prefix = "listening on 127.0.0.1:";
    eventually([&] {
      const std::string out = strider::testing::read_file(stdout_file);
      if (out.rfind(prefix, 0) != 0 || out.find('\n') == std::string::npos) return !process || !process->running();
      port = static_cast<unsigned short>(std::stoi(out.substr(prefix.size())));
      return true;
    });
  }
};

using ServerProcess = ServerRun;

TEST_F(ServerProcess, KilledMidGenerationResumesWithNothingAcknowledgedLost) {
  const auto params = small_params(20, 8);
  const auto run = start("kill.db", params, 61);
  std::set<std::uint64_t> acked;
  {
    ChildServer child(path, dir.file("server.out"), dir.file("server.log"));
    ASSERT_NE(child.port, 0);
    FakeClient c(child.port);
    ASSERT_TRUE(c.handshake("", "survivor")->ok);
    std::atomic<bool> stop{false};
    std::thread worker([&] {
      c.work([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        return stop.load();
      }, 0.0, 2, &acked);
    });
    auto reader = std::move(store::StoreReader::open(path)).value();
    ASSERT_TRUE(eventually([&] {
      auto s = reader->run_status(run).value();
      return s.generation >= 2 && s.generation_evaluated > 2;
    }));
    child.process->kill_now();
    EXPECT_EQ(child.process->term_signal(), SIGKILL);
    stop = true;
    worker.join();
  }
  ASSERT_FALSE(acked.empty());
  {
    // Every acknowledged result is in the database.
    auto reader = std::move(store::StoreReader::open(path)).value();
    for (std::uint64_t id : acked) {
      const IndividualKey k = decode_individual(id);
      if (k.verification) continue;
      auto g = reader->individual(k.run, k.generation, k.index);
      ASSERT_TRUE(g.ok());
      EXPECT_TRUE(g->status == "done" || g->status == "verified") << id << " " << g->status;
    }
    EXPECT_LT(reader->run_status(run).value().generation, params.max_generations - 1);  // really interrupted
  }
  ChildServer child(path, dir.file("server2.out"), dir.file("server2.log"));
  ASSERT_NE(child.port, 0);
  FakeClient c(child.port);
  ASSERT_TRUE(c.handshake("", "survivor")->ok);
  serve_until_done(path, run, {{c}});
  EXPECT_TRUE(child.process->stop(std::chrono::seconds(10)));
  EXPECT_EQ(child.process->exit_code(), 0) << child.process->describe_exit();
  expect_same_as_reference(path, run, params, 61);
}

}  // namespace
}  // namespace strider::server
