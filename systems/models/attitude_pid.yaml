# Attitude PID gains used (savgs_drake.systems.attitude_pid), front and rear alike. Table 7.1 as read
# is attitude_pid_thesis.yaml; these differ by the integral and proportional gains, each set from
# the loop it closes on our car. Quasi-static, a link turn of 1 rad at every corner in the
# motion's pattern corrects 0.022 m of heave (alpha, mean of the axles), 0.017 rad of pitch
# (2 alpha / wheelbase) and 0.027 rad of roll (2 alpha / track), so the loop gains are tiny: with
# the printed gains the corrections settle with time constants tau = (1 + g p) / (g i) of 23 s
# (heave), 12 s (pitch) and 15 s (roll), too slow to hold a corner or a braking car (seed
# 7.2.3-7.2.5). Roll and pitch are set on the transients they must correct (PID-SAVGS against
# passive, improvement of the peak; step steer 3 m/s^2, accel-brake braking / acceleration):
#   roll  p 2.5, i 75 (tau 0.5 s):   step steer +38.1 %;  p 25, i 200: +67.2 %;  p 50, i 200: +73.4 %
#   pitch p 5, i 120:                braking +19.8 %, accel. +23.1 %;  p 50, i 300: +48.4 / +58.1 %
# Higher gains (roll p 100, i 400: +83.5 %; pitch p 100: +59.3 / +70.9 %) bring peak electrical
# power to 490 W, near the 500 W limit. The cost is on rough roads, where the loop answers the
# road's own pitch and roll: PID-SAVGS on road A (seed 0, 500 m) pitch rms +22 % and roll +15 %
# worse than passive (with the previous p 5 / 2.5 gains +4 % and +1 %; road C pitch +15 %); on
# FE-PID-SAVGS the H-infinity loop takes the road band and road A's figures move by less than 1 %.
# The d terms are the printed ones (roll 0.5 on the roll rate changed the step steer by 1 point).
heave:
  front: {p: 2.0, i: 80.0, d: 1.0}
  rear: {p: 2.0, i: 80.0, d: 1.0}
pitch:
  front: {p: 50.0, i: 300.0, d: 0.04}
  rear: {p: 50.0, i: 300.0, d: 0.04}
roll:
  front: {p: 50.0, i: 200.0, d: 0.0}
  rear: {p: 50.0, i: 200.0, d: 0.0}
filter_time_constant_s: 0.005   # LF, seed 7.1.2
