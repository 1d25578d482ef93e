# The Steiner-law parameters of joint 1 (eqs. 1-3), exported from scene.xml
# by `pneumarm inertia --export-steiner`: what a controller needs to schedule the
# PPVA without MuJoCo. Regenerate it whenever the model changes.
transmission:
  pulley_radius_m: 0.1  # m, R_p
  piston_mass_kg: 1.6  # kg, m_CE
  clamp_mass_kg: 0.25  # kg, m_C
  belt_mass_kg: 0.35  # kg
  aux_pulley_inertia_kg_m2: 0.00125  # kg m^2, I_p of each auxiliary pulley
subset1_inertia_kg_m2: 0.5627920000000001  # kg m^2, shaft, pulley, column and carriage
joint3_actuator:
  mass_kg: 2.70798  # kg
  com_radial_m: 0  # m, along joint 3 at q3 = 0
  com_tangential_m: 0  # m, horizontal, normal to joint 3
  izz_com_kg_m2: 0.082069  # kg m^2, about the vertical at the com
joint4_actuator:
  mass_kg: 0.3  # kg
  com_radial_m: 0.4600000000000001  # m, along joint 3 at q3 = 0
  com_tangential_m: 0  # m, horizontal, normal to joint 3
  izz_com_kg_m2: 0.0008  # kg m^2, about the vertical at the com
wrist:
  mass_kg: 0.8493919999999999  # kg
  joint4_radial_m: 0.5  # m, along joint 3 at q3 = 0
  joint4_tangential_m: 0  # m
  com_along_m: 0.11784309247084979  # m, at q4 = 0, outward
  com_normal_m: 0  # m, at q4 = 0
  com_tangential_m: 0  # m, along joint 4's axis
  ix_kg_m2: 0.0003530772  # kg m^2, I_XG
  iy_kg_m2: 0.0036151190159921433  # kg m^2, I_YG
  ixy_kg_m2: 0  # kg m^2, I_XYG
