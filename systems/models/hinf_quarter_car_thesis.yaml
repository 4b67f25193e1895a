# QA-SAVGS H-infinity weights exactly as published, seed 4.3.3 (the third weight is printed twice as W_perf2; it is
# W_perf3). Weights are zero-pole-gain, in the thesis's design units (Table 4.1): deflections and
# road height in cm, acceleration m/s^2, force N, link rate rad/s. `units` says how the toolbox
# scales its SI plant into those units before synthesis and the controller back to SI afterwards.
w_perf1:          # 245 (0.001 s + 1) / (s + 314), on tyre deflection [cm]
  gain: 0.245
  zeros: [-1000.0]
  poles: [-314.0]
w_perf2:          # 351.86 (0.001 s + 1) / (s + 628), on sprung acceleration [m/s^2]
  gain: 0.35186
  zeros: [-1000.0]
  poles: [-628.0]
w_perf3:          # 351.86 (0.001 s + 1) / (s + 314), on suspension deflection [cm]
  gain: 0.35186
  zeros: [-1000.0]
  poles: [-314.0]
w_act1:           # 3e5 s / ((s + 1200)^2 (s + 180)), loop shaping of the acceleration measurement
  gain: 3.0e5
  zeros: [0.0]
  poles: [-1200.0, -1200.0, -180.0]
w_act2:           # 2e5 s / ((s + 1200)^2 (s + 180)), loop shaping of the deflection measurement
  gain: 2.0e5
  zeros: [0.0]
  poles: [-1200.0, -1200.0, -180.0]
w_act3:           # 0.01, control effort (link rate)
  gain: 0.01
  zeros: []
  poles: []
w_dist1: 0.7      # road height rate [cm/s]
w_dist2: 0.3      # external force [N]
measurement_noise: 1.0e-3   # ours: small noise on both measurements makes D21 full row rank
gamma_max: 1000.0           # upper end of the verified gamma bisection (savgs_drake.synthesis.hinf.solve_hinf)
units:
  deflection_m: 0.01        # thesis deflection unit (cm) in m
  road_rate_m_per_s: 0.01   # thesis road height rate unit (cm/s) in m/s
inner_loop_lag_hz: 0.0      # seed 4.3: ideal link velocity
loop_delay_s: 0.0
link_washout_hz: 0.0         # seed 4.2: pure integrator
