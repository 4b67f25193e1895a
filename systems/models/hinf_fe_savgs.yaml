# FE-SAVGS H-infinity weights used (savgs_drake.synthesis.hinf_fe_savgs' default): the published set
# (hinf_fe_savgs_thesis.yaml, seed 6.2.2) with these differences, each measured (the closing note of
# issue 10 and README, chapter 6, give the numbers):
# 1. the sampled loop's 1.5 ms delay (ours, as in the F-SAVGS and QA-SAVGS plants): without it the
#    loop is unstable even with the linear damper (72 Hz, damping ratio -0.20): the inner loops and
#    the 1 ms sampling lag behind W_lp above 20 Hz;
# 2. W_trk x 30000 (0.006 -> 180): with the published W_trk the tracking loop is so weak that the
#    equivalent actuators drift (linear closed loop on ISO road A: z_lin reaches 0.080 m) far beyond
#    what a link gives over 0..160 deg (front -0.023..+0.026 m, rear -0.017..+0.019 m), so the links
#    sit at their limits and the nonlinear car loses most of the design's gain; and a design that
#    minimises body accelerations alone yields to a lasting roll or pitch moment (with x 3000 its
#    own loop rolls 9.8 x the passive car per N m of roll torque 2 s after a step), which fights
#    the attitude PID of FE-PID-SAVGS. x 30000 keeps z_lin within 0.008 m on road A and the
#    quasi-static roll within 1.6 x of passive, at 1.6 points of linear heave rms; x 90000 holds
#    it at 1.1 x but costs half the pitch improvement (linear road A pitch +26 % instead of +47 %);
#    the chapter-7 test rides the FE-PID car on it (steady cornering, 3 m/s^2: roll 0.25 deg against
#    passive 0.93; with x 3000 2.0 deg);
# 3. W_act x 6 (gain 90 instead of 15): with the published W_act, the nonlinear damper at rest
#    (slope c0 = c / 0.41) makes the loop unstable at 90 Hz (damping ratio -0.15);
# 4. W_cmv x 2.2, W_cmp and W_cmr x 3: with the published body weights (W_trk x 1000, W_act x 3)
#    road A heave improves by 26 %, pitch 9 %, roll -1 % (nonlinear car, seed 0, 500 m); heavier
#    body weights with a heavier W_act (so that the loop stays stable at rest) give 47 / 32 / 15 %
#    there (with W_trk x 3000; x 30000: 46.8 / 36.9 / 15.2 %; chosen on that one case, checked at
#    trim on both dampers).
# SI, zero-pole-gain form; the thesis's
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
w_act:      # actuator speeds: 6 x 0.15 (s^2/(2 pi 10)^2 + 2 s/(2 pi 10) + 1) / (s^2/(2 pi 100)^2 + 2 s/(2 pi 100) + 1)
  gain: 90.0
  zeros: [-62.83185307179586, -62.83185307179586]
  poles: [-628.3185307179586, -628.3185307179586]
w_trk:      # tracking errors: 30000 x 0.006 (s / (2 pi 120) + 1) / (s / (2 pi 0.3) + 1)
  gain: 0.45
  zeros: [-753.9822368615503]
  poles: [-1.8849555921538759]
w_td:       # tyre deflections: 0.5 (s / (2 pi 0.001) + 1) / (s^2 / (2 pi 5)^2 + 6 s / (2 pi 5) + 1)
  gain: 78539.81633974482
  zeros: [-0.006283185307179587]
  poles: [-183.10543837, -5.39012084]
w_cmv:      # heave acceleration: 2.2 x 3 / (s / (2 pi 20) + 1)
  gain: 829.3804605477053
  zeros: []
  poles: [-125.66370614359172]
w_cmp:      # pitch acceleration: 3 x 4.8 / (s / (2 pi 1) + 1)
  gain: 90.47786842338604
  zeros: []
  poles: [-6.283185307179586]
w_cmr:      # roll acceleration: 3 x 1.44 / (s / (2 pi 1) + 1)
  gain: 27.143360527015815
  zeros: []
  poles: [-6.283185307179586]
tracking_integrator_gain: 8.0   # M = 8 / s on the tracking-error measurements
tracking_integrator_leak_hz: 0.01   # ours: M = 8 / (s + 2 pi 0.01), see hinf_fe_savgs.py
road_warp_leak_hz: 0.01             # ours: the unreachable road-warp integrator leaks
actuator_lag_hz: 17.8           # W_lp = 1 / (s / (2 pi 17.8) + 1)
loop_delay_s: 0.0015            # ours (see the header)
actuator_noise: 1.0e-3          # ours: z_lin rate disturbance with the commands, m/s per unit
measurement_noise: 1.0e-3       # ours
gamma_max: 1000.0               # ours
