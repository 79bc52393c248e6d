// A campaign through the real server and clients: its rounds are ordinary
// runs the server starts one after another, each the in-process reference
// run for its seed; a campaign that never finds a good-quality gait ends
// after --max-tries, saying so.
#include <filesystem>
#include <fstream>

#include "server/store/sqlite_db.hpp"
#include "tests/integration/integration_fixture.hpp"

namespace strider::integration {
namespace {

class CampaignLoopback : public IntegrationTest {
 protected:
  // Campaign 1 of `db` reaches "done" within 90 s while `server` runs;
  // `status_json` is its last `strider campaign status --json`.
  bool wait_for_campaign_done(const std::string& db, ChildProcess* server, std::string& status_json) {
    return wait_until(
        [&] {
          status_json = strider({"campaign", "status", "--db", db, "--campaign", "1", "--json"}).out;
          return parse_json(status_json).value("state", "") == "done";
        },
        seconds(90), {server});
  }
};

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

TEST_F(CampaignLoopback, EndsAfterMaxTriesWhenNoGaitIsGoodQuality) {
  const std::string db = path("c.db");
  const auto created = strider({"campaign", "create", "--db", db, "--model", kModelsDir + "/test-biped.xml", "--population",
                                "10", "--generations", "2", "--try-generations", "3", "--stall-generations", "0",
                                "--max-tries", "2", "--seed", "3", "--morph-optimiser", "cmaes", "--morph-population",
                                "6", "--morph-sigma0", "0.05", "--spot-check-fraction", "0.5",
                                "--good-quality-distance", "40"});
  ASSERT_EQ(created.status, 0) << created.err;
  ASSERT_EQ(created.out, "1\n");
  // The bar is the campaign model's, and status states it.
  EXPECT_NE(strider({"campaign", "status", "--db", db, "--campaign", "1"}).out.find(
                "quality   good when: no fall, at least 40 m in 3 s, still up at half the step"),
            std::string::npos);
  const ServerProcess server = start_server(db);
  ASSERT_TRUE(server.process);
  for (const char* id : {"alpha", "beta"}) start_client(server.address, id);
  std::string status;
  const bool ended = wait_for_campaign_done(db, server.process, status);
  ASSERT_TRUE(ended) << status;
  EXPECT_TRUE(parse_json(status)["rounds"].is_array()) << status;
  EXPECT_NE(status.find("\"outcome\":\"no good-quality gait (no fall, at least 40 m) in 2 tries"), std::string::npos)
      << status;
  EXPECT_TRUE(parse_json(status)["top_speed_m_s"].is_null()) << status;
  EXPECT_EQ(parse_json(status)["good_quality_distance_m"], 40.0) << status;
  // Two rounds, each a run of its own seed, each the reference run.
  auto reader = open_reader(db);
  ASSERT_TRUE(reader);
  const auto rounds = reader->campaign_rounds(1);
  ASSERT_TRUE(rounds.ok());
  ASSERT_EQ(rounds.value().size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    const auto& round = rounds.value()[r];
    EXPECT_EQ(round.phase, 1);
    EXPECT_EQ(round.good_quality, false);
    const auto info = reader->run_info(round.run);
    ASSERT_TRUE(info.ok());
    EXPECT_EQ(info.value().seed, 3u + 7919u * r);
    // Each try ran with the tries' own generation limit.
    EXPECT_NE(info.value().ga_params.find("max_generations = 3\n"), std::string::npos) << info.value().ga_params;
    EXPECT_EQ(info.value().spot_check_fraction, 0.5);  // the campaign's, for every round
    EXPECT_EQ(info.value().state, store::RunState::done);
    expect_same_run(stored_history(db, round.run), reference_for(db, round.run));
  }
  EXPECT_NE(server.process->output().find("campaign 1 round 0 done (not good quality): round 1 starts"), std::string::npos)
      << server.process->output();
  // The record: exported, imported into a new database (same rounds and
  // bests, checked by re-simulation), and refused when edited.
  const std::string rec = path("record");
  const auto ex = strider({"campaign", "export", "--db", db, "--campaign", "1", "-o", rec});
  ASSERT_EQ(ex.status, 0) << ex.err;
  const auto im = strider({"campaign", "import", rec, "--db", path("copy.db")});
  ASSERT_EQ(im.status, 0) << im.err;
  const auto copied = strider({"campaign", "status", "--db", path("copy.db"), "--campaign", "1", "--json"});
  EXPECT_EQ(parse_json(copied.out).value("state", "?"), "done") << copied.out;
  EXPECT_EQ(parse_json(copied.out)["outcome"], parse_json(status)["outcome"]) << copied.out;
  {
    auto copy_reader = open_reader(path("copy.db"));
    ASSERT_TRUE(copy_reader);
    const auto copy_rounds = copy_reader->campaign_rounds(1);
    ASSERT_TRUE(copy_rounds.ok());
    ASSERT_EQ(copy_rounds.value().size(), 2u);
    const auto best = reader->best_genome(rounds.value()[1].run);
    ASSERT_TRUE(best.ok() && best.value());
    EXPECT_TRUE(same_bits(copy_rounds.value()[1].best_genes, best.value()->genes));
    EXPECT_EQ(copy_rounds.value()[1].run, 0);  // imported rounds have no run here
    EXPECT_EQ(copy_reader->campaign(1).value().try_optimiser_params, reader->campaign(1).value().try_optimiser_params);
    EXPECT_TRUE(reader->campaign(1).value().try_optimiser_params.has_value());
    // The morphing rounds' own optimiser (never used here: no try was good
    // quality) is kept in the record and comes back on import.
    const auto morph = reader->campaign(1).value().morph_optimiser;
    ASSERT_TRUE(morph.has_value());
    EXPECT_EQ(morph->kind, "cmaes");
    EXPECT_NE(morph->params.find("sigma0_fraction = 0.05\n"), std::string::npos) << morph->params;
    EXPECT_NE(morph->params.find("population_size = 6\n"), std::string::npos) << morph->params;
    EXPECT_EQ(copy_reader->campaign(1).value().morph_optimiser, morph);
  }
  // The imported campaign exports the same record (rounds without runs keep
  // their bests and costs).
  const auto again = strider({"campaign", "export", "--db", path("copy.db"), "--campaign", "1", "-o", path("record2")});
  ASSERT_EQ(again.status, 0) << again.err;
  const std::string original = read_file(rec + "/campaign.json"), copy = read_file(path("record2") + "/campaign.json");
  const Json original_record = parse_json(original), copy_record = parse_json(copy);
  EXPECT_EQ(copy_record["evaluations"], original_record["evaluations"]);
  ASSERT_EQ(copy_record["rounds"].size(), original_record["rounds"].size());
  for (std::size_t r = 0; r < original_record["rounds"].size(); ++r)
    EXPECT_EQ(copy_record["rounds"][r]["best_genome"], original_record["rounds"][r]["best_genome"]) << "round " << r;
  std::string json = read_file(rec + "/campaign.json");
  const auto at = json.find("\"best_fitness\":");
  ASSERT_NE(at, std::string::npos);
  json.insert(at + std::string("\"best_fitness\":").size(), "1");  // an edited number
  write_file(rec + "/campaign.json", json);
  const auto bad = strider({"campaign", "import", rec, "--db", path("edited.db")});
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("round 0"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("best_fitness"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("does not reproduce on this build"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(path("edited.db")));  // checked before any database is touched
  // Invalid optimiser parameters for the tries are refused, naming the field.
  std::string params = original;
  const std::string key = "\"try_optimiser_params\":\"";
  const auto p = params.find(key);
  ASSERT_NE(p, std::string::npos) << original;
  params.insert(p + key.size(), "tournament_size = 0\\n");
  write_file(rec + "/campaign.json", params);
  const auto bad_params = strider({"campaign", "import", rec, "--db", path("edited.db")});
  EXPECT_EQ(bad_params.status, 1);
  EXPECT_NE(bad_params.err.find("try_optimiser_params"), std::string::npos) << bad_params.err;
  EXPECT_FALSE(std::filesystem::exists(path("edited.db")));

  // Pausing an ended campaign is refused, naming why.
  const auto pause = strider({"campaign", "pause", "--db", db, "--campaign", "1"});
  EXPECT_EQ(pause.status, 2);
  EXPECT_NE(pause.err.find("campaign 1 is done; only a running campaign can be paused"), std::string::npos) << pause.err;
}

// kill -9 the server in the middle of a campaign's second round and start it
// again: the campaign ends as an uninterrupted one would, every round the
// reference run of its seed.
// A round that cannot be planned (here: the tries' optimiser parameters
// edited into nonsense in the database) pauses the campaign, saying why,
// instead of leaving it "running" with nothing to run; once put right,
// `campaign resume` goes on from the round already done.
TEST_F(CampaignLoopback, ARoundThatCannotBePlannedPausesTheCampaignSayingWhy) {
  const std::string db = path("c.db");
  const auto created = strider({"campaign", "create", "--db", db, "--model", kModelsDir + "/test-biped.xml", "--population",
                                "10", "--generations", "2", "--try-generations", "3", "--stall-generations", "0",
                                "--max-tries", "2", "--seed", "3"});
  ASSERT_EQ(created.status, 0) << created.err;
  std::string good_params;
  const auto set_try_params = [&](const std::string& text) {
    auto conn = store::SqliteDb::open(db, false, store::Durability::full, false);
    ASSERT_TRUE(conn.ok());
    auto st = conn.value().prepare("UPDATE campaigns SET try_optimiser_params = ?1 WHERE id = 1");
    ASSERT_TRUE(st.ok());
    st.value().bind(1, text);
    ASSERT_TRUE(st.value().step().ok());
  };
  good_params = *open_reader(db)->campaign(1).value().try_optimiser_params;
  ASSERT_NO_FATAL_FAILURE(set_try_params("population_size = banana\n"));
  const ServerProcess server = start_server(db);
  ASSERT_TRUE(server.process);
  start_client(server.address, "alpha");
  std::string status;
  const bool paused = wait_until(
      [&] {
        status = strider({"campaign", "status", "--db", db, "--campaign", "1", "--json"}).out;
        return parse_json(status).value("state", "") == "paused";
      },
      seconds(60), {server.process});
  ASSERT_TRUE(paused) << status;
  const std::string outcome = parse_json(status).value("outcome", "");
  EXPECT_NE(outcome.find("paused: round 1 cannot be planned"), std::string::npos) << outcome;
  EXPECT_NE(outcome.find("population_size"), std::string::npos) << outcome;  // names what is wrong
  EXPECT_NE(server.process->output().find("campaign 1 paused: round 1 cannot be planned"), std::string::npos)
      << server.process->output();
  const auto round0 = open_reader(db)->campaign_rounds(1).value();
  ASSERT_EQ(round0.size(), 1u);  // the round that ran is kept, still open
  // Put right and resumed: the second try runs and the campaign ends.
  ASSERT_NO_FATAL_FAILURE(set_try_params(good_params));
  const auto resumed = strider({"campaign", "resume", "--db", db, "--campaign", "1"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  ASSERT_TRUE(wait_for_campaign_done(db, server.process, status)) << status;
  const auto rounds = open_reader(db)->campaign_rounds(1).value();
  ASSERT_EQ(rounds.size(), 2u);
  EXPECT_EQ(rounds[0].run, round0[0].run);
  EXPECT_NE(status.find("\"outcome\":\"no good-quality gait (no fall, at least 15 m) in 2 tries"), std::string::npos)
      << status;
}

TEST_F(CampaignLoopback, ServerKilledMidCampaignAndRestartedEndsTheSame) {
  const std::string db = path("c.db");
  const auto created = strider({"campaign", "create", "--db", db, "--model", kModelsDir + "/test-biped.xml", "--population",
                                "10", "--generations", "4", "--stall-generations", "0", "--max-tries", "3", "--seed", "8"});
  ASSERT_EQ(created.status, 0) << created.err;
  ServerProcess server = start_server(db, "127.0.0.1:0", {"--lease-seconds", "2"});
  ASSERT_TRUE(server.process);
  for (const char* id : {"alpha", "beta"}) start_client(server.address, id, {"--eval-delay-ms", "20"});
  auto reader = open_reader(db);
  ASSERT_TRUE(reader);
  ASSERT_TRUE(wait_until(
      [&] {
        const auto rounds = reader->campaign_rounds(1);
        if (!rounds.ok() || rounds.value().size() < 2) return false;
        const auto s = status(db, rounds.value()[1].run);
        return s && s->evaluations > 5;
      },
      seconds(60), {server.process}));
  server.process->kill_now();
  server = start_server(db, "127.0.0.1:" + std::to_string(server.port), {"--lease-seconds", "2"});
  ASSERT_TRUE(server.process);
  std::string status_json;
  ASSERT_TRUE(wait_for_campaign_done(db, server.process, status_json)) << status_json;
  EXPECT_NE(status_json.find("in 3 tries"), std::string::npos) << status_json;
  const auto rounds = reader->campaign_rounds(1);
  ASSERT_TRUE(rounds.ok());
  ASSERT_EQ(rounds.value().size(), 3u);
  for (std::size_t r = 0; r < 3; ++r) {
    const auto info = reader->run_info(rounds.value()[r].run);
    ASSERT_TRUE(info.ok());
    EXPECT_EQ(info.value().seed, 8u + 7919u * r);
    expect_same_run(stored_history(db, rounds.value()[r].run), reference_for(db, rounds.value()[r].run));
  }
}

// A record exported while round 1 runs, imported into a new database on
// "another machine": a server there continues from round 0 and the campaign
// ends with the same rounds (seeds) as it would have.
TEST_F(CampaignLoopback, ImportedRecordContinuesFromItsLastCompletedRound) {
  const std::string db = path("c.db");
  ASSERT_EQ(strider({"campaign", "create", "--db", db, "--model", kModelsDir + "/test-biped.xml", "--population", "10",
                     "--generations", "3", "--stall-generations", "0", "--max-tries", "3", "--seed", "4"})
                .status,
            0);
  // One client per server: each round's end waits --verification-seconds
  // for another client to take its spot checks.
  ServerProcess server = start_server(db, "127.0.0.1:0", {"--verification-seconds", "1"});
  ASSERT_TRUE(server.process);
  start_client(server.address, "alpha", {"--eval-delay-ms", "20"});
  auto reader = open_reader(db);
  ASSERT_TRUE(reader);
  ASSERT_TRUE(wait_until([&] { return reader->campaign_rounds(1).value().size() >= 2; }, seconds(60), {server.process}));
  server.process->kill_now();
  const std::string rec = path("record");
  ASSERT_EQ(strider({"campaign", "export", "--db", db, "--campaign", "1", "-o", rec}).status, 0);
  const std::string other = path("other.db");
  const auto im = strider({"campaign", "import", rec, "--db", other});
  ASSERT_EQ(im.status, 0) << im.err;
  EXPECT_NE(im.err.find("with 1 completed round(s); a running server continues from the last one"), std::string::npos)
      << im.err;
  ServerProcess there = start_server(other, "127.0.0.1:0", {"--verification-seconds", "1"});
  ASSERT_TRUE(there.process);
  start_client(there.address, "beta");
  std::string st;
  ASSERT_TRUE(wait_for_campaign_done(other, there.process, st)) << st;
  EXPECT_NE(st.find("in 3 tries"), std::string::npos) << st;
  auto other_reader = open_reader(other);
  const auto rounds = other_reader->campaign_rounds(1);
  ASSERT_TRUE(rounds.ok());
  ASSERT_EQ(rounds.value().size(), 3u);
  EXPECT_EQ(rounds.value()[0].run, 0);  // imported
  for (std::size_t r = 1; r < 3; ++r) {
    const auto info = other_reader->run_info(rounds.value()[r].run);
    ASSERT_TRUE(info.ok());
    EXPECT_EQ(info.value().seed, 4u + 7919u * r);
    expect_same_run(stored_history(other, rounds.value()[r].run), reference_for(other, rounds.value()[r].run));
  }
}

// The method repeats runs until one is good quality, so --max-tries is only
// a budget: a campaign that ended in phase 1 without a good-quality gait,
// given more tries, goes on with the next seed as if created with them, and
// so does its exported record imported elsewhere.
TEST_F(CampaignLoopback, AnEndedPhaseOneGivenMoreTriesGoesOnAsIfCreatedWithThem) {
  const std::string db = path("c.db");
  ASSERT_EQ(strider({"campaign", "create", "--db", db, "--model", kModelsDir + "/test-biped.xml", "--population", "10",
                     "--generations", "3", "--stall-generations", "0", "--max-tries", "1", "--seed", "6"})
                .status,
            0);
  ServerProcess server = start_server(db, "127.0.0.1:0", {"--verification-seconds", "1"});
  ASSERT_TRUE(server.process);
  start_client(server.address, "alpha");
  std::string st;
  ASSERT_TRUE(wait_for_campaign_done(db, server.process, st)) << st;
  ASSERT_NE(st.find("no good-quality gait"), std::string::npos) << st;
  const std::string rec = path("record");
  ASSERT_EQ(strider({"campaign", "export", "--db", db, "--campaign", "1", "-o", rec}).status, 0);

  const auto same = strider({"campaign", "extend", "--db", db, "--campaign", "1", "--max-tries", "1"});
  EXPECT_EQ(same.status, 2);
  EXPECT_NE(same.err.find("--max-tries 1: campaign 1 has had 1 tries; give more than that"), std::string::npos)
      << same.err;
  const auto more = strider({"campaign", "extend", "--db", db, "--campaign", "1", "--max-tries", "2"});
  ASSERT_EQ(more.status, 0) << more.err;
  EXPECT_EQ(more.out, "campaign 1: up to 2 tries (had 1); a running server plans its next round\n");
  const auto twice = strider({"campaign", "extend", "--db", db, "--campaign", "1", "--max-tries", "3"});
  EXPECT_EQ(twice.status, 2);  // running again, not ended
  EXPECT_NE(twice.err.find("campaign 1 is running in phase 1; only a campaign that ended without a good-quality gait"),
            std::string::npos)
      << twice.err;
  ASSERT_TRUE(wait_for_campaign_done(db, server.process, st)) << st;
  EXPECT_NE(st.find("in 2 tries"), std::string::npos) << st;
  auto reader = open_reader(db);
  {
    // Bridging rounds (not the method's) for the same ended campaign: the
    // server plans again from its last try, and a bridge needs a try whose
    // best stays up, which none of these has.
    const auto bridge = strider({"campaign", "extend", "--db", db, "--campaign", "1", "--bridge-rounds", "2"});
    ASSERT_EQ(bridge.status, 0) << bridge.err;
    EXPECT_EQ(bridge.out, "campaign 1: up to 2 bridging rounds (had 0); a running server plans its next round\n");
    ASSERT_TRUE(wait_for_campaign_done(db, server.process, st)) << st;
    EXPECT_NE(st.find("in 2 tries; every try's best fell"), std::string::npos) << st;
    EXPECT_NE(st.find("so there is nothing to bridge from"), std::string::npos) << st;
    EXPECT_EQ(parse_json(st).value("bridge_rounds", -1), 2) << st;
    const auto again = strider({"campaign", "extend", "--db", db, "--campaign", "1", "--bridge-rounds", "2"});
    EXPECT_EQ(again.status, 2);
    EXPECT_NE(again.err.find("--bridge-rounds 2: campaign 1 has 2; give more than that"), std::string::npos)
        << again.err;
  }
  ASSERT_TRUE(reader);
  const auto rounds = reader->campaign_rounds(1);
  ASSERT_TRUE(rounds.ok());
  ASSERT_EQ(rounds.value().size(), 2u);
  EXPECT_EQ(reader->campaign(1).value().max_tries, 2);
  for (std::size_t r = 0; r < 2; ++r) {
    const auto info = reader->run_info(rounds.value()[r].run);
    ASSERT_TRUE(info.ok());
    EXPECT_EQ(info.value().seed, 6u + 7919u * r);
    EXPECT_EQ(rounds.value()[r].good_quality, false) << "round " << r;
    expect_same_run(stored_history(db, rounds.value()[r].run), reference_for(db, rounds.value()[r].run));
  }

  // The one-try record, imported and extended on another machine, makes the
  // same second try.
  const std::string other = path("other.db");
  ASSERT_EQ(strider({"campaign", "import", rec, "--db", other}).status, 0);
  ASSERT_EQ(strider({"campaign", "extend", "--db", other, "--campaign", "1", "--max-tries", "2"}).status, 0);
  ServerProcess there = start_server(other, "127.0.0.1:0", {"--verification-seconds", "1"});
  ASSERT_TRUE(there.process);
  start_client(there.address, "beta");
  ASSERT_TRUE(wait_for_campaign_done(other, there.process, st)) << st;
  EXPECT_NE(st.find("in 2 tries"), std::string::npos) << st;
  auto other_reader = open_reader(other);
  const auto copied = other_reader->campaign_rounds(1);
  ASSERT_TRUE(copied.ok());
  ASSERT_EQ(copied.value().size(), 2u);
  EXPECT_EQ(copied.value()[0].run, 0);  // imported
  const auto best = reader->best_genome(rounds.value()[1].run);
  const auto copy_best = other_reader->best_genome(copied.value()[1].run);
  ASSERT_TRUE(best.ok() && best.value() && copy_best.ok() && copy_best.value());
  EXPECT_TRUE(same_bits(copy_best.value()->genes, best.value()->genes));
}

// A branch of a record: its tries kept (--rounds), its morphing rounds given
// new settings (--morph-FLAG). The server morphs from the kept good-quality
// try exactly as the record's campaign did (the same round-1 model, seed
// and start), only with the new optimiser settings. Refused, with the round
// named, when a kept round is a morphing round the new settings would not
// have made.
TEST_F(CampaignLoopback, ABranchOfARecordsTriesMorphsWithItsNewSettings) {
  const std::string rec = std::string(STRIDER_RECORDS_DIR) + "/homo";  // round 0 a good-quality try, rounds 1-5 morphing
  const auto too_late = strider({"campaign", "import", rec, "--db", path("late.db"), "--rounds", "2",
                                 "--morph-generations", "1"});
  EXPECT_EQ(too_late.status, 2);
  EXPECT_NE(too_late.err.find("round 1 is a morphing round"), std::string::npos) << too_late.err;
  const auto too_many = strider({"campaign", "import", rec, "--db", path("late.db"), "--rounds", "7"});
  EXPECT_EQ(too_many.status, 2);
  EXPECT_NE(too_many.err.find("the record has 6 completed round(s)"), std::string::npos) << too_many.err;
  EXPECT_FALSE(std::filesystem::exists(path("late.db")));  // refused before any database is touched

  // A prefix alone: the campaign as it stood after round 2, running again.
  const auto prefix = strider({"campaign", "import", rec, "--db", path("prefix.db"), "--rounds", "3"});
  ASSERT_EQ(prefix.status, 0) << prefix.err;
  const Json prefix_status =
      parse_json(strider({"campaign", "status", "--db", path("prefix.db"), "--campaign", "1", "--json"}).out);
  EXPECT_EQ(prefix_status.value("state", ""), "running");
  EXPECT_EQ(prefix_status["rounds"].size(), 3u);

  const std::string db = path("branch.db");
  const auto im = strider({"campaign", "import", rec, "--db", db, "--rounds", "1", "--morph-population", "4",
                           "--morph-generations", "1", "--name", "homo branch"});
  ASSERT_EQ(im.status, 0) << im.err;
  auto reader = open_reader(db);
  ASSERT_TRUE(reader);
  const store::CampaignInfo branch = reader->campaign(1).value();
  EXPECT_EQ(branch.name, "homo branch");
  EXPECT_EQ(branch.phase, 1);
  ASSERT_TRUE(branch.morph_optimiser.has_value());
  EXPECT_EQ(branch.morph_optimiser->kind, "ga");
  // The flags given over the record's own parameters, the rest kept.
  std::string expected = branch.optimiser_params;
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"population_size = ", "4"},
                                   {"max_generations = ", "1"}}) {
    const auto at = expected.find(key);
    ASSERT_NE(at, std::string::npos) << expected;
    expected.replace(at + key.size(), expected.find('\n', at) - at - key.size(), value);
  }
  EXPECT_EQ(branch.morph_optimiser->params, expected);

  ServerProcess server = start_server(db, "127.0.0.1:0", {"--verification-seconds", "1"});
  ASSERT_TRUE(server.process);
  start_client(server.address, "alpha");
  ASSERT_TRUE(wait_until(
      [&] {
        const auto rounds = reader->campaign_rounds(1);
        return rounds.ok() && rounds.value().size() >= 2 && rounds.value()[1].good_quality.has_value();
      },
      seconds(90), {server.process}));
  const auto rounds = reader->campaign_rounds(1).value();
  EXPECT_EQ(rounds[1].phase, 2);
  const Json original = parse_json(read_file(rec + "/campaign.json"));
  EXPECT_EQ(rounds[1].model_hash, original["rounds"][1].value("model_hash", ""));  // the same morph
  const auto info = reader->run_info(rounds[1].run);
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info.value().seed, 1u + 7919u);
  EXPECT_EQ(info.value().ga_params, expected);
  EXPECT_EQ(rounds[1].evaluations, std::optional<std::int64_t>(4));  // one generation of 4
}

}  // namespace
}  // namespace strider::integration
