#include "common/model/model_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/core/sha256.hpp"
#include "tests/model/model_test_util.hpp"

namespace strider {
namespace {

using test::line_of;
using test::replace_once;
using test::valid_model;

constexpr double kTol = 1e-12;

std::vector<std::string> errors_of(const std::string& text) {
  const auto r = load_model_text(text, "m.xml");
  std::vector<std::string> out;
  for (const auto& d : r.errors()) out.push_back(d.str());
  EXPECT_FALSE(r.ok());
  return out;
}

// "m.xml:<line of needle>: rest"
std::string at(const std::string& text, std::string_view needle, const std::string& rest) {
  return "m.xml:" + std::to_string(line_of(text, needle)) + ": " + rest;
}

const Segment& seg(const CompiledModel& m, std::string_view name) {
  for (const auto& s : m.segments) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no segment " << name;
  return m.segments.front();
}

// World position and velocity of a point given in a segment's frame, from
// that segment's initial state (rigid body kinematics).
Vec2 world_point(const Segment& s, const Vec2& local) {
  return s.initial_com_m + Eigen::Rotation2Dd(s.initial_angle_rad) * (local - s.com_m);
}
Vec2 world_velocity(const Segment& s, const Vec2& local) {
  const Vec2 r = world_point(s, local) - s.initial_com_m;
  const double w = s.initial_angular_velocity_rad_s;
  return s.initial_velocity_m_s + Vec2(-w * r.y(), w * r.x());
}

TEST(ModelLoader, LoadsMinimalModel) {
  const std::string text = valid_model();
  const auto r = load_model_text(text, "m.xml");
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  const CompiledModel& m = r.value();
  EXPECT_EQ(m.name, "test-biped");
  EXPECT_EQ(m.source_file, "m.xml");
  EXPECT_EQ(m.generated_by, "by hand for the tests");
  ASSERT_EQ(m.provenance.size(), 1u);
  EXPECT_EQ(m.provenance[0].what, "segment trunk mass_kg");
  EXPECT_EQ(m.provenance[0].status, "PLACEHOLDER");
  EXPECT_EQ(m.provenance[0].note, "round number");
  EXPECT_EQ(m.segments.size(), 7u);
  EXPECT_EQ(m.joints.size(), 6u);
  EXPECT_EQ(m.muscles.size(), 12u);
  EXPECT_EQ(m.contacts.size(), 2u);
  EXPECT_EQ(m.trunk.value, 0u);
  // Defaults from the doc.
  EXPECT_EQ(m.world.erp, 0.2);
  EXPECT_EQ(m.world.cfm, 1e-10);
  EXPECT_EQ(m.world.gravity_m_s2, 9.81);
  EXPECT_EQ(m.world.friction, 1.0);
  EXPECT_EQ(m.genome.activation_min, 0.0);
  EXPECT_EQ(m.genome.activation_max, 1.0);
  EXPECT_EQ(m.muscles[0].curvature_k, 0.17);
  EXPECT_FALSE(m.muscles[0].activation_kinetics);
  EXPECT_EQ(m.start.support_side, Side::kLeft);
  // Knee anchor defaults to the thigh's distal end.
  EXPECT_EQ(m.joints[1].anchor_in_parent_m, Vec2(0.4, 0.0));
  EXPECT_EQ(m.joints[0].anchor_in_parent_m, Vec2(0.2, 0.0));
  EXPECT_EQ(m.segments[1].role, SegmentRole::kThigh);
  EXPECT_EQ(m.segments[1].side, Side::kLeft);
  EXPECT_EQ(m.muscles[0].origin.segment.value, 0u);
  EXPECT_EQ(m.muscles[0].insertion.segment.value, 1u);
  EXPECT_EQ(m.muscles[0].insertion.point_m, Vec2(0.05, 0.02));
  EXPECT_EQ(m.muscles[0].fmax_n, 2000.0);
  EXPECT_EQ(m.contacts[1].segment.value, 6u);
}

TEST(ModelLoader, DerivedValues) {
  const auto r = load_model_text(valid_model(), "m.xml");
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  const CompiledModel& m = r.value();
  EXPECT_DOUBLE_EQ(m.total_mass_kg, 60.0);
  EXPECT_DOUBLE_EQ(m.leg_length_m, 1.0);
  EXPECT_DOUBLE_EQ(m.trunk_speed_m_s, std::sqrt(1.5 * 9.81 * 1.0));
  // Mirrors: left muscle i (0..5) <-> right muscle i + 6, same group.
  for (std::size_t i = 0; i < 12; ++i) {
    const Muscle& mu = m.muscles[i];
    EXPECT_EQ(mu.mirror.value, i < 6 ? i + 6 : i - 6) << mu.name;
    EXPECT_EQ(m.muscle(mu.mirror).group, mu.group);
    EXPECT_NE(m.muscle(mu.mirror).side, mu.side);
  }
}

TEST(ModelLoader, StartPoseByHand) {
  const auto r = load_model_text(valid_model(), "m.xml");
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  const CompiledModel& m = r.value();
  const double v = std::sqrt(1.5 * 9.81);
  const double w = -v / 0.8;  // support leg, hip 0.8 m above the toe
  // Trunk origin at (-0.2, 0.8): the hip (trunk x = 0.2) is at x = 0.
  const Segment& trunk = seg(m, "trunk");
  EXPECT_NEAR(trunk.initial_com_m.x(), 0.1, kTol);
  EXPECT_NEAR(trunk.initial_com_m.y(), 0.8, kTol);
  EXPECT_EQ(trunk.initial_angle_rad, 0.0);
  EXPECT_EQ(trunk.initial_velocity_m_s, Vec2(v, 0.0));
  EXPECT_EQ(trunk.initial_angular_velocity_rad_s, 0.0);
  const Segment& thigh = seg(m, "thigh_left");
  const Segment& shank = seg(m, "shank_left");
  const Segment& foot = seg(m, "foot_left");
  EXPECT_NEAR(thigh.initial_com_m.x(), 0.0, kTol);
  EXPECT_NEAR(thigh.initial_com_m.y(), 0.6, kTol);
  EXPECT_NEAR(shank.initial_com_m.y(), 0.2, kTol);
  EXPECT_NEAR(foot.initial_com_m.x(), 0.1, kTol);
  EXPECT_NEAR(foot.initial_com_m.y(), 0.0, kTol);
  EXPECT_NEAR(thigh.initial_angle_rad, -std::numbers::pi / 2, kTol);
  EXPECT_NEAR(foot.initial_angle_rad, 0.0, kTol);
  // Forward speed falls linearly with height: 0.75 v at 0.6 m, 0.25 v at 0.2 m.
  EXPECT_NEAR(thigh.initial_velocity_m_s.x(), 0.75 * v, kTol);
  EXPECT_NEAR(thigh.initial_velocity_m_s.y(), 0.0, kTol);
  EXPECT_NEAR(shank.initial_velocity_m_s.x(), 0.25 * v, kTol);
  EXPECT_NEAR(foot.initial_velocity_m_s.x(), 0.0, kTol);
  EXPECT_NEAR(foot.initial_velocity_m_s.y(), w * 0.1, kTol);
  for (const Segment* s : {&thigh, &shank, &foot}) EXPECT_NEAR(s->initial_angular_velocity_rad_s, w, kTol);
}

TEST(ModelLoader, SupportContactOnGroundAndHipAtOrigin) {
  const auto r = load_model_text(valid_model(), "m.xml");
  ASSERT_TRUE(r.ok());
  const CompiledModel& m = r.value();
  const double v = m.trunk_speed_m_s;
  const Contact& toe = m.contacts[0];
  const Segment& foot = m.segment(toe.segment);
  EXPECT_NEAR(world_point(foot, toe.point_m).y(), 0.0, kTol);
  EXPECT_NEAR(world_velocity(foot, toe.point_m).x(), 0.0, kTol);
  for (const char* thigh_name : {"thigh_left", "thigh_right"}) {
    const Segment& thigh = seg(m, thigh_name);
    EXPECT_NEAR(world_point(thigh, Vec2::Zero()).x(), 0.0, kTol) << thigh_name;
    EXPECT_NEAR(world_point(thigh, Vec2::Zero()).y(), 0.8, kTol) << thigh_name;
    EXPECT_NEAR(world_velocity(thigh, Vec2::Zero()).x(), v, kTol) << thigh_name;
    EXPECT_NEAR(world_velocity(thigh, Vec2::Zero()).y(), 0.0, kTol) << thigh_name;
  }
  // The swing toe is above the ground.
  EXPECT_GT(world_point(m.segment(m.contacts[1].segment), m.contacts[1].point_m).y(), 0.01);
}

TEST(ModelLoader, SwingLegGroundLevelSpeedIsTwiceTrunkSpeed) {
  const auto r = load_model_text(valid_model(), "m.xml");
  ASSERT_TRUE(r.ok());
  const CompiledModel& m = r.value();
  const double v = m.trunk_speed_m_s;
  for (const char* name : {"thigh_right", "shank_right", "foot_right"}) {
    const Segment& s = seg(m, name);
    EXPECT_NEAR(s.initial_angular_velocity_rad_s, v / 0.8, kTol) << name;
    // A point of the segment's rigid motion at y = 0: forward v_com - w (0 - y_com).
    const double at_ground = s.initial_velocity_m_s.x() + s.initial_angular_velocity_rad_s * s.initial_com_m.y();
    EXPECT_NEAR(at_ground, 2 * v, kTol) << name;
  }
}

TEST(ModelLoader, JointPointVelocityAgreesFromParentAndChild) {
  for (const char* support : {"left", "right"}) {
    std::string text = replace_once(valid_model(), "support_side=\"left\"", std::string("support_side=\"") + support + "\"");
    if (std::string(support) == "right") {
      // Mirror the pose so the right toe touches the ground.
      text = replace_once(text, "initial_angle_rad=\"-1.0707963267948966\"", "initial_angle_rad=\"-1.5707963267948966\"");
      text = replace_once(text, "child=\"shank_right\" lo_rad=\"-2.5\" hi_rad=\"0.5\" initial_angle_rad=\"-1\"",
                          "child=\"shank_right\" lo_rad=\"-2.5\" hi_rad=\"0.5\" initial_angle_rad=\"0\"");
      text = replace_once(text, "child=\"foot_right\" lo_rad=\"-0.5\" hi_rad=\"2.5\" initial_angle_rad=\"2\"",
                          "child=\"foot_right\" lo_rad=\"-0.5\" hi_rad=\"2.5\" initial_angle_rad=\"1.5\"");
    }
    const auto r = load_model_text(text, "m.xml");
    ASSERT_TRUE(r.ok()) << to_string(r.errors());
    const CompiledModel& m = r.value();
    for (const Joint& j : m.joints) {
      const Segment& p = m.segment(j.parent);
      const Segment& c = m.segment(j.child);
      const Vec2 from_parent = world_point(p, j.anchor_in_parent_m);
      const Vec2 from_child = world_point(c, Vec2::Zero());
      EXPECT_NEAR((from_parent - from_child).norm(), 0.0, kTol) << j.name;
      const Vec2 v_parent = world_velocity(p, j.anchor_in_parent_m);
      const Vec2 v_child = world_velocity(c, Vec2::Zero());
      EXPECT_NEAR((v_parent - v_child).norm(), 0.0, kTol) << support << " " << j.name;
      EXPECT_NEAR(c.initial_angle_rad - p.initial_angle_rad, j.initial_angle_rad, kTol) << j.name;
    }
    const Contact& toe = m.contacts[std::string(support) == "left" ? 0 : 1];
    EXPECT_NEAR(world_point(m.segment(toe.segment), toe.point_m).y(), 0.0, kTol);
    EXPECT_NEAR(world_velocity(m.segment(toe.segment), toe.point_m).x(), 0.0, kTol);
  }
}

TEST(ModelLoader, LowestSupportContactIsOnTheGround) {
  // A heel 0.05 m below the toe becomes the ground contact.
  const std::string text =
      replace_once(valid_model(), "  <contact name=\"toe_right\"",
                   "  <contact name=\"heel_left\" segment=\"foot_left\" x_m=\"0\" y_m=\"-0.05\"/>\n"
                   "  <contact name=\"toe_right\"");
  const auto r = load_model_text(text, "m.xml");
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  const CompiledModel& m = r.value();
  EXPECT_NEAR(world_point(m.segment(m.contacts[1].segment), m.contacts[1].point_m).y(), 0.0, kTol);
  EXPECT_NEAR(world_point(m.segment(m.contacts[0].segment), m.contacts[0].point_m).y(), 0.05, kTol);
  EXPECT_NEAR(seg(m, "trunk").initial_com_m.y(), 0.85, kTol);
}

TEST(ModelLoader, PcsaAndStressGiveFmax) {
  const std::string text = replace_once(valid_model(), "name=\"hip_extensor_left\" group=\"hip_extensor\" side=\"left\" origin_segment=\"trunk\" origin_x_m=\"0.1\" origin_y_m=\"0.02\" insertion_segment=\"thigh_left\" insertion_x_m=\"0.05\" insertion_y_m=\"0.02\" fmax_n=\"2000\"",
                                        "name=\"hip_extensor_left\" group=\"hip_extensor\" side=\"left\" origin_segment=\"trunk\" origin_x_m=\"0.1\" origin_y_m=\"0.02\" insertion_segment=\"thigh_left\" insertion_x_m=\"0.05\" insertion_y_m=\"0.02\" pcsa_m2=\"0.01\" stress_pa=\"300000\"");
  const auto r = load_model_text(text, "m.xml");
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  EXPECT_DOUBLE_EQ(r->muscles[0].fmax_n, 3000.0);
}

TEST(ModelLoader, WrapCylinder) {
  const std::string text = replace_once(
      valid_model(), "insertion_segment=\"shank_left\" insertion_x_m=\"0.05\" insertion_y_m=\"0.02\" fmax_n=\"2000\" fibre_length_m=\"0.1\" tendon_length_m=\"0.15\" vmax_fibre_lengths_per_s=\"8\" serial_strain_at_fmax=\"0.06\" parallel_strain_at_fmax=\"0.6\"/>\n  <muscle name=\"knee_flexor_left\"",
      "insertion_segment=\"shank_left\" insertion_x_m=\"0.05\" insertion_y_m=\"0.02\" fmax_n=\"2000\" fibre_length_m=\"0.1\" tendon_length_m=\"0.15\" vmax_fibre_lengths_per_s=\"8\" serial_strain_at_fmax=\"0.06\" parallel_strain_at_fmax=\"0.6\" activation_kinetics=\"true\">\n"
      "    <wrap segment=\"shank_left\" centre_x_m=\"0\" centre_y_m=\"0\" radius_m=\"0.05\" direction=\"cw\"/>\n  </muscle>\n  <muscle name=\"knee_flexor_left\"");
  const auto r = load_model_text(text, "m.xml");
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  const Muscle& knee = r->muscles[2];
  EXPECT_EQ(knee.name, "knee_extensor_left");
  EXPECT_TRUE(knee.activation_kinetics);
  ASSERT_TRUE(knee.wrap.has_value());
  EXPECT_EQ(knee.wrap->segment.value, 2u);
  EXPECT_EQ(knee.wrap->radius_m, 0.05);
  EXPECT_EQ(knee.wrap->direction, -1);
  EXPECT_FALSE(r->muscles[3].wrap.has_value());
}

TEST(ModelLoader, HashIsSha256OfTheExactBytes) {
  const std::string text = valid_model();
  const auto a = load_model_text(text, "a.xml");
  const auto b = load_model_text(std::string(text), "elsewhere/b.xml");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->content_hash, sha256_hex(text));
  EXPECT_EQ(a->content_hash.size(), 64u);
  EXPECT_EQ(a->content_hash, b->content_hash);
  EXPECT_EQ(a->text, text);
  // One byte changed (a still-valid mass): another hash.
  const auto c = load_model_text(replace_once(text, "mass_kg=\"40\"", "mass_kg=\"41\""), "a.xml");
  ASSERT_TRUE(c.ok());
  EXPECT_NE(c->content_hash, a->content_hash);
  // Whitespace is part of the bytes too.
  const auto d = load_model_text(text + "\n", "a.xml");
  ASSERT_TRUE(d.ok());
  EXPECT_NE(d->content_hash, a->content_hash);
}

TEST(ModelLoader, CrLfAndByteOrderMarkKeepLineNumbers) {
  std::string crlf;
  for (const char ch : replace_once(valid_model(), "mass_kg=\"40\"", "mass_kg=\"-40\"")) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  const int line = line_of(crlf, "mass_kg=\"-40\"");
  const std::string expected = "m.xml:" + std::to_string(line) +
                               ": segment 'trunk' attribute 'mass_kg': must be > 0, got '-40'";
  EXPECT_EQ(errors_of(crlf), std::vector<std::string>{expected});
  EXPECT_EQ(errors_of("\xEF\xBB\xBF" + crlf), std::vector<std::string>{expected});
  EXPECT_TRUE(load_model_text("\xEF\xBB\xBF" + valid_model(), "m.xml").ok());
}

TEST(ModelLoader, AttributeOnItsOwnLine) {
  const std::string text = replace_once(valid_model(), " mass_kg=\"40\"", "\n      mass_kg=\"zero\"");
  EXPECT_EQ(errors_of(text), std::vector<std::string>{at(text, "mass_kg=\"zero\"",
                                                         "segment 'trunk' attribute 'mass_kg': not a number: 'zero'")});
}

TEST(ModelLoader, MissingFile) {
  const auto r = load_model_file("/nonexistent/dir/model.xml");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors().size(), 1u);
  EXPECT_EQ(r.errors()[0].str(), "/nonexistent/dir/model.xml: cannot open model file: No such file or directory");
}

TEST(ModelLoader, DirectoryIsNotAModelFile) {
  const auto r = load_model_file("/");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors().size(), 1u);
  EXPECT_EQ(r.errors()[0].str(), "/: cannot read model file: Is a directory");
}

TEST(ModelLoader, LoadsFromFile) {
  const std::string path = ::testing::TempDir() + "strider_model_test.xml";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  const std::string text = valid_model();
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  const auto r = load_model_file(path);
  std::remove(path.c_str());
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  EXPECT_EQ(r->source_file, path);
  EXPECT_EQ(r->content_hash, sha256_hex(text));
}

}  // namespace
}  // namespace strider
