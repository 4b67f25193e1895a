# H2-SAVGS (issue 22): the H2 (LQG) controller of the bound (savgs_drake/synthesis/h2_bound.py:
# plant, road, noise and cost), taken at one point of its frontier. Ours; the thesis has no H2
# design. SI units.
link_rate_budget_rad_per_s: 4.0   # rms actual link rate on the synthesis plant
rhi_floor_pct: 0.0                # RHI not worse than passive (on the synthesis plant)
