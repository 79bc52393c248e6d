#include "client/item_evaluator.hpp"

#include <gtest/gtest.h>

#include <bit>

#include "client/model_cache.hpp"
#include "common/sim/evaluation.hpp"
#include "common/sim/ode_runtime.hpp"
#include "tests/client/test_models.hpp"

namespace strider::client {
namespace {

using testing::random_biped_genome;
using testing::random_synthetic_genome;
using testing::short_biped_text;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// A text the cache must compile, under its own hash.
std::shared_ptr<const CachedModel> compiled(ModelCache& cache, const std::string& text) {
  return cache.add(sha256_hex(text), text).value();
}

TEST(ModelCache, CompilesEachTextOnceAndRemembersFailures) {
  ModelCache cache;
  const std::string text = short_biped_text();
  const std::string hash = sha256_hex(text);
  auto a = cache.add(hash, text);
  ASSERT_TRUE(a.ok()) << to_string(a.errors());
  auto b = cache.add(hash, text);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a.value().get(), b.value().get());
  EXPECT_EQ(cache.find(hash).get(), a.value().get());
  EXPECT_EQ(cache.compilations(), 1u);
  EXPECT_EQ(a.value()->gene_count, 61u);
  EXPECT_EQ(a.value()->name, "model 'test-biped'");

  const std::string bad = "<model";
  EXPECT_FALSE(cache.add(sha256_hex(bad), bad).ok());
  EXPECT_FALSE(cache.add(sha256_hex(bad), bad).ok());
  EXPECT_EQ(cache.compilations(), 2u);
  EXPECT_NE(cache.failure(sha256_hex(bad)), nullptr);
  EXPECT_EQ(cache.find(sha256_hex(bad)), nullptr);
}

TEST(ModelCache, ObjectiveTextsMapToSyntheticObjectives) {
  ModelCache cache;
  const std::string text = "objective:rastrigin";
  auto m = cache.add(sha256_hex(text), text);
  ASSERT_TRUE(m.ok());
  ASSERT_TRUE(m.value()->objective.has_value());
  EXPECT_EQ(m.value()->name, "objective 'rastrigin'");
  EXPECT_EQ(m.value()->gene_count, 61u);
  const std::string unknown = "objective:ackley";
  auto u = cache.add(sha256_hex(unknown), unknown);
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(u.errors()[0].str(), "objective: unknown synthetic objective 'ackley' (known: sphere, rastrigin, walker)");
  EXPECT_EQ(cache.add(std::string(64, '0'), text).errors()[0].str(),
            "model 000000000000: the text's SHA-256 is not the hash it was sent under");
}

TEST(ItemEvaluator, SimulationMatchesEvaluateBitForBit) {
  sim::prepare_ode_for_this_thread();
  ModelCache cache;
  const auto model = compiled(cache, short_biped_text());
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const std::vector<double> genome = random_biped_genome(seed);
    const auto expected = sim::evaluate(*model->model, genome).value();
    const protocol::ResultItem r = evaluate_lease_item(*model, {100 + seed, genome});
    EXPECT_EQ(r.individual_id, 100 + seed);
    EXPECT_EQ(r.status, protocol::EvaluationStatus::kOk);
    EXPECT_EQ(bits(r.fitness), bits(expected.fitness));
    EXPECT_EQ(r.fell, expected.fell);
    EXPECT_EQ(bits(r.fall_time_s), bits(expected.fell ? expected.fall_time_s : expected.duration_s));
    EXPECT_EQ(bits(r.speed_m_s), bits(expected.speed_m_s));
    EXPECT_EQ(bits(r.cycle_time_s), bits(expected.cycle_time_s));
    EXPECT_EQ(bits(r.stride_length_m), bits(expected.stride_length_m));
    EXPECT_EQ(bits(r.metabolic_energy_j), bits(expected.metabolic_energy_j));
    EXPECT_EQ(bits(r.mechanical_energy_j), bits(expected.mechanical_energy_j));
    EXPECT_TRUE(r.error_text.empty());
  }
}

TEST(ItemEvaluator, SyntheticObjectiveIsTheObjectiveValueWithZeroMetrics) {
  ModelCache cache;
  const auto model = compiled(cache, "objective:walker");
  const auto objective = opt::SyntheticObjective::by_name("walker").value();
  const std::vector<double> genome = random_synthetic_genome(5);
  const protocol::ResultItem r = evaluate_lease_item(*model, {9, genome});
  EXPECT_EQ(r.status, protocol::EvaluationStatus::kOk);
  EXPECT_EQ(bits(r.fitness), bits(objective.fitness(genome)));
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.fall_time_s, 0.0);
  EXPECT_EQ(r.speed_m_s, 0.0);
  EXPECT_EQ(r.metabolic_energy_j, 0.0);
}

TEST(ItemEvaluator, WrongLengthGenomeIsAnErrorItem) {
  ModelCache cache;
  const auto model = compiled(cache, short_biped_text());
  std::vector<double> genome = random_biped_genome(1);
  genome.pop_back();
  const protocol::ResultItem r = evaluate_lease_item(*model, {42, genome});
  EXPECT_EQ(r.status, protocol::EvaluationStatus::kError);
  EXPECT_EQ(r.error_text, "genome of individual 42 has 60 genes; model 'test-biped' needs 61");
  EXPECT_EQ(r.fitness, 0.0);
  EXPECT_EQ(r.individual_id, 42u);
}

TEST(ItemEvaluator, OutOfBoundsGenesAreErrorItemsNamingTheGene) {
  sim::prepare_ode_for_this_thread();
  ModelCache cache;
  const auto model = compiled(cache, short_biped_text());
  std::vector<double> genome = random_biped_genome(1);
  genome[12] = 1.3;
  const protocol::ResultItem r = evaluate_lease_item(*model, {7, genome});
  EXPECT_EQ(r.status, protocol::EvaluationStatus::kError);
  EXPECT_EQ(r.error_text, "individual 7: gene 12 (knee_extensor_left level 1) = 1.3 is above the bound 1");

  const auto sphere = compiled(cache, "objective:sphere");
  std::vector<double> g = random_synthetic_genome(2);
  g[3] = 2.5;
  const protocol::ResultItem s = evaluate_lease_item(*sphere, {8, g});
  EXPECT_EQ(s.status, protocol::EvaluationStatus::kError);
  EXPECT_EQ(s.error_text, "individual 8: gene 3 = 2.5 is outside [0, 1] of objective 'sphere'");
}

TEST(ItemEvaluator, ErrorTextIsCutToTheWireLimitOnACharacterBoundary) {
  std::string text(4095, 'x');
  text += "\xC3\xA9\xC3\xA9";  // two 2-byte characters straddling the limit
  const protocol::ResultItem r = error_item(1, text);
  EXPECT_EQ(r.error_text.size(), 4095u);
  EXPECT_EQ(error_item(1, "").error_text, "evaluation failed");
}

}  // namespace
}  // namespace strider::client
