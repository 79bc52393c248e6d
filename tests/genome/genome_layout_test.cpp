#include "common/genome/genome_layout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/genome/test_model.hpp"

namespace strider::genome {
namespace {

Genome valid() {
  Genome g(61, 0.5);
  g[0] = 0.6;
  return g;
}

TEST(GenomeLayout, CountAndNames) {
  const GenomeLayout layout(testing::genome_test_model());
  EXPECT_EQ(layout.gene_count(), 61u);
  EXPECT_EQ(layout.describe(0), "cycle time");
  EXPECT_EQ(layout.describe(1), "hip_extensor_left level 0");
  EXPECT_EQ(layout.describe(12), "knee_extensor_left level 1");
  EXPECT_EQ(layout.describe(60), "ankle_flexor_right level 4");
  EXPECT_EQ(GenomeLayout::level_gene(3, 2), 18u);
  EXPECT_DOUBLE_EQ(layout.bounds(0).lo, 0.4);
  EXPECT_DOUBLE_EQ(layout.bounds(0).hi, 0.8);
  EXPECT_DOUBLE_EQ(layout.bounds(33).hi, 1.0);
}

TEST(GenomeLayout, AcceptsValid) {
  const GenomeLayout layout(testing::genome_test_model());
  EXPECT_TRUE(layout.check(valid(), "g.txt").empty());
}

TEST(GenomeLayout, RejectsWrongLength) {
  const GenomeLayout layout(testing::genome_test_model());
  const Diagnostics d = layout.check(Genome(60, 0.5), "g.txt");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].str(),
            "g.txt: genome has 60 genes; the model needs 61 (1 cycle time + 5 levels x 12 muscles)");
}

TEST(GenomeLayout, NamesEveryBadGene) {
  const GenomeLayout layout(testing::genome_test_model());
  Genome g = valid();
  g[12] = 1.3;
  g[0] = 0.3;
  g[5] = std::numeric_limits<double>::quiet_NaN();
  g[60] = -std::numeric_limits<double>::infinity();
  g[2] = -0.25;
  const Diagnostics d = layout.check(g, "g.txt");
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[0].message, "gene 0 (cycle time) = 0.3 is below the bound 0.4");
  EXPECT_EQ(d[1].message, "gene 2 (hip_extensor_left level 1) = -0.25 is below the bound 0");
  EXPECT_EQ(d[2].message, "gene 5 (hip_extensor_left level 4) = nan is not a finite number");
  EXPECT_EQ(d[3].message, "gene 12 (knee_extensor_left level 1) = 1.3 is above the bound 1");
  EXPECT_EQ(d[4].message, "gene 60 (ankle_flexor_right level 4) = -inf is not a finite number");
}

}  // namespace
}  // namespace strider::genome
