// Campaign rows: created with their first run in one transaction; a round
// closes and the next starts in one transaction, exactly once; pause,
// resume and cancel carry the open round's run along; a phase 1 that ended
// without a good-quality try can be given more tries, nothing else can.
#include <gtest/gtest.h>

#include <optional>
#include <variant>

#include "server/opt/genetic_algorithm.hpp"
#include "server/store/campaign_fields.hpp"
#include "server/store/store.hpp"
#include "common/objective/synthetic_objective.hpp"
#include "tests/store/every_campaign_setting.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::store {
namespace {

opt::GaParams params() {
  opt::GaParams p;
  p.population_size = 6;
  p.max_generations = 3;
  return p;
}

std::unique_ptr<opt::Optimizer> ga(std::uint64_t seed) {
  return std::make_unique<opt::GeneticAlgorithm>(
      std::move(opt::GeneticAlgorithm::create(params(), opt::synthetic_genome_bounds(), seed)).value());
}

struct Campaign {
  std::unique_ptr<Store> store;
  std::unique_ptr<StoreReader> reader;
  std::int64_t id = 0;
};

Campaign make(const std::string& db, std::optional<std::string> try_params = std::nullopt,
             std::optional<CampaignInfo::OptimiserSpec> morph = std::nullopt) {
  Campaign c;
  c.store = std::move(Store::open(db)).value();
  EXPECT_TRUE(c.store->put_model("h0", "homo", "<model/>").get().ok());
  CampaignInfo info;
  info.name = "homo campaign";
  info.model_hash = "h0";
  info.seed = 5;
  info.optimiser_kind = "ga";
  info.optimiser_params = params().to_text();
  info.try_optimiser_params = try_params;
  info.morph_optimiser = morph;
  RunInfo run;
  run.name = "homo campaign round 0";
  run.model_hash = "h0";
  run.state = RunState::pending;
  run.seed = 5;
  run.ga_params = info.optimiser_params;
  auto id = c.store->create_campaign(info, run, *ga(5)).get();
  EXPECT_TRUE(id.ok()) << to_string(id.errors());
  c.id = id.value();
  c.reader = std::move(StoreReader::open(db)).value();
  return c;
}

CampaignAdvance next_round(std::int64_t campaign, int round) {
  CampaignAdvance a;
  a.campaign = campaign;
  a.round = round;
  a.best_speed_m_s = 5.5;
  a.best_distance_m = 16.5;
  a.good_quality = true;
  a.phase = 2;
  a.next.emplace();
  a.next->model_hash = "h1";
  a.next->model_name = "homo";
  a.next->model_xml = "<morphed/>";
  a.next->run.name = "homo campaign round 1 (morph)";
  a.next->run.model_hash = "h1";
  a.next->run.state = RunState::pending;
  a.next->run.seed = 5 + 7919;
  a.next->run.ga_params = params().to_text();
  return a;
}

TEST(CampaignStore, CreatesTheCampaignWithItsFirstRound) {
  testing::TempDir dir;
  Campaign c = make(dir.file("c.db"));
  const auto info = c.reader->campaign(c.id);
  ASSERT_TRUE(info.ok()) << to_string(info.errors());
  EXPECT_EQ(info.value().state, CampaignState::running);
  EXPECT_EQ(info.value().phase, 1);
  EXPECT_EQ(info.value().max_tries, 5);
  EXPECT_FALSE(info.value().try_optimiser_params.has_value());
  EXPECT_EQ(info.value().spot_check_fraction, kDefaultSpotCheckFraction);
  const auto rounds = c.reader->campaign_rounds(c.id).value();
  ASSERT_EQ(rounds.size(), 1u);
  EXPECT_EQ(rounds[0].phase, 1);
  EXPECT_FALSE(rounds[0].good_quality.has_value());
  EXPECT_EQ(c.reader->run_info(rounds[0].run).value().state, RunState::pending);
}

TEST(CampaignStore, KeepsTheTriesOwnOptimiserParameters) {
  testing::TempDir dir;
  Campaign c = make(dir.file("c.db"), "max_generations = 600\n");
  const auto info = c.reader->campaign(c.id);
  ASSERT_TRUE(info.ok()) << to_string(info.errors());
  EXPECT_EQ(info.value().try_optimiser_params, std::optional<std::string>("max_generations = 600\n"));
  EXPECT_FALSE(info.value().morph_optimiser.has_value());
}

TEST(CampaignStore, KeepsTheMorphingRoundsOwnOptimiser) {
  testing::TempDir dir;
  const CampaignInfo::OptimiserSpec local{"cmaes", "population_size = 16\nsigma0_fraction = 0.05\n"};
  Campaign c = make(dir.file("c.db"), std::nullopt, local);
  const auto info = c.reader->campaign(c.id);
  ASSERT_TRUE(info.ok()) << to_string(info.errors());
  EXPECT_EQ(info.value().morph_optimiser, std::optional<CampaignInfo::OptimiserSpec>(local));
  EXPECT_EQ(info.value().optimiser_kind, "ga");
}

TEST(CampaignStore, KeepsTheSpotCheckFraction) {
  testing::TempDir dir;
  auto store = std::move(Store::open(dir.file("c.db"))).value();
  ASSERT_TRUE(store->put_model("h0", "homo", "<model/>").get().ok());
  CampaignInfo info;
  info.name = "checked";
  info.model_hash = "h0";
  info.optimiser_kind = "ga";
  info.optimiser_params = params().to_text();
  info.spot_check_fraction = 0.5;
  RunInfo run;
  run.name = "checked round 0";
  run.model_hash = "h0";
  run.ga_params = info.optimiser_params;
  run.spot_check_fraction = 0.5;
  const auto id = store->create_campaign(info, run, *ga(5)).get();
  ASSERT_TRUE(id.ok()) << to_string(id.errors());
  auto reader = std::move(StoreReader::open(dir.file("c.db"))).value();
  EXPECT_EQ(reader->campaign(id.value()).value().spot_check_fraction, 0.5);
  const auto rounds = reader->campaign_rounds(id.value()).value();
  ASSERT_EQ(rounds.size(), 1u);
  EXPECT_EQ(reader->run_info(rounds[0].run).value().spot_check_fraction, 0.5);
}

TEST(CampaignStore, AdvanceClosesTheRoundAndStartsTheNextExactlyOnce) {
  testing::TempDir dir;
  Campaign c = make(dir.file("c.db"));
  const auto a = next_round(c.id, 0);
  const auto optimizer = ga(5 + 7919);
  auto first = c.store->advance_campaign(a, optimizer.get()).get();
  ASSERT_TRUE(first.ok()) << to_string(first.errors());
  EXPECT_EQ(first.value(), 1);
  // The same advance again (a restarted server) changes nothing.
  auto again = c.store->advance_campaign(a, optimizer.get()).get();
  ASSERT_TRUE(again.ok()) << to_string(again.errors());
  EXPECT_EQ(again.value(), 0);
  const auto rounds = c.reader->campaign_rounds(c.id).value();
  ASSERT_EQ(rounds.size(), 2u);
  EXPECT_EQ(rounds[0].good_quality, true);
  EXPECT_EQ(rounds[0].best_speed_m_s, 5.5);
  EXPECT_EQ(rounds[1].phase, 2);
  EXPECT_EQ(rounds[1].model_hash, "h1");
  EXPECT_EQ(c.reader->model_xml("h1").value(), std::optional<std::string>("<morphed/>"));
  EXPECT_EQ(c.reader->run_info(rounds[1].run).value().seed, 5u + 7919u);
  EXPECT_EQ(c.reader->campaign(c.id).value().phase, 2);

  // The last round ends the campaign with its outcome.
  CampaignAdvance end;
  end.campaign = c.id;
  end.round = 1;
  end.phase = 2;
  end.outcome = "plateau";
  ASSERT_EQ(c.store->advance_campaign(end, nullptr).get().value(), 1);
  const auto done = c.reader->campaign(c.id).value();
  EXPECT_EQ(done.state, CampaignState::done);
  EXPECT_EQ(done.outcome, std::optional<std::string>("plateau"));
  EXPECT_EQ(c.reader->campaign_rounds(c.id).value().size(), 2u);
}

TEST(CampaignStore, PauseResumeCancelCarryTheOpenRunAlong) {
  testing::TempDir dir;
  Campaign c = make(dir.file("c.db"));
  const std::int64_t run = c.reader->campaign_rounds(c.id).value()[0].run;
  ASSERT_EQ(c.store->set_campaign_state(c.id, CampaignState::paused).get().value(), 1);
  EXPECT_EQ(c.reader->run_info(run).value().state, RunState::paused);
  // A paused campaign does not advance.
  const auto optimizer = ga(1);
  EXPECT_EQ(c.store->advance_campaign(next_round(c.id, 0), optimizer.get()).get().value(), 0);
  ASSERT_EQ(c.store->set_campaign_state(c.id, CampaignState::running).get().value(), 1);
  EXPECT_EQ(c.reader->run_info(run).value().state, RunState::running);
  ASSERT_EQ(c.store->set_campaign_state(c.id, CampaignState::cancelled).get().value(), 1);
  EXPECT_EQ(c.reader->run_info(run).value().state, RunState::cancelled);
  EXPECT_EQ(c.store->set_campaign_state(c.id, CampaignState::running).get().value(), 0);  // ended for good
}

// The end of phase 1 without a good-quality try: what closes round `round`
// and ends the campaign.
CampaignAdvance no_more_tries(std::int64_t campaign, int round) {
  CampaignAdvance a;
  a.campaign = campaign;
  a.round = round;
  a.best_speed_m_s = 3.5;
  a.best_distance_m = 10.5;
  a.good_quality = false;
  a.phase = 1;
  a.outcome = "no good-quality gait (no fall, at least 15 m) in 5 tries";
  return a;
}

TEST(CampaignStore, MoreTriesReopenAPhaseOneThatEndedWithoutAGoodGait) {
  testing::TempDir dir;
  Campaign c = make(dir.file("c.db"));
  EXPECT_EQ(c.store->extend_campaign(c.id, 7, 0).get().value(), 0);  // still running
  ASSERT_EQ(c.store->advance_campaign(no_more_tries(c.id, 0), nullptr).get().value(), 1);
  ASSERT_EQ(c.reader->campaign(c.id).value().state, CampaignState::done);
  EXPECT_EQ(c.store->extend_campaign(c.id, 5, 0).get().value(), 0);  // no more than it had (5)
  ASSERT_EQ(c.store->extend_campaign(c.id, 7, 0).get().value(), 1);
  const auto info = c.reader->campaign(c.id).value();
  EXPECT_EQ(info.state, CampaignState::running);
  EXPECT_EQ(info.max_tries, 7);
  EXPECT_EQ(info.outcome, std::nullopt);
  // The last try is open again, with what it found: a server advances it
  // once more, now to the next try.
  const auto rounds = c.reader->campaign_rounds(c.id).value();
  ASSERT_EQ(rounds.size(), 1u);
  EXPECT_EQ(rounds[0].good_quality, false);
  EXPECT_EQ(rounds[0].best_speed_m_s, 3.5);
  CampaignAdvance next = next_round(c.id, 0);
  next.good_quality = false;
  next.phase = 1;
  const auto optimizer = ga(5 + 7919);
  ASSERT_EQ(c.store->advance_campaign(next, optimizer.get()).get().value(), 1);
  EXPECT_EQ(c.reader->campaign_rounds(c.id).value().size(), 2u);
  EXPECT_EQ(c.store->extend_campaign(c.id, 9, 0).get().value(), 0);  // running again
}

TEST(CampaignStore, BridgingRoundsReopenAPhaseOneThatEndedWithoutAGoodGait) {
  testing::TempDir dir;
  Campaign c = make(dir.file("c.db"));
  ASSERT_EQ(c.store->advance_campaign(no_more_tries(c.id, 0), nullptr).get().value(), 1);
  EXPECT_EQ(c.store->extend_campaign(c.id, 4, 3).get().value(), 0);  // fewer tries than it had
  ASSERT_EQ(c.store->extend_campaign(c.id, 5, 3).get().value(), 1);
  const auto info = c.reader->campaign(c.id).value();
  EXPECT_EQ(info.state, CampaignState::running);
  EXPECT_EQ(info.max_tries, 5);
  EXPECT_EQ(info.bridge_rounds, 3);
  EXPECT_EQ(c.reader->campaign_rounds(c.id).value().size(), 1u);
}

TEST(CampaignStore, ACampaignThatEndedWhileBridgingGetsMoreBridgingRoundsOnly) {
  testing::TempDir dir;
  Campaign c = make(dir.file("c.db"));
  CampaignAdvance bridge = next_round(c.id, 0);  // a try that is not good quality, then a bridging round
  bridge.good_quality = false;
  const auto optimizer = ga(5 + 7919);
  ASSERT_EQ(c.store->advance_campaign(bridge, optimizer.get()).get().value(), 1);
  CampaignAdvance end;
  end.campaign = c.id;
  end.round = 1;
  end.phase = 2;
  end.outcome = "no good-quality gait in 1 try and 1 bridging round";
  ASSERT_EQ(c.store->advance_campaign(end, nullptr).get().value(), 1);
  EXPECT_EQ(c.store->extend_campaign(c.id, 6, 2).get().value(), 0);  // not more tries
  ASSERT_EQ(c.store->extend_campaign(c.id, 5, 2).get().value(), 1);
  const auto info = c.reader->campaign(c.id).value();
  EXPECT_EQ(info.state, CampaignState::running);
  EXPECT_EQ(info.phase, 2);
  EXPECT_EQ(info.bridge_rounds, 2);
}

TEST(CampaignStore, MoreTriesAreRefusedOnceACampaignReachedPhaseTwo) {
  testing::TempDir dir;
  Campaign c = make(dir.file("c.db"));
  const auto optimizer = ga(5 + 7919);
  ASSERT_EQ(c.store->advance_campaign(next_round(c.id, 0), optimizer.get()).get().value(), 1);
  CampaignAdvance end;
  end.campaign = c.id;
  end.round = 1;
  end.phase = 2;
  end.outcome = "plateau";
  ASSERT_EQ(c.store->advance_campaign(end, nullptr).get().value(), 1);
  EXPECT_EQ(c.store->extend_campaign(c.id, 9, 0).get().value(), 0);
  EXPECT_EQ(c.reader->campaign(c.id).value().state, CampaignState::done);
  EXPECT_EQ(c.reader->campaign(c.id).value().max_tries, 5);
}

TEST(CampaignStore, ACancelledCampaignGetsNoMoreTries) {
  testing::TempDir dir;
  Campaign c = make(dir.file("c.db"));
  ASSERT_EQ(c.store->set_campaign_state(c.id, CampaignState::cancelled).get().value(), 1);
  EXPECT_EQ(c.store->extend_campaign(c.id, 9, 0).get().value(), 0);
  EXPECT_EQ(c.reader->campaign(c.id).value().state, CampaignState::cancelled);
}

TEST(CampaignStore, ACampaignsFirstRunMustBeOnItsModel) {
  testing::TempDir dir;
  auto store = std::move(Store::open(dir.file("c.db"))).value();
  CampaignInfo info;
  info.name = "x";
  info.model_hash = "h0";
  RunInfo run;
  run.name = "x";
  run.model_hash = "other";
  const auto r = store->create_campaign(info, run, *ga(1)).get();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(to_string(r.errors()).find("its first run is not on its model"), std::string::npos);
}

TEST(CampaignStore, EveryDeclaredSettingSurvivesAnImport) {
  const CampaignInfo defaults;
  CampaignInfo c = testing::every_setting_changed();
  for (const CampaignField& f : campaign_fields())
    std::visit([&](auto member) { EXPECT_NE(c.*member, defaults.*member) << f.column << " is left at its default"; },
               f.member);
  testing::TempDir dir;
  auto store = std::move(Store::open(dir.file("c.db"))).value();
  CampaignRound round;
  round.round = 0;
  round.model_hash = "h0";
  round.good_quality = true;
  round.best_fitness = 15.5;
  const auto id = store->import_campaign(c, {round}, {{"h0", "<model/>"}}).get();
  ASSERT_TRUE(id.ok()) << to_string(id.errors());
  auto reader = std::move(StoreReader::open(dir.file("c.db"))).value();
  c.id = id.value();
  EXPECT_TRUE(reader->campaign(id.value()).value() == c);
}

}  // namespace
}  // namespace strider::store
