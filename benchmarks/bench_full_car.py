"""Benchmark: full car on ISO road A at 100 km/h, passive, Q1-SAVGS and F-SAVGS, simulated
seconds per wall second of the simulation alone (trim, synthesis and diagram build excluded), the
best of ``--repeats`` runs.

Run: ``python benchmarks/bench_full_car.py [--length-m 100] [--repeats 3] [--baseline REF]``;
prints JSON. ``--baseline REF`` also runs commit REF's own benchmark (``benchmarks/_baseline.py``)
in the same session, alternating with ours, and reports both and the speed-ups.
"""

import argparse
import json
import time

from pydrake.systems.analysis import Simulator
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig, make_full_car_diagram

from savgs_drake.studies.designs import prepare_full_car

BENCH_SCHEMES = {"passive": "passive", "q1_savgs": "q1-savgs", "f_savgs": "f-savgs"}
"""JSON key -> scheme name (the keys are what a baseline run compares)."""


def _rate(config, prepared):
    diagram, handles = make_full_car_diagram(config, prepared)
    context = diagram.CreateDefaultContext()
    handles.start(context)
    sim = Simulator(diagram, context)
    sim.Initialize()
    t0 = time.perf_counter()
    sim.AdvanceTo(config.road.duration_s)
    return config.road.duration_s / (time.perf_counter() - t0)


def measure(length_m: float, repeats: int) -> dict:
    cases = {}
    for key, scheme in BENCH_SCHEMES.items():
        cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="A", length_m=length_m))
        cases[key] = (cfg, prepare_full_car(cfg))  # trim and design (cached) outside the timing
    rates = {k: max(_rate(*case) for _ in range(repeats)) for k, case in cases.items()}
    out = {"length_m": length_m, "repeats": repeats}
    out.update({f"{k}_sim_s_per_wall_s": r for k, r in rates.items()})
    out["f_over_passive_wall_time"] = rates["passive"] / rates["f_savgs"]
    out["estimated_wall_s_for_1km_at_100kmh"] = {BENCH_SCHEMES[k]: 36.0 / r for k, r in rates.items()}
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--length-m", type=float, default=100.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--baseline", metavar="REF", help="git commit to compare with")
    args = parser.parse_args(argv)
    if args.baseline is None:
        print(json.dumps(measure(args.length_m, args.repeats), indent=2))
        return
    from _baseline import baseline, best, speedups

    ours, theirs = [], []
    for _ in range(args.repeats):  # alternate, so both see the same machine load
        ours.append(measure(args.length_m, 1))
        theirs.append(baseline(args.baseline, "bench_full_car.py", ["--length-m", str(args.length_m)]))
    current, base = best(ours), best(theirs)
    for d in (current, base):
        d["f_over_passive_wall_time"] = d["passive_sim_s_per_wall_s"] / d["f_savgs_sim_s_per_wall_s"]
    print(json.dumps({**current, "repeats": args.repeats,
                      "baseline": {"ref": args.baseline, **base},
                      "speedup_over_baseline": speedups(current, base)}, indent=2))


if __name__ == "__main__":
    main()
