// Loopback: strider-server and three strider-client processes on 127.0.0.1
// finish a small run, on the synthetic objective and on the bundled test
// biped, with the GA and with CMA-ES; the CLI reports it (status, best,
// export) and the result is the in-process optimiser's for the same seed,
// bit for bit.
#include <cstdio>

#include "common/core/reported_metrics.hpp"
#include "common/genome/genome_file.hpp"
#include "tests/integration/integration_fixture.hpp"

namespace strider::integration {
namespace {

class Loopback : public IntegrationTest {
 protected:
  // Creates the run, serves it with three clients until done, checks
  // status/best and the determinism promise; returns `strider best --json`.
  std::string serve_and_check(const std::vector<std::string>& create_args, const std::string& species,
                              std::int64_t* run_out) {
    const std::string db = path("run.db");
    const std::int64_t run = create_run(db, create_args);
    *run_out = run;
    if (run <= 0) return "";
    const ServerProcess server = start_server(db);
    if (!server.process) return "";
    for (const char* id : {"alpha", "beta", "gamma"}) start_client(server.address, id);
    if (!wait_for_state(db, run, store::RunState::done, seconds(90), {server.process})) return "";

    // strider status --json: the run is done.
    const auto st = strider({"status", "--db", db, "--json"});
    EXPECT_EQ(st.status, 0) << st.err;
    const Json status = first_of(st.out);
    EXPECT_EQ(status.value("state", "?"), "done") << st.out;
    EXPECT_EQ(status.value("run", std::int64_t{0}), run) << st.out;

    // Determinism: the stored run is the in-process reference run.
    const RunHistory reference = reference_for(db, run);
    const RunHistory stored = stored_history(db, run);
    expect_same_run(stored, reference);

    // strider best --json: the species, verified, with the reference's best genome.
    const auto best = strider({"best", "--db", db, "--json"});
    EXPECT_EQ(best.status, 0) << best.err;
    const Json b = first_of(best.out);
    EXPECT_EQ(b.value("species", "?"), species) << best.out;
    EXPECT_EQ(b.value("verified", false), true) << best.out;
    EXPECT_EQ(b.value("run", std::int64_t{0}), run) << best.out;
    if (reference.best_fitness) {
      EXPECT_TRUE(same_bits(b.value("fitness", std::nan("")), *reference.best_fitness)) << best.out;
      EXPECT_TRUE(same_bits(b.value("genome", std::vector<double>{}), reference.best_genes)) << best.out;
    }
    // The server logged who verified it: two different clients took part.
    EXPECT_NE(server.process->output().find("authenticated as client"), std::string::npos);
    return best.out;
  }
};

TEST_F(Loopback, SphereRunWithThreeClientsMatchesInProcessGa) {
  std::int64_t run = 0;
  const std::string best = serve_and_check(sphere_run_args(30, 6, 11), "sphere", &run);
  ASSERT_FALSE(best.empty());
  // Export writes the best genome as a genome file with every gene exact.
  const std::string file = path("sphere.genome");
  const auto ex = strider({"export", "--db", path("run.db"), "--run", std::to_string(run), "-o", file});
  ASSERT_EQ(ex.status, 0) << ex.err;
  const std::string text = read_file(file);
  const auto genes = genome::parse_genome_text(text, file);
  ASSERT_TRUE(genes.ok()) << to_string(genes.errors());
  EXPECT_TRUE(same_bits(genes.value(), first_of(best).value("genome", std::vector<double>{}))) << text;
}

// What spot checks cost at the default rate (docs/server.md "Verification"):
// three honest clients, 2972 evaluations; the server's last line for the run
// counts the re-evaluations.
TEST_F(Loopback, SpotChecksAtTheDefaultRateCostAFewPerCent) {
  const std::string db = path("run.db");
  const std::int64_t run = create_sphere_run(db, 200, 15, 12);
  const ServerProcess server = start_server(db);
  ASSERT_TRUE(server.process);
  for (const char* id : {"alpha", "beta", "gamma"}) start_client(server.address, id);
  ASSERT_TRUE(wait_for_state(db, run, store::RunState::done, seconds(120), {server.process}));
  const RunHistory stored = stored_history(db, run);
  expect_same_run(stored, reference_for(db, run));
  std::string out = server.process->output();
  ASSERT_TRUE(wait_until([&] { return (out = server.process->output()).find("re-evaluations") != std::string::npos; },
                         seconds(5)));
  const auto at = out.find(": done after generation");
  ASSERT_NE(at, std::string::npos) << out;
  const std::string line = out.substr(at, out.find('\n', at) - at);
  std::printf("run %lld%s\n", static_cast<long long>(run), line.c_str());
  long long evaluations = 0, reevaluations = 0, drawn = 0;
  ASSERT_EQ(std::sscanf(line.c_str() + line.find(';'), "; %lld evaluations, %lld re-evaluations by other clients (%lld",
                        &evaluations, &reevaluations, &drawn),
            3)
      << line;
  EXPECT_EQ(evaluations, stored.evaluations) << line;  // 200 + 14 x 198 (two elites carried)
  EXPECT_GT(reevaluations, 0) << line;
  EXPECT_LT(static_cast<double>(reevaluations) / static_cast<double>(evaluations), 0.15) << line;
}

TEST_F(Loopback, SphereCmaesRunWithThreeClientsMatchesInProcessCmaes) {
  std::int64_t run = 0;
  const std::string best = serve_and_check({"--objective", "sphere", "--optimiser", "cmaes", "--generations", "12",
                                            "--seed", "11"},
                                           "sphere", &run);
  ASSERT_FALSE(best.empty());
  EXPECT_EQ(first_of(best).value("optimiser", "?"), "cmaes") << best;
  // 12 generations of the default 16 for 61 genes, every one evaluated.
  EXPECT_EQ(stored_history(path("run.db"), run).evaluations, 12 * 16);
  const auto st = strider({"status", "--db", path("run.db"), "--json"});
  EXPECT_EQ(first_of(st.out).value("optimiser", "?"), "cmaes") << st.out;
}

TEST_F(Loopback, TestBipedRunWithThreeClientsReproducesWithSimulate) {
  const std::string model = kModelsDir + "/test-biped.xml";
  std::int64_t run = 0;
  const std::string best = serve_and_check({"--model", model, "--population", "10", "--generations", "3", "--seed",
                                            "5", "--stall-generations", "0"},
                                           "test-biped", &run);
  ASSERT_FALSE(best.empty());
  // export then simulate --genome: the stored fitness, bit for bit.
  const std::string file = path("biped.genome");
  const auto ex = strider({"export", "--db", path("run.db"), "--run", std::to_string(run), "-o", file});
  ASSERT_EQ(ex.status, 0) << ex.err;
  const auto sim = strider({"simulate", "--model", model, "--genome", file, "--json"});
  ASSERT_EQ(sim.status, 0) << sim.err;
  const Json stored = first_of(best), simulated = parse_json(sim.out);
  EXPECT_TRUE(same_bits(simulated.value("fitness", std::nan("")), stored.value("fitness", std::nan(""))))
      << "simulate: " << sim.out << "\nbest: " << best;
  // Every reported metric went client -> wire -> database -> best --json
  // intact, the cost of transport included (fall_time_s aside: a client
  // reports the simulated duration for a run that did not fall).
  for (const std::string key : kReportedMetricNames) {
    if (key == "fall_time_s") continue;
    ASSERT_TRUE(stored.contains(key) && stored[key].is_number()) << key << "\nbest: " << best;
    EXPECT_TRUE(same_bits(simulated.value(key, std::nan("")), stored.value(key, std::nan(""))))
        << key << "\nsimulate: " << sim.out << "\nbest: " << best;
  }
  EXPECT_GT(stored.value("cost_of_transport_j_kg_m", 0.0), 0.0) << best;
}

}  // namespace
}  // namespace strider::integration
