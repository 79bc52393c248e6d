// Store::rewind_run and the reads a rewind uses (generation_state,
// generation_results, first_unchecked_generation): a caught liar's results
// since its last passed check are taken back, in one transaction, and the
// run resumes from the start of the earliest generation holding one.
#include <gtest/gtest.h>

#include "common/objective/synthetic_objective.hpp"
#include "server/opt/genetic_algorithm.hpp"
#include "server/store/sqlite_db.hpp"
#include "server/store/store.hpp"
#include "tests/store/run_setup.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::store {
namespace {

opt::GaParams params() { return testing::small_ga_params(6, 10); }

// A run advanced to generation 2: in generations 0 and 1, even indices were
// evaluated by `honest`, odd ones by `liar` (who lies by +1).
struct Fixture : testing::StoreInTempDir {
  std::int64_t run = 0, honest = 0, liar = 0;
  std::vector<std::vector<std::uint8_t>> start_states;  // per generation
  opt::GeneticAlgorithm ga = opt::GeneticAlgorithm::create(params(), opt::synthetic_genome_bounds(), 9).value();

  Fixture() : StoreInTempDir("r.db") {
    RunInfo info = testing::objective_run("r", 9, params());
    info.spot_check_fraction = 0.25;
    run = store->create_run(info, ga).get().value();
    honest = store->register_client("honest", "fp").get().value();
    liar = store->register_client("liar", "fp").get().value();
    const auto f = opt::SyntheticObjective::by_name("sphere").value();
    for (int g = 0; g < 2; ++g) {
      start_states.push_back(ga.save_state());
      std::vector<EvaluationResult> batch;
      for (int i : ga.pending()) {
        const bool lies = i % 2 == 1;
        const double fitness = f.fitness(ga.ask()[static_cast<std::size_t>(i)].genes) + (lies ? 1.0 : 0.0);
        (void)ga.tell(i, fitness);
        batch.push_back({run, g, i, fitness, {}, lies ? liar : honest});
      }
      EXPECT_TRUE(store->record_results(batch).get().ok());
      const auto summary = *ga.summary();
      EXPECT_TRUE(ga.advance().ok());
      EXPECT_EQ(store->advance_generation(run, summary, ga).get().value(), 1);
    }
    start_states.push_back(ga.save_state());
  }
  std::int64_t sql_int(const std::string& sql) {
    auto db = std::move(SqliteDb::open(path, false, Durability::full, true)).value();
    auto st = std::move(db.prepare(sql)).value();
    EXPECT_TRUE(st.step().value());
    return st.column_int64(0);
  }
  std::string q(const std::string& sql) {
    std::string out = sql;
    for (auto at = out.find("RUN"); at != std::string::npos; at = out.find("RUN")) out.replace(at, 3, std::to_string(run));
    return out;
  }
};

TEST(StoreRewind, EveryGenerationKeepsItsStartStateAndTheRunItsFraction) {
  Fixture f;
  auto reader = std::move(StoreReader::open(f.path)).value();
  for (int g = 0; g <= 2; ++g) {
    auto state = reader->generation_state(f.run, g).value();
    ASSERT_TRUE(state.has_value()) << "generation " << g;
    EXPECT_TRUE(*state == f.start_states[static_cast<std::size_t>(g)]) << "generation " << g;
  }
  EXPECT_FALSE(reader->generation_state(f.run, 3).value().has_value());
  EXPECT_EQ(reader->run_info(f.run).value().spot_check_fraction, 0.25);
  const auto results = reader->generation_results(f.run, 1).value();
  ASSERT_EQ(results.size(), 5u);  // the elite is carried, not evaluated
  for (const StoredResult& r : results) EXPECT_FALSE(r.verified);
}

TEST(StoreRewind, FirstUncheckedGenerationCountsFromTheLastPassedCheck) {
  Fixture f;
  auto reader = std::move(StoreReader::open(f.path)).value();
  EXPECT_EQ(reader->first_unchecked_generation(f.run, f.liar).value(), std::optional<int>(0));
  // A passed check in generation 1: generation 0's results are trusted.
  auto odd = f.sql_int(f.q("SELECT min(idx) FROM individuals WHERE run = RUN AND generation = 1 AND evaluated_by = " +
                           std::to_string(f.liar)));
  ASSERT_EQ(f.store->mark_verified(f.run, 1, static_cast<int>(odd), f.honest).get().value(), 1);
  EXPECT_EQ(reader->first_unchecked_generation(f.run, f.liar).value(), std::optional<int>(1));
  // Nothing of a client that never evaluated.
  const auto other = f.store->register_client("other", "fp").get().value();
  EXPECT_EQ(reader->first_unchecked_generation(f.run, other).value(), std::nullopt);
}

TEST(StoreRewind, RewindTakesBackLaterGenerationsAndTheLiarsResults) {
  Fixture f;
  const std::int64_t lease = (f.run << 40) | 7;
  ASSERT_TRUE(f.store->record_lease({lease, f.run, f.honest, 2, {0, 1}, 1000}).get().ok());
  const auto discarded = f.store->rewind_run(f.run, 0, f.liar, f.start_states[0]).get();
  ASSERT_TRUE(discarded.ok()) << to_string(discarded.errors());
  EXPECT_EQ(discarded.value(), 3);  // indices 1, 3, 5 of generation 0
  EXPECT_EQ(f.sql_int(f.q("SELECT generation FROM runs WHERE id = RUN")), 0);
  EXPECT_EQ(f.sql_int(f.q("SELECT count(*) FROM individuals WHERE run = RUN AND generation > 0")), 0);
  EXPECT_EQ(f.sql_int(f.q("SELECT count(*) FROM generations WHERE run = RUN")), 1);
  EXPECT_EQ(f.sql_int(f.q("SELECT count(*) FROM generations WHERE run = RUN AND completed_ms IS NOT NULL")), 0);
  EXPECT_EQ(f.sql_int(f.q("SELECT count(*) FROM generation_states WHERE run = RUN")), 1);
  EXPECT_EQ(f.sql_int(f.q("SELECT count(*) FROM individuals WHERE run = RUN AND status = 'pending'")), 3);
  EXPECT_EQ(f.sql_int(f.q("SELECT count(*) FROM individuals WHERE run = RUN AND evaluated_by = " + std::to_string(f.liar))), 0);
  EXPECT_EQ(f.sql_int("SELECT count(*) FROM leases WHERE state = 'outstanding'"), 0);
  auto status = f.store->run_status(f.run).value();
  EXPECT_EQ(status.evaluations, 3);
  // The best is recomputed from what is left: an honest (even) index.
  auto best = f.store->best_genome(f.run).value();
  ASSERT_TRUE(best.has_value());
  EXPECT_EQ(best->generation, 0);
  EXPECT_EQ(best->index % 2, 0);
  // A restarted server resumes at generation 0 with the honest results.
  auto point = f.store->resume_point(f.run).value();
  EXPECT_EQ(point.generation, 0);
  EXPECT_TRUE(point.optimiser_state == f.start_states[0]);
  ASSERT_EQ(point.results.size(), 3u);
  for (const auto& [index, fitness] : point.results) EXPECT_EQ(index % 2, 0);
  EXPECT_TRUE(resume_optimizer(point).ok());
  // The run can advance again from there.
  auto o = std::move(resume_optimizer(point)).value();
  const auto fn = opt::SyntheticObjective::by_name("sphere").value();
  std::vector<EvaluationResult> batch;
  for (int i : o->pending()) {
    const double fitness = fn.fitness(o->ask()[static_cast<std::size_t>(i)].genes);
    (void)o->tell(i, fitness);
    batch.push_back({f.run, 0, i, fitness, {}, f.honest});
  }
  EXPECT_EQ(f.store->record_results(batch).get().value(), 3);
  const auto summary = *o->summary();
  ASSERT_TRUE(o->advance().ok());
  EXPECT_EQ(f.store->advance_generation(f.run, summary, *o).get().value(), 1);
}

TEST(StoreRewind, RewindWithinTheCurrentGenerationKeepsItsLeasesAndRefusesTheFuture) {
  Fixture f;
  const std::int64_t lease = (f.run << 40) | 7;
  ASSERT_TRUE(f.store->record_lease({lease, f.run, f.honest, 2, {0, 1}, 1000}).get().ok());
  std::vector<EvaluationResult> batch{{f.run, 2, 1, -3.0, {}, f.liar}, {f.run, 2, 2, -4.0, {}, f.honest}};
  ASSERT_EQ(f.store->record_results(batch).get().value(), 2);
  EXPECT_EQ(f.store->rewind_run(f.run, 2, f.liar, f.start_states[2]).get().value(), 1);
  EXPECT_EQ(f.sql_int(f.q("SELECT generation FROM runs WHERE id = RUN")), 2);
  EXPECT_EQ(f.sql_int(f.q("SELECT count(*) FROM generations WHERE run = RUN")), 3);
  EXPECT_EQ(f.sql_int("SELECT count(*) FROM leases WHERE state = 'outstanding'"), 1);
  EXPECT_FALSE(f.store->rewind_run(f.run, 3, f.liar, f.start_states[2]).get().ok());
}

}  // namespace
}  // namespace strider::store
