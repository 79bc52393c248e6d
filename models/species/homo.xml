<?xml version="1.0" encoding="UTF-8"?>
<!-- Species input for strider build-model (docs/species-format.md). Every value carries
     its provenance: SOURCED (source), DERIVED
     (rule) or PLACEHOLDER (no source; replace when one is found). -->
<species format_version="1" name="homo" taxon="Homo sapiens">
  <value name="body_mass_kg" value="71" status="SOURCED" note="Sellers &amp; Manning 2007 Table 1"/>
  <value name="leg_length_m" value="0.994" status="SOURCED" note="Sellers &amp; Manning 2007 Table 1; thigh + shank + metatarsus"/>
  <value name="trunk_angle_deg" value="-90" status="PLACEHOLDER" note="no source: trunk upright at mid-stance; the trunk frame runs from the head end down to the hip (-90 deg) so that hip angles sit near 0, away from the hinge stops at +-180 deg"/>
  <value name="thigh_fraction_of_leg_length" value="0.422862" status="DERIVED" note="subject 1 thigh 0.455 m / (0.455 + 0.452 + 0.169) m, scaled to Table 1 leg length (Gemma's subjects.xls, GaitSym_Wii_Kinect)"/>
  <value name="shank_fraction_of_leg_length" value="0.420074" status="DERIVED" note="subject 1 calf 0.452 m / 1.076 m, scaled to Table 1 leg length (Gemma's subjects.xls, GaitSym_Wii_Kinect)"/>
  <value name="thigh_mass_fraction" value="0.1" status="SOURCED" note="Winter thigh relative mass (Gemma's subjects.xls, GaitSym_Wii_Kinect)"/>
  <value name="shank_mass_fraction" value="0.0465" status="SOURCED" note="Winter leg relative mass (Gemma's subjects.xls, GaitSym_Wii_Kinect)"/>
  <value name="foot_mass_fraction" value="0.0145" status="SOURCED" note="Winter foot relative mass (Gemma's subjects.xls, GaitSym_Wii_Kinect)"/>
  <value name="thigh_com_fraction" value="0.433" status="SOURCED" note="Winter thigh CM from proximal (Gemma's subjects.xls, GaitSym_Wii_Kinect)"/>
  <value name="shank_com_fraction" value="0.433" status="SOURCED" note="Winter leg CM from proximal (Gemma's subjects.xls, GaitSym_Wii_Kinect)"/>
  <value name="foot_com_fraction" value="0.5" status="SOURCED" note="Winter foot CM from proximal (Gemma's subjects.xls, GaitSym_Wii_Kinect)"/>
  <value name="trunk_length_per_leg_length" value="0.510223" status="DERIVED" note="subject 1 torso 0.549 m / leg 1.076 m (Gemma's subjects.xls, GaitSym_Wii_Kinect)"/>
  <value name="trunk_com_fraction" value="0.374" status="DERIVED" note="1 - Winter HAT CM 0.626 from the greater trochanter (Gemma's subjects.xls, GaitSym_Wii_Kinect), measured from the head end of the trunk frame"/>
  <value name="hip_position_fraction" value="1" status="DERIVED" note="Winter HAT runs from the greater trochanter, so the hip is the trunk's hip end, the distal end of the head-to-hip trunk frame (Gemma's subjects.xls, GaitSym_Wii_Kinect)"/>
  <value name="segment_density_kg_m3" value="1000" status="PLACEHOLDER" note="no source: cone radius rule uses water density"/>
  <value name="knee_included_angle_deg" value="140" status="PLACEHOLDER" note="typical running mid-stance, 40 deg knee flexion, unverified"/>
  <value name="ankle_included_angle_deg" value="90" status="PLACEHOLDER" note="10 deg dorsiflexion, unverified; anatomical foot (shank-foot included angle 100 deg, Sellers' foot angle 80 deg) minus 10 deg"/>
  <value name="hip_extensor_moment_arm_per_leg_length" value="0.081006" status="DERIVED" note="moment arm 0.0871625 m computed from the attachment points at the anatomical pose of Sellers' 74.8 kg human model, Gemma's subject 1 (GaitSym_Wii_Kinect GaitSymODE/xml: human.xml, Gemma's subjects.xls), per leg length 1.076 m (ankle extensor = plantarflexor)"/>
  <value name="knee_extensor_moment_arm_per_leg_length" value="0.0557621" status="DERIVED" note="knee extensor wrap radius 0.06 m of Sellers' 74.8 kg human model, Gemma's subject 1 (GaitSym_Wii_Kinect GaitSymODE/xml: human.xml, Gemma's subjects.xls), per leg length 1.076 m (ankle extensor = plantarflexor)"/>
  <value name="ankle_extensor_moment_arm_per_leg_length" value="0.0565106" status="DERIVED" note="moment arm 0.0608054 m computed from the attachment points at the anatomical pose of Sellers' 74.8 kg human model, Gemma's subject 1 (GaitSym_Wii_Kinect GaitSymODE/xml: human.xml, Gemma's subjects.xls), per leg length 1.076 m (ankle extensor = plantarflexor)"/>
  <value name="hip_extensor_fibre_length_per_leg_length" value="0.120818" status="DERIVED" note="fibre length 0.13 m of Sellers' 74.8 kg human model, Gemma's subject 1 (GaitSym_Wii_Kinect GaitSymODE/xml: human.xml, Gemma's subjects.xls) per leg length 1.076 m (ankle extensor = plantarflexor)"/>
  <value name="knee_extensor_fibre_length_per_leg_length" value="0.098513" status="DERIVED" note="fibre length 0.106 m of Sellers' 74.8 kg human model, Gemma's subject 1 (GaitSym_Wii_Kinect GaitSymODE/xml: human.xml, Gemma's subjects.xls) per leg length 1.076 m (ankle extensor = plantarflexor)"/>
  <value name="ankle_extensor_fibre_length_per_leg_length" value="0.0511152" status="DERIVED" note="fibre length 0.055 m of Sellers' 74.8 kg human model, Gemma's subject 1 (GaitSym_Wii_Kinect GaitSymODE/xml: human.xml, Gemma's subjects.xls) per leg length 1.076 m (ankle extensor = plantarflexor)"/>
  <value name="muscle_density_kg_m3" value="1056" status="SOURCED" note="Sellers &amp; Manning 2007 (docs/method.md 'Physiological constants')"/>
  <value name="muscle_stress_pa" value="300000" status="SOURCED" note="Sellers &amp; Manning 2007: 300 000 N/m^2, literature 250-400 kPa (docs/method.md 'Physiological constants')"/>
  <value name="vmax_fibre_lengths_per_s" value="8" status="SOURCED" note="Sellers &amp; Manning 2007: Vmax 8 fibre lengths/s, mixed-fibre muscle (docs/method.md 'Physiological constants')"/>
  <value name="serial_strain_at_fmax" value="0.06" status="SOURCED" note="Sellers &amp; Manning 2007: serial element strain 6% at Fmax (docs/method.md 'Physiological constants')"/>
  <value name="parallel_strain_at_fmax" value="0.6" status="SOURCED" note="Sellers &amp; Manning 2007: parallel element strain 60% at Fmax (docs/method.md 'Physiological constants')"/>
  <value name="curvature_k" value="0.17" status="SOURCED" note="Minetti-Alexander K = 0.17 in all later GaitSym models (docs/physics.md 2.1)"/>
  <value name="activation_kinetics" value="0" status="PLACEHOLDER" note="paper silent; 0 = activation equals the controller level (docs/physics.md 2.5; the GaitSym default)"/>
  <value name="extensor_mass_percent_hip" value="5" status="SOURCED" note="Sellers &amp; Manning 2007: extensor muscle mass 5% of body mass per joint (docs/method.md 'Muscle sizing')"/>
  <value name="extensor_mass_percent_knee" value="5" status="SOURCED" note="Sellers &amp; Manning 2007: extensor muscle mass 5% of body mass per joint (docs/method.md 'Muscle sizing')"/>
  <value name="extensor_mass_percent_ankle" value="5" status="SOURCED" note="Sellers &amp; Manning 2007: extensor muscle mass 5% of body mass per joint (docs/method.md 'Muscle sizing')"/>
  <value name="flexor_share" value="0.59" status="SOURCED" note="Sellers &amp; Manning 2007: flexors 59% of the extensor's mass, a human proportion (docs/method.md 'Muscle sizing'); default reading, see docs/species-format.md"/>
  <value name="hip_extensor_tendon_per_fibre" value="0.992308" status="DERIVED" note="Sellers &amp; Manning 2007: tendon lengths scaled from human proportions (docs/method.md 'Physiological constants'); tendon/fibre of Sellers' 74.8 kg human model (GaitSym_Wii_Kinect GaitSymODE/xml/human.xml; ankle extensor = plantarflexor)"/>
  <value name="knee_extensor_tendon_per_fibre" value="1.68868" status="DERIVED" note="Sellers &amp; Manning 2007: tendon lengths scaled from human proportions (docs/method.md 'Physiological constants'); tendon/fibre of Sellers' 74.8 kg human model (GaitSym_Wii_Kinect GaitSymODE/xml/human.xml; ankle extensor = plantarflexor)"/>
  <value name="ankle_extensor_tendon_per_fibre" value="6.70909" status="DERIVED" note="Sellers &amp; Manning 2007: tendon lengths scaled from human proportions (docs/method.md 'Physiological constants'); tendon/fibre of Sellers' 74.8 kg human model (GaitSym_Wii_Kinect GaitSymODE/xml/human.xml; ankle extensor = plantarflexor)"/>
  <value name="knee_extensor_wrap_angle_deg" value="60" status="PLACEHOLDER" note="builder rule: wrap angle at mid-stance, chosen so the wrap stays engaged for 60 deg of extension and 120 deg of flexion; the flexor copy wraps the other side with the same angle, engaged for 60 deg of flexion and 120 deg of extension"/>
  <value name="ankle_extensor_wrap_angle_deg" value="60" status="PLACEHOLDER" note="builder rule: wrap angle at mid-stance, chosen so the wrap stays engaged for 60 deg of extension and 120 deg of flexion; the flexor copy wraps the other side with the same angle, engaged for 60 deg of flexion and 120 deg of extension"/>
  <value name="dt_s" value="0.0001" status="SOURCED" note="Sellers GaitSym models (GaitSym_Wii_Kinect trex.xml; docs/physics.md 5.2)"/>
  <value name="erp" value="0.2" status="SOURCED" note="GaitSym templates and models (docs/physics.md 5.2)"/>
  <value name="cfm" value="1e-10" status="SOURCED" note="GaitSym templates and models (docs/physics.md 5.2)"/>
  <value name="gravity_m_s2" value="9.81" status="SOURCED" note="Sellers &amp; Manning 2007 (docs/method.md 'Physics')"/>
  <value name="friction" value="1" status="SOURCED" note="mu = 1 in the GaitSym human walker and tutorial models (docs/physics.md 5.3)"/>
  <value name="contact_deflection_per_leg_length" value="0.005" status="PLACEHOLDER" note="no source: contact stiffness k = m g / (0.005 h), static sink 0.5% of leg length, the same for every species (dynamic similarity)"/>
  <value name="contact_damping_ratio" value="0.5" status="PLACEHOLDER" note="no source: contact damping c = 2 x 0.5 x sqrt(k m)"/>
  <value name="time_limit_s" value="3" status="SOURCED" note="Sellers &amp; Manning 2007: 3 s, 5 s for Allosaurus and Tyrannosaurus (docs/method.md 'Fitness and good quality')"/>
  <value name="fall_min_trunk_com_height_per_leg_length" value="0.5" status="PLACEHOLDER" note="no source: a fall when the trunk centre of mass is below half the leg length"/>
  <value name="fall_max_trunk_pitch_deg" value="60" status="PLACEHOLDER" note="no source: a fall when the trunk pitches 60 deg from its start angle"/>
  <value name="froude" value="1.5" status="SOURCED" note="Sellers &amp; Manning 2007: Froude number 1.5 (docs/method.md 'Starting conditions')"/>
  <value name="cycle_time_min_s_reference" value="0.4" status="SOURCED" note="Strider's own measurement (docs/method.md 'Search difficulty'): 0.4-0.8 s worked for a 71 kg biped"/>
  <value name="cycle_time_max_s_reference" value="0.8" status="SOURCED" note="Strider's own measurement (docs/method.md 'Search difficulty'): 0.4-0.8 s worked for a 71 kg biped"/>
  <value name="cycle_time_reference_leg_length_m" value="0.994" status="PLACEHOLDER" note="leg length of that 71 kg biped not given; taken as Table 1's 71 kg Homo (0.994 m); bounds scale as sqrt(h / h_ref) (dynamic similarity)"/>
  <value name="joint_limit_deg" value="170" status="PLACEHOLDER" note="Sellers &amp; Manning 2007: joint limits extreme, the muscles limit motion (docs/method.md 'Model'); +-170 deg for every joint"/>
  <value name="knee_hyperextension_limit_deg" value="5" status="SOURCED" note="normal adult knee range of motion: hyperextension to 5 deg (women) and 6 deg (men) past straight, the ligaments' stop (KneeGuru, 'Normal knee range of motion in men and women', reviewed 2023); the smaller value"/>
  <value name="swing_passive_torque_fraction" value="0.5" status="PLACEHOLDER" note="builder rule: the swing hip and knee start flexed until the stretched extensor's passive torque is half what its flexor holds at full activation, leaving the flexor the other half to drive the swing (issue 7: the start state may not put more passive torque on a joint than its antagonist can hold)"/>
</species>
