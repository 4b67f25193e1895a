# FE-SAVGS H-infinity weights of FE-PID-SAVGS (savgs_drake.studies.designs.fe_pid_savgs_design's
# default): the FE-SAVGS set used (hinf_fe_savgs.yaml, whose header reasons every difference from the
# published set) with one difference: W_trk x 150000 instead of x 30000 (gain 0.45 -> 2.25).
# Why: the chapter-6 design still yields to a manoeuvre's roll and pitch moments in the band where
# they build up (0.3-2 s, the body modes' band), and the attitude PID, acting through the
# z_lin references, cannot undo that: FE-PID-SAVGS on it rolled more than the passive car in a step
# steer. The heavier tracking weight trades road comfort for attitude, the trade the thesis's own
# FE-PID-SAVGS makes (Table 7.2, road A: heave -39.6 %, pitch -6.4 %, roll -4.0 % against FE-SAVGS's
# -46.3 / -26.2 / -12.5 %). Measured with the attitude_pid.yaml gains (road A seed 0, 500 m,
# 100 km/h; step steer 3 m/s^2; accel-brake; improvement against passive, FE-PID-SAVGS):
#   W_trk x    road A heave / pitch / roll    step-steer peak roll    braking / accel. peak pitch
#    30000       +46.7 / +37.4 / +15.1 %          -24.5 % (worse)          -20.7 / -3.5 %
#    90000       +43.6 / +29.0 / +15.7 %          +44.5 %                  +42.5 / +59.6 %
#   150000       +40.2 / +10.8 / +12.6 %          +59.8 %                  +47.6 / +63.3 %
#   300000       +33.5 / -14.3 /  -1.0 %          +69.8 %                  +51.0 / +63.2 %
# (PID-SAVGS alone: step steer +73.4 %, braking +48.4 %.) x 150000 is the one whose road figures
# sit with the thesis's FE-PID-SAVGS (heave within a point) while the manoeuvres come within 14
# points of PID-SAVGS; x 300000 would reach the step-steer target at the cost of road pitch and roll.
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
w_trk:      # tracking errors: 150000 x 0.006 (s / (2 pi 120) + 1) / (s / (2 pi 0.3) + 1)
  gain: 2.25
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
