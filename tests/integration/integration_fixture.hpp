#pragma once
// Shared fixture of the multi-process integration tests: a temporary
// directory, strider-server / strider-client processes (ChildProcess, killed
// at the end whatever happens), strider commands, bounded waits, and the
// determinism check: the run stored in the database against the same run
// computed in-process with strider_opt (the run's optimiser, GA or CMA-ES)
// and the objective or the simulator.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/objective/synthetic_objective.hpp"
#include "common/sim/evaluation.hpp"
#include "common/sim/ode_runtime.hpp"
#include "server/opt/optimizer_factory.hpp"
#include "server/store/genome_blob.hpp"
#include "server/store/store_reader.hpp"
#include "tests/support/child_process.hpp"

namespace strider::integration {

using testing::ChildProcess;
using testing::ProcessResult;
using testing::read_file;
using testing::run_command;

inline const std::string kStriderBin = STRIDER_BIN;
inline const std::string kServerBin = STRIDER_SERVER_BIN;
inline const std::string kClientBin = STRIDER_CLIENT_BIN;
// The test build of the client: the release one plus the fault-injection
// flags (docs/client.md), used by start_client when a test passes one.
inline const std::string kClientFaultsBin = STRIDER_CLIENT_FAULTS_BIN;
inline const std::string kModelsDir = STRIDER_MODELS_DIR;

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using std::chrono::seconds;

// ---------------------------------------------------------------- history

struct GenerationRecord {
  std::vector<std::vector<double>> genes;
  std::vector<std::optional<double>> fitness;
  std::vector<std::string> status;  // stored runs only
};

struct RunHistory {
  std::vector<GenerationRecord> generations;
  std::int64_t evaluations = 0;
  std::optional<double> best_fitness;
  std::vector<double> best_genes;
};

using FitnessFn = std::function<double(const std::vector<double>&)>;

// The run as strider_opt computes it on its own: every pending individual
// told in index order, generation after generation, until done().
inline RunHistory reference_history(const std::string& kind, const std::string& params_text,
                                    std::vector<opt::GeneBound> bounds, std::uint64_t seed,
                                    const FitnessFn& fitness) {
  RunHistory h;
  auto created = opt::create_optimizer(kind, params_text, std::move(bounds), seed);
  if (!created.ok()) {
    ADD_FAILURE() << to_string(created.errors());
    return h;
  }
  opt::Optimizer& o = *created.value();
  for (;;) {
    for (int i : o.pending()) {
      const auto told = o.tell(i, fitness(o.ask()[static_cast<std::size_t>(i)].genes));
      if (!told.ok()) ADD_FAILURE() << to_string(told.errors());
    }
    GenerationRecord g;
    for (const auto& c : o.ask()) {
      g.genes.push_back(c.genes);
      g.fitness.push_back(c.fitness);
    }
    h.generations.push_back(std::move(g));
    if (o.done()) break;
    if (!o.advance().ok()) {
      ADD_FAILURE() << "reference " << kind << " cannot advance";
      break;
    }
  }
  h.evaluations = o.evaluations();
  if (auto best = o.best()) {
    h.best_fitness = best->fitness;
    h.best_genes = best->genes;
  }
  return h;
}

inline std::unique_ptr<store::StoreReader> open_reader(const std::string& db) {
  auto r = store::StoreReader::open(db);
  if (!r.ok()) {
    ADD_FAILURE() << to_string(r.errors());
    return nullptr;
  }
  return std::move(r).value();
}

// Every individual of the run as stored, the run's counters and best.
inline RunHistory stored_history(const std::string& db, std::int64_t run) {
  RunHistory h;
  auto reader = open_reader(db);
  if (!reader) return h;
  auto st = reader->db().prepare(
      "SELECT generation, idx, genome, fitness, status FROM individuals WHERE run = ?1 ORDER BY generation, idx");
  if (!st.ok()) {
    ADD_FAILURE() << to_string(st.errors());
    return h;
  }
  st.value().bind(1, run);
  for (;;) {
    auto row = st.value().step();
    if (!row.ok() || !row.value()) break;
    const auto generation = static_cast<std::size_t>(st.value().column_int64(0));
    const auto index = static_cast<std::size_t>(st.value().column_int64(1));
    if (h.generations.size() <= generation) h.generations.resize(generation + 1);
    auto& g = h.generations[generation];
    if (g.genes.size() != index) ADD_FAILURE() << "generation " << generation << " skips to index " << index;
    auto genes = store::decode_genome(st.value().column_blob(2), "individuals.genome");
    g.genes.push_back(genes.ok() ? genes.value() : std::vector<double>{});
    g.fitness.push_back(st.value().column_optional_double(3));
    g.status.push_back(st.value().column_text(4));
  }
  auto counters = reader->db().prepare("SELECT evaluations FROM runs WHERE id = ?1");
  if (counters.ok()) {
    counters.value().bind(1, run);
    if (auto row = counters.value().step(); row.ok() && row.value())
      h.evaluations = counters.value().column_int64(0);
  }
  if (auto best = reader->best_genome(run); best.ok() && best.value()) {
    h.best_fitness = best.value()->fitness;
    h.best_genes = best.value()->genes;
  }
  return h;
}

inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i], b[i])) return false;
  return true;
}

// The determinism promise and "nothing lost": every generation, genome and
// fitness bit-identical to the reference, every individual evaluated (done
// or verified), the evaluation counter equal to the reference's (no result
// counted twice), the same best.
inline void expect_same_run(const RunHistory& stored, const RunHistory& reference) {
  ASSERT_EQ(stored.generations.size(), reference.generations.size()) << "generations";
  for (std::size_t g = 0; g < stored.generations.size(); ++g) {
    const auto& s = stored.generations[g];
    const auto& r = reference.generations[g];
    ASSERT_EQ(s.genes.size(), r.genes.size()) << "population of generation " << g;
    for (std::size_t i = 0; i < s.genes.size(); ++i) {
      EXPECT_TRUE(same_bits(s.genes[i], r.genes[i])) << "genome of generation " << g << " index " << i;
      ASSERT_TRUE(s.fitness[i].has_value()) << "generation " << g << " index " << i << " has no fitness";
      ASSERT_TRUE(r.fitness[i].has_value());
      EXPECT_TRUE(same_bits(*s.fitness[i], *r.fitness[i]))
          << "fitness of generation " << g << " index " << i << ": stored " << *s.fitness[i] << ", reference "
          << *r.fitness[i];
      EXPECT_TRUE(s.status[i] == "done" || s.status[i] == "verified")
          << "generation " << g << " index " << i << " has status " << s.status[i];
    }
  }
  EXPECT_EQ(stored.evaluations, reference.evaluations) << "runs.evaluations";
  ASSERT_TRUE(stored.best_fitness.has_value());
  ASSERT_TRUE(reference.best_fitness.has_value());
  EXPECT_TRUE(same_bits(*stored.best_fitness, *reference.best_fitness))
      << "best: stored " << *stored.best_fitness << ", reference " << *reference.best_fitness;
  EXPECT_TRUE(same_bits(stored.best_genes, reference.best_genes)) << "best genome";
}

// The in-process reference for run `run` of `db`: same optimiser, seed,
// parameters, bounds and objective or model as `strider run create` stored.
inline RunHistory reference_for(const std::string& db, std::int64_t run) {
  auto reader = open_reader(db);
  if (!reader) return {};
  auto info = reader->run_info(run);
  if (!info.ok()) {
    ADD_FAILURE() << to_string(info.errors());
    return {};
  }
  const std::string kind = info.value().optimiser_kind;
  const std::string params = info.value().ga_params;
  if (info.value().objective) {
    auto f = opt::SyntheticObjective::by_name(*info.value().objective);
    if (!f.ok()) {
      ADD_FAILURE() << to_string(f.errors());
      return {};
    }
    const auto objective = f.value();
    return reference_history(kind, params, opt::synthetic_genome_bounds(), info.value().seed,
                             [objective](const std::vector<double>& g) { return objective.fitness(g); });
  }
  auto xml = reader->model_xml(*info.value().model_hash);
  if (!xml.ok() || !xml.value()) {
    ADD_FAILURE() << "model of run " << run << " not stored";
    return {};
  }
  auto model = load_model_text(*xml.value(), "stored model");
  if (!model.ok()) {
    ADD_FAILURE() << to_string(model.errors());
    return {};
  }
  auto compiled = std::make_shared<CompiledModel>(std::move(model).value());
  sim::prepare_ode_for_this_thread();  // as every client's simulation thread does
  return reference_history(kind, params, genome::GenomeLayout(*compiled).all_bounds(), info.value().seed,
                           [compiled](const std::vector<double>& g) {
                             auto r = sim::evaluate(*compiled, g);
                             if (!r.ok()) {
                               ADD_FAILURE() << to_string(r.errors());
                               return 0.0;
                             }
                             return r.value().fitness;
                           });
}

// ---------------------------------------------------------------- JSON

using Json = nlohmann::ordered_json;

// A command's JSON output, parsed; anything else fails the test (showing
// the text) and reads as an empty object.
inline Json parse_json(const std::string& text) {
  Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    ADD_FAILURE() << "not JSON: " << text;
    return Json::object();
  }
  return j;
}

// The first object of a list output (strider status/best/run list --json).
inline Json first_of(const std::string& text) {
  const Json j = parse_json(text);
  return j.is_array() && !j.empty() ? j[0] : Json::object();
}

// ---------------------------------------------------------------- fixture

struct ServerProcess {
  ChildProcess* process = nullptr;
  std::string address;  // "127.0.0.1:PORT" as printed on stdout
  unsigned short port = 0;
};

class IntegrationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = ::testing::TempDir() + "strider-integ-" + std::to_string(::getpid()) + "-" + info->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    stop_all();
    if (HasFailure()) {
      std::cerr << "logs kept in " << dir_ << "\n";
      for (const auto& c : children_)
        std::cerr << "---- " << c->stdout_path() << " (" << c->describe_exit() << ")\n" << tail(c->output(), 3000);
    } else {
      std::filesystem::remove_all(dir_);
    }
  }
  static std::string tail(const std::string& text, std::size_t n) {
    return text.size() <= n ? text : "..." + text.substr(text.size() - n);
  }

  // Clients first (SIGTERM: they send what they have and say goodbye), then
  // the servers.
  void stop_all() {
    const auto is_client = [](const auto& c) { return c->argv()[0] == kClientBin || c->argv()[0] == kClientFaultsBin; };
    for (auto& c : children_)
      if (is_client(c)) c->signal(SIGTERM);
    for (auto& c : children_)
      if (is_client(c)) c->stop(milliseconds(3000));
    for (auto& c : children_) c->stop(milliseconds(5000));
  }

  std::string path(const std::string& name) const { return dir_ + "/" + name; }

  ChildProcess* spawn(const std::vector<std::string>& argv, const std::string& log_name, const std::string& netns = "") {
    std::string error;
    auto child = ChildProcess::spawn(argv, {path(log_name), "", netns}, &error);
    if (!child) {
      ADD_FAILURE() << error;
      return nullptr;
    }
    children_.push_back(std::move(child));
    return children_.back().get();
  }

  // strider-server; waits (up to 10 s) for its "listening on ADDR:PORT" line.
  ServerProcess start_server(const std::string& db, const std::string& listen = "127.0.0.1:0",
                             std::vector<std::string> extra = {}, const std::string& netns = "") {
    std::vector<std::string> argv = {kServerBin, "--db", db, "--listen", listen};
    argv.insert(argv.end(), extra.begin(), extra.end());
    ServerProcess s;
    s.process = spawn(argv, "server-" + std::to_string(++servers_started_) + ".log", netns);
    if (!s.process) return s;
    const auto end = Clock::now() + seconds(10);
    while (Clock::now() < end) {
      const std::string out = s.process->output();
      const auto at = out.find("listening on ");
      const auto eol = at == std::string::npos ? at : out.find('\n', at);
      if (eol != std::string::npos) {
        s.address = out.substr(at + 13, eol - at - 13);
        s.port = static_cast<unsigned short>(std::stoi(s.address.substr(s.address.rfind(':') + 1)));
        return s;
      }
      if (!s.process->running()) break;
      std::this_thread::sleep_for(milliseconds(10));
    }
    ADD_FAILURE() << "strider-server did not report its address (" << s.process->describe_exit() << "):\n"
                  << s.process->output();
    return s;
  }

  // strider-client with fast reconnects (a restarted server is found again
  // within a second).
  ChildProcess* start_client(const std::string& address, const std::string& id, std::vector<std::string> extra = {},
                             const std::string& netns = "") {
    const bool faults = std::any_of(extra.begin(), extra.end(), [](const std::string& a) {
      return a == "--corrupt-fitness" || a == "--eval-delay-ms" || a == "--abort-evaluations";
    });
    std::vector<std::string> argv = {faults ? kClientFaultsBin : kClientBin, "--connect", address, "--client-id", id,
                                     "--threads",     "1",                   "--backoff-initial-ms", "100",
                                     "--backoff-max-ms", "500"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return spawn(argv, "client-" + id + ".log", netns);
  }

  ProcessResult strider(std::vector<std::string> args, milliseconds limit = seconds(60)) {
    args.insert(args.begin(), kStriderBin);
    return run_command(args, dir_, limit);
  }

  // `strider run create --db DB ARGS` -> the run id.
  std::int64_t create_run(const std::string& db, std::vector<std::string> args) {
    args.insert(args.begin(), {"run", "create", "--db", db});
    const auto r = strider(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? std::stoll(r.out) : 0;
  }

  // A GA run of the sphere objective with no stall stop, so that it runs
  // all its generations.
  std::int64_t create_sphere_run(const std::string& db, int population, int generations, int seed) {
    return create_run(db, sphere_run_args(population, generations, seed));
  }
  static std::vector<std::string> sphere_run_args(int population, int generations, int seed) {
    return {"--objective", "sphere", "--population", std::to_string(population),
            "--generations", std::to_string(generations), "--seed", std::to_string(seed),
            "--stall-generations", "0"};
  }

  std::optional<store::RunStatus> status(const std::string& db, std::int64_t run) {
    auto reader = store::StoreReader::open(db);
    if (!reader.ok()) return std::nullopt;
    auto s = reader.value()->run_status(run);
    if (!s.ok()) return std::nullopt;
    return s.value();
  }

  // Polls `condition` every 20 ms for up to `limit`; gives up early (false)
  // when a process in `must_run` has exited.
  bool wait_until(const std::function<bool()>& condition, milliseconds limit,
                  std::vector<ChildProcess*> must_run = {}) {
    const auto end = Clock::now() + limit;
    for (;;) {
      if (condition()) return true;
      for (auto* p : must_run)
        if (p && !p->running()) {
          ADD_FAILURE() << p->argv()[0] << " " << p->describe_exit() << " while waiting";
          return false;
        }
      if (Clock::now() >= end) return false;
      std::this_thread::sleep_for(milliseconds(20));
    }
  }

  bool wait_for_state(const std::string& db, std::int64_t run, store::RunState state, milliseconds limit,
                      std::vector<ChildProcess*> must_run = {}) {
    const bool ok = wait_until(
        [&] {
          auto s = status(db, run);
          return s && s->state == state;
        },
        limit, must_run);
    if (!ok) {
      auto s = status(db, run);
      ADD_FAILURE() << "run " << run << " did not reach state " << store::to_string(state) << " within "
                    << limit.count() << " ms; now "
                    << (s ? std::string(store::to_string(s->state)) + " at generation " + std::to_string(s->generation) +
                                ", " + std::to_string(s->evaluations) + " evaluations"
                          : std::string("unreadable"));
    }
    return ok;
  }

  std::string dir_;
  std::vector<std::unique_ptr<ChildProcess>> children_;
  int servers_started_ = 0;
};

}  // namespace strider::integration
