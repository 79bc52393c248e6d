#include "server/opt/cmaes_params.hpp"

#include <gtest/gtest.h>

#include "tests/support/result_value.hpp"

namespace strider::opt {
namespace {

TEST(CmaesParams, DefaultsAndTheDefaultPopulation) {
  CmaesParams p;
  EXPECT_EQ(p.population_size, 0);
  EXPECT_EQ(p.max_generations, 1000);
  EXPECT_EQ(p.sigma0_fraction, 0.3);
  EXPECT_EQ(p.max_restarts, 9);
  EXPECT_EQ(p.boundary, BoundaryMode::reflect);
  EXPECT_TRUE(p.validate().empty());
  // 4 + floor(3 ln n): 61 genes -> 16, 10 -> 10, 2 -> 6.
  EXPECT_EQ(p.initial_population(61), 16);
  EXPECT_EQ(p.initial_population(10), 10);
  EXPECT_EQ(p.initial_population(2), 6);
  EXPECT_EQ(p.population_of_restart(61, 0), 16);
  EXPECT_EQ(p.population_of_restart(61, 3), 128);
  p.population_size = 50;
  EXPECT_EQ(p.initial_population(61), 50);
  EXPECT_EQ(p.population_of_restart(61, 1), 100);
}

TEST(CmaesParams, TextRoundTripIsExact) {
  CmaesParams p;
  p.population_size = 37;
  p.max_generations = 12345;
  p.sigma0_fraction = 0.1 + 1e-17 * 3;  // needs all 17 digits
  p.max_restarts = 4;
  p.tol_fun = 1.0 / 3.0;
  p.tol_x = 2e-13;
  p.max_condition = 1e10;
  p.boundary = BoundaryMode::clamp;
  EXPECT_EQ(p.to_text(),
            "population_size = 37\nmax_generations = 12345\nsigma0_fraction = 0.10000000000000003\n"
            "max_restarts = 4\ntol_fun = 0.3333333333333333\ntol_x = 2e-13\nmax_condition = 1e+10\n"
            "boundary = clamp\n");
  auto back = CmaesParams::from_text(p.to_text());
  ASSERT_TRUE(back.ok()) << to_string(back.errors());
  EXPECT_EQ(back.value(), p);
  EXPECT_EQ(CmaesParams::from_text(CmaesParams{}.to_text()).value(), CmaesParams{});
}

TEST(CmaesParams, MissingKeysTakeDefaultsAndCommentsAreIgnored) {
  auto p = CmaesParams::from_text("# tuned\nsigma0_fraction = 0.2  # smaller\n\n");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->sigma0_fraction, 0.2);
  EXPECT_EQ(p->max_restarts, 9);
  EXPECT_EQ(p->population_size, 0);
  auto empty = CmaesParams::from_text("");
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty.value(), CmaesParams{});
}

TEST(CmaesParams, ParseErrorsNameLineAndKey) {
  auto p = CmaesParams::from_text(
      "max_restarts = 2\nelite_count = 1\nmax_restarts = 3\nboundary = wrap\nnot a pair\nsigma0_fraction = 0.3x\n",
      "run 3");
  EXPECT_EQ(strider::testing::all_errors(p),
            "run 3:2: attribute 'elite_count': unknown key\n"
            "run 3:3: attribute 'max_restarts': given twice\n"
            "run 3:4: attribute 'boundary': invalid value 'wrap'\n"
            "run 3:5: expected 'key = value', got 'not a pair'\n"
            "run 3:6: attribute 'sigma0_fraction': invalid value '0.3x'\n");
}

TEST(CmaesParams, ValidationNamesEveryBadKey) {
  CmaesParams p;
  p.population_size = 1;
  p.max_generations = 0;
  p.sigma0_fraction = 0.0;
  p.max_restarts = -1;
  p.tol_fun = -1.0;
  p.tol_x = 0.0;
  p.max_condition = 1.0;
  EXPECT_EQ(to_string(p.validate()),
            "cmaes params: attribute 'population_size': must be 0 (default) or in [2, 1048576], got 1\n"
            "cmaes params: attribute 'max_generations': must be at least 1, got 0\n"
            "cmaes params: attribute 'sigma0_fraction': must be finite and > 0, got 0\n"
            "cmaes params: attribute 'max_restarts': must be in [0, 20], got -1\n"
            "cmaes params: attribute 'tol_fun': must be finite and > 0, got -1\n"
            "cmaes params: attribute 'tol_x': must be finite and > 0, got 0\n"
            "cmaes params: attribute 'max_condition': must be finite and > 1, got 1\n");
  auto parsed = CmaesParams::from_text("max_restarts = 21\n");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.errors()[0].message, "must be in [0, 20], got 21");
}

TEST(CmaesParams, TheLastRestartsPopulationMustFitTheWireIndex) {
  CmaesParams p;
  p.population_size = 1024;
  p.max_restarts = 10;  // 1024 x 2^10 = 2^20: the limit itself is allowed
  EXPECT_TRUE(p.validate().empty());
  p.max_restarts = 11;
  EXPECT_EQ(to_string(p.validate()),
            "cmaes params: attribute 'max_restarts': the last restart's population 1024 x 2^11 exceeds 1048576\n");
}

TEST(CmaesParams, NonFiniteNumbersAreRejected) {
  EXPECT_EQ(strider::testing::first_error(CmaesParams::from_text("tol_fun = nan\n")),
            "cmaes params:1: attribute 'tol_fun': invalid value 'nan'");
  EXPECT_EQ(strider::testing::first_error(CmaesParams::from_text("sigma0_fraction = inf\n")),
            "cmaes params:1: attribute 'sigma0_fraction': invalid value 'inf'");
}

}  // namespace
}  // namespace strider::opt
