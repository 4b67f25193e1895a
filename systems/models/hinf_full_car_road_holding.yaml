# F-SAVGS H-infinity weights for road holding (ours, issue 8): the seed 5.3.2 set of
# hinf_full_car.yaml with two changes, found by a linear closed-loop screen on ISO 8608 road A.
# Why: with the thesis's W_t on tyre deflection in metres the tyre channel peaks at ~0.01 against
# gamma ~8, which is set by the corner-acceleration invariant point at wheel hop (10.4 Hz): W_t is
# inert (x2 and x4 change nothing). It binds from ~x300 (between a cm and a mm reading of the
# thesis's deflections); here x780, and W_za's pole moved from 20 Hz to 5 Hz so the controller
# stops buying body acceleration with wheel-hop tyre load. Measured on the nonlinear car (road A,
# 1 km, seed 0): RCI 5.8 / 7.9 / 16.2 / 17.2 %, rms tyre deflection -6.0 / -6.5 / -1.4 / -1.7 %
# against 21.0 / 22.4 / 28.8 / 29.7 % and -18 / -13 / -20 / -17 % with the thesis set: ~0.7 RCI points per
# % of rms tyre deflection (README, chapter 5). Select it by path (FullCarConfig.hinf_weights).
# F-SAVGS H-infinity weights, seed 5.3.2 (SI). Zero-pole-gain form; thesis expression beside each.
# Ours (the thesis gives none): disturbance scalings, measurement noise, the pre-weight of the heave
# acceleration measurement, and - as for the quarter car - the inner-loop lag, the sampling delay
# and the washout of the integrated link references in the synthesis plant.
w_t:              # tyre deflections: 780 x thesis 21.98 (0.01 s + 10) / (s + 62.8) (SI m: thesis gain is ~1e-3 of gamma)
  gain: 171.444
  zeros: [-1000.0]
  poles: [-62.8]
w_za:             # corner and heave accelerations: thesis DC gain, pole moved 125.6 -> 31.4 (5 Hz)
  gain: 0.10205
  zeros: [-1000.0]
  poles: [-31.4]
w_rot:            # pitch and roll accelerations: 204.1 s / (s + 3.5)^3
  gain: 204.1
  zeros: [0.0]
  poles: [-3.5, -3.5, -3.5]
w_vsl:            # link rates: 0.25
  gain: 0.25
  zeros: []
  poles: []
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
