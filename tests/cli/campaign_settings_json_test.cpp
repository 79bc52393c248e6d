// A campaign's settings in its JSON (cli/campaign_settings_json.hpp): what
// is written reads back equal, an older record without a later setting
// keeps its default, and a bad value is named.
#include "cli/campaign_settings_json.hpp"

#include <gtest/gtest.h>

#include "tests/store/every_campaign_setting.hpp"

namespace strider::cli {
namespace {

store::CampaignInfo changed() { return store::testing::every_setting_changed(); }

nlohmann::json written(const store::CampaignInfo& c) {
  Json j = Json::object();
  write_campaign_settings(j, c);
  return nlohmann::json::parse(j.dump());
}

TEST(CampaignSettingsJson, WhatIsWrittenReadsBackEqual) {
  const store::CampaignInfo c = changed();
  store::CampaignInfo back;
  EXPECT_FALSE(read_campaign_settings(written(c), back));
  EXPECT_TRUE(back == c);
  store::CampaignInfo plain;  // defaults, no optional texts, no morphing optimiser
  plain.name = "plain";
  plain.optimiser_kind = "ga";
  back = changed();
  EXPECT_FALSE(read_campaign_settings(written(plain), back));
  EXPECT_TRUE(back == plain);
}

TEST(CampaignSettingsJson, AnOlderRecordKeepsTheDefaultOfALaterSetting) {
  nlohmann::json j = written(changed());
  j.erase("spot_check_fraction");
  store::CampaignInfo back;
  EXPECT_FALSE(read_campaign_settings(j, back));
  EXPECT_EQ(back.spot_check_fraction, store::CampaignInfo{}.spot_check_fraction);
}

TEST(CampaignSettingsJson, ABadValueIsNamed) {
  struct Case {
    const char* key;
    nlohmann::json value;
    std::string message;
  };
  for (const Case& c : std::initializer_list<Case>{
           {"max_tries", 0, "missing or not a valid value"},
           {"phase", 3, "missing or not a valid value"},
           {"seed", -1, "missing or not a valid value"},
           {"name", 5, "missing or not a valid value"},
           {"plateau", 2.0, "must be a number in [0, 1]"},
           {"spot_check_fraction", "x", "must be a number in [0, 1]"},
           {"outcome", 1, "not a string or null"},
           {"state", "sleeping", "missing, or not running, paused, done or cancelled"},
       }) {
    nlohmann::json j = written(changed());
    j[c.key] = c.value;
    store::CampaignInfo back;
    const auto problem = read_campaign_settings(j, back);
    ASSERT_TRUE(problem) << c.key;
    EXPECT_EQ(problem->first, c.key);
    EXPECT_EQ(problem->second, c.message) << c.key;
  }
  nlohmann::json j = written(changed());
  j.erase("optimiser");
  store::CampaignInfo back;
  EXPECT_EQ(read_campaign_settings(j, back)->first, "optimiser");
}

}  // namespace
}  // namespace strider::cli
