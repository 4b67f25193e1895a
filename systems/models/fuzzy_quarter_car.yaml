# FUZZY-SAVGS (issue 22; seed 8.2 names fuzzy control as future work): a zero-order Sugeno blend of
# a skyhook and a groundhook link-rate law, scheduled on the estimated body and wheel speeds. Ours;
# the thesis has no fuzzy design. SI units.
skyhook_gain_rad_per_m: 60.0        # link rate per body speed (rad/s per m/s)
groundhook_gain_rad_per_m: 40.0     # link rate per wheel speed (rad/s per m/s)
body_speed_scale_m_per_s: 0.05      # "small" body speed: exp(-(v / 0.05)^2 / 2)
wheel_speed_scale_m_per_s: 0.15     # "small" wheel speed
rules:                              # the skyhook share of the blend in each rule
  body_small_wheel_small: 0.5
  body_large_wheel_small: 1.0
  body_small_wheel_large: 0.0
  body_large_wheel_large: 0.6
body_speed_leak_hz: 0.3             # body speed: the sprung acceleration, integrated with a leak
rate_filter_hz: 40.0                # deflection rate: filtered derivative
link_washout_hz: 0.3                # the integrated link reference leaks back to the trim
