# F-H2-SAVGS (issue 22, ours): the F-SAVGS weights of hinf_full_car.yaml (seed 5.3.2, SI) used for an H2
# design (savgs_drake/synthesis/h2_full_car.py), with one change: the link-rate weight rises 30x from 10 to
# 300 Hz (as the quarter car's W_act3), so the H2 controller rolls off (with the constant 0.25 its rear
# loops crossed over at 61 Hz with 1.75 ms of delay margin). gamma_max is unused by H2.
# Ours (the thesis gives none): disturbance scalings, measurement noise, the pre-weight of the heave
# acceleration measurement, and - as for the quarter car - the inner-loop lag, the sampling delay
# and the washout of the integrated link references in the synthesis plant.
# W_t as printed, read in metres, is inert on our plant (gamma is set by the wheel-hop invariant point
# of the corner accelerations): see hinf_full_car_road_holding.yaml for the road-holding retune.
w_t:              # tyre deflections: 21.98 (0.01 s + 10) / (s + 62.8)
  gain: 0.2198
  zeros: [-1000.0]
  poles: [-62.8]
w_za:             # corner and heave accelerations: 40.82 (0.01 s + 10) / (s + 125.6)
  gain: 0.4082
  zeros: [-1000.0]
  poles: [-125.6]
w_rot:            # pitch and roll accelerations: 204.1 s / (s + 3.5)^3
  gain: 204.1
  zeros: [0.0]
  poles: [-3.5, -3.5, -3.5]
w_vsl:            # link rates: 0.25 (s / (2 pi 10) + 1) / (s / (2 pi 300) + 1) (F-SAVGS: 0.25)
  gain: 7.5
  zeros: [-62.8319]
  poles: [-1884.96]
w_sd:             # suspension deflection measurements: 100 s / (s + 100)^3
  gain: 100.0
  zeros: [0.0]
  poles: [-100.0, -100.0, -100.0]
w_rot_meas:       # pitch and roll acceleration measurements: 200 s / (s + 100)^2
  gain: 200.0
  zeros: [0.0]
  poles: [-100.0, -100.0]
w_heave_meas:     # heave acceleration measurement (ours: as pitch and roll)
  gain: 200.0
  zeros: [0.0]
  poles: [-100.0, -100.0]
road_rate_scale_m_per_s: 0.05   # ours: road disturbances are rates, 0.05 m/s per unit,
road_corner_hz: 0.1             #   shaped 1 / (s + 2 pi 0.1) into heights (ISO 8608 slope)
torque_scale_Nm: 500.0          # ours: a unit disturbance is 500 N m of pitch or roll torque
measurement_noise: 1.0e-3
inner_loop_lag_hz: 18.0
loop_delay_s: 0.0015
link_washout_hz: 0.5
gamma_max: 1000.0
