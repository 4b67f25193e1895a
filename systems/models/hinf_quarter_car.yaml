# QA-SAVGS H-infinity weights used by the toolbox: retuned on OUR plant (the thesis's own weights,
# seed 4.3.3, are in hinf_quarter_car_thesis.yaml). Why: with the thesis weights the synthesised
# controller is stable on the ideal-velocity plant but the loop goes unstable once the measured
# 18 Hz inner-loop lag is in it, and it amplifies acceleration above 5 Hz. Changes, each beside the
# thesis value: the inner-loop lag (18 Hz, measured; seed 6.2.2 uses W_lp = 17.8 Hz) and the 1.5 ms
# sampling delay are part of the synthesis plant; W_perf are low-pass weights centred where each
# objective lives; W_act3 rises 30x above 8 Hz so the controller rolls off before the wheel hop.
# Zero-pole-gain, in the thesis's design units (Table 4.1): deflections and road height in cm,
# acceleration m/s^2, force N, link rate rad/s; `units` says how the SI plant is scaled.
w_perf1:          # tyre deflection [cm]: 3 / (s / (2 pi 15) + 1)      (thesis 245 (0.001 s + 1) / (s + 314))
  gain: 282.743
  zeros: []
  poles: [-94.2478]
w_perf2:          # sprung acceleration: 1 / (s / (2 pi 2) + 1)        (thesis 351.86 (0.001 s + 1) / (s + 628))
  gain: 12.5664
  zeros: []
  poles: [-12.5664]
w_perf3:          # suspension deflection [cm]: 0.1 / (s / (2 pi 5) + 1) (thesis 351.86 (0.001 s + 1) / (s + 314))
  gain: 3.14159
  zeros: []
  poles: [-31.4159]
w_act1:           # 3e5 s / ((s + 1200)^2 (s + 180))  (as the thesis)
  gain: 3.0e5
  zeros: [0.0]
  poles: [-1200.0, -1200.0, -180.0]
w_act2:           # 2e5 s / ((s + 1200)^2 (s + 180))  (as the thesis)
  gain: 2.0e5
  zeros: [0.0]
  poles: [-1200.0, -1200.0, -180.0]
w_act3:           # link rate: 0.1 (s / (2 pi 8) + 1) / (s / (2 pi 240) + 1)  (thesis 0.01)
  gain: 3.0
  zeros: [-50.2655]
  poles: [-1507.96]
w_dist1: 0.7      # road height rate [cm/s] (as the thesis)
w_dist2: 0.3      # external force [N] (as the thesis)
measurement_noise: 1.0e-3   # ours: small noise on both measurements makes D21 full row rank
inner_loop_lag_hz: 18.0     # ours, measured (savgs-drake actuator); thesis chapter 4: none
loop_delay_s: 0.0015        # ours: one 1 ms sample + half a zero-order hold
gamma_max: 1000.0           # upper end of the bounded gamma bisection (sb10ad, job 1)
units:
  deflection_m: 0.01        # thesis deflection unit (cm) in m
  road_rate_m_per_s: 0.01   # thesis road height rate unit (cm/s) in m/s
