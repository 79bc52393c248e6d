#include "common/genome/controller.hpp"

#include <gtest/gtest.h>

#include "tests/genome/test_model.hpp"

namespace strider::genome {
namespace {

// Gene value encodes muscle and level so every lookup is checkable.
Genome coded() {
  Genome g(61);
  g[0] = 0.5;
  for (std::size_t m = 0; m < 12; ++m)
    for (std::size_t k = 0; k < 5; ++k)
      g[GenomeLayout::level_gene(m, k)] = (static_cast<double>(m) * 5 + static_cast<double>(k)) / 100.0;
  return g;
}

TEST(Controller, OwnLevelsThenMirrorLevels) {
  const CompiledModel model = testing::genome_test_model();
  const Controller c(model, coded());
  for (std::size_t m = 0; m < 12; ++m) {
    const std::size_t mirror = (m + 6) % 12;
    for (std::size_t k = 0; k < 5; ++k) {
      EXPECT_DOUBLE_EQ(c.excitation(m, k), (m * 5.0 + k) / 100.0) << m << " " << k;
      EXPECT_DOUBLE_EQ(c.excitation(m, k + 5), (mirror * 5.0 + k) / 100.0) << m << " " << k;
    }
  }
}

TEST(Controller, PiecewiseConstantPeriods) {
  const CompiledModel model = testing::genome_test_model();
  const Controller c(model, coded());  // cycle 0.5 s: periods of 0.05 s
  EXPECT_EQ(c.period(0.0), 0u);
  EXPECT_EQ(c.period(0.049), 0u);
  EXPECT_EQ(c.period(0.051), 1u);
  EXPECT_EQ(c.period(0.2499), 4u);
  EXPECT_EQ(c.period(0.25), 5u);  // the swap happens exactly at half a cycle
  EXPECT_EQ(c.period(0.4999), 9u);
  EXPECT_EQ(c.period(0.5), 0u);   // next cycle
  EXPECT_EQ(c.period(0.76), 5u);
  // hip_extensor_left (muscle 0) just before and after the half cycle.
  EXPECT_DOUBLE_EQ(c.excitation_at(0, 0.24), 0.04);         // own level 4
  EXPECT_DOUBLE_EQ(c.excitation_at(0, 0.26), 30 / 100.0);   // hip_extensor_right level 0
  EXPECT_DOUBLE_EQ(c.excitation_at(6, 0.26), 0.0);          // hip_extensor_left level 0
  // Constant within a period.
  EXPECT_EQ(c.excitation_at(2, 0.101), c.excitation_at(2, 0.149));
}

}  // namespace
}  // namespace strider::genome
