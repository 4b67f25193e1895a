# F-H2-PREVIEW-SAVGS (issue 22, ours): wheelbase preview on F-H2-SAVGS's problem
# (savgs_drake/synthesis/h2_preview.py). The rear roads are the front ones a wheelbase / V later
# (wheelbase from vehicle_gt.yaml); the delay is a chain of Pade sections of pade_order, as many as
# delay / section_s (4 at 100 km/h), or the nearest count that gives a stable controller.
# Measured (module docstring): one section of order 3 or 6 gives an unstable controller that winds
# the links to their stops; 4 sections of order 2 a stable one.
weights: h2_full_car.yaml     # the feedback weights, unchanged
design_speed_kmh: 100.0       # the chapter-5 random roads' speed
section_s: 0.0234
pade_order: 2
max_sections: 15              # from ~16 sections sb10hd's Riccati solvers fail (20 km/h)
rear_residual: 0.5            # each rear road = the delayed front one + 0.5 x an independent road
