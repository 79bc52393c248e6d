// Every committed campaign record (results/*/campaign.json,
// results/seed-spread/*/campaign.json and results/experiments/*/campaign.json)
// re-simulates on this build to what it records, bit for bit; the campaign
// records (not the experiments) also pass
// the checks `strider campaign import` makes (cli/campaign_record.hpp:
// model hashes, genome files, fitness, the good-quality rule); the recorded
// metrics (distance, speed, cycle time, stride length, duty
// factor, energies) are this build's. A difference names the record, the
// round and the field.
#include <gtest/gtest.h>

#include <bit>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli/campaign_record.hpp"

namespace strider {
namespace {

// Campaign records (the species' and the seed-spread campaigns); with
// experiments, also the historical ones under results/experiments (made
// under earlier rules: they re-simulate, but are not records a campaign can
// continue from).
std::vector<std::string> records(bool experiments) {
  std::vector<std::string> out;
  for (const char* root : {STRIDER_RESULTS_DIR, STRIDER_RESULTS_DIR "/seed-spread", STRIDER_RESULTS_DIR "/experiments"}) {
    if (!experiments && std::string(root).ends_with("/experiments")) continue;
    if (!std::filesystem::is_directory(root)) continue;
    for (const auto& d : std::filesystem::directory_iterator(root))
      if (std::filesystem::exists(d.path() / "campaign.json")) out.push_back(d.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

TEST(CommittedResults, EveryRecordReSimulatesBitForBit) {
  const auto dirs = records(true);
  ASSERT_FALSE(dirs.empty()) << "no campaign record under " STRIDER_RESULTS_DIR;
  for (const std::string& dir : dirs) {
    SCOPED_TRACE(dir);
    std::ifstream in(dir + "/campaign.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    int checked = 0;
    for (const auto& r : j["rounds"]) {
      if (!r.contains("best_genome") || !r.contains("resimulated")) continue;
      const int round = r["round"].get<int>();
      const std::string stem = dir + "/rounds/round-" + (round < 10 ? "0" : "") + std::to_string(round);
      const auto model = load_model_file(stem + ".xml");
      ASSERT_TRUE(model.ok()) << to_string(model.errors());
      std::vector<double> genes;
      for (const auto& g : r["best_genome"]) genes.push_back(g.get<double>());
      const auto e = sim::evaluate(model.value(), genes);
      ASSERT_TRUE(e.ok()) << to_string(e.errors());
      const auto& m = r["resimulated"];
      const sim::EvaluationResult& v = e.value();
      const std::pair<const char*, double> fields[] = {
          {"fitness", v.fitness}, {"distance_m", v.distance_m}, {"speed_m_s", v.speed_m_s},
          {"cycle_time_s", v.cycle_time_s}, {"stride_length_m", v.stride_length_m}, {"duty_factor", v.duty_factor},
          {"metabolic_energy_j", v.metabolic_energy_j}, {"mechanical_energy_j", v.mechanical_energy_j}};
      for (const auto& [name, value] : fields)
        EXPECT_TRUE(same(m[name].get<double>(), value))
            << dir << " round " << round << " " << name << ": recorded " << m[name].get<double>() << ", this build "
            << value;
      EXPECT_EQ(m["fell"].get<bool>(), v.fell) << dir << " round " << round << " fell";
      ++checked;
    }
    EXPECT_GT(checked, 0) << dir << " has no round with a best";
  }
}

// Each campaign record passes the import checks (hashes, genome files,
// fitness bit for bit, the good-quality rule).
TEST(CommittedResults, EveryCampaignRecordCanBeImported) {
  for (const std::string& dir : records(false)) {
    const auto rec = cli::read_campaign_record(dir);
    EXPECT_TRUE(rec.ok()) << dir << ": " << to_string(rec.errors());
  }
}

// The top gait's files are the top round's.
TEST(CommittedResults, TopFilesAreTheTopRounds) {
  for (const std::string& dir : records(true)) {
    SCOPED_TRACE(dir);
    std::ifstream in(dir + "/campaign.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j["top_round"].is_null()) continue;
    const int round = j["top_round"].get<int>();
    const std::string stem = dir + "/rounds/round-" + (round < 10 ? "0" : "") + std::to_string(round);
    auto text = [](const std::string& p) {
      std::ifstream f(p, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(f), {});
    };
    EXPECT_EQ(text(dir + "/top.xml"), text(stem + ".xml"));
    EXPECT_EQ(text(dir + "/top.genome"), text(stem + ".genome"));
  }
}

}  // namespace
}  // namespace strider
