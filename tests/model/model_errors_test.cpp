// One test per error class, each checking the exact diagnostic text.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/model/model_loader.hpp"
#include "tests/model/model_test_util.hpp"

namespace strider {
namespace {

using test::line_of;
using test::replace_once;
using test::valid_model;
using Lines = std::vector<std::string>;

Lines errors_of(const std::string& text) {
  const auto r = load_model_text(text, "m.xml");
  EXPECT_FALSE(r.ok());
  Lines out;
  for (const auto& d : r.errors()) out.push_back(d.str());
  return out;
}

// "m.xml:<line of needle>: rest"
std::string at(const std::string& text, std::string_view needle, const std::string& rest) {
  return "m.xml:" + std::to_string(line_of(text, needle)) + ": " + rest;
}

// The valid model with one edit, and the single diagnostic it must give at
// the line of `to`.
void expect_one(std::string_view from, std::string_view to, const std::string& message) {
  const std::string text = replace_once(valid_model(), from, to);
  // The edit starts on the line where `from` started.
  EXPECT_EQ(errors_of(text), Lines{at(valid_model(), from, message)}) << "edit: " << to;
}

TEST(ModelErrors, ValidModelHasNone) {
  const auto r = load_model_text(valid_model(), "m.xml");
  EXPECT_TRUE(r.ok()) << to_string(r.errors());
}

TEST(ModelErrors, MalformedXml) {
  EXPECT_EQ(errors_of("<strider_model format_version=\"1\">\n  <world dt_s=\"1\"\n</strider_model>\n"),
            Lines{"m.xml:3: malformed XML: Error parsing start element tag"});
  EXPECT_EQ(errors_of("<strider_model format_version=\"1\">\n<world/>\n"),
            Lines{"m.xml:2: malformed XML: Start-end tags mismatch"});
  EXPECT_EQ(errors_of(""), Lines{"m.xml:1: malformed XML: No document element found"});
  EXPECT_EQ(errors_of(std::string("<a>\0</a>", 8)), Lines{"m.xml:1: malformed XML: NUL byte in the text"});
}

TEST(ModelErrors, WrongRootAndVersion) {
  EXPECT_EQ(errors_of("<model/>"), Lines{"m.xml:1: model: root element must be 'strider_model'"});
  EXPECT_EQ(errors_of(replace_once(valid_model(), "format_version=\"1\"", "format_version=\"2\"")),
            Lines{"m.xml:2: strider_model attribute 'format_version': unsupported format_version '2'; this loader reads 1"});
  EXPECT_EQ(errors_of("<strider_model name=\"x\"/>"),
            Lines{"m.xml:1: strider_model attribute 'format_version': missing required attribute"});
  EXPECT_EQ(errors_of("<strider_model format_version=\"1\" name=\"x\"/><second/>"),
            (Lines{"m.xml:1: second: more than one root element",
                   "m.xml:1: strider_model: missing required element 'world'",
                   "m.xml:1: strider_model: missing required element 'fall'",
                   "m.xml:1: strider_model: missing required element 'genome'",
                   "m.xml:1: strider_model: missing required element 'start'",
                   "m.xml:1: strider_model: no segment has role 'trunk'; a model has exactly one",
                   "m.xml:1: strider_model: the left leg has no thigh",
                   "m.xml:1: strider_model: the left leg has no shank",
                   "m.xml:1: strider_model: the left leg has no foot",
                   "m.xml:1: strider_model: the right leg has no thigh",
                   "m.xml:1: strider_model: the right leg has no shank",
                   "m.xml:1: strider_model: the right leg has no foot"}));
}

TEST(ModelErrors, UnknownElement) {
  expect_one("  <contact name=\"toe_right\"", "<colour/>\n  <contact name=\"toe_right\"",
             "strider_model: unknown element 'colour'");
  expect_one("<genome cycle_time_min_s=\"0.4\" cycle_time_max_s=\"0.8\"/>",
             "<genome cycle_time_min_s=\"0.4\" cycle_time_max_s=\"0.8\"><gene/></genome>",
             "genome: unknown element 'gene'");
}

TEST(ModelErrors, UnexpectedText) {
  expect_one("  <contact name=\"toe_right\"", "hello\n  <contact name=\"toe_right\"",
             "strider_model: unexpected text content");
}

TEST(ModelErrors, UnknownAttribute) {
  expect_one("name=\"trunk\" role=\"trunk\"", "name=\"trunk\" colour=\"red\" role=\"trunk\"",
             "segment 'trunk' attribute 'colour': unknown attribute");
}

TEST(ModelErrors, DuplicateAttribute) {
  expect_one("name=\"trunk\" role=\"trunk\"", "name=\"trunk\" role=\"trunk\" role=\"trunk\"",
             "segment 'trunk' attribute 'role': duplicate attribute");
}

TEST(ModelErrors, MissingRequiredAttribute) {
  const std::string text = replace_once(valid_model(), "name=\"foot_left\" role=\"foot\" side=\"left\" mass_kg=\"1\"",
                                        "name=\"foot_left\" role=\"foot\" side=\"left\"");
  EXPECT_EQ(errors_of(text), Lines{at(text, "name=\"foot_left\"", "segment 'foot_left' attribute 'mass_kg': missing required attribute")});
}

TEST(ModelErrors, MissingRequiredElement) {
  const std::string text = replace_once(valid_model(), "  <fall min_trunk_com_height_m=\"0.3\" max_trunk_pitch_rad=\"1.0\"/>\n", "");
  EXPECT_EQ(errors_of(text), Lines{"m.xml:2: strider_model: missing required element 'fall'"});
}

TEST(ModelErrors, DuplicateElement) {
  const std::string text = replace_once(valid_model(), "<fall min_trunk_com_height_m=\"0.3\" max_trunk_pitch_rad=\"1.0\"/>",
                                        "<fall min_trunk_com_height_m=\"0.3\" max_trunk_pitch_rad=\"1.0\"/><fall/>");
  const int line = line_of(text, "<fall/>");
  EXPECT_EQ(errors_of(text), Lines{"m.xml:" + std::to_string(line) + ": strider_model: duplicate element 'fall' (first at line " + std::to_string(line) + ")"});
}

TEST(ModelErrors, NotANumber) {
  expect_one("mass_kg=\"40\"", "mass_kg=\"heavy\"", "segment 'trunk' attribute 'mass_kg': not a number: 'heavy'");
  expect_one("mass_kg=\"40\"", "mass_kg=\"40kg\"", "segment 'trunk' attribute 'mass_kg': not a number: '40kg'");
  expect_one("mass_kg=\"40\"", "mass_kg=\"\"", "segment 'trunk' attribute 'mass_kg': must not be empty");
  expect_one("mass_kg=\"40\"", "mass_kg=\"1e999\"", "segment 'trunk' attribute 'mass_kg': number out of range: '1e999'");
}

TEST(ModelErrors, NonFinite) {
  expect_one("mass_kg=\"40\"", "mass_kg=\"nan\"", "segment 'trunk' attribute 'mass_kg': must be finite, got 'nan'");
  expect_one("length_m=\"0.6\"", "length_m=\"inf\"", "segment 'trunk' attribute 'length_m': must be finite, got 'inf'");
  expect_one("com_x_m=\"0.3\"", "com_x_m=\"-infinity\"", "segment 'trunk' attribute 'com_x_m': must be finite, got '-infinity'");
}

TEST(ModelErrors, NegativeMass) {
  expect_one("mass_kg=\"40\"", "mass_kg=\"-40\"", "segment 'trunk' attribute 'mass_kg': must be > 0, got '-40'");
  expect_one("mass_kg=\"40\"", "mass_kg=\"0\"", "segment 'trunk' attribute 'mass_kg': must be > 0, got '0'");
}

TEST(ModelErrors, ZeroLengthInertiaRadiusForce) {
  expect_one("length_m=\"0.6\"", "length_m=\"0\"", "segment 'trunk' attribute 'length_m': must be > 0, got '0'");
  expect_one("inertia_kg_m2=\"2\"", "inertia_kg_m2=\"-2\"", "segment 'trunk' attribute 'inertia_kg_m2': must be > 0, got '-2'");
  const std::string wrapped = replace_once(valid_model(), "name=\"knee_extensor_left\"",
                                           "name=\"knee_extensor_left\" curvature_k=\"0\"");
  EXPECT_EQ(errors_of(wrapped), Lines{at(wrapped, "curvature_k", "muscle 'knee_extensor_left' attribute 'curvature_k': must be > 0, got '0'")});
  std::string text = valid_model();
  const std::string needle = "fmax_n=\"2000\" fibre_length_m=\"0.1\" tendon_length_m=\"0.15\"";
  const auto first = text.find(needle);
  text.replace(first, needle.size(), "fmax_n=\"-5\" fibre_length_m=\"0\" tendon_length_m=\"-0.1\"");
  const std::string where = at(text, "fmax_n=\"-5\"", "muscle 'hip_extensor_left' attribute '");
  EXPECT_EQ(errors_of(text), (Lines{where + "fmax_n': must be > 0, got '-5'", where + "fibre_length_m': must be > 0, got '0'",
                                    where + "tendon_length_m': must be > 0, got '-0.1'"}));
}

TEST(ModelErrors, WrapRadius) {
  const std::string text = replace_once(
      valid_model(), "parallel_strain_at_fmax=\"0.6\"/>\n  <muscle name=\"knee_flexor_left\"",
      "parallel_strain_at_fmax=\"0.6\">\n    <wrap segment=\"shank_left\" centre_x_m=\"0\" centre_y_m=\"0\" radius_m=\"0\" direction=\"up\"/>\n  </muscle>\n  <muscle name=\"knee_flexor_left\"");
  const std::string where = at(text, "<wrap", "wrap in muscle 'knee_extensor_left' attribute '");
  EXPECT_EQ(errors_of(text), (Lines{where + "radius_m': must be > 0, got '0'", where + "direction': must be ccw or cw, got 'up'"}));
}

TEST(ModelErrors, ForceGivenTwiceOrNotAtAll) {
  const std::string both = replace_once(valid_model(), "name=\"hip_flexor_right\"", "name=\"hip_flexor_right\" pcsa_m2=\"0.01\"");
  EXPECT_EQ(errors_of(both), Lines{at(both, "pcsa_m2", "muscle 'hip_flexor_right' attribute 'fmax_n': give fmax_n or pcsa_m2 with stress_pa, not both")});
  std::string none = valid_model();
  none.replace(none.find(" fmax_n=\"2000\""), 14, " pcsa_m2=\"0.01\"");
  EXPECT_EQ(errors_of(none), Lines{at(none, "pcsa_m2", "muscle 'hip_extensor_left' attribute 'stress_pa': missing required attribute")});
}

TEST(ModelErrors, InvertedLimits) {
  expect_one("lo_rad=\"-2.5\" hi_rad=\"0.5\" initial_angle_rad=\"0\"", "lo_rad=\"0.5\" hi_rad=\"-2.5\" initial_angle_rad=\"0\"",
             "joint 'knee_left' attribute 'lo_rad': lo_rad (0.5) must be less than hi_rad (-2.5)");
  expect_one("lo_rad=\"-2.5\" hi_rad=\"0.5\" initial_angle_rad=\"0\"", "lo_rad=\"0.5\" hi_rad=\"0.5\" initial_angle_rad=\"0\"",
             "joint 'knee_left' attribute 'lo_rad': lo_rad (0.5) must be less than hi_rad (0.5)");
  expect_one("lo_rad=\"-2.5\" hi_rad=\"0.5\" initial_angle_rad=\"0\"", "lo_rad=\"-7\" hi_rad=\"0.5\" initial_angle_rad=\"0\"",
             "joint 'knee_left' attribute 'lo_rad': must be within [-2 pi, 2 pi] (radians), got '-7'");
  expect_one("lo_rad=\"-2.5\" hi_rad=\"0.5\" initial_angle_rad=\"0\"", "lo_rad=\"-6\" hi_rad=\"0.5\" initial_angle_rad=\"0\"",
             "joint 'knee_left' attribute 'hi_rad': the range [lo_rad, hi_rad] = [-6, 0.5] must be narrower than a full turn (2 pi)");
}

TEST(ModelErrors, InitialAngleOutsideLimits) {
  expect_one("lo_rad=\"-2.5\" hi_rad=\"0.5\" initial_angle_rad=\"0\"", "lo_rad=\"-2.5\" hi_rad=\"0.5\" initial_angle_rad=\"0.6\"",
             "joint 'knee_left' attribute 'initial_angle_rad': initial_angle_rad (0.6) is outside [lo_rad, hi_rad] = [-2.5, 0.5]");
}

TEST(ModelErrors, WorldGenomeStartBounds) {
  expect_one("dt_s=\"1e-4\"", "dt_s=\"0\"", "world attribute 'dt_s': must be > 0, got '0'");
  expect_one("dt_s=\"1e-4\"", "dt_s=\"4\"", "world attribute 'dt_s': dt_s (4) must not exceed time_limit_s (3)");
  expect_one("cycle_time_min_s=\"0.4\" cycle_time_max_s=\"0.8\"", "cycle_time_min_s=\"0.9\" cycle_time_max_s=\"0.8\"",
             "genome attribute 'cycle_time_min_s': cycle_time_min_s (0.9) must be less than cycle_time_max_s (0.8)");
  expect_one("cycle_time_max_s=\"0.8\"", "cycle_time_max_s=\"0.8\" activation_max=\"1.5\"",
             "genome attribute 'activation_max': must be in [0, 1], got '1.5'");
  expect_one("cycle_time_max_s=\"0.8\"", "cycle_time_max_s=\"0.8\" activation_min=\"-0.1\"",
             "genome attribute 'activation_min': must be in [0, 1], got '-0.1'");
  expect_one("cycle_time_max_s=\"0.8\"", "cycle_time_max_s=\"0.8\" activation_min=\"1\"",
             "genome attribute 'activation_min': activation_min (1) must be less than activation_max (1)");
  expect_one("support_side=\"left\"", "support_side=\"both\"", "start attribute 'support_side': must be left or right, got 'both'");
  expect_one("froude=\"1.5\"", "froude=\"-1\"", "start attribute 'froude': must be >= 0, got '-1'");
}

TEST(ModelErrors, BadEnums) {
  expect_one("name=\"thigh_left\" role=\"thigh\"", "name=\"thigh_left\" role=\"arm\"",
             "segment 'thigh_left' attribute 'role': must be trunk, thigh, shank or foot, got 'arm'");
  expect_one("name=\"thigh_left\" role=\"thigh\" side=\"left\"", "name=\"thigh_left\" role=\"thigh\" side=\"middle\"",
             "segment 'thigh_left' attribute 'side': must be left or right, got 'middle'");
  expect_one("group=\"hip_flexor\" side=\"right\"", "group=\"hip_flexor\" side=\"r\"",
             "muscle 'hip_flexor_right' attribute 'side': must be left or right, got 'r'");
  expect_one("status=\"PLACEHOLDER\"", "status=\"GUESS\"",
             "provenance item 'segment trunk mass_kg' attribute 'status': must be SOURCED, DERIVED or PLACEHOLDER, got 'GUESS'");
  expect_one("name=\"hip_extensor_left\"", "name=\"hip_extensor_left\" activation_kinetics=\"yes\"",
             "muscle 'hip_extensor_left' attribute 'activation_kinetics': must be true or false, got 'yes'");
}

TEST(ModelErrors, SideRules) {
  expect_one("name=\"trunk\" role=\"trunk\"", "name=\"trunk\" role=\"trunk\" side=\"left\"",
             "segment 'trunk' attribute 'side': the trunk has no side");
  const std::string text = replace_once(valid_model(), "name=\"thigh_left\" role=\"thigh\" side=\"left\"", "name=\"thigh_left\" role=\"thigh\"");
  EXPECT_EQ(errors_of(text), Lines{at(text, "name=\"thigh_left\"", "segment 'thigh_left' attribute 'side': missing required attribute")});
}

TEST(ModelErrors, UndefinedSegment) {
  expect_one("parent=\"trunk\" child=\"thigh_left\"", "parent=\"pelvis\" child=\"thigh_left\"",
             "joint 'hip_left' attribute 'parent': undefined segment 'pelvis'");
  expect_one("<contact name=\"toe_left\" segment=\"foot_left\"", "<contact name=\"toe_left\" segment=\"foot\"",
             "contact 'toe_left' attribute 'segment': undefined segment 'foot'");
  const std::string text = replace_once(valid_model(), "knee_extensor_right\" group=\"knee_extensor\" side=\"right\" origin_segment=\"thigh_right\" origin_x_m=\"0.1\" origin_y_m=\"0.02\" insertion_segment=\"shank_right\"",
                                        "knee_extensor_right\" group=\"knee_extensor\" side=\"right\" origin_segment=\"thigh_right\" origin_x_m=\"0.1\" origin_y_m=\"0.02\" insertion_segment=\"shin\"");
  EXPECT_EQ(errors_of(text), Lines{at(text, "\"shin\"", "muscle 'knee_extensor_right' attribute 'insertion_segment': undefined segment 'shin'")});
}

TEST(ModelErrors, DuplicateName) {
  const std::string text = replace_once(valid_model(), "name=\"hip_flexor_right\"", "name=\"hip_flexor_left\"");
  const int first = line_of(text, "name=\"hip_flexor_left\"");
  const std::size_t second_at = text.find("name=\"hip_flexor_left\"", text.find("name=\"hip_flexor_left\"") + 1);
  int line = 1;
  for (std::size_t i = 0; i < second_at; ++i) line += text[i] == '\n';
  EXPECT_EQ(errors_of(text), Lines{"m.xml:" + std::to_string(line) + ": muscle 'hip_flexor_left' attribute 'name': duplicate muscle name 'hip_flexor_left' (first defined at line " + std::to_string(first) + ")"});
  expect_one("<joint name=\"knee_right\"", "<joint name=\"knee_left\"",
             "joint 'knee_left' attribute 'name': duplicate joint name 'knee_left' (first defined at line " +
                 std::to_string(line_of(valid_model(), "<joint name=\"knee_left\"")) + ")");
}

TEST(ModelErrors, MissingMirror) {
  const std::string text = replace_once(valid_model(), "group=\"knee_flexor\" side=\"right\"", "group=\"knee_bender\" side=\"right\"");
  EXPECT_EQ(errors_of(text), (Lines{at(text, "name=\"knee_flexor_left\"", "muscle 'knee_flexor_left' attribute 'group': no mirror: group 'knee_flexor' has no right muscle"),
                                    at(text, "name=\"knee_flexor_right\"", "muscle 'knee_flexor_right' attribute 'group': no mirror: group 'knee_bender' has no left muscle")}));
}

TEST(ModelErrors, TwoMusclesOfOneGroupOnOneSide) {
  const std::string text = replace_once(valid_model(), "group=\"knee_flexor\" side=\"right\"", "group=\"knee_flexor\" side=\"left\"");
  EXPECT_EQ(errors_of(text), (Lines{at(text, "name=\"knee_flexor_right\"", "muscle 'knee_flexor_right' attribute 'group': second left muscle in group 'knee_flexor': muscle 'knee_flexor_left' (line " +
                                                                              std::to_string(line_of(text, "name=\"knee_flexor_left\"")) + ") is already there"),
                                    at(text, "name=\"knee_flexor_left\"", "muscle 'knee_flexor_left' attribute 'group': no mirror: group 'knee_flexor' has no right muscle"),
                                    at(text, "name=\"knee_flexor_right\"", "muscle 'knee_flexor_right' attribute 'group': no mirror: group 'knee_flexor' has no right muscle"),
                                    at(text, "name=\"knee_flexor_right\"", "muscle 'knee_flexor_right' attribute 'origin_segment': segment 'thigh_right' is on the right leg; a left muscle's origin is on the trunk or the left leg"),
                                    at(text, "name=\"knee_flexor_right\"", "muscle 'knee_flexor_right' attribute 'insertion_segment': segment 'shank_right' is on the right leg; a left muscle's insertion is on the trunk or the left leg")}));
}

TEST(ModelErrors, MuscleOnTheOtherLeg) {
  const std::string text = replace_once(valid_model(), "group=\"ankle_flexor\" side=\"left\" origin_segment=\"shank_left\"",
                                        "group=\"ankle_flexor\" side=\"left\" origin_segment=\"shank_right\"");
  EXPECT_EQ(errors_of(text), Lines{at(text, "shank_right\" origin_x_m", "muscle 'ankle_flexor_left' attribute 'origin_segment': segment 'shank_right' is on the right leg; a left muscle's origin is on the trunk or the left leg")});
  const std::string same = replace_once(valid_model(), "group=\"ankle_flexor\" side=\"left\" origin_segment=\"shank_left\"",
                                        "group=\"ankle_flexor\" side=\"left\" origin_segment=\"foot_left\"");
  EXPECT_EQ(errors_of(same), Lines{at(same, "name=\"ankle_flexor_left\"", "muscle 'ankle_flexor_left' attribute 'insertion_segment': origin and insertion are on the same segment")});
}

TEST(ModelErrors, TwoTrunks) {
  const std::string text = replace_once(valid_model(), "  <segment name=\"thigh_left\"",
                                        "  <segment name=\"tail\" role=\"trunk\" mass_kg=\"1\" inertia_kg_m2=\"1\" length_m=\"1\" com_x_m=\"0\" com_y_m=\"0\"/>\n  <segment name=\"thigh_left\"");
  EXPECT_EQ(errors_of(text), Lines{at(text, "name=\"tail\"", "segment 'tail' attribute 'role': second trunk: segment 'trunk' (line " +
                                                                  std::to_string(line_of(text, "name=\"trunk\"")) + ") is the trunk; a model has exactly one")});
}

TEST(ModelErrors, NoTrunk) {
  const std::string text = replace_once(valid_model(), "name=\"trunk\" role=\"trunk\"", "name=\"trunk\" role=\"foot\" side=\"left\"");
  EXPECT_EQ(errors_of(text), (Lines{at(text, "name=\"foot_left\"", "segment 'foot_left' attribute 'role': second left foot: segment 'trunk' (line " +
                                                                        std::to_string(line_of(text, "name=\"trunk\"")) + ") is the left foot"),
                                    "m.xml:2: strider_model: no segment has role 'trunk'; a model has exactly one"}));
}

TEST(ModelErrors, LegMissingASegment) {
  const std::string text = replace_once(valid_model(), "name=\"shank_right\" role=\"shank\"", "name=\"shank_right\" role=\"thigh\"");
  EXPECT_EQ(errors_of(text), (Lines{at(text, "name=\"shank_right\"", "segment 'shank_right' attribute 'role': second right thigh: segment 'thigh_right' (line " +
                                                                          std::to_string(line_of(text, "name=\"thigh_right\"")) + ") is the right thigh"),
                                    "m.xml:2: strider_model: the right leg has no shank"}));
}

TEST(ModelErrors, SegmentHangingFromNoJoint) {
  const std::string text = replace_once(valid_model(), "parent=\"shank_right\" child=\"foot_right\"", "parent=\"shank_right\" child=\"shank_left\"");
  EXPECT_EQ(errors_of(text), (Lines{at(text, "child=\"shank_left\" lo_rad=\"-0.5\"", "joint 'ankle_right' attribute 'child': segment 'shank_left' is already the child of joint 'knee_left' (line " +
                                                                                      std::to_string(line_of(text, "<joint name=\"knee_left\"")) + ")"),
                                    at(text, "name=\"foot_right\"", "segment 'foot_right': not the child of any joint")}));
  const std::string same = replace_once(valid_model(), "parent=\"trunk\" child=\"thigh_left\"", "parent=\"trunk\" child=\"trunk\"");
  EXPECT_EQ(errors_of(same), (Lines{at(same, "child=\"trunk\"", "joint 'hip_left' attribute 'child': parent and child are the same segment"),
                                    at(same, "name=\"thigh_left\"", "segment 'thigh_left': not the child of any joint")}));
}

TEST(ModelErrors, JointCycle) {
  // thigh_right hangs from foot_right: thigh -> shank -> foot -> thigh.
  const std::string text = replace_once(valid_model(), "parent=\"trunk\" child=\"thigh_right\"", "parent=\"foot_right\" child=\"thigh_right\"");
  const std::string cycle = "not connected to the trunk: its joints form a cycle";
  EXPECT_EQ(errors_of(text), (Lines{at(text, "name=\"thigh_right\"", "segment 'thigh_right': " + cycle),
                                    at(text, "name=\"shank_right\"", "segment 'shank_right': " + cycle),
                                    at(text, "name=\"foot_right\"", "segment 'foot_right': " + cycle)}));
}

TEST(ModelErrors, LegChainOrder) {
  const std::string text = replace_once(valid_model(), "parent=\"shank_left\" child=\"foot_left\"", "parent=\"thigh_left\" child=\"foot_left\"");
  EXPECT_EQ(errors_of(text), Lines{at(text, "<joint name=\"ankle_left\"", "joint 'ankle_left' attribute 'parent': a left foot must hang from the left shank, not from segment 'thigh_left'")});
}

TEST(ModelErrors, FootWithoutContact) {
  const std::string text = replace_once(valid_model(), "  <contact name=\"toe_right\" segment=\"foot_right\" x_m=\"0.2\" y_m=\"0\"/>\n", "");
  EXPECT_EQ(errors_of(text), Lines{at(text, "name=\"foot_right\"", "segment 'foot_right': foot has no contact")});
}

TEST(ModelErrors, ImpossibleStartPose) {
  // Swing knee straight, ankle at 0.5: the right toe ends 0.8 cos(0.5) + 0.2 cos(1)
  // below the hip, which is 0.8 m up.
  const std::string text = replace_once(
      replace_once(valid_model(), "child=\"shank_right\" lo_rad=\"-2.5\" hi_rad=\"0.5\" initial_angle_rad=\"-1\"",
                   "child=\"shank_right\" lo_rad=\"-2.5\" hi_rad=\"0.5\" initial_angle_rad=\"0\""),
      "child=\"foot_right\" lo_rad=\"-0.5\" hi_rad=\"2.5\" initial_angle_rad=\"2\"",
      "child=\"foot_right\" lo_rad=\"-0.5\" hi_rad=\"2.5\" initial_angle_rad=\"0.5\"");
  char y[32];
  std::snprintf(y, sizeof y, "%.6g", 0.8 - 0.8 * std::cos(0.5) - 0.2 * std::cos(1.0));
  EXPECT_EQ(errors_of(text), Lines{at(text, "<contact name=\"toe_right\"", std::string("contact 'toe_right': starts below the ground at y = ") + y +
                                                                            " m (the support foot's lowest contact is at y = 0); check the joints' initial angles")});
  const std::string fall = replace_once(valid_model(), "min_trunk_com_height_m=\"0.3\"", "min_trunk_com_height_m=\"0.9\"");
  EXPECT_EQ(errors_of(fall), Lines{at(fall, "<fall", "fall attribute 'min_trunk_com_height_m': the trunk's centre of mass starts at y = 0.8 m, below min_trunk_com_height_m: the run would start as a fall")});
  // Trunk upside down: the legs point up and the hips end below the support toe.
  const std::string upside = replace_once(valid_model(), "trunk_angle_rad=\"0\"", "trunk_angle_rad=\"3.14159\"");
  const auto up = errors_of(upside);
  ASSERT_EQ(up.size(), 2u);
  EXPECT_EQ(up[0].substr(0, up[0].find("y = ")), at(upside, "<start", "start attribute 'support_side': the left hip starts at "));
  EXPECT_EQ(up[1].substr(0, up[1].find("y = ")), at(upside, "<start", "start attribute 'support_side': the right hip starts at "));
  EXPECT_NE(up[0].find(" m, not above the ground; check the joints' initial angles"), std::string::npos);
}

TEST(ModelErrors, OverflowingTotals) {
  const std::string text = replace_once(replace_once(valid_model(), "mass_kg=\"40\"", "mass_kg=\"1e308\""),
                                        "name=\"thigh_left\" role=\"thigh\" side=\"left\" mass_kg=\"6\"",
                                        "name=\"thigh_left\" role=\"thigh\" side=\"left\" mass_kg=\"1e308\"");
  EXPECT_EQ(errors_of(text), Lines{"m.xml:2: strider_model: the compiled totals or start state are not finite; check for extreme values"});
}

TEST(ModelErrors, SeveralErrorsAllReported) {
  std::string text = valid_model();
  text = replace_once(text, "mass_kg=\"40\"", "mass_kg=\"-1\"");
  text = replace_once(text, "name=\"trunk\" role=\"trunk\"", "name=\"trunk\" colour=\"red\" role=\"trunk\"");
  text = replace_once(text, "parent=\"trunk\" child=\"thigh_left\"", "parent=\"pelvis\" child=\"thigh_left\"");
  text = replace_once(text, "dt_s=\"1e-4\"", "dt_s=\"fast\"");
  text = replace_once(text, "  <contact name=\"toe_right\"", "  <wing/>\n  <contact name=\"toe_right\"");
  EXPECT_EQ(errors_of(text), (Lines{at(text, "dt_s=\"fast\"", "world attribute 'dt_s': not a number: 'fast'"),
                                    at(text, "mass_kg=\"-1\"", "segment 'trunk' attribute 'mass_kg': must be > 0, got '-1'"),
                                    at(text, "mass_kg=\"-1\"", "segment 'trunk' attribute 'colour': unknown attribute"),
                                    at(text, "<wing/>", "strider_model: unknown element 'wing'"),
                                    at(text, "\"pelvis\"", "joint 'hip_left' attribute 'parent': undefined segment 'pelvis'")}));
}

TEST(ModelErrors, GarbageNeverCrashes) {
  for (const std::string& junk : {std::string("\xff\xfe<\x00s", 5), std::string("<<<>>>"), std::string("<strider_model"),
                                 std::string("<?xml version=\"1.0\"?>"), std::string("<!DOCTYPE x [<!ENTITY a \"b\">]><x>&a;</x>"),
                                 std::string("<strider_model format_version=\"1\"><segment name=\"&lt;\"/></strider_model>")}) {
    const auto r = load_model_text(junk, "m.xml");
    EXPECT_FALSE(r.ok());
    EXPECT_FALSE(r.errors().empty());
  }
}

}  // namespace
}  // namespace strider

namespace strider {
namespace {

constexpr std::string_view kStart = "<start froude=\"1.5\" support_side=\"left\" trunk_angle_rad=\"0\"/>";

std::string with_evaluation(std::string_view attrs) {
  return std::string(kStart) + "\n  <evaluation " + std::string(attrs) + "/>";
}

TEST(ModelErrors, EvaluationElement) {
  const auto ok = load_model_text(replace_once(valid_model(), kStart, with_evaluation("start_speed_factors=\"0.99 1 1.01\"")), "m.xml");
  ASSERT_TRUE(ok.ok()) << to_string(ok.errors());
  EXPECT_EQ(ok.value().evaluation.start_speed_factors, (std::vector<double>{0.99, 1, 1.01}));
  const auto plain = load_model_text(valid_model(), "m.xml");
  EXPECT_EQ(plain.value().evaluation.start_speed_factors, std::vector<double>{1});

  const std::string bad = replace_once(valid_model(), kStart, with_evaluation("start_speed_factors=\"1 2.5\""));
  EXPECT_EQ(errors_of(bad), Lines{at(bad, "<evaluation", "evaluation attribute 'start_speed_factors': factor 2.5 is outside [0.5, 2]")});
  const std::string word = replace_once(valid_model(), kStart, with_evaluation("start_speed_factors=\"1 fast\""));
  EXPECT_EQ(errors_of(word), Lines{at(word, "<evaluation", "evaluation attribute 'start_speed_factors': not a number: 'fast'")});
  const std::string many = replace_once(valid_model(), kStart, with_evaluation("start_speed_factors=\"1 1 1 1 1 1 1 1 1 1\""));
  EXPECT_EQ(errors_of(many), Lines{at(many, "<evaluation", "evaluation attribute 'start_speed_factors': needs 1 to 9 factors, got 10")});
  const std::string none = replace_once(valid_model(), kStart, with_evaluation("start_speed_factors=\" \""));
  EXPECT_EQ(errors_of(none), Lines{at(none, "<evaluation", "evaluation attribute 'start_speed_factors': needs 1 to 9 factors, got 0")});
}

}  // namespace
}  // namespace strider

namespace strider {
namespace {

TEST(ModelErrors, FallPenaltyFraction) {
  const std::string start(kStart);
  const auto ok = load_model_text(
      replace_once(valid_model(), start, start + "\n  <evaluation fall_penalty_fraction=\"1\" step_factors=\"1 0.5\"/>"), "m.xml");
  ASSERT_TRUE(ok.ok()) << to_string(ok.errors());
  EXPECT_EQ(ok.value().evaluation.fall_penalty_fraction, 1.0);
  EXPECT_EQ(ok.value().evaluation.step_factors, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(ok.value().evaluation.finest_dt_s(0.001), 0.0005);
  const std::string big = replace_once(valid_model(), start, start + "\n  <evaluation fall_penalty_fraction=\"11\"/>");
  EXPECT_EQ(errors_of(big), Lines{at(big, "<evaluation", "evaluation attribute 'fall_penalty_fraction': must be at most 10, got 11")});
  const std::string zero = replace_once(valid_model(), start, start + "\n  <evaluation step_factors=\"0\"/>");
  EXPECT_EQ(errors_of(zero), Lines{at(zero, "<evaluation", "evaluation attribute 'step_factors': factor 0 is outside (0, 1]")});
}

TEST(ModelErrors, GoodQualityDistance) {
  const std::string start(kStart);
  EXPECT_EQ(load_model_text(valid_model(), "m.xml").value().evaluation.good_quality_distance_m,
            kMethodGoodQualityDistanceM);
  const auto ok = load_model_text(
      replace_once(valid_model(), start, start + "\n  <evaluation good_quality_distance_m=\"10.5\"/>"), "m.xml");
  ASSERT_TRUE(ok.ok()) << to_string(ok.errors());
  EXPECT_EQ(ok.value().evaluation.good_quality_distance_m, 10.5);
  const std::string big = replace_once(valid_model(), start, start + "\n  <evaluation good_quality_distance_m=\"15000\"/>");
  EXPECT_EQ(errors_of(big),
            Lines{at(big, "<evaluation", "evaluation attribute 'good_quality_distance_m': must be at most 1000 m, got 15000")});
  const std::string zero = replace_once(valid_model(), start, start + "\n  <evaluation good_quality_distance_m=\"0\"/>");
  ASSERT_EQ(errors_of(zero).size(), 1u);
  EXPECT_NE(errors_of(zero)[0].find("good_quality_distance_m"), std::string::npos) << errors_of(zero)[0];
}

}  // namespace
}  // namespace strider
