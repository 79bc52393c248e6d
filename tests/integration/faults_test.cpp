// Faults on 127.0.0.1: a client killed with SIGKILL in the middle of a
// batch, the server killed with SIGKILL in the middle of a generation and
// restarted on the same database, a slow client, a client whose results are
// wrong. Each run ends complete and identical to the uninterrupted
// in-process result, with nothing acknowledged lost.
#include <atomic>
#include <map>
#include <mutex>
#include <set>

#include "common/core/sha256.hpp"
#include "tests/integration/integration_fixture.hpp"
#include "tests/integration/wire_client.hpp"

namespace strider::integration {
namespace {

class Faults : public IntegrationTest {
 protected:
  std::int64_t query_int(const std::string& db, const std::string& sql) {
    auto reader = open_reader(db);
    if (!reader) return -1;
    auto st = reader->db().prepare(sql);
    if (!st.ok()) return -1;
    auto row = st.value().step();
    return row.ok() && row.value() ? st.value().column_int64(0) : -1;
  }
  static int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  }
  void expect_reference(const std::string& db, std::int64_t run) {
    expect_same_run(stored_history(db, run), reference_for(db, run));
  }
  // A sphere run (no stall stop) in run.db as `db` and `run`, and `server`
  // serving it with leases of 2 s.
  void serve_sphere_run(int population, int generations, int seed) {
    db = path("run.db");
    run = create_sphere_run(db, population, generations, seed);
    server = start_server(db, "127.0.0.1:0", {"--lease-seconds", "2"});
    ASSERT_TRUE(server.process);
  }

  std::string db;
  std::int64_t run = 0;
  ServerProcess server;
};

TEST_F(Faults, ClientKilledMidBatchLosesNothing) {
  ASSERT_NO_FATAL_FAILURE(serve_sphere_run(30, 6, 21));
  // The victim takes batches of 4 genomes at 100 ms each; the others are
  // slowed a little so the run is still going when the victim dies.
  ChildProcess* victim = start_client(server.address, "victim", {"--eval-delay-ms", "100", "--batch", "4"});
  start_client(server.address, "steady-1", {"--eval-delay-ms", "10"});
  start_client(server.address, "steady-2", {"--eval-delay-ms", "10"});
  const std::string victim_leases =
      "SELECT count(*) FROM leases JOIN clients ON clients.id = leases.client WHERE clients.name = 'victim' AND "
      "leases.state = 'outstanding'";
  ASSERT_TRUE(wait_until(
      [&] {
        auto s = status(db, run);
        return s && s->evaluations >= 40 && query_int(db, victim_leases) > 0;
      },
      seconds(30), {server.process, victim}));
  victim->kill_now();
  EXPECT_EQ(victim->term_signal(), std::optional<int>(SIGKILL));
  const auto s = status(db, run);
  ASSERT_TRUE(s);
  EXPECT_NE(s->state, store::RunState::done) << "the run finished before the kill";
  ASSERT_TRUE(wait_for_state(db, run, store::RunState::done, seconds(60), {server.process}));
  expect_reference(db, run);
  // The victim's genomes were given to others once its lease expired or its
  // connection went: its outstanding lease did not block anything.
  EXPECT_NE(server.process->output().find("authenticated as client"), std::string::npos);
}

// An in-process protocol client that evaluates the sphere at once and
// remembers every acknowledged (individual id, fitness), until its
// connection breaks.
class AckRecorder {
 public:
  explicit AckRecorder(unsigned short port) : thread_([this, port] { loop(port); }) {}
  ~AckRecorder() {
    stop_ = true;
    thread_.join();
  }
  std::map<std::uint64_t, double> acked() {
    std::lock_guard lock(mutex_);
    return acked_;
  }
  int leases() const { return leases_; }

 private:
  void loop(unsigned short port) {
    WireClient c(port);
    if (!c.connected() || !c.handshake("", "recorder")) return;
    const auto f = opt::SyntheticObjective::by_name("sphere").value();
    while (!stop_) {
      if (!c.send(protocol::WorkRequest{4})) return;
      auto m = c.receive();
      if (!m) return;
      if (std::holds_alternative<protocol::NoWork>(*m)) continue;
      auto* lease = std::get_if<protocol::WorkLease>(&*m);
      if (!lease) return;
      protocol::ResultBatch b{lease->lease_id, lease->model_hash, {}};
      std::map<std::uint64_t, double> sent;
      for (const auto& item : lease->items) {
        protocol::ResultItem r;
        r.individual_id = item.individual_id;
        r.fitness = f.fitness(item.genome);
        sent[r.individual_id] = r.fitness;
        b.items.push_back(r);
      }
      if (!c.send(b)) return;
      auto reply = c.receive();
      if (!reply) return;
      if (auto* ack = std::get_if<protocol::ResultAck>(&*reply)) {
        std::lock_guard lock(mutex_);
        for (auto id : ack->individual_ids) acked_[id] = sent[id];
      }
      ++leases_;
      std::this_thread::sleep_for(milliseconds(20));
    }
  }
  std::atomic<bool> stop_{false};
  std::atomic<int> leases_{0};
  std::mutex mutex_;
  std::map<std::uint64_t, double> acked_;
  std::thread thread_;
};

TEST_F(Faults, ServerKilledMidGenerationAndRestartedLosesNothingAcknowledged) {
  ASSERT_NO_FATAL_FAILURE(serve_sphere_run(30, 6, 33));
  start_client(server.address, "worker-1", {"--eval-delay-ms", "15"});
  start_client(server.address, "worker-2", {"--eval-delay-ms", "15"});
  std::map<std::uint64_t, double> acked;
  {
    AckRecorder recorder(server.port);
    ASSERT_TRUE(wait_until(
        [&] {
          auto s = status(db, run);
          return s && s->generation >= 2 && s->generation_evaluated > 4 && s->generation_evaluated < s->population &&
                 recorder.leases() > 2;
        },
        seconds(30), {server.process}));
    server.process->kill_now();
    EXPECT_EQ(server.process->term_signal(), std::optional<int>(SIGKILL));
    acked = recorder.acked();  // all of it arrived before the kill
  }
  ASSERT_FALSE(acked.empty());
  const auto at_kill = status(db, run);
  ASSERT_TRUE(at_kill);
  EXPECT_NE(at_kill->state, store::RunState::done);

  // Every result the dead server acknowledged is in the database.
  {
    auto reader = open_reader(db);
    ASSERT_TRUE(reader);
    auto st = reader->db().prepare("SELECT fitness FROM individuals WHERE run = ?1 AND generation = ?2 AND idx = ?3");
    ASSERT_TRUE(st.ok());
    int checked = 0;
    for (const auto& [id, fitness] : acked) {
      if (id >> 63) continue;  // a verification re-evaluation
      const auto id_run = static_cast<std::int64_t>((id >> 40) & ((1ull << 23) - 1));
      const auto generation = static_cast<std::int64_t>((id >> 20) & ((1ull << 20) - 1));
      const auto index = static_cast<std::int64_t>(id & ((1ull << 20) - 1));
      ASSERT_EQ(id_run, run);
      st.value().reset();
      st.value().bind(1, run).bind(2, generation).bind(3, index);
      auto row = st.value().step();
      ASSERT_TRUE(row.ok() && row.value()) << "generation " << generation << " index " << index;
      ASSERT_FALSE(st.value().is_null(0)) << "acknowledged result of generation " << generation << " index " << index
                                          << " is not in the database";
      EXPECT_TRUE(same_bits(st.value().column_double(0), fitness));
      ++checked;
    }
    EXPECT_GT(checked, 0);
  }

  // Restart on the same database and port; the clients find it again.
  server = start_server(db, "127.0.0.1:" + std::to_string(server.port), {"--lease-seconds", "2"});
  ASSERT_TRUE(server.process);
  ASSERT_TRUE(wait_for_state(db, run, store::RunState::done, seconds(60), {server.process}));
  EXPECT_NE(server.process->output().find("run " + std::to_string(run) + " active at generation " +
                                          std::to_string(at_kill->generation)),
            std::string::npos)
      << server.process->output();
  expect_reference(db, run);
}

TEST_F(Faults, SlowClientDoesNotChangeOrStallTheRun) {
  ASSERT_NO_FATAL_FAILURE(serve_sphere_run(20, 4, 44));
  // 1.5 s per genome, one genome per request: it heartbeats its leases
  // (deadline 2 s) while the others overtake it.
  ChildProcess* slow = start_client(server.address, "slow", {"--eval-delay-ms", "1500", "--batch", "1"});
  ASSERT_TRUE(wait_until([&] { return server.process->output().find("'slow'") != std::string::npos; }, seconds(10),
                         {server.process, slow}));
  start_client(server.address, "fast-1");
  start_client(server.address, "fast-2");
  ASSERT_TRUE(wait_for_state(db, run, store::RunState::done, seconds(90), {server.process, slow}));
  expect_reference(db, run);
  EXPECT_NE(slow->output().find("eval-delay"), std::string::npos) << slow->output();
}

TEST_F(Faults, ClientWithWrongResultsIsFlaggedAndHonestOnesAreNot) {
  ASSERT_NO_FATAL_FAILURE(serve_sphere_run(20, 4, 55));
  // Honest clients first: a candidate best can always be re-evaluated.
  // Slowed a little so that the run is still going when the liar comes.
  start_client(server.address, "honest-1", {"--eval-delay-ms", "20"});
  start_client(server.address, "honest-2", {"--eval-delay-ms", "20"});
  ASSERT_TRUE(wait_until([&] { return count(server.process->output(), "authenticated as client") >= 2; }, seconds(10),
                         {server.process}));
  ASSERT_TRUE(start_client(server.address, "liar", {"--corrupt-fitness"}));
  ASSERT_TRUE(wait_for_state(db, run, store::RunState::done, seconds(90), {server.process}));
  // A new client's results are all spot-checked: the liar is caught on its
  // first checked result, and everything it returned is evaluated again.
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM clients WHERE name = 'liar' AND flagged = 1"), 1);
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM clients WHERE name LIKE 'honest-%' AND flagged = 1"), 0);
  EXPECT_NE(server.process->output().find("client 'liar' is flagged"), std::string::npos) << server.process->output();
  expect_reference(db, run);
}

// A lying client alone during a generation: its candidate best is "left
// unverified: no other client connected" and the generation advances on
// its wrong numbers; its spot checks wait (the run's end too) until the
// honest clients come, catch it, and the run is rewound to the earliest
// generation it touched.
TEST_F(Faults, LiarAloneForAGenerationDoesNotChangeTheRun) {
  ASSERT_NO_FATAL_FAILURE(serve_sphere_run(20, 4, 55));
  ASSERT_TRUE(start_client(server.address, "liar", {"--corrupt-fitness"}));
  ASSERT_TRUE(wait_until(
      [&] {
        auto s = status(db, run);
        return s && s->generation >= 1;
      },
      seconds(20), {server.process}));
  start_client(server.address, "honest-1");
  start_client(server.address, "honest-2");
  ASSERT_TRUE(wait_for_state(db, run, store::RunState::done, seconds(90), {server.process}));
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM clients WHERE name = 'liar' AND flagged = 1"), 1);
  EXPECT_NE(server.process->output().find("to generation 0 to evaluate again"), std::string::npos)
      << server.process->output();
  expect_reference(db, run);
}

}  // namespace
}  // namespace strider::integration
