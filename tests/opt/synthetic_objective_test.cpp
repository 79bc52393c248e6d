#include "common/objective/synthetic_objective.hpp"

#include <gtest/gtest.h>

#include "tests/support/result_value.hpp"

namespace strider::opt {
namespace {

TEST(SyntheticObjective, BoundsMatchTheGenomeLayout) {
  const auto b = synthetic_genome_bounds();
  ASSERT_EQ(b.size(), 61u);
  EXPECT_EQ(b[0].lo, 0.4);
  EXPECT_EQ(b[0].hi, 0.8);
  for (std::size_t i = 1; i < 61; ++i) {
    EXPECT_EQ(b[i].lo, 0.0);
    EXPECT_EQ(b[i].hi, 1.0);
  }
}

TEST(SyntheticObjective, OptimumIsWhereItSaysAndIsTheMaximum) {
  for (auto name : SyntheticObjective::names()) {
    auto f = SyntheticObjective::by_name(name);
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f->name(), name);
    const auto best = f->optimum_genes();
    EXPECT_NEAR(f->fitness(best), f->optimum_fitness(), 1e-12) << name;
    auto nudged = best;
    nudged[10] += 0.05;
    EXPECT_LT(f->fitness(nudged), f->fitness(best)) << name;
    const std::vector<double> middle = [] {
      std::vector<double> m(61, 0.5);
      m[0] = 0.6;
      return m;
    }();
    EXPECT_LT(f->fitness(middle), f->optimum_fitness()) << name;
  }
}

TEST(SyntheticObjective, WalkerHasADeceptiveFallingOptimum) {
  auto f = SyntheticObjective::by_name("walker").value();
  const auto bounds = synthetic_genome_bounds();
  const auto best = f.optimum_genes();
  std::vector<double> fall(61);
  for (std::size_t i = 0; i < 61; ++i) {
    const double u = (best[i] - bounds[i].lo) / bounds[i].range();
    fall[i] = bounds[i].lo + (1.0 - u) * bounds[i].range();
  }
  EXPECT_DOUBLE_EQ(f.fitness(fall), 3.0);  // "falls forward 3 m"
  EXPECT_EQ(f.fitness(best), 20.0);
}

TEST(SyntheticObjective, UnknownNameListsTheKnownOnes) {
  EXPECT_EQ(strider::testing::first_error(SyntheticObjective::by_name("ackley")),
            "objective: unknown synthetic objective 'ackley' (known: sphere, rastrigin, walker)");
}

}  // namespace
}  // namespace strider::opt
