# Single-link inner position loop, chapter 4 quarter car (SI units; gains are ours, limits from the thesis).
position_bandwidth_hz: 15.3          # design value; measured link-velocity bandwidth ~18 Hz (W_lp 17.8 Hz, seed 6.2.2)
speed_bandwidth_hz: 90.0
speed_integral_ratio: 0.2
speed_margin_rad_per_s: 1.0
braking_deceleration_rad_per_s2: 400.0
limits:
  torque_Nm: 200.0                   # seed 4.4.1 / 5.4.4
  link_speed_rad_per_s: 13.0         # seed 4.4.1 / 5.4.4
  power_max_W: 1500.0                # seed 4.4.1: +-1500 W soft constraint
  power_min_W: -1500.0               # seed 4.4.1
  current_A: 21.0                    # Table 3.6, peak
  angle_min_deg: 0.0
  angle_max_deg: 180.0               # seed 4.2: 0..180 deg
