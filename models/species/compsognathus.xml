<?xml version="1.0" encoding="UTF-8"?>
<!-- Species input for strider build-model (docs/species-format.md). Every value carries
     its provenance: SOURCED (source), DERIVED
     (rule) or PLACEHOLDER (no source; replace when one is found). -->
<species format_version="1" name="compsognathus" taxon="Compsognathus longipes">
  <value name="body_mass_kg" value="3" status="SOURCED" note="Sellers &amp; Manning 2007 Table 1"/>
  <value name="leg_length_m" value="0.179" status="SOURCED" note="Sellers &amp; Manning 2007 Table 1; thigh + shank + metatarsus"/>
  <value name="tib_mt_over_femur" value="1.93" status="SOURCED" note="(tibia + metatarsus) / femur of Compsognathus MNHN CNJ 79 ('Teropods' e-book p. 176, models/README.md 'Sources')"/>
  <value name="tibia_fraction_of_tib_mt" value="0.58" status="PLACEHOLDER" note="tibia 58% of tibia + metatarsus, no source"/>
  <value name="thigh_mass_fraction" value="0.08259" status="DERIVED" note="15% of body mass per leg (Sellers' T. rex 30% recipe, T rex Model Data.xls) x T. rex split 0.5506/0.2685/0.1809"/>
  <value name="shank_mass_fraction" value="0.040275" status="DERIVED" note="15% of body mass per leg (Sellers' T. rex 30% recipe, T rex Model Data.xls) x T. rex split 0.5506/0.2685/0.1809"/>
  <value name="foot_mass_fraction" value="0.027135" status="DERIVED" note="15% of body mass per leg (Sellers' T. rex 30% recipe, T rex Model Data.xls) x T. rex split 0.5506/0.2685/0.1809"/>
  <value name="thigh_com_fraction" value="0.428454" status="DERIVED" note="Sellers' T. rex thigh CM 0.474418 / length 1.10728 (T rex Model Data.xls)"/>
  <value name="shank_com_fraction" value="0.493484" status="DERIVED" note="Sellers' T. rex leg CM 0.595541 / length 1.20681 (T rex Model Data.xls)"/>
  <value name="foot_com_fraction" value="0.556166" status="DERIVED" note="Sellers' T. rex foot CM 0.654302 / length 1.17645 (T rex Model Data.xls)"/>
  <value name="trunk_angle_deg" value="0" status="PLACEHOLDER" note="no source: trunk horizontal at mid-stance"/>
  <value name="trunk_length_per_leg_length" value="3.11613" status="PLACEHOLDER" note="Sellers' T. rex torso radius of gyration 1.71980 m per leg length 3.49054 (T rex Model Data.xls) x sqrt(40) (symmetric double cone, radius term neglected); T. rex value used, no source for this taxon"/>
  <value name="trunk_com_fraction" value="0.5" status="PLACEHOLDER" note="no source: trunk centre of mass midway along the trunk (two equal cones)"/>
  <value name="hip_position_fraction" value="0.449357" status="PLACEHOLDER" note="hip 0.550844 m / 3.49054 m leg lengths behind the trunk centre of mass (Sellers' T. rex, T rex Model Data.xls); T. rex value used"/>
  <value name="segment_density_kg_m3" value="1000" status="PLACEHOLDER" note="no source: cone radius rule uses water density"/>
  <value name="knee_included_angle_deg" value="89.988" status="PLACEHOLDER" note="Main &amp; Biewener 2007 emu regression 88.9 + 0.04 x 27.2 kg (J. Exp. Biol. 210:2676, Fig. 2); emu value used for theropods (no theropod data)"/>
  <value name="ankle_included_angle_deg" value="128.832" status="PLACEHOLDER" note="Main &amp; Biewener 2007 emu regression 127.2 + 0.06 x 27.2 kg (J. Exp. Biol. 210:2676, Fig. 2); emu value used for theropods (no theropod data)"/>
  <value name="hip_extensor_moment_arm_per_leg_length" value="0.0872652" status="DERIVED" note="mean moment arm = MTU excursion / joint range of Sellers' T. rex (T rex Model Data.xls), per its leg length 3.49054 m; scaled to this taxon by leg length (the fallback for theropods without data, models/README.md)"/>
  <value name="knee_extensor_moment_arm_per_leg_length" value="0.0514058" status="DERIVED" note="mean moment arm = MTU excursion / joint range of Sellers' T. rex (T rex Model Data.xls), per its leg length 3.49054 m; scaled to this taxon by leg length (the fallback for theropods without data, models/README.md)"/>
  <value name="ankle_extensor_moment_arm_per_leg_length" value="0.0343178" status="DERIVED" note="mean moment arm = MTU excursion / joint range of Sellers' T. rex (T rex Model Data.xls), per its leg length 3.49054 m; scaled to this taxon by leg length (the fallback for theropods without data, models/README.md)"/>
  <value name="hip_range_deg" value="52.0727" status="DERIVED" note="joint range of Sellers' T. rex (T rex Model Data.xls, sheet 'Muscle Length Data'); fibre length = moment arm x range (Sellers' excursion rule); scaled to this taxon by leg length (the fallback for theropods without data, models/README.md)"/>
  <value name="knee_range_deg" value="59.2931" status="DERIVED" note="joint range of Sellers' T. rex (T rex Model Data.xls, sheet 'Muscle Length Data'); fibre length = moment arm x range (Sellers' excursion rule); scaled to this taxon by leg length (the fallback for theropods without data, models/README.md)"/>
  <value name="ankle_range_deg" value="86.9522" status="DERIVED" note="joint range of Sellers' T. rex (T rex Model Data.xls, sheet 'Muscle Length Data'); fibre length = moment arm x range (Sellers' excursion rule); scaled to this taxon by leg length (the fallback for theropods without data, models/README.md)"/>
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
  <value name="swing_passive_torque_fraction" value="0.5" status="PLACEHOLDER" note="builder rule: the swing hip and knee start flexed until the stretched extensor's passive torque is half what its flexor holds at full activation, leaving the flexor the other half to drive the swing (issue 7: the start state may not put more passive torque on a joint than its antagonist can hold)"/>
</species>
