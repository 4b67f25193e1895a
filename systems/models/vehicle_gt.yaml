# GT vehicle, seed Table 3.5 (SI units).
sprung_mass_kg: 1325.0
unsprung_mass_front_kg: 62.5
unsprung_mass_rear_kg: 62.5
wheelbase_m: 2.6
cm_height_m: 0.424
front_weight_fraction: 0.57
track_front_m: 1.669
track_rear_m: 1.615
spring_stiffness_front_N_per_m: 92000.0
spring_stiffness_rear_N_per_m: 158000.0
damping_front_Ns_per_m: 5321.0     # "for linear analyses"
damping_rear_Ns_per_m: 9937.0
tyre_stiffness_N_per_m: 275000.0
tyre_damping_Ns_per_m: 300.0
Ixx_kg_m2: 300.0
Iyy_kg_m2: 1500.0
Izz_kg_m2: 1500.0
