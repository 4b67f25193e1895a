"""What the constraint-free loop closure would cost in accuracy: each scheme's chapter-5 metrics
with the C-D bushing against the rigid ball loop, road by road and seed by seed.

The bushing (``loop_closure="bushing"``, a stiff C-D ``LinearSpringDamper``) leaves the plant
without SAP constraints, which is the largest single lever on the full car's step time
(``bench_full_car.py --loop-closure bushing``); this prints the price, as the largest relative
change of each metric over the four corners (``worst_relative_change``) and the wall times.

Run: ``python benchmarks/compare_loop_closures.py [--schemes passive,f-savgs,fe-pid-savgs]
[--roads A,C,bump-left] [--seeds 0,1] [--length-m 200]``; prints JSON.
"""

import argparse
import json
import time

from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig

from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car

METRICS = ("rci_m_per_s2", "tyre_deflection_peak_m", "rhi_m", "suspension_travel_range_m",
           "rms_heave_acceleration_m_per_s2", "rms_pitch_acceleration_rad_per_s2",
           "rms_roll_acceleration_rad_per_s2", "power_mean_W")


def run(scheme, road, loop_closure):
    config = FullCarConfig(scheme=scheme, road=road)
    prepared = prepare_full_car(config, loop_closure=loop_closure)
    t0 = time.perf_counter()
    metrics = simulate_full_car(config, prepared).metrics
    return metrics, time.perf_counter() - t0


def worst_change(rigid, other):
    """Per metric, the largest relative change over its entries (None where the rigid value is
    zero, e.g. the passive car's power)."""
    out = {}
    for name in METRICS:
        a, b = rigid[name], other[name]
        a, b = (a, b) if isinstance(a, list) else ([a], [b])
        rel = [abs(y - x) / abs(x) for x, y in zip(a, b, strict=True) if x != 0.0]
        out[name] = max(rel) if rel else None
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--schemes", default="passive,f-savgs,fe-pid-savgs")
    parser.add_argument("--roads", default="A,C,bump-left")
    parser.add_argument("--seeds", default="0,1")
    parser.add_argument("--length-m", type=float, default=200.0)
    args = parser.parse_args(argv)
    cases = []
    for scheme in args.schemes.split(","):
        for kind in args.roads.split(","):
            seeds = [0] if kind == "bump-left" else [int(s) for s in args.seeds.split(",")]
            for seed in seeds:
                road = FullCarRoadConfig(kind=kind, seed=seed, length_m=args.length_m)
                (rigid, t_rigid), (free, t_free) = run(scheme, road, "ball"), run(scheme, road, "bushing")
                cases.append({"scheme": scheme, "road": kind, "seed": seed,
                              "wall_s": {"ball": t_rigid, "bushing": t_free},
                              "worst_relative_change": worst_change(rigid, free)})
    worst = {}
    for case in cases:
        for name, value in case["worst_relative_change"].items():
            if value is not None:
                worst[name] = max(worst.get(name, 0.0), value)
    print(json.dumps({"length_m": args.length_m, "cases": cases, "worst_over_all_cases": worst},
                     indent=2))


if __name__ == "__main__":
    main()
