// The batched and lease-persistence writes the GA server uses
// (record_results, record_lease/close_leases and recovery, discard_results)
// and the reads that go with them.
#include <gtest/gtest.h>

#include <limits>

#include "common/objective/synthetic_objective.hpp"
#include "server/opt/genetic_algorithm.hpp"
#include "server/store/store.hpp"
#include "tests/store/run_setup.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::store {
namespace {

opt::GaParams params() { return testing::small_ga_params(8, 10); }

struct Fixture : testing::StoreInTempDir {
  std::int64_t run = 0;
  Fixture() : StoreInTempDir("w.db") {
    auto ga = opt::GeneticAlgorithm::create(params(), opt::synthetic_genome_bounds(), 4).value();
    run = store->create_run(testing::objective_run("w", 4, params()), ga).get().value();
  }
};

TEST(StoreServerWrites, RecordResultsCountsDuplicatesAndKeepsTheBest) {
  Fixture f;
  const auto client = f.store->register_client("c", "fp").get().value();
  std::vector<EvaluationResult> batch;
  for (int i = 0; i < 4; ++i) batch.push_back({f.run, 0, i, -1.0 - i, {}, client});
  batch[2].fitness = -0.5;
  EXPECT_EQ(f.store->record_results(batch).get().value(), 4);
  // The same results again: all duplicates, nothing counted twice.
  EXPECT_EQ(f.store->record_results(batch).get().value(), 0);
  auto s = f.store->run_status(f.run).value();
  EXPECT_EQ(s.evaluations, 4);
  EXPECT_EQ(s.best_fitness, -0.5);
  auto best = f.store->best_genome(f.run).value();
  ASSERT_TRUE(best.has_value());
  EXPECT_EQ(best->index, 2);
  EXPECT_EQ(best->evaluated_by, client);
}

TEST(StoreServerWrites, RecordResultsRefusesTheWholeBatchOnABadRow) {
  Fixture f;
  std::vector<EvaluationResult> batch{{f.run, 0, 0, -1.0, {}, {}}, {f.run, 0, 99, -1.0, {}, {}}};
  auto w = f.store->record_results(batch).get();
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.errors()[0].str(), "store: run " + std::to_string(f.run) + " generation 0 individual 99: no such individual");
  batch = {{f.run, 0, 0, std::numeric_limits<double>::infinity(), {}, {}}};
  w = f.store->record_results(batch).get();
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.errors()[0].str(), "store: run " + std::to_string(f.run) + " generation 0 individual 0: fitness is not finite");
  EXPECT_EQ(f.store->run_status(f.run).value().evaluations, 0);
}

TEST(StoreServerWrites, OutstandingLeasesAreRecoveredOnOpen) {
  Fixture f;
  const auto client = f.store->register_client("c", "fp").get().value();
  const std::int64_t a = (f.run << 40) | 1, b = (f.run << 40) | 2, c = (f.run << 40) | 3;
  ASSERT_EQ(f.store->record_lease({a, f.run, client, 0, {0, 1, 2}, 1000}).get().value(), a);
  ASSERT_EQ(f.store->record_lease({b, f.run, client, 0, {3}, 1000}).get().value(), b);
  ASSERT_EQ(f.store->record_lease({c, f.run, client, 0, {4, 5}, 1000}).get().value(), c);
  EXPECT_EQ(f.store->close_leases({b}, "completed").get().value(), 1);
  EXPECT_EQ(f.store->close_leases({b}, "expired").get().value(), 0);  // already closed
  EXPECT_FALSE(f.store->close_leases({c}, "lost").get().ok());
  EXPECT_EQ(f.store->run_status(f.run).value().leases_outstanding, 2);
  auto reader = f.store->reader().value();
  EXPECT_EQ(reader->max_lease_id(f.run << 40, ((f.run + 1) << 40) - 1).value(), c);
  EXPECT_FALSE(reader->max_lease_id((f.run + 1) << 40, ((f.run + 2) << 40) - 1).value().has_value());
  reader.reset();
  f.store.reset();

  // A CLI process opening the file while a server runs leaves its leases live.
  StoreOptions no_recovery;
  no_recovery.recover_leases = false;
  auto cli = std::move(Store::open(f.path, no_recovery)).value();
  EXPECT_TRUE(cli->recovery().leases.empty());
  EXPECT_EQ(cli->run_status(f.run).value().leases_outstanding, 2);
  cli.reset();

  auto store = std::move(Store::open(f.path)).value();
  const auto& leases = store->recovery().leases;
  ASSERT_EQ(leases.size(), 2u);
  EXPECT_EQ(leases[0].id, a);
  EXPECT_EQ(leases[0].client, client);
  EXPECT_EQ(leases[0].run, f.run);
  EXPECT_EQ(leases[0].indices, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(leases[1].id, c);
  EXPECT_EQ(leases[1].indices, (std::vector<int>{4, 5}));
  EXPECT_EQ(store->recovery().leases_expired, 2);
  EXPECT_EQ(store->run_status(f.run).value().leases_outstanding, 0);
  // Recovered once: a second open finds nothing outstanding.
  store.reset();
  store = std::move(Store::open(f.path)).value();
  EXPECT_TRUE(store->recovery().leases.empty());
}

TEST(StoreServerWrites, DiscardResultsOfALyingClient) {
  Fixture f;
  const auto honest = f.store->register_client("honest", "fp").get().value();
  const auto liar = f.store->register_client("liar", "fp").get().value();
  ASSERT_EQ(f.store->record_results({{f.run, 0, 0, -2.0, {}, honest}, {f.run, 0, 1, 5.0, {}, liar},
                                     {f.run, 0, 2, 4.0, {}, liar}})
                .get()
                .value(),
            3);
  ASSERT_EQ(f.store->flag_client(liar, "fitness not reproduced").get().value(), 1);
  EXPECT_EQ(f.store->discard_results(f.run, 0, liar).get().value(), 2);
  auto s = f.store->run_status(f.run).value();
  EXPECT_EQ(s.evaluations, 1);
  EXPECT_EQ(s.best_fitness, -2.0);
  auto point = f.store->resume_point(f.run).value();
  ASSERT_EQ(point.results.size(), 1u);
  EXPECT_EQ(point.results[0], (std::pair<int, double>{0, -2.0}));
  // The discarded individuals take a result again.
  EXPECT_EQ(f.store->record_results({{f.run, 0, 1, -3.0, {}, honest}}).get().value(), 1);
  auto reader = f.store->reader().value();
  auto flagged = reader->flagged_clients().value();
  ASSERT_EQ(flagged.size(), 1u);
  EXPECT_EQ(flagged[0].id, liar);
  EXPECT_EQ(flagged[0].name, "liar");
  EXPECT_EQ(flagged[0].reason, "fitness not reproduced");
}

TEST(StoreServerWrites, RunInfoModelXmlAndBestVerified) {
  Fixture f;
  auto reader = f.store->reader().value();
  auto info = reader->run_info(f.run).value();
  EXPECT_EQ(info.name, "w");
  EXPECT_EQ(info.objective, std::optional<std::string>("sphere"));
  EXPECT_FALSE(info.model_hash.has_value());
  EXPECT_EQ(info.seed, 4u);
  EXPECT_EQ(info.ga_params, params().to_text());
  EXPECT_EQ(info.optimiser_kind, "ga");
  EXPECT_EQ(reader->run_info(999).errors()[0].str(), "database: run 999: not found");
  ASSERT_EQ(f.store->put_model("abc", "Compsognathus", "<model/>").get().value(), 1);
  EXPECT_EQ(reader->model_xml("abc").value(), std::optional<std::string>("<model/>"));
  EXPECT_FALSE(reader->model_xml("abd").value().has_value());
  EXPECT_FALSE(reader->best_verified_fitness(f.run).value().has_value());
  const auto c1 = f.store->register_client("a", "fp").get().value();
  const auto c2 = f.store->register_client("b", "fp").get().value();
  ASSERT_EQ(f.store->record_results({{f.run, 0, 3, -0.25, {}, c1}}).get().value(), 1);
  ASSERT_EQ(f.store->mark_verified(f.run, 0, 3, c2).get().value(), 1);
  EXPECT_EQ(reader->best_verified_fitness(f.run).value(), std::optional<double>(-0.25));
}

}  // namespace
}  // namespace strider::store
