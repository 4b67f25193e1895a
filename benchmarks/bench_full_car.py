"""Benchmark: full car on ISO road A at 100 km/h, passive, Q1-SAVGS and F-SAVGS, simulated
seconds per wall second of the simulation alone (diagram build, trim and synthesis excluded).

Run: ``python benchmarks/bench_full_car.py [--length-m 200]``; prints JSON.
"""

import argparse
import json
import time

from pydrake.systems.analysis import Simulator
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig, make_full_car_diagram


def _rate(scheme, length_m):
    cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="A", length_m=length_m))
    diagram, handles = make_full_car_diagram(cfg)
    context = diagram.CreateDefaultContext()
    handles.start(context)
    sim = Simulator(diagram, context)
    sim.Initialize()
    t0 = time.perf_counter()
    sim.AdvanceTo(cfg.road.duration_s)
    return cfg.road.duration_s / (time.perf_counter() - t0)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--length-m", type=float, default=200.0)
    args = parser.parse_args(argv)
    passive = _rate("passive", args.length_m)
    q1 = _rate("q1-savgs", args.length_m)
    f = _rate("f-savgs", args.length_m)
    print(json.dumps({"length_m": args.length_m, "passive_sim_s_per_wall_s": passive,
                      "q1_savgs_sim_s_per_wall_s": q1, "f_savgs_sim_s_per_wall_s": f,
                      "f_over_passive_wall_time": passive / f,
                      "estimated_wall_s_for_1km_at_100kmh": {"passive": 36.0 / passive,
                                                              "q1-savgs": 36.0 / q1,
                                                              "f-savgs": 36.0 / f}}, indent=2))


if __name__ == "__main__":
    main()
