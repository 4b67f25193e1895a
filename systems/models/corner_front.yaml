# Front SAVGS corner of the GT (seed Table 3.5): 1325 kg x 57% / 2 sprung, 62.5 kg unsprung.
# SI units throughout. Hardpoints are ours (the thesis publishes none), calibrated with
# `savgs-drake calibrate --corner front` to the equivalent properties of seed 6.1.2.
name: front
sprung_mass_kg: 377.6            # Table 3.5: 1325 kg x 0.57 / 2
unsprung_mass_kg: 62.5           # Table 3.5
wishbone_mass_kg: 0.5            # ours (thesis: massless linkage)
spring_stiffness_N_per_m: 92000.0    # Table 3.5, k_s_f = 92 N/mm
sprung_cm_m: [-0.6, 0.45]
damper:                          # Table 3.5 c_s and Fig 3.6 c0 (reference only): savgs_drake/thesis.py
  linear_Ns_per_m: 4149.9        # calibrated: c_eq_f = 1492.5 Ns/m (seed 6.1.2) / R_SD^2
  linear_fraction: 0.41          # Table 3.4
  knee_speed_m_per_s: 0.0841   # calibrated: savgs-drake calibrate-damper (ISO 8608 C, 100 km/h, 1 km, seed 0)
  high_speed_slope_ratio: 0.15   # ours
  road_equivalent_Ns_per_m: 6232.460662857775   # measured: savgs-drake calibrate-damper --road-equivalent (chapter-4 random road, seed 1000, 60 s)
tyre:
  stiffness_N_per_m: 275000.0    # Table 3.5
  damping_Ns_per_m: 300.0        # Table 3.5
  radius_m: 0.341                # chapter 4
link:
  length_m: 0.015                # Table 3.6, front 15.0 mm
  inertia_kg_m2: 0.16            # Table 3.6
  mass_kg: 0.2                   # ours
  trim_angle_deg: 90.0           # seed 3.1.6
  velocity_servo_damping_Nms_per_rad: 2000.0
  lock_bandwidth_hz: 5.0         # ours: the passive link held at its trim angle
hardpoints_m:                    # [y, z] in frame S: y outward, z up, origin on the ground
  A: [-0.50, 0.15]
  B: [-0.10, 0.17]
  C: [-0.44, 0.47]
  D: [-0.14, 0.50]
  E: [-0.240933, 0.162953]   # calibrated (savgs-drake calibrate)
  G: [-0.44308, 0.60]        # calibrated (savgs-drake calibrate)
  H: [0.0, 0.341]
