# QA-SAVGS H-infinity weights used by the toolbox, retuned on OUR plant. The thesis's own weights
# (seed 4.3.3) are in hinf_quarter_car_thesis.yaml; each value here is shown beside the thesis's.
# Why retune: on our plant, with the measured inner loop in the loop, the thesis weights give a
# controller that cuts the 2 Hz body mode by 8 dB but amplifies body acceleration by +7.6 dB at
# 5 Hz and asks for 5-13x the link rate of this design at 5-12 Hz; on the random road it then rides
# the torque limit (448 W mean) and is 63 % worse than passive (tests/test_hinf.py). What changed:
# * the synthesis plant carries the inner-loop lag (18 Hz, measured; seed 6.2.2 uses W_lp = 17.8 Hz)
#   and the 1.5 ms sampling delay (first-order Pade);
# * the integrated link reference leaks back to the trim with a 0.3 Hz washout (ours);
# * W_perf are first-order low-pass weights centred where each objective lives;
# * W_act3 rises 30x above 4 Hz so the controller rolls off before the wheel hop;
# * W_act1, W_act2 (absorbed into the controller) pass 0.5-60 Hz instead of the thesis's 30-190 Hz:
#   the band of the body and wheel modes; their zero at s = 0 keeps static deflection offsets from
#   winding the link away from the trim (with a plain low-pass the link drifted to 0 deg after the
#   bump).
# Retuned again (issue 8) on the corrected plant: the damper calibrated to Table 3.4's rule and the
# synthesis plant linearised with the damper's equivalent on this road (1.48 c). Chosen from a
# linear screen of 144 weight sets (closed-loop rms on the approach-1 road, savgs_drake.synthesis.h2_bound)
# and then nonlinear runs (30 s, seeds 0-2): the tyre weight x2.5 and the deflection weight x2.1
# keep RHI above passive, the acceleration weight's corner moves to 5 Hz, W_act3 is 2/3 of the old
# one and the washout 0.3 Hz. Designs asking more link rate (W_act3 <= 1.5, or W_perf3 lower)
# score better in the linear screen but, on the nonlinear corner, ride the 0/180 deg angle limits
# or limit-cycle at ~7 rad/s rms (measured; see the README's chapter-4 section).
# Zero-pole-gain, in the thesis's design units (Table 4.1): deflections and road height in cm,
# acceleration m/s^2, force N, link rate rad/s; `units` says how the SI plant is scaled.
w_perf1:          # tyre deflection [cm]: 7.43 / (s / (2 pi 15) + 1)      (thesis 245 (0.001 s + 1) / (s + 314))
  gain: 700.0
  zeros: []
  poles: [-94.2478]
w_perf2:          # sprung acceleration: 1.5 / (s / (2 pi 5) + 1)         (thesis 351.86 (0.001 s + 1) / (s + 628))
  gain: 47.1239
  zeros: []
  poles: [-31.4159]
w_perf3:          # suspension deflection [cm]: 0.64 / (s / (2 pi 5) + 1) (thesis 351.86 (0.001 s + 1) / (s + 314))
  gain: 20.0
  zeros: []
  poles: [-31.4159]
w_act1:           # acceleration measurement, band-pass 0.5-60 Hz: 2 pi 60 s / ((s + 2 pi 0.5)(s + 2 pi 60))
  gain: 376.991   #   (thesis 3e5 s / ((s + 1200)^2 (s + 180)))
  zeros: [0.0]
  poles: [-3.14159, -376.991]
w_act2:           # deflection measurement, band-pass 0.5-60 Hz (thesis 2e5 s / ((s + 1200)^2 (s + 180)))
  gain: 376.991
  zeros: [0.0]
  poles: [-3.14159, -376.991]
w_act3:           # link rate: 0.067 (s / (2 pi 4) + 1) / (s / (2 pi 120) + 1)  (thesis 0.01)
  gain: 2.0
  zeros: [-25.1327]
  poles: [-753.982]
w_dist1: 0.7      # road height rate [cm/s] (as the thesis)
w_dist2: 0.3      # external force [N] (as the thesis)
measurement_noise: 1.0e-3   # ours: small noise on both measurements makes D21 full row rank
inner_loop_lag_hz: 18.0     # ours, measured (savgs-drake actuator); thesis chapter 4: none
loop_delay_s: 0.0015        # ours: one 1 ms sample + half a zero-order hold
link_washout_hz: 0.3        # ours; thesis: pure integrator
gamma_max: 1000.0           # upper end of the verified gamma bisection (savgs_drake.synthesis.hinf.solve_hinf)
units:
  deflection_m: 0.01        # thesis deflection unit (cm) in m
  road_rate_m_per_s: 0.01   # thesis road height rate unit (cm/s) in m/s
