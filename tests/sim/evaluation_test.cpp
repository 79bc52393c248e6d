#include "common/sim/evaluation.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "common/core/rng.hpp"
#include "common/genome/genome_file.hpp"
#include "common/model/model_loader.hpp"
#include "tests/support/result_value.hpp"

namespace strider::sim {
namespace {

const CompiledModel& biped() {
  static const CompiledModel m =
      strider::testing::value_or_failure(load_model_file(STRIDER_MODELS_DIR "/test-biped.xml"));
  return m;
}

genome::Genome random_genome(std::uint64_t seed) {
  Rng rng(seed);
  genome::Genome g;
  const genome::GenomeLayout layout(biped());
  for (const auto& b : layout.all_bounds()) g.push_back(rng.uniform(b.lo, b.hi));
  return g;
}

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(Evaluation, RejectsBadGenomeNamingTheGene) {
  genome::Genome g = random_genome(1);
  g[12] = 1.3;
  const auto r = evaluate(biped(), g, {}, "g.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors()[0].str(), "g.txt: gene 12 (knee_extensor_left level 1) = 1.3 is above the bound 1");
}

TEST(Evaluation, PassiveModelFalls) {
  genome::Genome g(61, 0.0);
  g[0] = 0.6;
  const auto r = evaluate(biped(), g);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->fell);
  EXPECT_FALSE(r->fall_reason.empty());
  EXPECT_GT(r->fall_time_s, 0.0);
  EXPECT_LT(r->fall_time_s, 3.0);
  EXPECT_NEAR(r->duration_s, r->fall_time_s, 1e-12);  // ended at the fall
  EXPECT_EQ(r->fitness, r->distance_m);
  EXPECT_EQ(r->metabolic_energy_j, 0.0);  // no activation, no metabolic cost
}

TEST(Evaluation, CostOfTransportIsMetabolicEnergyPerKilogramAndMetre) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto r = evaluate(biped(), random_genome(seed));
    ASSERT_TRUE(r.ok());
    if (r->distance_m > 0)
      EXPECT_EQ(r->cost_of_transport_j_kg_m, r->metabolic_energy_j / (biped().total_mass_kg * r->distance_m));
    else
      EXPECT_EQ(r->cost_of_transport_j_kg_m, 0.0) << "no forward travel, no cost per metre";
  }
  genome::Genome passive(61, 0.0);
  passive[0] = 0.6;
  EXPECT_EQ(evaluate(biped(), passive)->cost_of_transport_j_kg_m, 0.0);  // no activation
}

TEST(Evaluation, NoEarlyStopSimulatesWholeTime) {
  genome::Genome g(61, 0.0);
  g[0] = 0.6;
  EvaluationOptions o;
  o.early_termination = false;
  const auto r = evaluate(biped(), g, o);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->fell);
  EXPECT_EQ(r->steps, 30000u);
  EXPECT_EQ(r->whole_cycles, 5u);
}

TEST(Evaluation, NoMuscleForcesIsTheBareChain) {
  // Muscles switched off vs a model without muscles: the same trajectory.
  EvaluationOptions o;
  o.time_limit_s = 0.5;
  o.muscles_enabled = false;
  o.early_termination = false;
  o.kinematics_interval_s = 0.05;
  const auto off = evaluate(biped(), random_genome(3), o);
  CompiledModel bare = biped();
  bare.muscles.clear();
  o.muscles_enabled = true;
  const auto none = evaluate(bare, genome::Genome{0.6}, o);
  ASSERT_TRUE(off.ok() && none.ok());
  EXPECT_EQ(bits(off->fitness), bits(none->fitness));
  ASSERT_EQ(off->kinematics.frames.size(), none->kinematics.frames.size());
  for (std::size_t f = 0; f < off->kinematics.frames.size(); ++f)
    EXPECT_EQ(off->kinematics.frames[f].values, none->kinematics.frames[f].values);
  EXPECT_EQ(off->mechanical_energy_j, 0.0);
}

TEST(Evaluation, OutOfPlaneDriftStaysSmall) {
  EvaluationOptions o;
  o.early_termination = false;
  for (std::uint64_t seed : {1, 2}) {
    const auto r = evaluate(biped(), random_genome(seed), o);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->steps, 30000u);
    // Measured with this model over 3 s: see the report; bound with margin.
    EXPECT_LT(r->max_out_of_plane_m, 1e-9) << seed;
    EXPECT_LT(r->max_tilt_rad, 1e-9) << seed;
    std::printf("seed %llu: max |z| %.3g m, max tilt %.3g rad\n",
                static_cast<unsigned long long>(seed), r->max_out_of_plane_m, r->max_tilt_rad);
  }
}

TEST(Evaluation, KinematicsCsv) {
  EvaluationOptions o;
  o.time_limit_s = 0.1;
  o.early_termination = false;
  o.kinematics_interval_s = 0.01;
  const auto r = evaluate(biped(), random_genome(4), o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->kinematics.frames.size(), 11u);  // t = 0, 0.01, ..., 0.1
  const std::string csv = kinematics_csv(r->kinematics);
  EXPECT_EQ(csv.rfind("time_s,hip_left_x,hip_left_y,knee_left_x", 0), 0u);
  EXPECT_NE(csv.find("trunk_com_x,trunk_com_y,trunk_front_x,trunk_front_y,trunk_rear_x,trunk_rear_y\n"),
            std::string::npos);
}

TEST(Evaluation, BitIdenticalAcrossThreads) {
  EvaluationOptions o;
  o.time_limit_s = 1.0;
  o.early_termination = false;
  const std::vector<genome::Genome> genomes = {random_genome(11), random_genome(12),
                                               random_genome(13), random_genome(14)};
  auto signature = [](const EvaluationResult& r) {
    return std::vector<std::uint64_t>{bits(r.fitness), bits(r.metabolic_energy_j),
                                      bits(r.mechanical_energy_j), bits(r.duty_factor),
                                      bits(r.fall_time_s)};
  };
  std::vector<std::vector<std::uint64_t>> sequential, concurrent(4);
  for (const auto& g : genomes) sequential.push_back(signature(evaluate(biped(), g, o).value()));
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < 4; ++i)
    threads.emplace_back([&, i] { concurrent[i] = signature(evaluate(biped(), genomes[i], o).value()); });
  for (auto& t : threads) t.join();
  EXPECT_EQ(sequential, concurrent);
  // All four threads on the same genome as well.
  threads.clear();
  for (std::size_t i = 0; i < 4; ++i)
    threads.emplace_back([&, i] { concurrent[i] = signature(evaluate(biped(), genomes[0], o).value()); });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(concurrent[i], sequential[0]) << i;
}

}  // namespace
}  // namespace strider::sim

namespace strider::sim {
namespace {

CompiledModel homo() {
  auto r = load_model_file(STRIDER_MODELS_DIR "/homo.xml");
  EXPECT_TRUE(r.ok()) << to_string(r.errors());
  return r.value();
}

genome::Genome random_genome_for(const CompiledModel& m, std::uint64_t seed) {
  Rng rng(seed);
  genome::Genome g;
  const genome::GenomeLayout layout(m);
  for (const auto& b : layout.all_bounds()) g.push_back(rng.uniform(b.lo, b.hi));
  return g;
}

TEST(Robustness, FitnessIsTheWorstOverStartSpeeds) {
  const CompiledModel m = homo();
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const genome::Genome g = random_genome_for(m, seed);
    EvaluationOptions o;
    o.dt_s = 1e-3;
    double worst = 1e300;
    for (double f : {0.95, 1.0, 1.05}) {
      o.start_speed_factors = {f};
      const auto one = evaluate(m, g, o);
      ASSERT_TRUE(one.ok());
      EXPECT_EQ(one.value().start_speed_factor, f);
      worst = std::min(worst, one.value().fitness);
    }
    o.start_speed_factors = {0.95, 1.0, 1.05};
    const auto all = evaluate(m, g, o);
    ASSERT_TRUE(all.ok());
    EXPECT_EQ(bits(all.value().fitness), bits(worst)) << "seed " << seed;
    EXPECT_EQ(all.value().runs, 3u);
  }
}

TEST(Robustness, StartSpeedFactorScalesEveryStartVelocity) {
  // With the factor, the trunk covers a different distance in the first
  // step by exactly its start speed difference (to first order).
  const CompiledModel m = homo();
  const genome::Genome g = random_genome_for(m, 9);
  EvaluationOptions o;
  o.time_limit_s = 1e-4;
  o.start_speed_factors = {1.0};
  const double d1 = evaluate(m, g, o).value().distance_m;
  o.start_speed_factors = {1.1};
  const double d11 = evaluate(m, g, o).value().distance_m;
  EXPECT_NEAR(d11 - d1, 0.1 * m.trunk_speed_m_s * 1e-4, 1e-6);
}

TEST(PlausibilityGuard, AbsurdMuscleForceIsDivergedNotRewarded) {
  const CompiledModel base = homo();
  std::string text = base.text;
  const std::string key = "fmax_n=\"";
  const auto at = text.find(key) + key.size();  // the first muscle: the left hip extensor
  text.replace(at, text.find('"', at) - at, "1e12");
  // The loader's limits refuse it (docs/model-format.md "Plausibility limits") ...
  const auto refused = load_model_text(text, "absurd.xml");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(to_string(refused.errors()).find("muscle 'hip_extensor_left' attribute 'fmax_n': implausible"),
            std::string::npos)
      << to_string(refused.errors());
  // ... and the guard still catches it when a model gets past them.
  CompiledModel absurd = base;
  absurd.muscles[0].fmax_n = 1e12;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto r = evaluate(absurd, random_genome_for(absurd, seed));
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r.value().diverged) << "seed " << seed;
    EXPECT_LE(r.value().fitness, 0.0) << "seed " << seed;
    EXPECT_NE(r.value().diverged_reason.find("more than the bound"), std::string::npos) << r.value().diverged_reason;
  }
}

TEST(FallRules, AMuscleThatCollapsesEndsTheGaitAsAFall) {
  // A gait found on a build without this rule: upright for 5 s, 43.9 m, but
  // at t = 0.95 s its right ankle extensor's fibre is driven below zero
  // length (the muscle model has no force-length limit to stop the joint).
  const auto m = load_model_file(STRIDER_TESTS_DIR "/sim/data/tyrannosaurus-extensor-mass-percent-7.5.xml");
  ASSERT_TRUE(m.ok()) << to_string(m.errors());
  const auto g = genome::load_genome_file(STRIDER_TESTS_DIR "/sim/data/tyrannosaurus-extensor-mass-percent-7.5-try1-best.genome");
  ASSERT_TRUE(g.ok()) << to_string(g.errors());
  EvaluationOptions o;
  o.dt_s = 1e-3;  // the search step it was found at
  const auto r = evaluate(m.value(), g.value(), o);
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  EXPECT_TRUE(r.value().fell);
  EXPECT_FALSE(r.value().diverged);
  EXPECT_NEAR(r.value().fall_time_s, 0.953, 0.001);
  EXPECT_NE(r.value().fall_reason.find("muscle ankle_extensor_right collapsed: its contractile element is -"),
            std::string::npos)
      << r.value().fall_reason;
  EXPECT_LT(r.value().distance_m, 10.0);
}

TEST(PlausibilityGuard, OrdinaryGaitsStayFarBelowTheBound) {
  const CompiledModel m = homo();
  EvaluationOptions o;
  o.dt_s = 1e-3;
  o.early_termination = false;  // falls and their impacts included
  double worst = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    const auto r = evaluate(m, random_genome_for(m, seed), o);
    ASSERT_TRUE(r.ok());
    EXPECT_FALSE(r.value().diverged) << "seed " << seed << ": " << r.value().diverged_reason;
    worst = std::max(worst, r.value().energy_guard_ratio);
  }
  std::printf("largest energy guard ratio over 16 random genomes: %.4f\n", worst);
  EXPECT_LT(worst, 0.5);
}

}  // namespace
}  // namespace strider::sim

namespace strider::sim {
namespace {

TEST(FallPenalty, AFallCostsTheGivenShareOfAWholeRunAtTheStartSpeed) {
  auto base = load_model_file(STRIDER_MODELS_DIR "/homo.xml");
  ASSERT_TRUE(base.ok());
  CompiledModel m = base.value();
  m.evaluation.fall_penalty_fraction = 1.0;
  int falls = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed);
    genome::Genome g;
    const genome::GenomeLayout layout(m);
    for (const auto& b : layout.all_bounds()) g.push_back(rng.uniform(b.lo, b.hi));
    EvaluationOptions o;
    o.dt_s = 1e-3;
    const auto plain = evaluate(base.value(), g, o);
    const auto penalised = evaluate(m, g, o);
    ASSERT_TRUE(plain.ok() && penalised.ok());
    EXPECT_EQ(bits(plain.value().distance_m), bits(penalised.value().distance_m));
    if (plain.value().fell) {
      ++falls;
      EXPECT_EQ(bits(penalised.value().fitness),
                bits(plain.value().distance_m - m.trunk_speed_m_s * m.world.time_limit_s));
    } else {
      EXPECT_EQ(bits(penalised.value().fitness), bits(plain.value().fitness));
    }
  }
  EXPECT_GT(falls, 0);  // random genomes fall: the penalty was exercised
}

}  // namespace
}  // namespace strider::sim

namespace strider::sim {
namespace {

TEST(Evaluation, AStepOverrideCannotMakeTheRunEndless) {
  EvaluationOptions o;
  o.dt_s = 1e-12;  // the model's 3 s would be 3e12 steps
  const auto r = evaluate(biped(), random_genome(3), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(to_string(r.errors()).find("evaluation: would simulate 3e+12 steps (time limit 3 s, step 1e-12 s), more than the maximum 1e+07"),
            std::string::npos)
      << to_string(r.errors());
}

}  // namespace
}  // namespace strider::sim
