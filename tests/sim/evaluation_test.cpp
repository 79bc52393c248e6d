#include "common/sim/evaluation.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "common/core/rng.hpp"
#include "common/model/model_loader.hpp"

namespace strider::sim {
namespace {

const CompiledModel& biped() {
  static const CompiledModel m = [] {
    auto r = load_model_file(STRIDER_MODELS_DIR "/test-biped.xml");
    if (!r.ok()) ADD_FAILURE() << to_string(r.errors());
    return r.value();
  }();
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
