# MPC-SAVGS (issue 22, ours): constrained linear MPC on H2-SAVGS's model and cost
# (savgs_drake/synthesis/mpc_design.py); the thesis has no MPC. SI units.
h2_weights: h2_quarter_car.yaml   # the model, cost and estimator: H2-SAVGS's
block_s: 0.001                    # one move of the horizon (input held): the plant step
horizon_blocks: 50                # 50 ms
angle_margin_deg: 5.0             # predicted link-angle reference kept 5 deg inside the range
angle_stride: 5                   # the reference constrained every 5th move (10 rows)
slack_weight: 1.0e5               # angle slack (per rad^2 and per rad) over one move's cost
solver: clarabel                  # interior point, cold; osqp (warm-started) measured slower: bench_mpc.py
solver_tolerance: 1.0e-5          # the solver's absolute and relative tolerances
