<strider_model format_version="1" name="x">
  <world dt_s="0" time_limit_s="3" contact_stiffness_n_m="1e5" contact_damping_n_s_m="1000"/>
  <segment name="trunk" role="trunk" mass_kg="-1" inertia_kg_m2="nan" length_m="0" com_x_m="a" com_y_m="0"/>
  <joint name="hip" parent="trunk" child="trunk" lo_rad="1" hi_rad="0" initial_angle_rad="2"/>
  <muscle name="m" group="g" side="left" origin_segment="trunk" origin_x_m="0" origin_y_m="0"
          insertion_segment="nowhere" insertion_x_m="0" insertion_y_m="0" pcsa_m2="0.1"
          fibre_length_m="0.1" tendon_length_m="0.1" vmax_fibre_lengths_per_s="8"
          serial_strain_at_fmax="0.06" parallel_strain_at_fmax="0.6">
    <wrap segment="trunk" centre_x_m="0" centre_y_m="0" radius_m="0.05" direction="ccw"/>
    <wrap/>
  </muscle>
  <contact name="c" segment="trunk" x_m="0" y_m="0"/>
  <unknown/>
</strider_model>
