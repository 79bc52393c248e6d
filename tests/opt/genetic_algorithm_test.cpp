#include "server/opt/genetic_algorithm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

#include "common/objective/synthetic_objective.hpp"
#include "tests/opt/optimizer_checks.hpp"

namespace strider::opt {
namespace {

using namespace testing;  // strider::opt::testing

GaParams small_params(int population_size = 60) {
  GaParams p;
  p.population_size = population_size;
  p.max_generations = 40;
  p.elite_count = 2;
  p.stall_generations = 0;
  return p;
}

GeneticAlgorithm make(const GaParams& p, std::uint64_t seed) {
  auto ga = GeneticAlgorithm::create(p, synthetic_genome_bounds(), seed);
  EXPECT_TRUE(ga.ok()) << to_string(ga.errors());
  return std::move(ga).value();
}

const SyntheticObjective& sphere() {
  static const SyntheticObjective s = SyntheticObjective::by_name("sphere").value();
  return s;
}

TEST(GeneticAlgorithm, InitialPopulationInsideBounds) {
  auto ga = make(small_params(), 1);
  ASSERT_EQ(ga.ask().size(), 60u);
  expect_unevaluated_within(ga, synthetic_genome_bounds());
  EXPECT_EQ(ga.pending().size(), 60u);
}

TEST(GeneticAlgorithm, EveryGenerationStaysInBounds) {
  GaParams p = small_params();
  p.mutation_probability = 0.5;
  p.mutation_sigma_fraction = 2.0;  // steps far beyond the box
  for (BoundaryMode mode : {BoundaryMode::reflect, BoundaryMode::clamp}) {
    for (CrossoverKind cx : {CrossoverKind::uniform, CrossoverKind::blend}) {
      p.boundary = mode;
      p.crossover = cx;
      auto ga = make(p, 2);
      for (int g = 0; g < 5; ++g) {
        evaluate(ga, sphere());
        ASSERT_TRUE(ga.advance().ok());
        ASSERT_NO_FATAL_FAILURE(assert_within(ga, synthetic_genome_bounds()));
      }
    }
  }
}

TEST(GeneticAlgorithm, ElitesAreCopiedUnchangedWithTheirFitness) {
  auto ga = make(small_params(), 3);
  evaluate(ga, sphere());
  std::vector<std::pair<double, int>> ranked;
  for (const auto& c : ga.ask()) ranked.emplace_back(*c.fitness, c.index);
  std::sort(ranked.begin(), ranked.end(), [](auto a, auto b) { return a.first > b.first; });
  const auto first = ga.ask()[static_cast<std::size_t>(ranked[0].second)];
  const auto second = ga.ask()[static_cast<std::size_t>(ranked[1].second)];
  ASSERT_TRUE(ga.advance().ok());
  EXPECT_EQ(ga.generation(), 1);
  EXPECT_EQ(ga.ask()[0].genes, first.genes);
  EXPECT_EQ(ga.ask()[0].fitness, first.fitness);
  EXPECT_EQ(ga.ask()[1].genes, second.genes);
  EXPECT_FALSE(ga.ask()[2].fitness);
  // Elites need no evaluation.
  EXPECT_EQ(ga.pending().size(), 58u);
  EXPECT_EQ(ga.pending().front(), 2);
}

TEST(GeneticAlgorithm, BestNeverGetsWorse) {
  auto ga = make(small_params(), 4);
  double last = -std::numeric_limits<double>::infinity();
  for (int g = 0; g < 20; ++g) {
    evaluate(ga, sphere());
    ASSERT_TRUE(ga.best());
    EXPECT_GE(ga.best()->fitness, last);
    EXPECT_EQ(ga.summary()->best_fitness, ga.best()->fitness);  // elitism keeps it in the population
    last = ga.best()->fitness;
    ASSERT_TRUE(ga.advance().ok());
  }
}

TEST(GeneticAlgorithm, SphereConverges) {
  GaParams p = small_params(100);
  p.max_generations = 150;
  auto ga = make(p, 5);
  evaluate(ga, sphere());
  const double initial = ga.best()->fitness;
  run_generations(ga, 150, sphere());
  EXPECT_TRUE(ga.done());
  EXPECT_EQ(ga.generation(), 149);
  EXPECT_LT(initial, -2.0);
  EXPECT_GT(ga.best()->fitness, -0.05);
}

TEST(GeneticAlgorithm, SameSeedSameRunDifferentSeedDifferentRun) {
  auto a = make(small_params(), 42), b = make(small_params(), 42), c = make(small_params(), 43);
  run_generations(a, 15, sphere());
  run_generations(b, 15, sphere());
  run_generations(c, 15, sphere());
  EXPECT_EQ(a.best()->fitness, b.best()->fitness);
  EXPECT_EQ(a.best()->genes, b.best()->genes);
  EXPECT_EQ(a.save_state(), b.save_state());
  EXPECT_NE(a.best()->fitness, c.best()->fitness);
}

TEST(GeneticAlgorithm, TellOrderDoesNotMatter) {
  GaParams p = small_params();
  auto forward = make(p, 7), backward = make(p, 7), shuffled = make(p, 7);
  for (int g = 0; g < 6; ++g) {
    const auto orders = tell_orders(forward.pending().size(), static_cast<std::uint64_t>(100 + g));
    evaluate(forward, sphere());
    evaluate(backward, sphere(), orders.reversed);
    evaluate(shuffled, sphere(), orders.shuffled);
    ASSERT_TRUE(forward.advance().ok());
    ASSERT_TRUE(backward.advance().ok());
    ASSERT_TRUE(shuffled.advance().ok());
    ASSERT_EQ(forward.save_state(), backward.save_state()) << "generation " << g;
    ASSERT_EQ(forward.save_state(), shuffled.save_state()) << "generation " << g;
  }
}

TEST(GeneticAlgorithm, TiedFitnessGivesTheSameBestWhateverTheOrder) {
  GaParams p = small_params();
  auto a = make(p, 8), b = make(p, 8);
  expect_a_tie_keeps_the_first(a, b, 60);
}

TEST(GeneticAlgorithm, SaveRestoreMidGenerationContinuesBitIdentically) {
  GaParams p = small_params();
  p.crossover = CrossoverKind::blend;  // uses uniform draws and a cached normal
  auto reference = make(p, 9);
  auto interrupted = make(p, 9);
  run_generations(reference, 3, sphere());
  run_generations(interrupted, 3, sphere());
  // Tell half of generation 3, save, restore into a fresh object, finish.
  const auto todo = interrupted.pending();
  for (std::size_t k = 0; k < todo.size() / 2; ++k)
    ASSERT_TRUE(interrupted.tell(todo[k], sphere().fitness(interrupted.ask()[static_cast<std::size_t>(todo[k])].genes)).ok());
  const auto bytes = interrupted.save_state();
  auto restored = Optimizer::restore(bytes);
  ASSERT_TRUE(restored.ok()) << to_string(restored.errors());
  std::unique_ptr<Optimizer> resumed = std::move(restored).value();
  EXPECT_EQ(resumed->kind(), "ga");
  EXPECT_EQ(resumed->save_state(), bytes);
  EXPECT_EQ(resumed->pending().size(), todo.size() - todo.size() / 2);
  run_generations(*resumed, 10, sphere());
  run_generations(reference, 10, sphere());
  EXPECT_EQ(resumed->save_state(), reference.save_state());
  EXPECT_EQ(resumed->best()->genes, reference.best()->genes);
  EXPECT_EQ(resumed->evaluations(), reference.evaluations());
}

TEST(GeneticAlgorithm, RngSpareNormalIsPartOfTheState) {
  // Save where the Rng holds a cached normal deviate; dropping it from the
  // saved bytes must change the continuation, keeping it must not.
  GaParams p = small_params();
  p.mutation_probability = 0.5;  // odd or even number of normals per generation
  auto ga = make(p, 10);
  const std::size_t spare_flag =
      8 + 4 + 2 + 4 + 4 + p.to_text().size() + 8 + 4 + 61 * 16 + 32;  // layout in genetic_algorithm.cpp
  std::vector<std::uint8_t> bytes;
  for (int g = 0; g < 20; ++g) {
    run_generations(ga, 1, sphere());
    bytes = ga.save_state();
    if (bytes[spare_flag] == 1) break;
  }
  ASSERT_EQ(bytes[spare_flag], 1);
  auto kept = GeneticAlgorithm::restore(bytes);
  auto lost_bytes = bytes;
  lost_bytes[spare_flag] = 0;
  auto lost = GeneticAlgorithm::restore(lost_bytes);
  ASSERT_TRUE(kept.ok() && lost.ok());
  run_generations(ga, 3, sphere());
  run_generations(kept.value(), 3, sphere());
  run_generations(lost.value(), 3, sphere());
  EXPECT_EQ(ga.save_state(), kept.value().save_state());
  EXPECT_NE(ga.save_state(), lost.value().save_state());
}

TEST(GeneticAlgorithm, NonFiniteFitnessIsRejected) {
  auto ga = make(small_params(), 11);
  auto r = ga.tell(3, std::numeric_limits<double>::quiet_NaN());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(to_string(r.errors()),
            "ga: generation 0 individual 3: fitness nan is not finite; score a failed evaluation with a finite penalty\n");
  r = ga.tell(4, -std::numeric_limits<double>::infinity());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors()[0].message, "fitness -inf is not finite; score a failed evaluation with a finite penalty");
  EXPECT_EQ(ga.pending().size(), 60u);
  EXPECT_EQ(ga.evaluations(), 0);
}

TEST(GeneticAlgorithm, DuplicatesAndBadIndicesAreHandled) {
  auto ga = make(small_params(), 12);
  ASSERT_EQ(ga.ask().size(), 60u);
  expect_duplicates_and_bad_indices_handled(ga, "ga");
}

TEST(GeneticAlgorithm, StopsEarlyWhenStalled) {
  GaParams p = small_params();
  p.max_generations = 1000;
  p.stall_generations = 5;
  p.stall_fraction = 0.01;
  auto ga = make(p, 13);
  int g = 0;
  for (; g < 1000 && !ga.done(); ++g) {
    for (int i : ga.pending()) ASSERT_TRUE(ga.tell(i, 1.0).ok());  // flat objective: never improves
    if (!ga.done()) {
      ASSERT_TRUE(ga.advance().ok());
    }
  }
  EXPECT_TRUE(ga.done());
  EXPECT_EQ(ga.generation(), 5);  // history has 6 entries: 5 generations without gain
  auto adv = ga.advance();
  ASSERT_FALSE(adv.ok());
  EXPECT_EQ(adv.errors()[0].message, "the run is done");
}

TEST(GeneticAlgorithm, InitialGenomesSeedThePopulation) {
  const auto target = sphere().optimum_genes();
  auto ga = GeneticAlgorithm::create(small_params(), synthetic_genome_bounds(), 14, {target});
  ASSERT_TRUE(ga.ok());
  EXPECT_EQ(ga->ask()[0].genes, target);
  expect_bad_initial_genomes_refused("ga", [](const auto& initial) {
    return GeneticAlgorithm::create(small_params(), synthetic_genome_bounds(), 14, initial);
  });
}

TEST(GeneticAlgorithm, BadBoundsAreRejected) {
  expect_bad_bounds_refused("ga", [](const auto& bounds) { return GeneticAlgorithm::create(small_params(), bounds, 1); });
}

TEST(GeneticAlgorithm, CorruptStateIsDiagnosedNotTrusted) {
  GaParams p = small_params(4);
  p.elite_count = 1;
  auto ga = make(p, 15);
  evaluate(ga, sphere());
  const auto bytes = ga.save_state();
  // Every truncation fails cleanly.
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    auto r = Optimizer::restore(std::span(bytes.data(), n));
    ASSERT_FALSE(r.ok()) << n;
  }
  auto extra = bytes;
  extra.push_back(0);
  auto r = GeneticAlgorithm::restore(extra);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors()[0].message, "1 unexpected bytes after the state");
  auto wrong_tag = bytes;
  wrong_tag[12] = 'x';
  auto o = Optimizer::restore(wrong_tag);
  ASSERT_FALSE(o.ok());
  EXPECT_EQ(o.errors()[0].str(), "optimiser state: unknown optimiser type 'xa'");
  // Each part is validated, not only its length (layout: genetic_algorithm.cpp).
  const std::size_t n = synthetic_genome_bounds().size();
  const std::size_t spare_flag = 8 + 4 + 2 + 4 + 4 + p.to_text().size() + 8 + 4 + 16 * n + 32;
  const std::size_t first_told = spare_flag + 1 + 8 + 4 + 4 + 8 * n;
  for (const auto& [offset, value, message] : std::initializer_list<std::tuple<std::size_t, std::uint8_t, std::string>>{
           {spare_flag, 2, "invalid cached normal deviate"},
           {first_told, 2, "individual 0 has an invalid told flag"},
       }) {
    auto bad = bytes;
    bad[offset] = value;
    auto b = GeneticAlgorithm::restore(bad);
    ASSERT_FALSE(b.ok()) << message;
    EXPECT_EQ(b.errors()[0].message, message);
  }
}

}  // namespace
}  // namespace strider::opt
