<?xml version="1.0" encoding="UTF-8"?>
<strider_model format_version="1" name="test-biped">
  <provenance generated_by="by hand for the tests">
    <item what="segment trunk mass_kg" status="PLACEHOLDER" note="round number" />
    <item what="start_state" status="DERIVED" note="run setting (fuzz corpus) on model test-biped 29426614fe19047776719ef2a4674f2df432c40468db7f0869c918ba8b3807c6: the rule-made state, phase 0.25" />
  </provenance>
  <world dt_s="1e-4" time_limit_s="3" contact_stiffness_n_m="1e5" contact_damping_n_s_m="1000" />
  <fall min_trunk_com_height_m="0.3" max_trunk_pitch_rad="1.0" />
  <genome cycle_time_min_s="0.4" cycle_time_max_s="0.8" />
  <start froude="1.5" support_side="left" trunk_angle_rad="0" />
  <start_state phase="0.25" note="the rule-made state, phase 0.25">
    <body segment="trunk" x_m="0.09999999999999998" y_m="0.8" angle_rad="0" vx_m_s="3.8360135557633264" vy_m_s="0" omega_rad_s="0" />
    <body segment="thigh_left" x_m="1.2246467991473533e-17" y_m="0.6000000000000001" angle_rad="-1.5707963267948966" vx_m_s="2.8770101668224948" vy_m_s="-5.872202153189268e-17" omega_rad_s="-4.795016944704158" />
    <body segment="shank_left" x_m="4.0002043607102443e-17" y_m="0.2" angle_rad="-1.5707963267948966" vx_m_s="0.9590033889408311" vy_m_s="-1.9181047691885085e-16" omega_rad_s="-4.795016944704158" />
    <body segment="foot_left" x_m="0.10000000000000006" y_m="0" angle_rad="0" vx_m_s="0" vy_m_s="-0.4795016944704161" omega_rad_s="-4.795016944704158" />
    <body segment="thigh_right" x_m="0.09588510772084062" y_m="0.6244834876219255" angle_rad="-1.0707963267948966" vx_m_s="4.677618206691571" vy_m_s="0.45977071626621424" omega_rad_s="4.795016944704158" />
    <body segment="shank_right" x_m="0.09588510772084062" y_m="0.27345046286577646" angle_rad="-2.0707963267948966" vx_m_s="6.360827508548059" vy_m_s="0.45977071626621424" omega_rad_s="4.795016944704158" />
    <body segment="foot_right" x_m="0.09974949866040547" y_m="0.09086023032093164" angle_rad="-0.07079632679489656" vx_m_s="7.236350767538063" vy_m_s="0.47830053630238895" omega_rad_s="4.795016944704158" />
    <muscle name="hip_extensor_left" ce_length_m="0.1" path_velocity_m_s="0" />
    <muscle name="hip_flexor_left" ce_length_m="0.1" path_velocity_m_s="0.01" />
    <muscle name="knee_extensor_left" ce_length_m="0.1" path_velocity_m_s="0.02" />
    <muscle name="knee_flexor_left" ce_length_m="0.1" path_velocity_m_s="0.03" />
    <muscle name="ankle_extensor_left" ce_length_m="0.1" path_velocity_m_s="0.04" />
    <muscle name="ankle_flexor_left" ce_length_m="0.1" path_velocity_m_s="0.05" />
    <muscle name="hip_extensor_right" ce_length_m="0.1" path_velocity_m_s="0.06" />
    <muscle name="hip_flexor_right" ce_length_m="0.1" path_velocity_m_s="0.07" />
    <muscle name="knee_extensor_right" ce_length_m="0.1" path_velocity_m_s="0.08" />
    <muscle name="knee_flexor_right" ce_length_m="0.1" path_velocity_m_s="0.09" />
    <muscle name="ankle_extensor_right" ce_length_m="0.1" path_velocity_m_s="0.1" />
    <muscle name="ankle_flexor_right" ce_length_m="0.1" path_velocity_m_s="0.11" />
  </start_state>
  <segment name="trunk" role="trunk" mass_kg="40" inertia_kg_m2="2" length_m="0.6" com_x_m="0.3" com_y_m="0" />
  <segment name="thigh_left" role="thigh" side="left" mass_kg="6" inertia_kg_m2="0.1" length_m="0.4" com_x_m="0.2" com_y_m="0" />
  <segment name="shank_left" role="shank" side="left" mass_kg="3" inertia_kg_m2="0.05" length_m="0.4" com_x_m="0.2" com_y_m="0" />
  <segment name="foot_left" role="foot" side="left" mass_kg="1" inertia_kg_m2="0.01" length_m="0.2" com_x_m="0.1" com_y_m="0" />
  <segment name="thigh_right" role="thigh" side="right" mass_kg="6" inertia_kg_m2="0.1" length_m="0.4" com_x_m="0.2" com_y_m="0" />
  <segment name="shank_right" role="shank" side="right" mass_kg="3" inertia_kg_m2="0.05" length_m="0.4" com_x_m="0.2" com_y_m="0" />
  <segment name="foot_right" role="foot" side="right" mass_kg="1" inertia_kg_m2="0.01" length_m="0.2" com_x_m="0.1" com_y_m="0" />
  <joint name="hip_left" parent="trunk" child="thigh_left" anchor_x_m="0.2" anchor_y_m="0" lo_rad="-3" hi_rad="0" initial_angle_rad="-1.5707963267948966" />
  <joint name="knee_left" parent="thigh_left" child="shank_left" lo_rad="-2.5" hi_rad="0.5" initial_angle_rad="0" />
  <joint name="ankle_left" parent="shank_left" child="foot_left" lo_rad="-0.5" hi_rad="2.5" initial_angle_rad="1.5707963267948966" />
  <joint name="hip_right" parent="trunk" child="thigh_right" anchor_x_m="0.2" anchor_y_m="0" lo_rad="-3" hi_rad="0" initial_angle_rad="-1.0707963267948966" />
  <joint name="knee_right" parent="thigh_right" child="shank_right" lo_rad="-2.5" hi_rad="0.5" initial_angle_rad="-1" />
  <joint name="ankle_right" parent="shank_right" child="foot_right" lo_rad="-0.5" hi_rad="2.5" initial_angle_rad="2" />
  <muscle name="hip_extensor_left" group="hip_extensor" side="left" origin_segment="trunk" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="thigh_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <muscle name="hip_flexor_left" group="hip_flexor" side="left" origin_segment="trunk" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="thigh_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <muscle name="knee_extensor_left" group="knee_extensor" side="left" origin_segment="thigh_left" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="shank_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <muscle name="knee_flexor_left" group="knee_flexor" side="left" origin_segment="thigh_left" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="shank_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <muscle name="ankle_extensor_left" group="ankle_extensor" side="left" origin_segment="shank_left" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="foot_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <muscle name="ankle_flexor_left" group="ankle_flexor" side="left" origin_segment="shank_left" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="foot_left" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <muscle name="hip_extensor_right" group="hip_extensor" side="right" origin_segment="trunk" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="thigh_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <muscle name="hip_flexor_right" group="hip_flexor" side="right" origin_segment="trunk" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="thigh_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <muscle name="knee_extensor_right" group="knee_extensor" side="right" origin_segment="thigh_right" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="shank_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <muscle name="knee_flexor_right" group="knee_flexor" side="right" origin_segment="thigh_right" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="shank_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <muscle name="ankle_extensor_right" group="ankle_extensor" side="right" origin_segment="shank_right" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="foot_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <muscle name="ankle_flexor_right" group="ankle_flexor" side="right" origin_segment="shank_right" origin_x_m="0.1" origin_y_m="0.02" insertion_segment="foot_right" insertion_x_m="0.05" insertion_y_m="0.02" fmax_n="2000" fibre_length_m="0.1" tendon_length_m="0.15" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" />
  <contact name="toe_left" segment="foot_left" x_m="0.2" y_m="0" />
  <contact name="toe_right" segment="foot_right" x_m="0.2" y_m="0" />
</strider_model>
