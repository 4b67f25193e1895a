# Rear SAVGS corner: the chapter-4 quarter car (seed 4.3-4.4) on the GT rear axle geometry.
# SI units throughout. Hardpoints are ours (the thesis publishes none), calibrated with
# `savgs-drake calibrate --corner rear` to the equivalent properties of seed 6.1.2.
name: rear
sprung_mass_kg: 313.0            # chapter 4 quarter car
unsprung_mass_kg: 53.0           # chapter 4 quarter car
wishbone_mass_kg: 0.5            # ours (thesis: massless linkage)
spring_stiffness_N_per_m: 158000.0   # Table 3.5, k_s_r = 158 N/mm
sprung_cm_m: [-0.6, 0.45]
damper:                          # Table 3.5 c_s and Fig 3.6 c0 (reference only): savgs_drake/thesis.py
  linear_Ns_per_m: 5736.9        # calibrated: c_eq_r = 2027.4 Ns/m (seed 6.1.2) / R_SD^2
  linear_fraction: 0.41          # Table 3.4
  knee_speed_m_per_s: 0.0726   # calibrated: savgs-drake calibrate-damper (ISO 8608 C, 100 km/h, 1 km, seed 0)
  high_speed_slope_ratio: 0.15   # ours
  road_equivalent_Ns_per_m: 8461.01838915553   # measured: savgs-drake calibrate-damper --road-equivalent (chapter-4 random road, seed 1000, 60 s)
tyre:
  stiffness_N_per_m: 275000.0    # Table 3.5
  damping_Ns_per_m: 300.0        # Table 3.5
  radius_m: 0.341                # chapter 4
link:
  length_m: 0.011                # Table 3.6, rear 11.0 mm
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
  E: [-0.213882, 0.164306]   # calibrated (savgs-drake calibrate)
  G: [-0.537701, 0.60]       # calibrated (savgs-drake calibrate)
  H: [0.0, 0.341]
