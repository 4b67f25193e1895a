# H2-SAVGS (issue 22): the H2 (LQG) controller of the bound (savgs_drake/synthesis/h2_bound.py:
# plant, road, noise and cost), taken at one point of its frontier, with four robustness choices
# (savgs_drake/synthesis/h2_design.py). Ours; the thesis has no H2 design. SI units.
link_rate_budget_rad_per_s: 4.0   # rms actual link rate on the synthesis plant
rhi_floor_pct: 0.0                # RHI not worse than passive (on the synthesis plant)
link_washout_hz: 0.3              # as QA-SAVGS: the integrated reference leaks back to the trim
command_rolloff_zero_hz: 4.0      # as QA-SAVGS's W_act3: the command's weight rises 30x
command_rolloff_pole_hz: 120.0    #   from 4 Hz to 120 Hz, so the controller rolls off
deflection_weight: 1000.0         # eps, s^-4 (the bound: 100): the link kept within its range
deflection_noise: 1.0e-7          # m^2 s (the bound: 1e-12): no unstable controller pole
