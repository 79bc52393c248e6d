#include "common/model/model_variant.hpp"

#include <gtest/gtest.h>

#include "common/model/model_loader.hpp"
#include "tests/model/model_test_util.hpp"

namespace strider {
namespace {

bool has_item(const CompiledModel& m, const std::string& what, const std::string& note_part) {
  for (const auto& p : m.provenance)
    if (p.what == what && p.status == "DERIVED" && p.note.find(note_part) != std::string::npos) return true;
  return false;
}

TEST(ModelVariant, ReplacesSettingsAndRecordsThem) {
  const CompiledModel b = test::valid_compiled_model();
  ModelVariant v;
  v.reason = "strider run create --dt 0.001 --robust 0.01";
  v.dt_s = 0.001;
  v.start_speed_factors = robust_start_speed_factors(0.01);
  v.cycle_time_max_s = b.genome.cycle_time_max_s * 1.25;
  const auto r = make_model_variant(b, v);
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  const CompiledModel& m = r.value();
  EXPECT_EQ(m.world.dt_s, 0.001);
  EXPECT_EQ(m.evaluation.start_speed_factors, (std::vector<double>{0.99, 1.0, 1.01}));
  EXPECT_EQ(m.genome.cycle_time_max_s, b.genome.cycle_time_max_s * 1.25);
  EXPECT_EQ(m.genome.cycle_time_min_s, b.genome.cycle_time_min_s);
  EXPECT_NE(m.content_hash, b.content_hash);
  EXPECT_EQ(m.name, b.name);
  // Everything physical is unchanged.
  ASSERT_EQ(m.segments.size(), b.segments.size());
  for (std::size_t i = 0; i < m.segments.size(); ++i) {
    EXPECT_EQ(m.segments[i].mass_kg, b.segments[i].mass_kg);
    EXPECT_EQ(m.segments[i].initial_velocity_m_s, b.segments[i].initial_velocity_m_s);
  }
  EXPECT_TRUE(has_item(m, "world dt_s", b.content_hash));
  EXPECT_TRUE(has_item(m, "evaluation start_speed_factors", "--robust 0.01"));
  EXPECT_TRUE(has_item(m, "genome cycle_time_max_s", "whose bound is"));
}

TEST(ModelVariant, AnotherGoodQualityBarIsRecordedWithTheMethods) {
  const CompiledModel b = test::valid_compiled_model();
  ModelVariant v;
  v.reason = "strider campaign create --good-quality-distance 10.5";
  v.good_quality_distance_m = 10.5;
  const auto r = make_model_variant(b, v);
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  EXPECT_EQ(r.value().evaluation.good_quality_distance_m, 10.5);
  EXPECT_NE(r.value().content_hash, b.content_hash);
  EXPECT_TRUE(has_item(r.value(), "evaluation good_quality_distance_m", "the base model's bar is 15 m"));
  // A variant that leaves the bar alone keeps it.
  ModelVariant step;
  step.reason = "strider run create --dt 0.002";
  step.dt_s = 0.002;
  EXPECT_EQ(make_model_variant(r.value(), step).value().evaluation.good_quality_distance_m, 10.5);
}

TEST(ModelVariant, AppliedTwiceKeepsOneItemPerSetting) {
  ModelVariant v;
  v.reason = "a";
  v.dt_s = 0.002;
  const auto once = make_model_variant(test::valid_compiled_model(), v);
  ASSERT_TRUE(once.ok());
  v.dt_s = 0.0005;
  const auto twice = make_model_variant(once.value(), v);
  ASSERT_TRUE(twice.ok());
  int items = 0;
  for (const auto& p : twice.value().provenance) items += p.what == "world dt_s";
  EXPECT_EQ(items, 1);
  EXPECT_EQ(twice.value().world.dt_s, 0.0005);
}

TEST(ModelVariant, InvalidSettingIsADiagnostic) {
  ModelVariant v;
  v.reason = "test";
  v.start_speed_factors = std::vector<double>{3.0};
  const auto r = make_model_variant(test::valid_compiled_model(), v);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(to_string(r.errors()).find("factor 3 is outside [0.5, 2]"), std::string::npos) << to_string(r.errors());
}

}  // namespace
}  // namespace strider
