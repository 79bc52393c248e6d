#include "server/opt/optimizer_factory.hpp"

#include <gtest/gtest.h>

#include "common/objective/synthetic_objective.hpp"
#include "server/opt/cmaes.hpp"
#include "server/opt/genetic_algorithm.hpp"

namespace strider::opt {
namespace {

TEST(OptimizerFactory, CreatesEachKindWithItsParameters) {
  ASSERT_EQ(optimizer_kinds().size(), 2u);
  EXPECT_EQ(optimizer_kinds()[0], "ga");
  EXPECT_EQ(optimizer_kinds()[1], "cmaes");
  auto ga = create_optimizer("ga", "population_size = 12\n", synthetic_genome_bounds(), 3);
  ASSERT_TRUE(ga.ok()) << to_string(ga.errors());
  EXPECT_EQ(ga.value()->kind(), "ga");
  EXPECT_EQ(ga.value()->ask().size(), 12u);
  GaParams gp;
  gp.population_size = 12;
  EXPECT_EQ(ga.value()->save_state(), GeneticAlgorithm::create(gp, synthetic_genome_bounds(), 3).value().save_state());

  auto es = create_optimizer("cmaes", "", synthetic_genome_bounds(), 3);
  ASSERT_TRUE(es.ok()) << to_string(es.errors());
  EXPECT_EQ(es.value()->kind(), "cmaes");
  EXPECT_EQ(es.value()->ask().size(), 16u);  // the default for 61 genes
  EXPECT_EQ(es.value()->save_state(), Cmaes::create(CmaesParams{}, synthetic_genome_bounds(), 3).value().save_state());

  const auto start = SyntheticObjective::by_name("sphere").value().optimum_genes();
  auto seeded = create_optimizer("cmaes", "sigma0_fraction = 0.1\n", synthetic_genome_bounds(), 3, {start});
  ASSERT_TRUE(seeded.ok());
  EXPECT_EQ(seeded.value()->ask()[0].genes, start);
}

TEST(OptimizerFactory, UnknownKindAndBadTextAreDiagnosed) {
  auto none = create_optimizer("pso", "", synthetic_genome_bounds(), 1);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.errors()[0].str(), "optimiser: unknown optimiser 'pso' (known: ga, cmaes)");
  auto bad = create_optimizer("cmaes", "elite_count = 2\n", synthetic_genome_bounds(), 1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.errors()[0].str(), "cmaes params:1: attribute 'elite_count': unknown key");
  auto invalid = create_optimizer("ga", "population_size = 1\n", synthetic_genome_bounds(), 1);
  ASSERT_FALSE(invalid.ok());
  EXPECT_EQ(invalid.errors()[0].str(), "ga params: attribute 'population_size': must be at least 2, got 1");
  auto bounds = create_optimizer("cmaes", "", {}, 1);
  ASSERT_FALSE(bounds.ok());
  EXPECT_EQ(bounds.errors()[0].str(), "cmaes: bounds: at least one gene is needed");
}

}  // namespace
}  // namespace strider::opt
