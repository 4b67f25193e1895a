# Attitude PID gains used (savgs_drake.systems.attitude_pid), front and rear alike. Table 7.1 as read
# is attitude_pid_thesis.yaml; these differ by the integral gains (and heave, pitch, roll p), each
# set from the loop it closes (quasi-static, our car): a link turn of 1 rad at every corner in the
# motion's pattern corrects 0.022 m of heave (alpha, mean of the axles), 0.017 rad of pitch
# (2 alpha / wheelbase) and 0.027 rad of roll (2 alpha / track); with the printed gains the
# corrections settle with time constants tau = (1 + g p) / (g i) of 23 s (heave), 12 s (pitch) and
# 15 s (roll), too slow to hold a corner or a braking car (seed 7.2.3-7.2.5: roll neutralised in
# steady cornering, pitch flat while accelerating). The gains here give tau of about 0.5 s. The d
# terms are the printed ones: they act on the rates, which the road excites (more would bring the
# attitude loop into the H-infinity controller's band, seed 7.1.2).
heave:
  front: {p: 2.0, i: 80.0, d: 1.0}
  rear: {p: 2.0, i: 80.0, d: 1.0}
pitch:
  front: {p: 5.0, i: 120.0, d: 0.04}
  rear: {p: 5.0, i: 120.0, d: 0.04}
roll:
  front: {p: 2.5, i: 75.0, d: 0.0}
  rear: {p: 2.5, i: 75.0, d: 0.0}
filter_time_constant_s: 0.005   # LF, seed 7.1.2
