"""Benchmark: the vehicle beside the full car, straight on ISO road A at 100 km/h, in one run:
simulated seconds per wall second of the simulation alone (trim, design and diagram build
excluded), the best of ``--repeats`` runs taken in turn (car after car, scheme after scheme).

Prints JSON: ``<car>_<scheme>_sim_s_per_wall_s`` for the full car and the vehicle and
``vehicle_over_full_car_wall_time_<scheme>``. No target (issue 23 asks for the measurement).

Run: ``python benchmarks/bench_vehicle.py [--length-m 100] [--repeats 2]
[--schemes passive,f-savgs]``.
"""

import argparse
import json
import time

from pydrake.systems.analysis import Simulator
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig, make_full_car_diagram
from savgs_drake.diagrams.vehicle import VehicleConfig, make_vehicle_diagram

from savgs_drake.studies.designs import prepare_full_car, prepare_vehicle

CARS = {"full_car": (FullCarConfig, prepare_full_car, make_full_car_diagram),
        "vehicle": (VehicleConfig, prepare_vehicle, make_vehicle_diagram)}


def _rate(make, config, prepared) -> float:
    diagram, handles = make(config, prepared)
    context = diagram.CreateDefaultContext()
    handles.start(context)
    sim = Simulator(diagram, context)
    sim.Initialize()
    t0 = time.perf_counter()
    sim.AdvanceTo(handles.duration_s)
    return handles.duration_s / (time.perf_counter() - t0)


def run(length_m: float = 100.0, repeats: int = 2, schemes=("passive", "f-savgs")) -> dict:
    cases = {}
    for car, (config_class, prepare, make) in CARS.items():
        for scheme in schemes:
            cfg = config_class(scheme=scheme, road=FullCarRoadConfig(kind="A", length_m=length_m))
            cases[car, scheme] = (make, cfg, prepare(cfg))
    best = {key: 0.0 for key in cases}
    for _ in range(repeats):
        for key, (make, cfg, prepared) in cases.items():
            best[key] = max(best[key], _rate(make, cfg, prepared))
    out = {f"{car}_{scheme.replace('-', '_')}_sim_s_per_wall_s": rate
           for (car, scheme), rate in best.items()}
    for scheme in schemes:
        out[f"vehicle_over_full_car_wall_time_{scheme.replace('-', '_')}"] = (
            best["full_car", scheme] / best["vehicle", scheme])
    out.update(length_m=length_m, repeats=repeats)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--length-m", type=float, default=100.0)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--schemes", default="passive,f-savgs")
    a = ap.parse_args()
    print(json.dumps(run(a.length_m, a.repeats, tuple(a.schemes.split(","))), indent=1))


if __name__ == "__main__":
    main()
