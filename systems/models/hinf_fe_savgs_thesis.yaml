# FE-SAVGS H-infinity weights as published (seed 6.2.2), SI, zero-pole-gain form; the thesis's
# expression beside each. W_td3 = W_td4 is garbled in the text (its gain is lost): read as W_td1,
# front and rear treated alike as every other weight is. W_ref's text says a 2 Hz cut-off, its
# formula 1 Hz: the formula is kept. Ours (the thesis gives none): two leaks without which the
# problem has no solution, the measurement noise hinfsyn needs (D21 full row rank) and the search
# bound (see savgs_drake/synthesis/hinf_fe_savgs.py).
w_ref:      # z_lin references: 0.02 / (s / (2 pi 1) + 1)
  gain: 0.12566370614359174
  zeros: []
  poles: [-6.283185307179586]
w_rd:       # road height rates: 0.25
  gain: 0.25
  zeros: []
  poles: []
w_tqp: 4350.0   # pitch torque, N m
w_tqr: 2700.0   # roll torque, N m
w_act:      # actuator speeds: 0.15 (s^2/(2 pi 10)^2 + 2 s/(2 pi 10) + 1) / (s^2/(2 pi 100)^2 + 2 s/(2 pi 100) + 1)
  gain: 15.0
  zeros: [-62.83185307179586, -62.83185307179586]
  poles: [-628.3185307179586, -628.3185307179586]
w_trk:      # tracking errors: 0.006 (s / (2 pi 120) + 1) / (s / (2 pi 0.3) + 1)
  gain: 1.5e-05
  zeros: [-753.9822368615503]
  poles: [-1.8849555921538759]
w_td:       # tyre deflections: 0.5 (s / (2 pi 0.001) + 1) / (s^2 / (2 pi 5)^2 + 6 s / (2 pi 5) + 1)
  gain: 78539.81633974482
  zeros: [-0.006283185307179587]
  poles: [-183.10543837, -5.39012084]
w_cmv:      # heave acceleration: 3 / (s / (2 pi 20) + 1)
  gain: 376.99111843077515
  zeros: []
  poles: [-125.66370614359172]
w_cmp:      # pitch acceleration: 4.8 / (s / (2 pi 1) + 1)
  gain: 30.159289474462014
  zeros: []
  poles: [-6.283185307179586]
w_cmr:      # roll acceleration: 1.44 / (s / (2 pi 1) + 1)
  gain: 9.047786842338605
  zeros: []
  poles: [-6.283185307179586]
tracking_integrator_gain: 8.0   # M = 8 / s on the tracking-error measurements
tracking_integrator_leak_hz: 0.01   # ours: M = 8 / (s + 2 pi 0.01), see hinf_fe_savgs.py
road_warp_leak_hz: 0.01             # ours: the unreachable road-warp integrator leaks
actuator_lag_hz: 17.8           # W_lp = 1 / (s / (2 pi 17.8) + 1)
loop_delay_s: 0.0               # the thesis models no delay
actuator_noise: 1.0e-3          # ours: z_lin rate disturbance with the commands, m/s per unit
measurement_noise: 1.0e-3       # ours
gamma_max: 1000.0               # ours
