// A campaign through the real server and clients: its rounds are ordinary
// runs the server starts one after another, each the in-process reference
// run for its seed; a campaign that never finds a good-quality gait ends
// after --max-tries, saying so.
#include "tests/integration/integration_fixture.hpp"

namespace strider::integration {
namespace {

class CampaignLoopback : public IntegrationTest {};

TEST_F(CampaignLoopback, EndsAfterMaxTriesWhenNoGaitIsGoodQuality) {
  const std::string db = path("c.db");
  const auto created = strider({"campaign", "create", "--db", db, "--model", kModelsDir + "/test-biped.xml", "--population",
                                "10", "--generations", "2", "--stall-generations", "0", "--max-tries", "2", "--seed", "3"});
  ASSERT_EQ(created.status, 0) << created.err;
  ASSERT_EQ(created.out, "1\n");
  const ServerProcess server = start_server(db);
  ASSERT_TRUE(server.process);
  for (const char* id : {"alpha", "beta"}) start_client(server.address, id);
  std::string status;
  const bool ended = wait_until(
      [&] {
        status = strider({"campaign", "status", "--db", db, "--campaign", "1", "--json"}).out;
        return json_raw(status, "state").value_or("") == "\"done\"";
      },
      seconds(90), {server.process});
  ASSERT_TRUE(ended) << status;
  EXPECT_EQ(json_raw(status, "rounds").value_or("?").substr(0, 1), "[") << status;
  EXPECT_NE(status.find("\"outcome\":\"no good-quality gait (no fall, at least 15 m) in 2 tries"), std::string::npos)
      << status;
  EXPECT_EQ(json_raw(status, "top_speed_m_s").value_or("?"), "null") << status;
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
    EXPECT_EQ(info.value().state, store::RunState::done);
    expect_same_run(stored_history(db, round.run), reference_for(db, round.run));
  }
  EXPECT_NE(server.process->output().find("campaign 1 round 0 done (not good quality): round 1 starts"), std::string::npos)
      << server.process->output();
  // Pausing an ended campaign is refused, naming why.
  const auto pause = strider({"campaign", "pause", "--db", db, "--campaign", "1"});
  EXPECT_EQ(pause.status, 2);
  EXPECT_NE(pause.err.find("campaign 1 is done; only a running campaign can be paused"), std::string::npos) << pause.err;
}

// kill -9 the server in the middle of a campaign's second round and start it
// again: the campaign ends as an uninterrupted one would, every round the
// reference run of its seed.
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
  ASSERT_TRUE(wait_until(
      [&] {
        status_json = strider({"campaign", "status", "--db", db, "--campaign", "1", "--json"}).out;
        return json_raw(status_json, "state").value_or("") == "\"done\"";
      },
      seconds(90), {server.process}))
      << status_json;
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

}  // namespace
}  // namespace strider::integration
