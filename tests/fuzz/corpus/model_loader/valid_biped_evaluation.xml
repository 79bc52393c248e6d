<?xml version="1.0" encoding="UTF-8"?>
<strider_model format_version="1" name="test-biped">
  <provenance generated_by="by hand for the tests">
    <item what="segment trunk mass_kg" status="PLACEHOLDER" note="round number"/>
  </provenance>
  <world dt_s="1e-4" time_limit_s="3" contact_stiffness_n_m="1e5" contact_damping_n_s_m="1000"/>
  <fall min_trunk_com_height_m="0.3" max_trunk_pitch_rad="1.0"/>
  <genome cycle_time_min_s="0.4" cycle_time_max_s="0.8"/>
  <start froude="1.5" support_side="left" trunk_angle_rad="0"/>
  <evaluation start_speed_factors="0.99 1 1.01" step_factors="1 0.5" fall_penalty_fraction="1" good_quality_distance_m="10.5"/>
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
  <muscle name="hip_extensor_left" group="hip_extensor" side="left" origin_segment="trunk" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="thigh_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <muscle name="hip_flexor_left" group="hip_flexor" side="left" origin_segment="trunk" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="thigh_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <muscle name="knee_extensor_left" group="knee_extensor" side="left" origin_segment="thigh_left" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="shank_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <muscle name="knee_flexor_left" group="knee_flexor" side="left" origin_segment="thigh_left" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="shank_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <muscle name="ankle_extensor_left" group="ankle_extensor" side="left" origin_segment="shank_left" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="foot_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <muscle name="ankle_flexor_left" group="ankle_flexor" side="left" origin_segment="shank_left" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="foot_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <muscle name="hip_extensor_right" group="hip_extensor" side="right" origin_segment="trunk" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="thigh_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <muscle name="hip_flexor_right" group="hip_flexor" side="right" origin_segment="trunk" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="thigh_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <muscle name="knee_extensor_right" group="knee_extensor" side="right" origin_segment="thigh_right" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="shank_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <muscle name="knee_flexor_right" group="knee_flexor" side="right" origin_segment="thigh_right" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="shank_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <muscle name="ankle_extensor_right" group="ankle_extensor" side="right" origin_segment="shank_right" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="foot_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <muscle name="ankle_flexor_right" group="ankle_flexor" side="right" origin_segment="shank_right" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="foot_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6"/>
  <contact name="toe_left" segment="foot_left" x_m="0.2" y_m="0"/>
  <contact name="toe_right" segment="foot_right" x_m="0.2" y_m="0"/>
</strider_model>
