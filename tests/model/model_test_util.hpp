#pragma once
// A small valid 7-segment, 12-muscle biped for the model tests, and helpers
// to make one-error variants of it.
//
// Pose (trunk horizontal, both hips at trunk (0.2, 0)):
//   support (left):  hip -pi/2, knee 0, ankle +pi/2: thigh and shank hang
//                    straight down, the foot lies flat forward; toe at the
//                    foot's tip, 0.8 m below the hip.
//   swing (right):   hip -pi/2 + 0.5, knee -1, ankle +2: toe above the ground.
// Lengths thigh 0.4, shank 0.4, foot 0.2 (h = 1.0); masses trunk 40,
// thigh 6, shank 3, foot 1 (total 60).
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "common/model/model_loader.hpp"

namespace strider::test {

inline std::string muscle_xml(const std::string& joint, const std::string& kind, const std::string& side,
                              const std::string& origin, const std::string& insertion) {
  const std::string group = joint + "_" + kind;
  return "  <muscle name=\"" + group + "_" + side + "\" group=\"" + group + "\" side=\"" + side +
         "\" origin_segment=\"" + origin + "\" origin_x_m=\"0.1\" origin_y_m=\"0.02\" insertion_segment=\"" +
         insertion + "\" insertion_x_m=\"0.05\" insertion_y_m=\"0.02\" fmax_n=\"2000\" fibre_length_m=\"0.1\"" +
         " tendon_length_m=\"0.15\" vmax_fibre_lengths_per_s=\"8\" serial_strain_at_fmax=\"0.06\"" +
         " parallel_strain_at_fmax=\"0.6\"/>\n";
}

inline std::string valid_model() {
  std::string xml = R"(<?xml version="1.0" encoding="UTF-8"?>
<strider_model format_version="1" name="test-biped">
  <provenance generated_by="by hand for the tests">
    <item what="segment trunk mass_kg" status="PLACEHOLDER" note="round number"/>
  </provenance>
  <world dt_s="1e-4" time_limit_s="3" contact_stiffness_n_m="1e5" contact_damping_n_s_m="1000"/>
  <fall min_trunk_com_height_m="0.3" max_trunk_pitch_rad="1.0"/>
  <genome cycle_time_min_s="0.4" cycle_time_max_s="0.8"/>
  <start froude="1.5" support_side="left" trunk_angle_rad="0"/>
  <segment name="trunk" role="trunk" mass_kg="40" inertia_kg_m2="2" length_m="0.6" com_x_m="0.3" com_y_m="0"/>
  <segment name="thigh_left" role="thigh" side="left" mass_kg="6" inertia_kg_m2="0.1" length_m="0.4" com_x_m="0.2" com_y_m="0"/>
  <segment name="shank_left" role="shank" side="left" mass_kg="3" inertia_kg_m2="0.05" length_m="0.4" com_x_m="0.2" com_y_m="0"/>
  <segment name="foot_left" role="foot" side="left" mass_kg="1" inertia_kg_m2="0.01" length_m="0.2" com_x_m="0.1" com_y_m="0"/>
  <segment name="thigh_right" role="thigh" side="right" mass_kg="6" inertia_kg_m2="0.1" length_m="0.4" com_x_m="0.2" com_y_m="0"/>
  <segment name="shank_right" role="shank" side="right" mass_kg="3" inertia_kg_m2="0.05" length_m="0.4" com_x_m="0.2" com_y_m="0"/>
  <segment name="foot_right" role="foot" side="right" mass_kg="1" inertia_kg_m2="0.01" length_m="0.2" com_x_m="0.1" com_y_m="0"/>
  <joint name="hip_left" parent="trunk" child="thigh_left" anchor_x_m="0.2" anchor_y_m="0" lo_rad="-3" hi_rad="0" initial_angle_rad="-1.5707963267948966"/>
  <joint name="knee_left" parent="thigh_left" child="shank_left" lo_rad="-2.5" hi_rad="0.5" initial_angle_rad="0"/>
  <joint name="ankle_left" parent="shank_left" child="foot_left" lo_rad="-0.5" hi_rad="2.5" initial_angle_rad="1.5707963267948966"/>
  <joint name="hip_right" parent="trunk" child="thigh_right" anchor_x_m="0.2" anchor_y_m="0" lo_rad="-3" hi_rad="0" initial_angle_rad="-1.0707963267948966"/>
  <joint name="knee_right" parent="thigh_right" child="shank_right" lo_rad="-2.5" hi_rad="0.5" initial_angle_rad="-1"/>
  <joint name="ankle_right" parent="shank_right" child="foot_right" lo_rad="-0.5" hi_rad="2.5" initial_angle_rad="2"/>
)";
  for (const std::string side : {"left", "right"}) {
    xml += muscle_xml("hip", "extensor", side, "trunk", "thigh_" + side);
    xml += muscle_xml("hip", "flexor", side, "trunk", "thigh_" + side);
    xml += muscle_xml("knee", "extensor", side, "thigh_" + side, "shank_" + side);
    xml += muscle_xml("knee", "flexor", side, "thigh_" + side, "shank_" + side);
    xml += muscle_xml("ankle", "extensor", side, "shank_" + side, "foot_" + side);
    xml += muscle_xml("ankle", "flexor", side, "shank_" + side, "foot_" + side);
  }
  xml += R"(  <contact name="toe_left" segment="foot_left" x_m="0.2" y_m="0"/>
  <contact name="toe_right" segment="foot_right" x_m="0.2" y_m="0"/>
</strider_model>
)";
  return xml;
}

// valid_model() as the loader compiles it.
inline CompiledModel valid_compiled_model() {
  auto m = load_model_text(valid_model(), "m.xml");
  EXPECT_TRUE(m.ok()) << to_string(m.errors());
  return m.value();
}

// `text` with the single occurrence of `from` replaced by `to` (fails the
// test if `from` does not occur exactly once).
inline std::string replace_once(std::string text, std::string_view from, std::string_view to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "not found: " << from;
  if (at == std::string::npos) return text;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "found twice: " << from;
  text.replace(at, from.size(), to);
  return text;
}

// 1-based line of the first occurrence of `needle`.
inline int line_of(std::string_view text, std::string_view needle) {
  const auto at = text.find(needle);
  EXPECT_NE(at, std::string_view::npos) << "not found: " << needle;
  int line = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

}  // namespace strider::test
