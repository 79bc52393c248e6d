// strider run create/list/pause/resume/cancel, status, best and export, run
// as the built binary on databases filled through the store API.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/json_output.hpp"
#include "common/core/sha256.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/objective/synthetic_objective.hpp"
#include "common/sim/evaluation.hpp"
#include "common/sim/ode_runtime.hpp"
#include "server/opt/cmaes_params.hpp"
#include "server/opt/ga_params.hpp"
#include "server/opt/genetic_algorithm.hpp"
#include "server/store/store.hpp"
#include "tests/support/shell_command.hpp"

namespace strider {
namespace {

struct CmdRun {
  int status = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CmdRun strider(const std::string& args) {
  static int n = 0;
  const std::string err_path = ::testing::TempDir() + "/svc-err-" + std::to_string(::getpid()) + "-" +
                               std::to_string(++n);
  const auto ran = strider::testing::run_executable(STRIDER_BIN, args, 60, err_path);
  CmdRun r;
  r.status = ran.status;
  r.out = ran.out;
  r.err = slurp(err_path);
  std::remove(err_path.c_str());
  return r;
}

const std::string kModels = STRIDER_MODELS_DIR;
const std::string kBiped = kModels + "/test-biped.xml";

class ServiceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    db_ = ::testing::TempDir() + "/svc-" + std::to_string(::getpid()) + "-" + info->name() + ".db";
    remove_db();
  }
  void TearDown() override { remove_db(); }
  void remove_db() {
    for (const char* s : {"", "-wal", "-shm"}) std::remove((db_ + s).c_str());
  }
  std::string db() const { return "--db " + db_; }

  std::unique_ptr<store::StoreReader> reader() {
    auto r = store::StoreReader::open(db_);
    EXPECT_TRUE(r.ok()) << to_string(r.errors());
    return std::move(r).value();
  }
  std::unique_ptr<store::Store> open_store(store::StoreOptions options = {}) {
    auto s = store::Store::open(db_, std::move(options));
    EXPECT_TRUE(s.ok()) << to_string(s.errors());
    return std::move(s).value();
  }
  // One text column of one row.
  std::string query_text(const std::string& sql) {
    auto r = reader();
    auto st = r->db().prepare(sql);
    EXPECT_TRUE(st.ok());
    auto row = st.value().step();
    EXPECT_TRUE(row.ok() && row.value()) << sql;
    return st.value().column_text(0);
  }
  long long query_int(const std::string& sql) { return std::stoll(query_text(sql)); }

  std::int64_t create(const std::string& args) {
    const CmdRun r = strider("run create " + db() + " " + args);
    EXPECT_EQ(r.status, 0) << r.err;
    return std::stoll(r.out);
  }

  // Gives every pending individual of the run's current generation a fitness
  // (fitness_of(genes)) through the store, then advances the generation.
  template <class F>
  void complete_generation(std::int64_t run, F fitness_of, bool advance = true) {
    auto s = open_store();
    auto point = s->resume_point(run);
    ASSERT_TRUE(point.ok());
    auto o = store::resume_optimizer(point.value());
    ASSERT_TRUE(o.ok()) << to_string(o.errors());
    opt::Optimizer& ga = *o.value();
    for (int i : ga.pending()) {
      store::EvaluationResult r;
      r.run = run;
      r.generation = ga.generation();
      r.index = i;
      r.fitness = fitness_of(ga.ask()[static_cast<std::size_t>(i)].genes);
      r.metrics.speed_m_s = r.fitness / 3;
      r.metrics.fell = false;
      ASSERT_TRUE(s->record_result(r).get().ok());
      ASSERT_TRUE(ga.tell(i, r.fitness).ok());
    }
    if (!advance) return;
    const auto summary = *ga.summary();
    ASSERT_TRUE(ga.advance().ok());
    ASSERT_TRUE(s->advance_generation(run, summary, ga).get().ok());
  }

  std::string db_;
};

using cli::Json;
// Numbers as the commands print them (nlohmann-json).
std::string cli_number(double v) { return Json(v).dump(); }

double sphere(const std::vector<double>& g) { return opt::SyntheticObjective::by_name("sphere").value().fitness(g); }

TEST_F(ServiceCli, CreateForModelStoresModelParamsAndHash) {
  const CmdRun r = strider("run create " + db() + " --model " + kBiped + " --population 12 --generations 7 --seed 42");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "1\n");
  const auto model = load_model_file(kBiped);
  ASSERT_TRUE(model.ok());
  EXPECT_EQ(query_text("SELECT model_hash FROM runs WHERE id = 1"), model->content_hash);
  EXPECT_EQ(query_text("SELECT name FROM runs WHERE id = 1"), "test-biped");  // default name = model name
  EXPECT_EQ(query_text("SELECT name FROM models WHERE hash = '" + model->content_hash + "'"), "test-biped");
  EXPECT_EQ(query_text("SELECT xml FROM models WHERE hash = '" + model->content_hash + "'"), model->text);
  EXPECT_EQ(query_int("SELECT seed FROM runs WHERE id = 1"), 42);
  EXPECT_EQ(query_text("SELECT state FROM runs WHERE id = 1"), "running");
  auto params = opt::GaParams::from_text(query_text("SELECT ga_params FROM runs WHERE id = 1"));
  ASSERT_TRUE(params.ok());
  opt::GaParams expected;
  expected.population_size = 12;
  expected.max_generations = 7;
  EXPECT_EQ(params.value(), expected);
  EXPECT_EQ(query_int("SELECT count(*) FROM individuals WHERE run = 1 AND generation = 0"), 12);
  // Gene bounds from the model's layout.
  const genome::GenomeLayout layout(model.value());
  auto g = reader()->individual(1, 0, 3);
  ASSERT_TRUE(g.ok());
  ASSERT_EQ(g.value().genes.size(), layout.gene_count());
  EXPECT_TRUE(layout.check(g.value().genes, "stored").empty());
  // A second run gets the next id; the model row is shared.
  EXPECT_EQ(create("--model " + kBiped + " --seed 1 --population 4 --name second"), 2);
  EXPECT_EQ(query_int("SELECT count(*) FROM models"), 1);
  EXPECT_EQ(query_text("SELECT name FROM runs WHERE id = 2"), "second");
}

TEST_F(ServiceCli, RunSettingsMakeAVariantModelThatTheRunUses) {
  const CmdRun r = strider("run create " + db() + " --model " + kBiped +
                           " --population 4 --seed 1 --dt 0.0005 --robust 0.01 --step-robust");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto base = load_model_file(kBiped);
  ASSERT_TRUE(base.ok());
  const std::string hash = query_text("SELECT model_hash FROM runs WHERE id = 1");
  EXPECT_NE(hash, base->content_hash);
  const auto variant = load_model_text(query_text("SELECT xml FROM models WHERE hash = '" + hash + "'"), "stored");
  ASSERT_TRUE(variant.ok()) << to_string(variant.errors());
  EXPECT_EQ(variant->content_hash, hash);
  EXPECT_EQ(variant->name, base->name);
  EXPECT_EQ(variant->world.dt_s, 0.0005);
  EXPECT_EQ(variant->evaluation.start_speed_factors, (std::vector<double>{0.99, 1.0, 1.01}));
  EXPECT_EQ(variant->evaluation.step_factors, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(variant->world.time_limit_s, base->world.time_limit_s);

  // The run's best is reported with its re-simulation at half the finest step.
  complete_generation(1, [](const std::vector<double>& g) { return g[1]; });
  const CmdRun best = strider("best " + db() + " --json");
  ASSERT_EQ(best.status, 0) << best.err;
  EXPECT_NE(best.out.find("\"half_step\":{\"dt_s\":0.000125,\"fell\":"), std::string::npos) << best.out;
  const CmdRun text = strider("best " + db());
  EXPECT_NE(text.out.find("  at half step (0.000125 s): "), std::string::npos) << text.out;

  for (const char* bad : {"--dt 0", "--dt x", "--robust 0.7", "--robust -1"}) {
    const CmdRun b = strider("run create " + db() + " --model " + kBiped + " --seed 1 " + bad);
    EXPECT_EQ(b.status, 2) << bad;
    EXPECT_NE(b.err.find("must be a number in"), std::string::npos) << bad << ": " << b.err;
  }
  const CmdRun obj = strider("run create " + db() + " --objective sphere --seed 1 --dt 0.001");
  EXPECT_EQ(obj.status, 2);
  EXPECT_NE(obj.err.find("a synthetic objective has none"), std::string::npos) << obj.err;
}

TEST_F(ServiceCli, CreateForObjectiveUsesMethodDefaults) {
  EXPECT_EQ(create("--objective sphere --seed 3 --elite 4 --mutation-sigma 0.2 --stall-generations 0"), 1);
  EXPECT_EQ(query_text("SELECT objective FROM runs WHERE id = 1"), "sphere");
  EXPECT_EQ(query_text("SELECT coalesce(model_hash, 'null') FROM runs WHERE id = 1"), "null");
  const std::string hash = sha256_hex("objective:sphere");
  EXPECT_EQ(query_text("SELECT xml FROM models WHERE hash = '" + hash + "'"), "objective:sphere");
  EXPECT_EQ(query_text("SELECT name FROM models WHERE hash = '" + hash + "'"), "sphere");
  auto params = opt::GaParams::from_text(query_text("SELECT ga_params FROM runs WHERE id = 1"));
  ASSERT_TRUE(params.ok());
  opt::GaParams expected;  // population 1000, 1000 generations (docs/method.md)
  expected.elite_count = 4;
  expected.mutation_sigma_fraction = 0.2;
  expected.stall_generations = 0;
  EXPECT_EQ(params.value(), expected);
  EXPECT_EQ(params.value().population_size, 1000);
  EXPECT_EQ(query_int("SELECT count(*) FROM individuals WHERE run = 1"), 1000);
  auto g = reader()->individual(1, 0, 0);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g.value().genes.size(), 61u);
}

TEST_F(ServiceCli, CreateStoresTheSpotCheckFraction) {
  EXPECT_EQ(create("--objective sphere --seed 3 --population 10"), 1);
  EXPECT_EQ(query_text("SELECT spot_check_fraction FROM runs WHERE id = 1"), "0.03");
  EXPECT_EQ(create("--objective sphere --seed 3 --population 10 --spot-check-fraction 0.25"), 2);
  EXPECT_EQ(query_text("SELECT spot_check_fraction FROM runs WHERE id = 2"), "0.25");
  EXPECT_EQ(create("--objective sphere --seed 3 --population 10 --spot-check-fraction 0"), 3);
  for (const char* bad : {"1.5", "-0.1", "x"}) {
    const CmdRun r = strider("run create " + db() + " --objective sphere --seed 1 --spot-check-fraction " + bad);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find("--spot-check-fraction"), std::string::npos) << r.err;
  }
}

TEST_F(ServiceCli, CreateCmaesStoresItsKindAndParams) {
  EXPECT_EQ(create("--objective sphere --seed 4 --optimiser cmaes --sigma0 0.2 --restarts 3 --generations 50"), 1);
  EXPECT_EQ(query_text("SELECT optimiser_kind FROM runs WHERE id = 1"), "cmaes");
  auto params = opt::CmaesParams::from_text(query_text("SELECT ga_params FROM runs WHERE id = 1"));
  ASSERT_TRUE(params.ok()) << to_string(params.errors());
  opt::CmaesParams expected;
  expected.sigma0_fraction = 0.2;
  expected.max_restarts = 3;
  expected.max_generations = 50;
  EXPECT_EQ(params.value(), expected);
  // The default population for 61 genes; --population sets the first one.
  EXPECT_EQ(query_int("SELECT count(*) FROM individuals WHERE run = 1 AND generation = 0"), 16);
  EXPECT_EQ(create("--objective sphere --seed 4 --optimiser cmaes --population 40"), 2);
  EXPECT_EQ(query_int("SELECT count(*) FROM individuals WHERE run = 2 AND generation = 0"), 40);
  // Generations are evaluated and advanced like the GA's.
  complete_generation(1, sphere);
  EXPECT_EQ(query_int("SELECT generation FROM runs WHERE id = 1"), 1);
  EXPECT_EQ(query_int("SELECT count(*) FROM individuals WHERE run = 1 AND generation = 1"), 16);

  CmdRun r = strider("run list " + db());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* row : {"    1  sphere                sphere            running            1/50            16  ",
                          "  cmaes\n    2  sphere"})
    EXPECT_NE(r.out.find(row), std::string::npos) << r.out;
  r = strider("run list " + db() + " --json");
  EXPECT_NE(r.out.find("\"optimiser\":\"cmaes\",\"max_generations\":50,\"population\":16,"), std::string::npos)
      << r.out;
  r = strider("status " + db());
  EXPECT_NE(r.out.find("       0  cmaes\n"), std::string::npos) << r.out;
  r = strider("status " + db() + " --json");
  EXPECT_NE(r.out.find("\"optimiser\":\"cmaes\",\"max_generations\":50"), std::string::npos) << r.out;
  r = strider("best " + db());
  EXPECT_NE(r.out.find("sphere: fitness "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" (run 1, cmaes, generation 0, individual "), std::string::npos) << r.out;
  r = strider("best " + db() + " --json");
  EXPECT_NE(r.out.find("\"run\":1,\"optimiser\":\"cmaes\","), std::string::npos) << r.out;

  // --from: the parent's best is the first mean and individual 0.
  auto best = reader()->best_genome(1);
  ASSERT_TRUE(best.ok() && best.value());
  EXPECT_EQ(create("--objective sphere --seed 5 --optimiser cmaes --from 1"), 3);
  EXPECT_EQ(reader()->individual(3, 0, 0).value().genes, best.value()->genes);
  EXPECT_NE(reader()->individual(3, 0, 1).value().genes, best.value()->genes);
  EXPECT_EQ(query_int("SELECT parent_run FROM runs WHERE id = 3"), 1);
}

TEST_F(ServiceCli, CreateRefusesTheOtherOptimisersFlags) {
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::initializer_list<Case>{
           {"--optimiser pso", "strider run: --optimiser 'pso' is not ga or cmaes\n"},
           {"--optimiser cmaes --elite 3", "strider run: --elite is not a parameter of --optimiser cmaes\n"},
           {"--optimiser cmaes --crossover blend", "strider run: --crossover is not a parameter of --optimiser cmaes\n"},
           {"--restarts 2", "strider run: --restarts is not a parameter of --optimiser ga\n"},
           {"--optimiser ga --sigma0 0.1", "strider run: --sigma0 is not a parameter of --optimiser ga\n"},
           {"--optimiser cmaes --restarts 21", "strider run: --restarts '21' is not an integer in [0, 20]\n"},
           {"--optimiser cmaes --sigma0 x", "strider run: --sigma0 'x' is not a number\n"},
           {"--optimiser cmaes --sigma0 -1",
            "strider run: CMA-ES parameters: attribute 'sigma0_fraction': must be finite and > 0, got -1\n"},
           {"--optimiser cmaes --population 1024 --restarts 11",
            "strider run: CMA-ES parameters: attribute 'max_restarts': the last restart's population 1024 x 2^11 "
            "exceeds 1048576\n"},
       }) {
    const CmdRun b = strider("run create " + db() + " --objective sphere --seed 1 " + c.args);
    EXPECT_NE(b.status, 0) << c.args;
    EXPECT_EQ(b.err, c.message) << c.args;
  }
  EXPECT_FALSE(std::ifstream(db_).good()) << "a refused run must not create the database";
}

TEST_F(ServiceCli, CreateRejectsBadInput) {
  const std::string bad = ::testing::TempDir() + "/svc-bad-model.xml";
  { std::ofstream(bad) << "<strider_model format_version=\"1\" name=\"x\">\n  <segment name=\"a\"\n"; }
  const auto expected = load_model_file(bad);
  ASSERT_FALSE(expected.ok());
  const CmdRun r = strider("run create " + db() + " --model " + bad + " --seed 1");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "strider run: " + expected.errors().front().str() + "\n");
  EXPECT_NE(r.err.find(bad + ":"), std::string::npos) << r.err;  // file:line
  EXPECT_FALSE(std::ifstream(db_).good()) << "a refused run must not create the database";

  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::initializer_list<Case>{
           {"--objective sphere", "strider run: --seed is required\n"},
           {"--seed 1", "strider run: give exactly one of --model and --objective\n"},
           {"--objective nope --seed 1",
            "strider run: objective: unknown synthetic objective 'nope' (known: sphere, rastrigin, walker)\n"},
           {"--objective sphere --seed x", "strider run: --seed 'x' is not a seed (a non-negative integer below 2^64)\n"},
           {"--objective sphere --seed 1 --population 1",
            "strider run: --population '1' is not an integer in [2, 10000000]\n"},
           {"--objective sphere --seed 1 --crossover foo", "strider run: --crossover 'foo' is not uniform or blend\n"},
           {"--objective sphere --seed 1 --from 0", "strider run: --from '0' is not a run id (a positive integer)\n"},
       }) {
    const CmdRun b = strider("run create " + db() + " " + c.args);
    EXPECT_NE(b.status, 0) << c.args;
    EXPECT_EQ(b.err.substr(0, c.message.size()), c.message) << c.args;
  }
}

TEST_F(ServiceCli, FromStartsWithParentsBestAndRefusesWrongGeneCount) {
  // A parent of 5 genes, filled through the store API.
  {
    auto s = open_store();
    opt::GaParams p;
    p.population_size = 6;
    std::vector<opt::GeneBound> bounds(5, opt::GeneBound{0, 1});
    auto ga = opt::GeneticAlgorithm::create(p, bounds, 9);
    ASSERT_TRUE(ga.ok());
    store::RunInfo info;
    info.name = "five";
    info.objective = "sphere";
    info.seed = 9;
    info.ga_params = p.to_text();
    ASSERT_EQ(s->create_run(info, ga.value()).get().value(), 1);
  }
  complete_generation(1, [](const std::vector<double>& g) { return g[0]; });
  CmdRun r = strider("run create " + db() + " --objective sphere --seed 1 --from 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "strider run: --from run 1 has genomes of 5 genes; objective 'sphere' needs 61\n");

  // A 61-gene parent: generation 0 of the child = parent's last completed
  // generation, best first.
  const std::int64_t parent = create("--objective sphere --seed 5 --population 8");
  ASSERT_EQ(parent, 2);
  r = strider("run create " + db() + " --objective sphere --seed 1 --population 10 --from 2");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "strider run: --from run 2 has no completed generation yet\n");
  complete_generation(parent, sphere);
  const std::int64_t child = create("--objective rastrigin --seed 1 --population 10 --from 2");
  ASSERT_EQ(child, 3);
  EXPECT_EQ(query_int("SELECT parent_run FROM runs WHERE id = 3"), 2);
  auto rd = reader();
  std::vector<std::pair<double, int>> parent_order;
  for (int i = 0; i < 8; ++i) parent_order.emplace_back(-rd->individual(2, 0, i).value().fitness, i);
  std::sort(parent_order.begin(), parent_order.end());
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(rd->individual(3, 0, i).value().genes, rd->individual(2, 0, parent_order[i].second).value().genes) << i;
  EXPECT_NE(rd->individual(3, 0, 8).value().genes, rd->individual(2, 0, 0).value().genes);  // random fill
}

TEST_F(ServiceCli, PauseResumeCancel) {
  create("--objective sphere --seed 1 --population 4");
  struct Step {
    std::string verb;
    int status;
    std::string out, err, state;
  };
  for (const Step& s : std::initializer_list<Step>{
           {"resume", 0, "run 1 is already running\n", "", "running"},
           {"pause", 0, "run 1: running -> paused\n", "", "paused"},
           {"pause", 0, "run 1 is already paused\n", "", "paused"},
           {"resume", 0, "run 1: paused -> running\n", "", "running"},
           {"cancel", 0, "run 1: running -> cancelled\n", "", "cancelled"},
           {"pause", 2, "", "strider run: run 1 is cancelled; only a running or pending run can be paused\n",
            "cancelled"},
           {"resume", 2, "", "strider run: run 1 is cancelled; only a paused run can be resumed\n", "cancelled"},
       }) {
    const CmdRun r = strider("run " + s.verb + " " + db() + " --run 1");
    EXPECT_EQ(r.status, s.status) << s.verb;
    EXPECT_EQ(r.out, s.out) << s.verb;
    EXPECT_EQ(r.err, s.err) << s.verb;
    EXPECT_EQ(query_text("SELECT state FROM runs WHERE id = 1"), s.state) << s.verb;
  }
  const CmdRun missing = strider("run pause " + db() + " --run 9");
  EXPECT_EQ(missing.status, 1);
  EXPECT_EQ(missing.err, "strider run: " + db_ + ": no run 9\n");
  const CmdRun nodb = strider("run pause --db /nonexistent/x.db --run 1");
  EXPECT_EQ(nodb.err, "strider run: /nonexistent/x.db: no such database file\n");
}

TEST_F(ServiceCli, ListStatusBestOnFilledDatabase) {
  create("--objective sphere --seed 1 --population 6 --generations 9 --name sph");
  create("--model " + kBiped + " --seed 2 --population 4 --generations 3");
  complete_generation(1, sphere);
  complete_generation(1, sphere, false);  // generation 1 fully evaluated, not advanced
  complete_generation(2, [](const std::vector<double>& g) { return g[0] * 10; });
  // Verify run 1's best of generation 0.
  auto rd = reader();
  auto best1 = rd->best_genome(1);
  ASSERT_TRUE(best1.ok() && best1.value());
  {
    auto s = open_store();
    const auto client = s->register_client("verifier", "fp").get();
    ASSERT_TRUE(client.ok());
    ASSERT_EQ(s->mark_verified(1, best1.value()->generation, best1.value()->index, client.value()).get().value(), 1);
    // Fresh live statistics: the server is running.
    store::ServerHeartbeat hb;
    hb.pid = 4242;
    hb.listen = "127.0.0.1:7878";
    hb.clients_connected = 3;
    hb.runs.push_back({1, 12.5, 2, 5, 0});
    ASSERT_TRUE(s->update_live_stats(hb).get().ok());
  }

  CmdRun r = strider("run list " + db());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("    1  sph                   sphere            running             1/9"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("    2  test-biped            test-biped        running             1/3             4"),
            std::string::npos)
      << r.out;
  r = strider("run list " + db() + " --json");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(r.out.substr(0, 2), "[{");
  for (const char* key : {"\"run\":1", "\"name\":\"sph\"", "\"species\":\"sphere\"", "\"state\":\"running\"",
                          "\"generation\":1", "\"optimiser\":\"ga\"", "\"max_generations\":9", "\"evaluations\":10",
                          "\"best_fitness\":"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;

  r = strider("status " + db());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("server: running, pid 4242, listening on 127.0.0.1:7878, 3 client(s) connected"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("  12.5        2       5  ga\n"), std::string::npos) << r.out;
  r = strider("status " + db() + " --json");
  ASSERT_EQ(r.status, 0);
  {
    const Json runs = Json::parse(r.out);
    ASSERT_TRUE(runs.is_array() && runs.size() == 2) << r.out;
    const Json& s = runs[0];
    EXPECT_EQ(s["state"], "running");
    EXPECT_EQ(s["generation"], 1);
    EXPECT_EQ(s["evaluations"], 10);
    EXPECT_TRUE(s["best_fitness"].is_number());
    EXPECT_TRUE(s["mean_fitness"].is_number());
    EXPECT_EQ(s["evaluations_per_s"], 12.5);
    EXPECT_EQ(s["clients_connected"], 3);
    EXPECT_EQ(s["leases_outstanding"], 5);
    EXPECT_EQ(s["server_running"], true);
    EXPECT_EQ(s["generation_evaluated"], 6);
  }

  // A heartbeat 60 s old: the server is not running.
  {
    store::StoreOptions old;
    old.clock_ms = [] {
      return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
                 .count() - 60000;
    };
    auto s = open_store(std::move(old));
    store::ServerHeartbeat hb;
    hb.pid = 4242;
    hb.runs.push_back({1, 12.5, 2, 5, 0});
    ASSERT_TRUE(s->update_live_stats(hb).get().ok());
  }
  r = strider("status " + db() + " --json");
  {
    const Json s = Json::parse(r.out).at(0);
    EXPECT_EQ(s["evaluations_per_s"], 0);
    EXPECT_EQ(s["clients_connected"], 0);
    EXPECT_EQ(s["clients_working"], 0);
    EXPECT_EQ(s["leases_outstanding"], 0);
    EXPECT_EQ(s["server_running"], false);
  }
  r = strider("status " + db());
  // 60 s, or a little more on a loaded machine.
  const std::string not_running = "server: not running (last heartbeat ";
  const auto at = r.out.find(not_running);
  ASSERT_NE(at, std::string::npos) << r.out;
  const int age_s = std::stoi(r.out.substr(at + not_running.size()));
  EXPECT_GE(age_s, 60);
  EXPECT_LE(age_s, 90);
  EXPECT_EQ(r.out.find(" s ago)", at), at + not_running.size() + std::to_string(age_s).size()) << r.out;

  // best: sphere verified, test-biped only unverified.
  r = strider("best " + db() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string sphere_best = "{\"species\":\"sphere\",\"species_key\":\"objective:sphere\",\"run\":1,";
  EXPECT_EQ(r.out.find(sphere_best), 1u) << r.out;
  EXPECT_NE(r.out.find("\"fitness\":" + cli_number(best1.value()->fitness)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"verified\":true,\"status\":\"verified\",\"genome\":["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("{\"species\":\"test-biped\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"verified\":false,\"status\":\"done\""), std::string::npos) << r.out;
  for (const char* key : {"\"speed_m_s\":", "\"genome\":[0."}) EXPECT_NE(r.out.find(key), std::string::npos) << key;

  r = strider("best " + db() + " --species TEST-Biped --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find("sphere"), std::string::npos) << r.out;
  auto best2 = rd->best_genome(2);
  ASSERT_TRUE(best2.ok() && best2.value());
  std::string genes = "[";
  for (double g : best2.value()->genes) genes += (genes.size() > 1 ? "," : "") + cli_number(g);
  EXPECT_NE(r.out.find("\"genome\":" + genes + "]}]"), std::string::npos) << r.out;
  r = strider("best " + db() + " --species objective:sphere");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("sphere: fitness "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", verified)"), std::string::npos) << r.out;
  r = strider("best " + db() + " --species trex");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "strider best: no species 'trex' in " + db_ + " (species: sphere, test-biped)\n");
}

TEST_F(ServiceCli, ExportThenSimulateReproducesFitness) {
  create("--model " + kBiped + " --seed 11 --population 3 --generations 2");
  const auto model = load_model_file(kBiped);
  ASSERT_TRUE(model.ok());
  sim::prepare_ode_for_this_thread();
  complete_generation(1, [&](const std::vector<double>& g) { return sim::evaluate(model.value(), g).value().fitness; },
                      false);
  auto best = reader()->best_genome(1);
  ASSERT_TRUE(best.ok() && best.value());
  const std::string out = ::testing::TempDir() + "/svc-export-" + std::to_string(::getpid()) + ".genome";
  CmdRun r = strider("export " + db() + " --run 1 -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("-> " + out), std::string::npos) << r.out;
  r = strider("simulate --model " + kBiped + " --genome " + out + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"fitness\":" + cli_number(best.value()->fitness) + ",", 0), 0u) << r.out;
  std::remove(out.c_str());

  EXPECT_EQ(strider("export " + db() + " --run 2 -o " + out).err, "strider export: database: run 2: not found\n");
  create("--objective sphere --seed 1 --population 4");
  EXPECT_EQ(strider("export " + db() + " --run 2 -o " + out).err, "strider export: run 2 has no evaluated genome yet\n");
  EXPECT_EQ(strider("export " + db() + " --run 1").err.rfind("strider export: -o is required", 0), 0u);
}

}  // namespace
}  // namespace strider
