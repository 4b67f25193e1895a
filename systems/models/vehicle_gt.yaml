# GT vehicle, seed Table 3.5 (SI units). Springs, dampers and tyres: corner_front.yaml, corner_rear.yaml.
sprung_mass_kg: 1325.0
unsprung_mass_front_kg: 62.5
unsprung_mass_rear_kg: 62.5
wheelbase_m: 2.6
cm_height_m: 0.424
front_weight_fraction: 0.57
track_front_m: 1.669
track_rear_m: 1.615
Ixx_kg_m2: 300.0
Iyy_kg_m2: 1500.0
Izz_kg_m2: 1500.0
