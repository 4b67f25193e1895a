"""Benchmark: what MPC-SAVGS's QP costs (issue 22), beside H2-SAVGS in the same run.

For each case (the chapter-4 random road, seed 0, 30 s; the 10 cm bump, where the links reach
their stops, 4 s), the quarter car is simulated with H2-SAVGS and with MPC-SAVGS (the design
from the cache) with each of its QP solvers (OSQP warm-started, Clarabel), each ``--repeats``
times; reported: simulated seconds per wall second (the best
run) of both and their ratio, the share of steps at which the QP was solved (H2-SAVGS's plan
would have broken a constraint; at the others it costs two matrix products), and the OSQP solve
time per solved step (mean, 95th percentile, max) and its share of the run's wall time.

Run: ``python benchmarks/bench_mpc.py [--repeats 3]``; prints JSON.
"""

import argparse
import dataclasses as dc
import json
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from savgs_drake.diagrams.quarter_car import make_quarter_car_diagram
from savgs_drake.diagrams.schemes import DesignRequest, design_for

from savgs_drake.studies.chapter4 import case_config
from savgs_drake.studies.designs import prepare_quarter_car

CASES = {"random_seed0": ("random", {"seed": 0}), "bump_10cm": ("bump", {"bump_height_m": 0.10})}


def _run(scheme, kind, kwargs, design=None):
    config = case_config(scheme, kind, **kwargs)
    diagram, handles = make_quarter_car_diagram(config, prepare_quarter_car(config, design=design))
    context = diagram.CreateDefaultContext()
    handles.start(context)
    sim = Simulator(diagram, context)
    t0 = time.perf_counter()
    sim.AdvanceTo(config.road.duration_s)
    wall = time.perf_counter() - t0
    out = {"sim_s_per_wall_s": config.road.duration_s / wall, "wall_s": wall,
           "steps": round(config.road.duration_s / 1e-3)}
    if scheme == "mpc-savgs":
        mpc = diagram.GetSubsystemByName("mpc_savgs_controller")
        times = np.array(mpc.solve_times_s)
        out.update(qp_steps=mpc.qp_steps, qp_failures=mpc.failures,
                   qp_step_share=mpc.qp_steps / out["steps"],
                   solve_ms_mean=float(1e3 * times.mean()) if len(times) else 0.0,
                   solve_ms_p95=float(1e3 * np.percentile(times, 95)) if len(times) else 0.0,
                   solve_ms_max=float(1e3 * times.max()) if len(times) else 0.0,
                   solve_share_of_wall=float(times.sum() / wall))
    return out


def measure(repeats: int) -> dict:
    out = {"repeats": repeats}
    mpc = design_for("mpc-savgs", DesignRequest(car="quarter")).design
    variants = {"h2-savgs": ("h2-savgs", None)}
    for solver in ("clarabel", "osqp"):
        variants[f"mpc-savgs_{solver}"] = ("mpc-savgs", dc.replace(
            mpc, params=dc.replace(mpc.params, solver=solver)))
    for name, (kind, kwargs) in CASES.items():
        for label, (scheme, design) in variants.items():
            runs = [_run(scheme, kind, kwargs, design) for _ in range(repeats)]
            out[f"{name}_{label}"] = max(runs, key=lambda r: r["sim_s_per_wall_s"])
        for label in variants:
            if label != "h2-savgs":
                out[f"{name}_{label}_over_h2_rate"] = (out[f"{name}_{label}"]["sim_s_per_wall_s"]
                                                       / out[f"{name}_h2-savgs"]["sim_s_per_wall_s"])
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    print(json.dumps(measure(parser.parse_args().repeats), indent=1))
