#include "server/opt/ga_params.hpp"

#include <gtest/gtest.h>

#include "tests/support/result_value.hpp"

namespace strider::opt {
namespace {

TEST(GaParams, DefaultsFollowTheMethod) {
  GaParams p;
  EXPECT_EQ(p.population_size, 1000);
  EXPECT_EQ(p.max_generations, 1000);
  EXPECT_TRUE(p.validate().empty());
}

TEST(GaParams, TextRoundTripIsExact) {
  GaParams p;
  p.population_size = 37;
  p.crossover = CrossoverKind::blend;
  p.boundary = BoundaryMode::clamp;
  p.mutation_sigma_fraction = 0.1 + 1e-17 * 3;  // needs all 17 digits
  p.stall_fraction = 1.0 / 3.0;
  auto back = GaParams::from_text(p.to_text());
  ASSERT_TRUE(back.ok()) << to_string(back.errors());
  EXPECT_EQ(back.value(), p);
}

TEST(GaParams, MissingKeysTakeDefaultsAndCommentsAreIgnored) {
  auto p = GaParams::from_text("# tuned\npopulation_size = 50  # small\n\n");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->population_size, 50);
  EXPECT_EQ(p->elite_count, 2);
}

TEST(GaParams, ParseErrorsNameLineAndKey) {
  const auto p = GaParams::from_text(
      "population_size = 10\nbogus = 1\npopulation_size = 11\ncrossover = sbx\nnot a pair\n", "run 3");
  EXPECT_EQ(strider::testing::all_errors(p),
            "run 3:2: attribute 'bogus': unknown key\n"
            "run 3:3: attribute 'population_size': given twice\n"
            "run 3:4: attribute 'crossover': invalid value 'sbx'\n"
            "run 3:5: expected 'key = value', got 'not a pair'\n");
}

TEST(GaParams, ValidationNamesEveryBadKey) {
  GaParams p;
  p.population_size = 4;
  p.elite_count = 4;
  p.mutation_probability = 1.5;
  p.mutation_sigma_fraction = 0.0;
  EXPECT_EQ(to_string(p.validate()),
            "ga params: attribute 'elite_count': must be in [0, population_size), got 4\n"
            "ga params: attribute 'mutation_probability': must be in [0, 1], got 1.5\n"
            "ga params: attribute 'mutation_sigma_fraction': must be finite and > 0, got 0\n");
  auto parsed = GaParams::from_text("population_size = 1\n");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.errors()[0].message, "must be at least 2, got 1");
}

TEST(GaParams, NonFiniteNumbersAreRejected) {
  EXPECT_EQ(strider::testing::first_error(GaParams::from_text("stall_fraction = nan\n")),
            "ga params:1: attribute 'stall_fraction': invalid value 'nan'");
}

}  // namespace
}  // namespace strider::opt
