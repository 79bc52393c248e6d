// The campaign's decisions: repeat until good quality (at most max_tries),
// then morph from the last good-quality best, stop at the plateau or the
// round limit. Lookups are fakes; the morph runs the real simulator on the
// fixture Homo gait.
#include "server/campaign/campaign_plan.hpp"

#include <gtest/gtest.h>

#include <map>

#include "common/genome/genome_file.hpp"
#include "common/model/model_loader.hpp"
#include "common/model/model_variant.hpp"
#include "server/opt/cmaes_params.hpp"
#include "server/opt/ga_params.hpp"

namespace strider::campaign {
namespace {

struct Fixture {
  CompiledModel model;  // homo at dt 1e-3, the fixture gait's step
  std::vector<double> gait;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    auto base = load_model_file(STRIDER_MODELS_DIR "/homo.xml");
    ModelVariant v;
    v.reason = "test";
    v.dt_s = 1e-3;
    x.model = make_model_variant(base.value(), v).value();
    x.gait = genome::load_genome_file(STRIDER_TESTS_DIR "/sim/data/homo-gait.genome").value();
    return x;
  }();
  return f;
}

store::CampaignInfo campaign(int phase) {
  store::CampaignInfo c;
  c.id = 3;
  c.name = "homo campaign";
  c.model_hash = fixture().model.content_hash;
  c.phase = phase;
  c.seed = 11;
  c.optimiser_kind = "ga";
  opt::GaParams p;
  p.population_size = 8;
  p.max_generations = 2;
  c.optimiser_params = p.to_text();
  c.max_tries = 3;
  c.min_rounds = 2;
  c.max_rounds = 5;
  c.plateau = 0.01;
  return c;
}

store::GenomeRecord record(bool fell, double distance_m, double speed_m_s, std::vector<double> genes = {}) {
  store::GenomeRecord g;
  g.metrics.fell = fell;
  g.metrics.distance_m = distance_m;
  g.metrics.speed_m_s = speed_m_s;
  g.genes = std::move(genes);
  return g;
}

// Fakes: run id -> its best; the fixture model (and any morphed one) by hash.
struct Fakes {
  std::map<std::int64_t, store::GenomeRecord> best;
  // "other" stands for a morphed round's model (the same bar).
  std::map<std::string, std::string> models{{fixture().model.content_hash, fixture().model.text},
                                            {"other", fixture().model.text}};
  PlanInputs inputs() {
    PlanInputs in;
    in.best_genome = [this](std::int64_t run) -> Result<std::optional<store::GenomeRecord>> {
      if (!best.count(run)) return std::optional<store::GenomeRecord>();
      return std::optional<store::GenomeRecord>(best.at(run));
    };
    in.model_text = [this](const std::string& hash) -> Result<std::string> {
      if (!models.count(hash)) return Result<std::string>::failure(Diagnostic{"fake", 0, "", "", "no model " + hash});
      return models.at(hash);
    };
    return in;
  }
};

store::CampaignRound round(int r, int phase, std::int64_t run, const std::string& hash,
                           std::optional<bool> gq = std::nullopt, std::optional<double> speed = std::nullopt) {
  store::CampaignRound x;
  x.round = r;
  x.phase = phase;
  x.run = run;
  x.model_hash = hash;
  x.good_quality = gq;
  x.best_speed_m_s = speed;
  return x;
}

TEST(CampaignPlan, GoodQualityNeedsNoFallAndTheBar) {
  EXPECT_TRUE(good_quality(record(false, 15.0, 5), 15));
  EXPECT_FALSE(good_quality(record(false, 14.99, 5), 15));
  EXPECT_FALSE(good_quality(record(true, 20, 7), 15));
  EXPECT_FALSE(good_quality(std::nullopt, 15));
  // Another bar (a model's good_quality_distance_m) moves the line, not the fall rule.
  EXPECT_TRUE(good_quality(record(false, 10.5, 3.5), 10.5));
  EXPECT_FALSE(good_quality(record(false, 10.49, 3.5), 10.5));
  EXPECT_FALSE(good_quality(record(true, 20, 7), 10.5));
  // As clients report it: fitness, no distance. Unpenalised when it stays up.
  store::GenomeRecord reported = record(false, 0, 5);
  reported.metrics.distance_m.reset();
  reported.fitness = 15.5;
  EXPECT_TRUE(good_quality(reported, 15));
  reported.metrics.fell = true;  // a fall's fitness carries its penalty: not a distance
  EXPECT_FALSE(good_quality(reported, 15));
  EXPECT_FALSE(distance_m(reported).has_value());
}

TEST(CampaignPlan, PhaseOneTriesAgainWithTheNextSeedOnTheSameModel) {
  Fakes f;
  f.best[100] = record(true, 9.5, 3.2);
  const auto plan = plan_next(campaign(1), {round(0, 1, 100, fixture().model.content_hash)}, f.inputs());
  ASSERT_TRUE(plan.ok()) << to_string(plan.errors());
  const auto& a = plan.value().advance;
  EXPECT_EQ(a.round, 0);
  EXPECT_FALSE(a.good_quality);
  EXPECT_EQ(a.phase, 1);
  ASSERT_TRUE(a.next.has_value());
  EXPECT_EQ(a.next->model_hash, fixture().model.content_hash);
  EXPECT_EQ(a.next->run.seed, 11u + kRoundSeedStride);
  EXPECT_EQ(a.next->run.name, "homo campaign round 1 (try 2)");
  EXPECT_EQ(a.next->run.spot_check_fraction, store::kDefaultSpotCheckFraction);
  EXPECT_FALSE(a.next->run.parent_run.has_value());
  ASSERT_NE(plan.value().optimizer, nullptr);
  EXPECT_EQ(plan.value().optimizer->generation(), 0);
}

// `plan` ends the campaign: a plan with no next round, whose outcome
// contains `why`.
::testing::AssertionResult ends_saying(const Result<Plan>& plan, const std::string& why) {
  if (!plan.ok()) return ::testing::AssertionFailure() << to_string(plan.errors());
  if (plan.value().advance.next) return ::testing::AssertionFailure() << "a next round is planned";
  if (plan.value().advance.outcome.find(why) == std::string::npos)
    return ::testing::AssertionFailure() << "the outcome is: " << plan.value().advance.outcome;
  return ::testing::AssertionSuccess();
}

TEST(CampaignPlan, PhaseOneEndsAfterMaxTriesSayingSo) {
  Fakes f;
  f.best[102] = record(true, 9.5, 3.2);
  f.best[102].metrics.distance_m.reset();  // as clients report it
  f.best[102].metrics.fall_time_s = 2.5;
  const std::string h = fixture().model.content_hash;
  const auto plan = plan_next(campaign(1), {round(0, 1, 100, h, false), round(1, 1, 101, h, false), round(2, 1, 102, h)},
                              f.inputs());
  ASSERT_TRUE(plan.ok()) << to_string(plan.errors());
  EXPECT_FALSE(plan.value().advance.next.has_value());
  EXPECT_EQ(plan.value().advance.outcome,
            "no good-quality gait (no fall, at least 15 m) in 3 tries; every try's best fell, the last at t = 2.500 s");
  EXPECT_EQ(plan.value().optimizer, nullptr);
  // The try that went farthest is named, and why it does not count.
  auto far = round(0, 1, 100, h, false);
  far.best_distance_m = 15.2;  // upright, so it fell at half the step
  auto near = round(1, 1, 101, h, false);
  near.best_distance_m = 12.5;
  const auto named = plan_next(campaign(1), {far, near, round(2, 1, 102, h)}, f.inputs());
  ASSERT_TRUE(named.ok()) << to_string(named.errors());
  EXPECT_EQ(named.value().advance.outcome,
            "no good-quality gait (no fall, at least 15 m) in 3 tries; the farthest, try 1, went 15.20 m without "
            "falling but fell at half the step");
  far.best_distance_m = 14.0;
  EXPECT_EQ(plan_next(campaign(1), {far, near, round(2, 1, 102, h)}, f.inputs()).value().advance.outcome,
            "no good-quality gait (no fall, at least 15 m) in 3 tries; the farthest, try 1, went 14.00 m without falling");
  // A fallen try's recorded distance is not one "without falling".
  auto fallen = round(0, 1, 100, h, false);
  fallen.best_distance_m = 20.0;
  fallen.best_fell = true;
  EXPECT_EQ(plan_next(campaign(1), {fallen, near, round(2, 1, 102, h)}, f.inputs()).value().advance.outcome,
            "no good-quality gait (no fall, at least 15 m) in 3 tries; the farthest, try 2, went 12.50 m without falling");
}

// A model with its own bar: the campaign judges and states its tries by it.
TEST(CampaignPlan, PhaseOneJudgesTheTriesByTheModelsBar) {
  ModelVariant v;
  v.reason = "test --good-quality-distance 10.5";
  v.good_quality_distance_m = 10.5;
  const CompiledModel low = make_model_variant(fixture().model, v).value();
  ASSERT_EQ(low.evaluation.good_quality_distance_m, 10.5);
  Fakes f;
  f.models[low.content_hash] = low.text;
  f.best[102] = record(false, 10.2, 3.4);
  store::CampaignInfo c = campaign(1);
  c.model_hash = low.content_hash;
  auto far = round(0, 1, 100, low.content_hash, false);
  far.best_distance_m = 14.0;  // over this bar, so it fell at half the step
  auto near = round(1, 1, 101, low.content_hash, false);
  near.best_distance_m = 9.0;
  const auto plan = plan_next(c, {far, near, round(2, 1, 102, low.content_hash)}, f.inputs());
  ASSERT_TRUE(plan.ok()) << to_string(plan.errors());
  EXPECT_FALSE(plan.value().advance.good_quality);
  EXPECT_EQ(plan.value().advance.outcome,
            "no good-quality gait (no fall, at least 10.5 m) in 3 tries; the farthest, try 1, went 14.00 m without "
            "falling but fell at half the step");
}

// Phase 1's tries may search longer than the morphing rounds (their own
// parameters); every morphing round runs with the rounds' parameters.
TEST(CampaignPlan, TriesRunWithTheirOwnParametersAndMorphingRoundsWithTheRounds) {
  store::CampaignInfo c = campaign(1);
  opt::GaParams longer = opt::GaParams::from_text(c.optimiser_params).value();
  longer.max_generations = 7;
  c.try_optimiser_params = longer.to_text();
  EXPECT_EQ(try_params(c), longer.to_text());
  Fakes f;
  f.best[100] = record(true, 9.5, 3.2);
  const auto retry = plan_next(c, {round(0, 1, 100, fixture().model.content_hash)}, f.inputs());
  ASSERT_TRUE(retry.ok()) << to_string(retry.errors());
  ASSERT_TRUE(retry.value().advance.next.has_value());
  EXPECT_EQ(retry.value().advance.next->run.ga_params, longer.to_text());
  f.best[100] = record(false, 15.26, 5.04, fixture().gait);
  const auto morph = plan_next(c, {round(0, 1, 100, fixture().model.content_hash)}, f.inputs());
  ASSERT_TRUE(morph.ok()) << to_string(morph.errors());
  ASSERT_TRUE(morph.value().advance.next.has_value());
  EXPECT_EQ(morph.value().advance.next->run.ga_params, c.optimiser_params);
  // Every round's run is spot-checked at the campaign's fraction.
  c.spot_check_fraction = 0.2;
  const auto checked = plan_next(c, {round(0, 1, 100, fixture().model.content_hash)}, f.inputs());
  ASSERT_TRUE(checked.ok() && checked.value().advance.next.has_value());
  EXPECT_EQ(checked.value().advance.next->run.spot_check_fraction, 0.2);
  // Without their own, the tries use the rounds' parameters.
  EXPECT_EQ(try_params(campaign(1)), campaign(1).optimiser_params);
}

// The morphing rounds may run with their own optimiser (e.g. CMA-ES as a
// local search around the previous best) while the tries keep theirs.
TEST(CampaignPlan, MorphingRoundsRunWithTheirOwnOptimiserAndTheTriesWithTheCampaigns) {
  store::CampaignInfo c = campaign(1);
  opt::CmaesParams local;
  local.population_size = 8;
  local.sigma0_fraction = 0.05;
  local.max_generations = 5;
  c.morph_optimiser = store::CampaignInfo::OptimiserSpec{"cmaes", local.to_text()};
  Fakes f;
  f.best[100] = record(true, 9.5, 3.2);
  const auto retry = plan_next(c, {round(0, 1, 100, fixture().model.content_hash)}, f.inputs());
  ASSERT_TRUE(retry.ok()) << to_string(retry.errors());
  ASSERT_TRUE(retry.value().advance.next.has_value());
  EXPECT_EQ(retry.value().advance.next->run.ga_params, c.optimiser_params);
  EXPECT_EQ(retry.value().optimizer->kind(), "ga");
  f.best[100] = record(false, 15.26, 5.04, fixture().gait);
  const auto morph = plan_next(c, {round(0, 1, 100, fixture().model.content_hash)}, f.inputs());
  ASSERT_TRUE(morph.ok()) << to_string(morph.errors());
  ASSERT_TRUE(morph.value().advance.next.has_value());
  EXPECT_EQ(morph.value().advance.next->run.ga_params, local.to_text());
  EXPECT_EQ(morph.value().advance.next->run.optimiser_kind, "cmaes");
  const opt::Optimizer& o = *morph.value().optimizer;
  EXPECT_EQ(o.kind(), "cmaes");
  // CMA-ES's first mean, and its individual 0, is the best it morphed from.
  ASSERT_EQ(o.ask().size(), 8u);
  EXPECT_EQ(o.ask().front().genes, fixture().gait);
  EXPECT_EQ(round_optimiser(c, 1).kind, "ga");
  EXPECT_EQ(round_optimiser(c, 2).kind, "cmaes");
  EXPECT_EQ(round_optimiser(campaign(1), 2).params, campaign(1).optimiser_params);
}

TEST(CampaignPlan, AGoodQualityBestStartsMorphingFromItsEndOfCycleState) {
  Fakes f;
  f.best[100] = record(false, 15.26, 5.04, fixture().gait);
  const auto plan = plan_next(campaign(1), {round(0, 1, 100, fixture().model.content_hash)}, f.inputs());
  ASSERT_TRUE(plan.ok()) << to_string(plan.errors());
  const auto& a = plan.value().advance;
  EXPECT_TRUE(a.good_quality);
  EXPECT_EQ(a.phase, 2);
  ASSERT_TRUE(a.next.has_value());
  EXPECT_NE(a.next->model_hash, fixture().model.content_hash);
  EXPECT_EQ(a.next->run.parent_run, 100);
  EXPECT_EQ(a.next->run.name, "homo campaign round 1 (morph)");
  const auto morphed = load_model_text(a.next->model_xml, "morphed");
  ASSERT_TRUE(morphed.ok()) << to_string(morphed.errors());
  EXPECT_EQ(morphed.value().content_hash, a.next->model_hash);
  ASSERT_TRUE(morphed.value().start_state.has_value());
  // A morphing round searches for gaits that stay up at half the step.
  EXPECT_EQ(morphed.value().evaluation.step_factors, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(morphed.value().world.dt_s, fixture().model.world.dt_s);
  // The fixture gait's cycle (0.4057 s) sits on the 0.4 s lower bound: widened by the rule.
  EXPECT_EQ(morphed.value().genome.cycle_time_min_s, fixture().model.genome.cycle_time_min_s / 1.25);
  EXPECT_EQ(morphed.value().genome.cycle_time_max_s, fixture().model.genome.cycle_time_max_s);
  // The round's first genome is the best it morphed from.
  EXPECT_EQ(plan.value().optimizer->ask().front().genes, fixture().gait);
}

// The planned round's model starts from the end of whole cycle `cycle` of
// the gait it morphed from (its start state's provenance says which).
::testing::AssertionResult starts_at_end_of_cycle(const Plan& plan, int cycle) {
  if (!plan.advance.next) return ::testing::AssertionFailure() << "no next round";
  const auto morphed = load_model_text(plan.advance.next->model_xml, "morphed");
  if (!morphed.ok()) return ::testing::AssertionFailure() << to_string(morphed.errors());
  const std::string at = "end of whole cycle " + std::to_string(cycle) + " ";
  for (const auto& p : morphed.value().provenance)
    if (p.what == "start_state" && p.note.find(at) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "no start_state provenance item names the " << at;
}

TEST(CampaignPlan, AFallenMorphRoundMorphsAgainFromTheLastGoodQualityBest) {
  Fakes f;
  f.best[100] = record(false, 15.26, 5.04, fixture().gait);
  f.best[101] = record(true, 12, 4.0);
  const std::string h = fixture().model.content_hash;
  const auto plan = plan_next(campaign(2), {round(0, 1, 100, h, true, 5.04), round(1, 2, 101, "other")}, f.inputs());
  ASSERT_TRUE(plan.ok()) << to_string(plan.errors());
  EXPECT_FALSE(plan.value().advance.good_quality);
  ASSERT_TRUE(plan.value().advance.next.has_value());
  EXPECT_EQ(plan.value().advance.next->run.parent_run, 100);
  // One failed round: the state one whole cycle before the last (of 7).
  EXPECT_TRUE(starts_at_end_of_cycle(plan.value(), 6));
}

TEST(CampaignPlan, MorphingEndsWhenNoCycleOfTheSourceGaitIsLeft) {
  Fakes f;
  f.best[100] = record(false, 15.26, 5.04, fixture().gait);  // 7 whole cycles in 3 s
  const std::string h = fixture().model.content_hash;
  std::vector<store::CampaignRound> rounds{round(0, 1, 100, h, true, 5.04)};
  for (int r = 1; r <= 7; ++r) {
    f.best[100 + r] = record(true, 3, 4.0);
    rounds.push_back(round(r, 2, 100 + r, "other", r < 7 ? std::optional<bool>(false) : std::nullopt));
  }
  auto c = campaign(2);
  c.min_rounds = 20;
  c.max_rounds = 50;
  const auto plan = plan_next(c, rounds, f.inputs());
  EXPECT_TRUE(ends_saying(plan, "gait morphing found no good-quality gait from the ends of the last 7 whole cycles "
                                "of round 0's best"));
}

// Compsognathus's committed round 37 and the three failed rounds after it
// (results/compsognathus/): the end of the fourth-last of its 21 whole
// cycles has a joint drifted apart, so the next round starts one earlier.
TEST(CampaignPlan, ACycleEndThatIsNotAValidStartIsNotAStepBack) {
  const CompiledModel comp = load_model_file(STRIDER_TESTS_DIR "/sim/data/compsognathus-round-37.xml").value();
  Fakes f;
  f.models[comp.content_hash] = comp.text;
  f.best[100] = record(false, 17.9, 5.96,
                       genome::load_genome_file(STRIDER_TESTS_DIR "/sim/data/compsognathus-round-37.genome").value());
  std::vector<store::CampaignRound> rounds{round(37, 2, 100, comp.content_hash, true, 5.96)};
  for (int r = 38; r <= 40; ++r) {
    f.best[100 + r - 37] = record(true, 5, 4.0);
    rounds.push_back(round(r, 2, 100 + r - 37, "other", r < 40 ? std::optional<bool>(false) : std::nullopt));
  }
  auto c = campaign(2);
  c.min_rounds = 20;
  c.max_rounds = 50;
  const auto plan = plan_next(c, rounds, f.inputs());
  ASSERT_TRUE(plan.ok()) << to_string(plan.errors());
  ASSERT_TRUE(plan.value().advance.next.has_value()) << plan.value().advance.outcome;
  // Cycles 21, 20 and 19 were rounds 38-40; 18 does not fit.
  EXPECT_TRUE(starts_at_end_of_cycle(plan.value(), 17));
  EXPECT_NE(plan.value().advance.next->model_xml.find("the end of whole cycle 18 was skipped (joint 'ankle_left'"),
            std::string::npos);
}

// A round whose best (run `run`) is recorded as upright at `distance_m`.
store::CampaignRound upright_round(int r, int phase, std::int64_t run, const std::string& hash, double distance_m) {
  store::CampaignRound x = round(r, phase, run, hash, false, distance_m / 3);
  x.best_fell = false;
  x.best_distance_m = distance_m;
  return x;
}

store::CampaignInfo bridging_campaign(int phase, int bridge_rounds) {
  store::CampaignInfo c = campaign(phase);
  c.bridge_rounds = bridge_rounds;
  return c;
}

TEST(CampaignPlan, WithoutBridgingRoundsNoGoodTryEndsTheCampaign) {
  Fakes f;
  const std::string h = fixture().model.content_hash;
  f.best[100] = record(false, 14.0, 4.7, fixture().gait);
  f.best[102] = record(true, 9.5, 3.2);
  const std::vector<store::CampaignRound> rounds{upright_round(0, 1, 100, h, 14.0), round(1, 1, 101, h, false),
                                                 round(2, 1, 102, h)};
  EXPECT_TRUE(ends_saying(plan_next(bridging_campaign(1, 0), rounds, f.inputs()), "in 3 tries; the farthest, try 1"));
}

TEST(CampaignPlan, BridgingStartsFromTheFarthestTryThatStaysUpAtBothSteps) {
  Fakes f;
  const std::string h = fixture().model.content_hash;
  f.best[100] = record(false, 14.0, 4.7, fixture().gait);  // stays up at both steps
  f.best[101] = record(true, 16.0, 5.3, fixture().gait);   // farther, but its best fell
  f.best[102] = record(true, 9.5, 3.2);
  auto fallen = round(1, 1, 101, h, false);
  fallen.best_fell = true;
  fallen.best_distance_m = 16.0;
  const auto plan = plan_next(bridging_campaign(1, 4), {upright_round(0, 1, 100, h, 14.0), fallen, round(2, 1, 102, h)},
                              f.inputs());
  ASSERT_TRUE(plan.ok()) << to_string(plan.errors());
  const auto& a = plan.value().advance;
  EXPECT_FALSE(a.good_quality);
  EXPECT_EQ(a.phase, 2);
  EXPECT_TRUE(a.outcome.empty());
  ASSERT_TRUE(a.next.has_value());
  EXPECT_EQ(a.next->run.parent_run, 100);
  EXPECT_EQ(a.next->run.name, "homo campaign round 3 (bridge)");
  // From the end of the try's last whole cycle, as any morphing round.
  const auto morphed = load_model_text(a.next->model_xml, "morphed");
  ASSERT_TRUE(morphed.ok()) << to_string(morphed.errors());
  EXPECT_TRUE(morphed.value().start_state.has_value());
  EXPECT_EQ(morphed.value().evaluation.step_factors, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(plan.value().optimizer->ask().front().genes, fixture().gait);
}

TEST(CampaignPlan, BridgingNeedsATryThatStaysUp) {
  Fakes f;
  const std::string h = fixture().model.content_hash;
  f.best[102] = record(true, 9.5, 3.2);
  f.best[102].metrics.distance_m.reset();  // as clients report a fall
  EXPECT_TRUE(ends_saying(
      plan_next(bridging_campaign(1, 4), {round(0, 1, 100, h, false), round(1, 1, 101, h, false), round(2, 1, 102, h)},
                f.inputs()),
      "in 3 tries; every try's best fell, the last at t = 0.000 s; no try's best stays up at both the step and half "
      "the step, so there is nothing to bridge from"));
}

TEST(CampaignPlan, BridgingMorphsFromTheLatestBridgingRoundThatStaysUp) {
  Fakes f;
  const std::string h = fixture().model.content_hash;
  f.best[100] = record(false, 14.0, 4.7, fixture().gait);
  f.best[103] = record(false, 14.5, 4.8, fixture().gait);
  f.best[104] = record(true, 6.0, 4.0);
  const std::vector<store::CampaignRound> rounds{upright_round(0, 1, 100, h, 14.0), round(1, 1, 101, h, false),
                                                 round(2, 1, 102, h, false), upright_round(3, 2, 103, "other", 14.5),
                                                 round(4, 2, 104, "other")};
  const auto plan = plan_next(bridging_campaign(2, 4), rounds, f.inputs());
  ASSERT_TRUE(plan.ok()) << to_string(plan.errors());
  ASSERT_TRUE(plan.value().advance.next.has_value());
  EXPECT_EQ(plan.value().advance.next->run.parent_run, 103);
  EXPECT_EQ(plan.value().advance.next->run.name, "homo campaign round 5 (bridge)");
  // Round 4 fell: one whole cycle before the last (of 7) of round 3's best.
  EXPECT_TRUE(starts_at_end_of_cycle(plan.value(), 6));
}

TEST(CampaignPlan, BridgingEndsAfterItsRoundsSayingSo) {
  Fakes f;
  const std::string h = fixture().model.content_hash;
  f.best[100] = record(false, 14.0, 4.7, fixture().gait);
  f.best[102] = record(true, 6.0, 4.0);
  const std::vector<store::CampaignRound> rounds{upright_round(0, 1, 100, h, 14.0), upright_round(1, 2, 101, "other", 14.5),
                                                 round(2, 2, 102, "other")};
  auto c = bridging_campaign(2, 2);
  c.max_tries = 1;
  EXPECT_TRUE(ends_saying(plan_next(c, rounds, f.inputs()),
                          "no good-quality gait (no fall, at least 15 m) in 1 try and 2 bridging rounds from try round "
                          "0; the farthest, round 1, went 14.50 m without falling"));
}

// A bridging round that is good quality is the campaign's first
// good-quality gait: morphing goes on from it, and the morphing rounds
// (min_rounds, max_rounds) count from it.
TEST(CampaignPlan, MorphingRoundsCountFromTheFirstGoodQualityBridgingRound) {
  Fakes f;
  const std::string h = fixture().model.content_hash;
  f.best[100] = record(false, 14.0, 4.7, fixture().gait);
  f.best[102] = record(false, 15.26, 5.04, fixture().gait);
  std::vector<store::CampaignRound> rounds{upright_round(0, 1, 100, h, 14.0), upright_round(1, 2, 101, h, 14.5),
                                           round(2, 2, 102, h)};
  auto c = bridging_campaign(2, 4);
  c.max_tries = 1;
  c.max_rounds = 2;
  const auto first = plan_next(c, rounds, f.inputs());
  ASSERT_TRUE(first.ok()) << to_string(first.errors());
  EXPECT_TRUE(first.value().advance.good_quality);
  ASSERT_TRUE(first.value().advance.next.has_value());
  EXPECT_EQ(first.value().advance.next->run.parent_run, 102);
  EXPECT_EQ(first.value().advance.next->run.name, "homo campaign round 3 (morph)");
  // Two morphing rounds after it reach max_rounds 2; the bridging rounds do not count.
  rounds.back() = round(2, 2, 102, h, true, 5.04);
  rounds.push_back(round(3, 2, 103, h, true, 6.0));
  rounds.push_back(round(4, 2, 104, h));
  f.best[104] = record(false, 21.0, 7.0, fixture().gait);
  EXPECT_TRUE(ends_saying(plan_next(c, rounds, f.inputs()), "round limit: 2 morphing rounds"));
  rounds.pop_back();
  rounds.back() = round(3, 2, 103, h);
  f.best[103] = record(false, 18.0, 6.0, fixture().gait);
  const auto before_limit = plan_next(c, rounds, f.inputs());
  ASSERT_TRUE(before_limit.ok()) << to_string(before_limit.errors());
  EXPECT_TRUE(before_limit.value().advance.next.has_value());
}

TEST(CampaignPlan, StopsAtThePlateauOnceItHasMinRounds) {
  Fakes f;
  f.best[104] = record(false, 16.0, 5.05, fixture().gait);
  const std::string h = fixture().model.content_hash;
  // Top speed 5.04 three rounds ago, 5.05 now: +0.2 % < 1 %.
  const auto plan = plan_next(campaign(2),
                              {round(0, 1, 100, h, true, 5.00), round(1, 2, 101, h, true, 5.04), round(2, 2, 102, h, true, 5.02),
                               round(3, 2, 103, h, false, 6.0), round(4, 2, 104, h)},
                              f.inputs());
  EXPECT_TRUE(ends_saying(plan, "plateau: top speed 5.050 m/s gained 0.20 % over the last 3 rounds"));
}

TEST(CampaignPlan, StopsAtTheRoundLimit) {
  Fakes f;
  f.best[105] = record(false, 20, 7.0, fixture().gait);
  const std::string h = fixture().model.content_hash;
  std::vector<store::CampaignRound> rounds{round(0, 1, 100, h, true, 5.0)};
  for (int r = 1; r <= 5; ++r) rounds.push_back(round(r, 2, 100 + r, h, r < 5 ? std::optional<bool>(true) : std::nullopt, 5.0 + r));
  const auto plan = plan_next(campaign(2), rounds, f.inputs());
  ASSERT_TRUE(plan.ok()) << to_string(plan.errors());
  EXPECT_FALSE(plan.value().advance.next.has_value());
  EXPECT_EQ(plan.value().advance.outcome, "round limit: 5 morphing rounds (max_rounds)");
}

}  // namespace
}  // namespace strider::campaign
