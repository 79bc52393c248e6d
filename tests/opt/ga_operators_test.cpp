#include "server/opt/ga_operators.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace strider::opt {
namespace {

TEST(ApplyBoundary, ClampAndReflect) {
  const GeneBound b{0.4, 0.8};
  EXPECT_EQ(apply_boundary(0.5, b, BoundaryMode::reflect), 0.5);
  EXPECT_EQ(apply_boundary(0.9, b, BoundaryMode::clamp), 0.8);
  EXPECT_EQ(apply_boundary(0.1, b, BoundaryMode::clamp), 0.4);
  EXPECT_NEAR(apply_boundary(0.9, b, BoundaryMode::reflect), 0.7, 1e-15);
  EXPECT_NEAR(apply_boundary(0.3, b, BoundaryMode::reflect), 0.5, 1e-15);
  // More than one range outside: folds twice.
  EXPECT_NEAR(apply_boundary(1.3, b, BoundaryMode::reflect), 0.5, 1e-15);
  EXPECT_NEAR(apply_boundary(-0.1, b, BoundaryMode::reflect), 0.7, 1e-15);
}

TEST(GaussianMutate, StaysInBoundsForHugeSteps) {
  Rng rng(1);
  const std::vector<GeneBound> bounds = {{0.4, 0.8}, {0.0, 1.0}, {-2.0, 3.0}};
  for (BoundaryMode mode : {BoundaryMode::reflect, BoundaryMode::clamp}) {
    std::vector<double> g = {0.6, 0.5, 0.0};
    for (int i = 0; i < 20000; ++i) {
      EXPECT_EQ(gaussian_mutate(g, bounds, 1.0, 3.0, mode, rng), 3);
      for (std::size_t k = 0; k < g.size(); ++k) {
        ASSERT_GE(g[k], bounds[k].lo);
        ASSERT_LE(g[k], bounds[k].hi);
      }
    }
  }
}

TEST(GaussianMutate, SigmaIsAFractionOfTheRange) {
  Rng rng(7);
  const std::vector<GeneBound> bounds = {{-1000.0, 1000.0}};  // wide: boundary never reached
  const double sigma = 0.01 * 2000.0;
  double sum = 0.0, sum2 = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    std::vector<double> g = {0.0};
    gaussian_mutate(g, bounds, 1.0, 0.01, BoundaryMode::reflect, rng);
    sum += g[0];
    sum2 += g[0] * g[0];
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.02 * sigma);
  EXPECT_NEAR(sd, sigma, 0.02 * sigma);
}

TEST(GaussianMutate, ProbabilityIsPerGene) {
  Rng rng(3);
  const std::vector<GeneBound> bounds(100, GeneBound{0.0, 1.0});
  int changed = 0;
  for (int i = 0; i < 1000; ++i) {
    std::vector<double> g(100, 0.5);
    changed += gaussian_mutate(g, bounds, 0.05, 0.1, BoundaryMode::reflect, rng);
  }
  EXPECT_NEAR(changed / 100000.0, 0.05, 0.005);
  std::vector<double> g(100, 0.5);
  EXPECT_EQ(gaussian_mutate(g, bounds, 0.0, 0.1, BoundaryMode::reflect, rng), 0);
  EXPECT_EQ(g, std::vector<double>(100, 0.5));
}

TEST(TournamentSelect, LargerTournamentsPickFitterIndividuals) {
  std::vector<double> fitness(100);
  for (int i = 0; i < 100; ++i) fitness[static_cast<std::size_t>(i)] = i;  // index == rank
  auto mean_pick = [&](int size) {
    Rng rng(11);
    double sum = 0.0;
    for (int i = 0; i < 20000; ++i) sum += static_cast<double>(tournament_select(fitness, size, rng));
    return sum / 20000.0;
  };
  const double m1 = mean_pick(1), m2 = mean_pick(2), m5 = mean_pick(5);
  // Expected index of the max of k uniform draws over 0..99 is about 99 k/(k+1).
  EXPECT_NEAR(m1, 49.5, 1.5);
  EXPECT_NEAR(m2, 66.0, 1.5);
  EXPECT_NEAR(m5, 82.5, 1.5);
}

TEST(TournamentSelect, TiesGoToTheLowerIndex) {
  const std::vector<double> fitness(10, 1.0);
  Rng rng(5);
  // With all equal, a tournament of many always ends on the smallest index drawn.
  Rng twin(5);
  for (int i = 0; i < 100; ++i) {
    std::size_t lowest = 99;
    for (int k = 0; k < 4; ++k) lowest = std::min<std::size_t>(lowest, twin.below(10));
    EXPECT_EQ(tournament_select(fitness, 4, rng), lowest);
  }
}

TEST(Crossover, UniformKeepsEachPositionsGenes) {
  Rng rng(9);
  std::vector<double> a(61), b(61);
  for (int i = 0; i < 61; ++i) {
    a[static_cast<std::size_t>(i)] = i;
    b[static_cast<std::size_t>(i)] = 100 + i;
  }
  uniform_crossover(a, b, rng);
  int swapped = 0;
  for (int i = 0; i < 61; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_EQ(std::min(a[k], b[k]), i);
    EXPECT_EQ(std::max(a[k], b[k]), 100 + i);
    swapped += a[k] != i;
  }
  EXPECT_GT(swapped, 10);
  EXPECT_LT(swapped, 51);
}

TEST(Crossover, BlendStaysInBounds) {
  Rng rng(13);
  const std::vector<GeneBound> bounds(3, GeneBound{0.0, 1.0});
  for (int i = 0; i < 10000; ++i) {
    std::vector<double> a = {0.0, 1.0, 0.5}, b = {1.0, 0.9, 0.5};
    blend_crossover(a, b, 0.5, bounds, BoundaryMode::reflect, rng);
    for (std::size_t k = 0; k < 3; ++k) {
      ASSERT_GE(std::min(a[k], b[k]), 0.0);
      ASSERT_LE(std::max(a[k], b[k]), 1.0);
    }
    EXPECT_EQ(a[2], 0.5);  // identical parents: nothing to blend
  }
}

}  // namespace
}  // namespace strider::opt
