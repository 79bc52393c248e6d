<?xml version="1.0" encoding="UTF-8"?>
<!-- Strider test biped: a hand-built human-like 2-D model (7 segments, 12 muscles)
     from the 74.8 kg GaitSym human (GaitSym_Wii_Kinect GaitSymODE/xml/human.xml), converted to Strider frames
     (docs/model-format.md): GaitSym body-local points are relative to the centre of mass
     with x distal (caudal for the torso) and z ventral; here x runs from the proximal
     joint (trunk: from the hip upwards) and y is x rotated +90 degrees, so for the leg
     segments y = z_GaitSym and x = com + x_GaitSym; for the trunk x = com - x_GaitSym,
     y = -z_GaitSym. Ankle extensor = plantarflexor (GaitSym "AnkleFlexor"), ankle flexor =
     dorsiflexor (GaitSym "AnkleExtensor"). Muscle origins were then slid along their
     segment so that each path length equals fibre + tendon length in the start pose. -->
<strider_model format_version="1" name="test-biped">
  <provenance generated_by="by hand (common/sim engineer), pose and origin shifts computed with a path-length script">
    <item what="segment trunk mass_kg inertia_kg_m2 length_m com_x_m" status="SOURCED" note="Sellers' 74.8 kg GaitSym human, GaitSym_Wii_Kinect GaitSymODE/xml/human.xml (pitch MOI = Iyy)"/>
    <item what="segment thigh mass_kg inertia_kg_m2 length_m com_x_m" status="SOURCED" note="Sellers' 74.8 kg GaitSym human, GaitSym_Wii_Kinect GaitSymODE/xml/human.xml (pitch MOI = Iyy)"/>
    <item what="segment shank mass_kg inertia_kg_m2 length_m com_x_m" status="SOURCED" note="Sellers' 74.8 kg GaitSym human, GaitSym_Wii_Kinect GaitSymODE/xml/human.xml (pitch MOI = Iyy)"/>
    <item what="segment foot mass_kg inertia_kg_m2 length_m com_x_m" status="SOURCED" note="Sellers' 74.8 kg GaitSym human, GaitSym_Wii_Kinect GaitSymODE/xml/human.xml (pitch MOI = Iyy)"/>
    <item what="trunk length and com measured from the hip" status="DERIVED" note="Torso length 0.549 and CM 0.34367 from the proximal joint (3.5(b)); hip joints at the trunk frame origin"/>
    <item what="contact toe_*" status="DERIVED" note="one contact per foot at its distal end (metatarsal head), as in docs/method.md 'Model': the only ground contact is at the distal end of the metatarsus"/>
    <item what="joint hip_* lo_rad hi_rad" status="DERIVED" note="hip flexion -0.175..2.094 rad (3.5(b)) shifted by -pi (thigh down, trunk up is -pi here); lo = -0.175 - pi = -3.3166, hi = 2.094 - pi = -1.0476"/>
    <item what="joint knee_* lo_rad hi_rad" status="SOURCED" note="knee -1.571..0 rad (3.5(b))"/>
    <item what="joint ankle_* lo_rad hi_rad" status="SOURCED" note="ankle 0.698..1.972 rad (3.5(b), Sellers foot axis; same sense here)"/>
    <item what="joint *_* initial_angle_rad, start trunk_angle_rad" status="PLACEHOLDER" note="running mid-stance pose (hip 10 deg flexion, knee 40 deg flexion; support toe on the ground), unverified; swing leg knee 86 deg flexion, foot hanging"/>
    <item what="muscle hip_extensor_* pcsa_m2 fibre_length_m tendon_length_m" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml"/>
    <item what="muscle hip_extensor_* attachment y offsets and insertion" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml, converted to Strider frames"/>
    <item what="muscle hip_extensor_* origin_x_m" status="DERIVED" note="slid along the segment so that path length = fibre + tendon in the start pose"/>
    <item what="muscle hip_flexor_* pcsa_m2 fibre_length_m tendon_length_m" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml"/>
    <item what="muscle hip_flexor_* attachment y offsets and insertion" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml, converted to Strider frames"/>
    <item what="muscle hip_flexor_* origin_x_m" status="DERIVED" note="slid along the segment so that path length = fibre + tendon in the start pose"/>
    <item what="muscle knee_extensor_* pcsa_m2 fibre_length_m tendon_length_m" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml"/>
    <item what="muscle knee_extensor_* attachment y offsets and insertion" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml, converted to Strider frames"/>
    <item what="muscle knee_extensor_* origin_x_m" status="DERIVED" note="slid along the segment so that path length = fibre + tendon in the start pose"/>
    <item what="muscle knee_flexor_* pcsa_m2 fibre_length_m tendon_length_m" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml"/>
    <item what="muscle knee_flexor_* attachment y offsets and insertion" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml, converted to Strider frames"/>
    <item what="muscle knee_flexor_* origin_x_m" status="DERIVED" note="slid along the segment so that path length = fibre + tendon in the start pose"/>
    <item what="muscle ankle_extensor_* pcsa_m2 fibre_length_m tendon_length_m" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml"/>
    <item what="muscle ankle_extensor_* attachment y offsets and insertion" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml, converted to Strider frames"/>
    <item what="muscle ankle_extensor_* origin_x_m" status="DERIVED" note="slid along the segment so that path length = fibre + tendon in the start pose"/>
    <item what="muscle ankle_flexor_* pcsa_m2 fibre_length_m tendon_length_m" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml"/>
    <item what="muscle ankle_flexor_* attachment y offsets and insertion" status="SOURCED" note="GaitSym_Wii_Kinect GaitSymODE/xml/human.xml, converted to Strider frames"/>
    <item what="muscle ankle_flexor_* origin_x_m" status="DERIVED" note="slid along the segment so that path length = fibre + tendon in the start pose"/>
    <item what="muscle knee_extensor_* wrap" status="SOURCED" note="cylinder at the knee (shank proximal end), radius 0.06 m (3.5(b))"/>
    <item what="muscle ankle_extensor_* wrap" status="PLACEHOLDER" note="cylinder at the ankle (foot proximal end), radius 0.04 m; no source"/>
    <item what="muscle * stress_pa vmax_fibre_lengths_per_s" status="SOURCED" note="Sellers &amp; Manning 2007 (docs/method.md): 300 kPa, 8 fibre lengths/s"/>
    <item what="muscle * serial_strain_at_fmax parallel_strain_at_fmax curvature_k" status="SOURCED" note="Sellers &amp; Manning 2007 (docs/method.md): 0.06, 0.6; K 0.17 as the GaitSym models (docs/physics.md 2.1)"/>
    <item what="world contact_stiffness_n_m contact_damping_n_s_m friction" status="PLACEHOLDER" note="k 1e5 N/m as the GaitSym human walker (docs/physics.md 5.3), damping 1000 N s/m, mu 1"/>
    <item what="world dt_s erp cfm" status="SOURCED" note="GaitSym templates (docs/physics.md 5.2): 1e-4 s, 0.2, 1e-10"/>
    <item what="fall min_trunk_com_height_m max_trunk_pitch_rad" status="PLACEHOLDER" note="trunk com starts at 1.26 m; 0.7 m and 1 rad chosen as clearly fallen"/>
    <item what="genome cycle_time_min_s cycle_time_max_s" status="SOURCED" note="Strider's own measurement (docs/method.md 'Search difficulty'): 0.4-0.8 s"/>
    <item what="start froude" status="SOURCED" note="Sellers &amp; Manning 2007: Froude 1.5 (docs/method.md 'Starting conditions')"/>
  </provenance>
  <world dt_s="1e-4" erp="0.2" cfm="1e-10" gravity_m_s2="9.81" time_limit_s="3"
         contact_stiffness_n_m="1e5" contact_damping_n_s_m="1000" friction="1"/>
  <fall min_trunk_com_height_m="0.7" max_trunk_pitch_rad="1.0"/>
  <genome cycle_time_min_s="0.4" cycle_time_max_s="0.8" activation_min="0" activation_max="1"/>
  <start froude="1.5" support_side="left" trunk_angle_rad="1.4708"/>
  <segment name="trunk" role="trunk" mass_kg="50.7144" inertia_kg_m2="3.7438" length_m="0.549" com_x_m="0.34367" com_y_m="0"/>
  <segment name="thigh_left" role="thigh" side="left" mass_kg="7.48" inertia_kg_m2="0.1612" length_m="0.455" com_x_m="0.197015" com_y_m="0"/>
  <segment name="shank_left" role="shank" side="left" mass_kg="3.4782" inertia_kg_m2="0.0649" length_m="0.452" com_x_m="0.195716" com_y_m="0"/>
  <segment name="foot_left" role="foot" side="left" mass_kg="1.0846" inertia_kg_m2="0.007" length_m="0.169" com_x_m="0.0845" com_y_m="0"/>
  <segment name="thigh_right" role="thigh" side="right" mass_kg="7.48" inertia_kg_m2="0.1612" length_m="0.455" com_x_m="0.197015" com_y_m="0"/>
  <segment name="shank_right" role="shank" side="right" mass_kg="3.4782" inertia_kg_m2="0.0649" length_m="0.452" com_x_m="0.195716" com_y_m="0"/>
  <segment name="foot_right" role="foot" side="right" mass_kg="1.0846" inertia_kg_m2="0.007" length_m="0.169" com_x_m="0.0845" com_y_m="0"/>
  <joint name="hip_left" parent="trunk" child="thigh_left" anchor_x_m="0" anchor_y_m="0" lo_rad="-3.3166" hi_rad="-1.0476" initial_angle_rad="-2.8668"/>
  <joint name="knee_left" parent="thigh_left" child="shank_left" lo_rad="-1.571" hi_rad="0" initial_angle_rad="-0.6981"/>
  <joint name="ankle_left" parent="shank_left" child="foot_left" lo_rad="0.698" hi_rad="1.972" initial_angle_rad="1.605"/>
  <joint name="hip_right" parent="trunk" child="thigh_right" anchor_x_m="0" anchor_y_m="0" lo_rad="-3.3166" hi_rad="-1.0476" initial_angle_rad="-2.8668"/>
  <joint name="knee_right" parent="thigh_right" child="shank_right" lo_rad="-1.571" hi_rad="0" initial_angle_rad="-1.5"/>
  <joint name="ankle_right" parent="shank_right" child="foot_right" lo_rad="0.698" hi_rad="1.972" initial_angle_rad="1.2"/>
  <muscle name="hip_extensor_left" group="hip_extensor" side="left" origin_segment="trunk" origin_x_m="-0.0808" origin_y_m="0.076" insertion_segment="thigh_left" insertion_x_m="0.3" insertion_y_m="-0.005" pcsa_m2="0.0137" stress_pa="300000" fibre_length_m="0.13" tendon_length_m="0.129" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false"/>
  <muscle name="hip_flexor_left" group="hip_flexor" side="left" origin_segment="trunk" origin_x_m="0.0979" origin_y_m="-0.071" insertion_segment="thigh_left" insertion_x_m="0.16" insertion_y_m="0.029" pcsa_m2="0.0075" stress_pa="300000" fibre_length_m="0.15" tendon_length_m="0.094" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false"/>
  <muscle name="knee_extensor_left" group="knee_extensor" side="left" origin_segment="thigh_left" origin_x_m="0.2926" origin_y_m="0.029" insertion_segment="shank_left" insertion_x_m="0.0757" insertion_y_m="0.043" pcsa_m2="0.0203" stress_pa="300000" fibre_length_m="0.106" tendon_length_m="0.179" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false">
    <wrap segment="shank_left" centre_x_m="0" centre_y_m="0" radius_m="0.06" direction="cw"/>
  </muscle>
  <muscle name="knee_flexor_left" group="knee_flexor" side="left" origin_segment="thigh_left" origin_x_m="0.2165" origin_y_m="0" insertion_segment="shank_left" insertion_x_m="0.0557" insertion_y_m="-0.04" pcsa_m2="0.0159" stress_pa="300000" fibre_length_m="0.104" tendon_length_m="0.16" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false"/>
  <muscle name="ankle_extensor_left" group="ankle_extensor" side="left" origin_segment="shank_left" origin_x_m="0.0688" origin_y_m="-0.029" insertion_segment="foot_left" insertion_x_m="-0.0575" insertion_y_m="-0.038" pcsa_m2="0.0264" stress_pa="300000" fibre_length_m="0.055" tendon_length_m="0.369" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false">
    <wrap segment="foot_left" centre_x_m="0" centre_y_m="0" radius_m="0.04" direction="ccw"/>
  </muscle>
  <muscle name="ankle_flexor_left" group="ankle_flexor" side="left" origin_segment="shank_left" origin_x_m="0.1341" origin_y_m="0.033" insertion_segment="foot_left" insertion_x_m="0.0285" insertion_y_m="0" pcsa_m2="0.0051" stress_pa="300000" fibre_length_m="0.089" tendon_length_m="0.228" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false"/>
  <muscle name="hip_extensor_right" group="hip_extensor" side="right" origin_segment="trunk" origin_x_m="-0.0808" origin_y_m="0.076" insertion_segment="thigh_right" insertion_x_m="0.3" insertion_y_m="-0.005" pcsa_m2="0.0137" stress_pa="300000" fibre_length_m="0.13" tendon_length_m="0.129" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false"/>
  <muscle name="hip_flexor_right" group="hip_flexor" side="right" origin_segment="trunk" origin_x_m="0.0979" origin_y_m="-0.071" insertion_segment="thigh_right" insertion_x_m="0.16" insertion_y_m="0.029" pcsa_m2="0.0075" stress_pa="300000" fibre_length_m="0.15" tendon_length_m="0.094" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false"/>
  <muscle name="knee_extensor_right" group="knee_extensor" side="right" origin_segment="thigh_right" origin_x_m="0.2926" origin_y_m="0.029" insertion_segment="shank_right" insertion_x_m="0.0757" insertion_y_m="0.043" pcsa_m2="0.0203" stress_pa="300000" fibre_length_m="0.106" tendon_length_m="0.179" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false">
    <wrap segment="shank_right" centre_x_m="0" centre_y_m="0" radius_m="0.06" direction="cw"/>
  </muscle>
  <muscle name="knee_flexor_right" group="knee_flexor" side="right" origin_segment="thigh_right" origin_x_m="0.2165" origin_y_m="0" insertion_segment="shank_right" insertion_x_m="0.0557" insertion_y_m="-0.04" pcsa_m2="0.0159" stress_pa="300000" fibre_length_m="0.104" tendon_length_m="0.16" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false"/>
  <muscle name="ankle_extensor_right" group="ankle_extensor" side="right" origin_segment="shank_right" origin_x_m="0.0688" origin_y_m="-0.029" insertion_segment="foot_right" insertion_x_m="-0.0575" insertion_y_m="-0.038" pcsa_m2="0.0264" stress_pa="300000" fibre_length_m="0.055" tendon_length_m="0.369" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false">
    <wrap segment="foot_right" centre_x_m="0" centre_y_m="0" radius_m="0.04" direction="ccw"/>
  </muscle>
  <muscle name="ankle_flexor_right" group="ankle_flexor" side="right" origin_segment="shank_right" origin_x_m="0.1341" origin_y_m="0.033" insertion_segment="foot_right" insertion_x_m="0.0285" insertion_y_m="0" pcsa_m2="0.0051" stress_pa="300000" fibre_length_m="0.089" tendon_length_m="0.228" vmax_fibre_lengths_per_s="8" serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6" curvature_k="0.17" activation_kinetics="false"/>
  <contact name="toe_left" segment="foot_left" x_m="0.169" y_m="0"/>
  <contact name="toe_right" segment="foot_right" x_m="0.169" y_m="0"/>
</strider_model>
