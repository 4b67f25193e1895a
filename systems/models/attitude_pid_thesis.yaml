# Attitude PID gains as read from seed Table 7.1 (garbled in the text, see the seed README), front
# and rear alike ("F&R"). Printed form (seed eqs 7.1-7.3), per motion m = heave, pitch, roll:
#   link-angle reference rate (rad/s) = p x rate + i x displacement + d x acceleration
# (heave in m, pitch and roll in rad), integrated into the reference increment: so p acts on the
# displacement, i on its integral and d on its rate, as the P, I, D names say (our reading; see
# systems/attitude_pid.py). The D column reads "1 0.04" under the heave and pitch rows: heave
# d = 1, pitch d = 0.04; the roll row prints no D: d = 0.
heave:
  front: {p: 0.1, i: 2.0, d: 1.0}
  rear: {p: 0.1, i: 2.0, d: 1.0}
pitch:
  front: {p: 1.0, i: 5.0, d: 0.04}
  rear: {p: 1.0, i: 5.0, d: 0.04}
roll:
  front: {p: 0.5, i: 2.5, d: 0.0}
  rear: {p: 0.5, i: 2.5, d: 0.0}
filter_time_constant_s: 0.005   # LF, seed 7.1.2
