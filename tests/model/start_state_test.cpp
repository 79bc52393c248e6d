// <start_state>: an explicit start state replaces the start-pose rules;
// every way it can be wrong is named.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/model/model_loader.hpp"
#include "common/model/model_variant.hpp"
#include "tests/model/model_test_util.hpp"

namespace strider {
namespace {

// The model's own rule-made start state, as an explicit one.
StartState own_state(const CompiledModel& m, double phase) {
  StartState s;
  s.phase = phase;
  for (const Segment& seg : m.segments)
    s.bodies.push_back({seg.initial_com_m, seg.initial_angle_rad, seg.initial_velocity_m_s, seg.initial_angular_velocity_rad_s});
  return s;
}

std::string with_state(const StartState& s) {
  ModelVariant v;
  v.reason = "test";
  v.start_state = s;
  v.start_state_note = "the test's state";
  const auto text = model_variant_text(test::valid_compiled_model(), v);
  EXPECT_TRUE(text.ok()) << to_string(text.errors());
  return text.ok() ? text.value() : "";
}

std::string first_error(const std::string& text) {
  const auto r = load_model_text(text, "m.xml");
  EXPECT_FALSE(r.ok());
  return r.ok() ? "" : r.errors().front().str();
}

// Every diagnostic of a text that must not load, one a line.
std::string all_errors(const std::string& text) {
  const auto r = load_model_text(text, "m.xml");
  EXPECT_FALSE(r.ok());
  return r.ok() ? "" : to_string(r.errors());
}

TEST(StartState, ExplicitStateReplacesTheRulesExactly) {
  const CompiledModel b = test::valid_compiled_model();
  StartState s = own_state(b, 0.25);
  s.bodies[0].velocity_m_s.x() += 0.5;  // something the rules would not give
  const auto m = load_model_text(with_state(s), "m.xml");
  ASSERT_TRUE(m.ok()) << to_string(m.errors());
  ASSERT_TRUE(m.value().start_state.has_value());
  EXPECT_EQ(m.value().start_state->phase, 0.25);
  EXPECT_TRUE(m.value().start_state->muscles.empty());
  for (std::size_t i = 0; i < b.segments.size(); ++i) {
    const Segment& seg = m.value().segments[i];
    EXPECT_EQ(seg.initial_com_m, s.bodies[i].com_m);
    EXPECT_EQ(seg.initial_angle_rad, s.bodies[i].angle_rad);
    EXPECT_EQ(seg.initial_velocity_m_s, s.bodies[i].velocity_m_s);
    EXPECT_EQ(seg.initial_angular_velocity_rad_s, s.bodies[i].angular_velocity_rad_s);
  }
  EXPECT_NE(m.value().content_hash, b.content_hash);
  // The reference speed of the Froude rule is unchanged (fall penalty, fitness scale).
  EXPECT_EQ(m.value().trunk_speed_m_s, b.trunk_speed_m_s);
  bool recorded = false;
  for (const auto& p : m.value().provenance)
    recorded = recorded || (p.what == "start_state" && p.status == "DERIVED" && p.note.find("the test's state") != std::string::npos);
  EXPECT_TRUE(recorded);
  EXPECT_FALSE(test::valid_compiled_model().start_state.has_value());
}

TEST(StartState, MuscleStatesAreAllOrNone) {
  const CompiledModel b = test::valid_compiled_model();
  StartState s = own_state(b, 0);
  for (std::size_t i = 0; i < b.muscles.size(); ++i) s.muscles.push_back({0.1 + 0.001 * i, -0.5, 0});
  const std::string text = with_state(s);
  const auto m = load_model_text(text, "m.xml");
  ASSERT_TRUE(m.ok()) << to_string(m.errors());
  ASSERT_EQ(m.value().start_state->muscles.size(), b.muscles.size());
  EXPECT_EQ(m.value().start_state->muscles[3].ce_length_m, 0.1 + 0.001 * 3);
  EXPECT_EQ(m.value().start_state->muscles[3].path_velocity_m_s, -0.5);

  const std::string one_missing =
      test::replace_once(text, "<muscle name=\"ankle_flexor_right\" ce_length_m", "<muscle name=\"ankle_flexor_left\" ce_length_m");
  EXPECT_NE(first_error(one_missing).find("second state for muscle 'ankle_flexor_left'"), std::string::npos)
      << first_error(one_missing);
  const auto r = load_model_text(one_missing, "m.xml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(to_string(r.errors()).find("none for muscle 'ankle_flexor_right' (give all or none)"), std::string::npos)
      << to_string(r.errors());
}

TEST(StartState, NamesWhatIsMissingUnknownOrRepeated) {
  const std::string text = with_state(own_state(test::valid_compiled_model(), 0));
  const std::string unknown = test::replace_once(text, "<body segment=\"foot_right\"", "<body segment=\"paw\"");
  const std::string all = all_errors(unknown);
  EXPECT_NE(all.find("names no segment: 'paw'"), std::string::npos) << all;
  EXPECT_NE(all.find("has no body for segment 'foot_right'"), std::string::npos) << all;
  EXPECT_NE(all.find("m.xml:" + std::to_string(test::line_of(unknown, "segment=\"paw\"")) + ": body in start_state"),
            std::string::npos) << all;

  const std::string twice = test::replace_once(text, "<body segment=\"foot_right\"", "<body segment=\"foot_left\"");
  EXPECT_NE(first_error(twice).find("second state for segment 'foot_left'"), std::string::npos) << first_error(twice);
}

TEST(StartState, RejectsAPhaseOutsideACycle) {
  const std::string text = with_state(own_state(test::valid_compiled_model(), 0.5));
  const std::string e = first_error(test::replace_once(text, "phase=\"0.5\"", "phase=\"1\""));
  EXPECT_NE(e.find("phase"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 1)"), std::string::npos) << e;
}

TEST(StartState, RejectsBodiesThatDoNotFitTogether) {
  StartState s = own_state(test::valid_compiled_model(), 0);
  s.bodies[0].com_m.x() += 0.05;  // the trunk moved away from both hips
  const std::string all = all_errors(with_state(s));
  EXPECT_NE(all.find("joint 'hip_left' is pulled apart by 0.05"), std::string::npos) << all;
  EXPECT_NE(all.find("joint 'hip_right' is pulled apart"), std::string::npos) << all;
}

TEST(StartState, RejectsAStateDeepInTheGround) {
  StartState s = own_state(test::valid_compiled_model(), 0);
  for (BodyStart& b : s.bodies) b.com_m.y() -= 0.2;
  const std::string all = all_errors(with_state(s));
  EXPECT_NE(all.find("contact 'toe_left'"), std::string::npos) << all;
  EXPECT_NE(all.find("deeper in the ground than"), std::string::npos) << all;
}

TEST(StartState, RejectsUnknownChildrenAndNonNumbers) {
  const std::string text = with_state(own_state(test::valid_compiled_model(), 0));
  const std::string child = test::replace_once(text, "<body segment=\"foot_right\"", "<wheel/><body segment=\"foot_right\"");
  EXPECT_NE(first_error(child).find("unknown element 'wheel'"), std::string::npos) << first_error(child);
  const auto at = text.find("omega_rad_s=\"");
  std::string bad = text;
  bad.replace(at, std::string("omega_rad_s=\"").size(), "omega_rad_s=\"fast\" x=\"");
  EXPECT_FALSE(load_model_text(bad, "m.xml").ok());
}

}  // namespace
}  // namespace strider
