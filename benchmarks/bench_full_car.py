"""Benchmark: the full car on ISO road A at 100 km/h, every full-car scheme of the registry,
simulated seconds per wall second of the simulation alone (trim, synthesis and diagram build
excluded), the best of ``--repeats`` runs taken in turn (scheme after scheme, so that every scheme
sees the same machine load).

Prints JSON: ``<scheme>_sim_s_per_wall_s`` for every scheme (``-`` as ``_``: ``passive``,
``q1_savgs``, ``f_savgs``, ``fe_pid_savgs``, ...), ``<scheme>_over_passive_wall_time`` for every
controller (``f_over_passive_wall_time`` too, the key of earlier versions), the estimated wall time
of a 1 km run, and ``targets``: the issue-21 targets (F- and FE-PID-SAVGS at 5x real time or
better, every controller at most 1.3x the passive car's wall time) as measured in this run.

Run: ``python benchmarks/bench_full_car.py [--length-m 100] [--repeats 3] [--loop-closure ball]
[--schemes passive,f-savgs] [--baseline REF]``. ``--loop-closure bushing`` measures the
constraint-free C-D bushing instead of the rigid ball loop (a lever whose metric change is
measured in README "Speed", not the default). ``--baseline REF`` also runs commit REF's own
benchmark (``benchmarks/_baseline.py``) in the same session, alternating with ours, and reports
both and the speed-ups.
"""

import argparse
import json
import time

from pydrake.systems.analysis import Simulator
from savgs_drake.diagrams import schemes as registry
from savgs_drake.diagrams.full_car import (
    FullCarConfig,
    FullCarRoadConfig,
    make_full_car_diagram,
)
from savgs_drake.systems.corner_plant import LOOP_CLOSURES

from savgs_drake.studies.designs import prepare_full_car

TARGET_SIM_S_PER_WALL_S = 5.0
"""F-SAVGS and FE-PID-SAVGS (issue 21)."""
TARGET_OVER_PASSIVE = 1.3
"""Every controller's wall time over the passive car's (issue 21)."""


def key_of(scheme: str) -> str:
    return scheme.replace("-", "_")


def _prepare(scheme: str, length_m: float, loop_closure: str):
    cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="A", length_m=length_m))
    # Trim and design (cached) outside the timing.
    return cfg, prepare_full_car(cfg, loop_closure=loop_closure)


def _rate(config, prepared, duration_s=None) -> float:
    duration_s = duration_s or config.road.duration_s
    diagram, handles = make_full_car_diagram(config, prepared)
    context = diagram.CreateDefaultContext()
    handles.start(context)
    sim = Simulator(diagram, context)
    sim.Initialize()
    t0 = time.perf_counter()
    sim.AdvanceTo(duration_s)
    return duration_s / (time.perf_counter() - t0)


def targets(out: dict) -> dict:
    """The issue-21 targets against the rates of ``out`` (the schemes it has)."""
    res = {}
    for scheme in ("f_savgs", "fe_pid_savgs"):
        if f"{scheme}_sim_s_per_wall_s" in out:
            res[f"{scheme} >= {TARGET_SIM_S_PER_WALL_S:g}x real time"] = (
                out[f"{scheme}_sim_s_per_wall_s"] >= TARGET_SIM_S_PER_WALL_S)
    ratios = {k: v for k, v in out.items() if k.endswith("_over_passive_wall_time")
              and k != "f_over_passive_wall_time"}
    if ratios:
        worst = max(ratios, key=ratios.get)
        res[f"every controller <= {TARGET_OVER_PASSIVE:g}x passive wall time"] = (
            ratios[worst] <= TARGET_OVER_PASSIVE)
        res["slowest controller"] = worst.removesuffix("_over_passive_wall_time")
    return res


def measure(length_m: float, repeats: int, schemes=None, loop_closure: str = "ball") -> dict:
    schemes = ["passive"] + [s for s in schemes or registry.names("full") if s != "passive"]
    cases = {key_of(s): _prepare(s, length_m, loop_closure) for s in schemes}
    for case in cases.values():  # untimed: a first run pays for cold caches (measured: 1.5-2x)
        _rate(*case, duration_s=0.3)
    rates = dict.fromkeys(cases, 0.0)
    for _ in range(repeats):  # in turn, so that every scheme sees the same load
        for key, case in cases.items():
            rates[key] = max(rates[key], _rate(*case))
    out = {"length_m": length_m, "repeats": repeats, "loop_closure": loop_closure}
    out.update({f"{k}_sim_s_per_wall_s": r for k, r in rates.items()})
    return summarise(out)


def summarise(out: dict) -> dict:
    """Add to ``out`` (a run's ``<scheme>_sim_s_per_wall_s`` rates, ours or a baseline's) each
    controller's wall time over the passive car's, the 1 km estimates and the targets."""
    rates = {k.removesuffix("_sim_s_per_wall_s"): v for k, v in out.items()
             if k.endswith("_sim_s_per_wall_s")}
    for k, r in rates.items():
        if k != "passive":
            out[f"{k}_over_passive_wall_time"] = rates["passive"] / r
    if "f_savgs" in rates:
        out["f_over_passive_wall_time"] = rates["passive"] / rates["f_savgs"]
    out["estimated_wall_s_for_1km_at_100kmh"] = {k.replace("_", "-"): 36.0 / r
                                                 for k, r in rates.items()}
    out["targets"] = targets(out)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--length-m", type=float, default=100.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--schemes", help="comma-separated scheme names (default: every full-car "
                        "scheme of the registry)")
    parser.add_argument("--loop-closure", choices=LOOP_CLOSURES, default="ball")
    parser.add_argument("--baseline", metavar="REF", help="git commit to compare with")
    args = parser.parse_args(argv)
    schemes = args.schemes.split(",") if args.schemes else None
    if args.baseline is not None and args.loop_closure != "ball":
        parser.error(f"--loop-closure {args.loop_closure} with --baseline: an older commit's own "
                     "benchmark times the rigid (ball) loop only")
    for s in schemes or ():
        try:
            registry.get(s, "full")
        except ValueError as err:  # an unknown name: one line, before any work
            parser.error(str(err))
    if args.baseline is None:
        print(json.dumps(measure(args.length_m, args.repeats, schemes, args.loop_closure), indent=2))
        return
    from _baseline import baseline, best, speedups

    ours, theirs = [], []
    for _ in range(args.repeats):  # alternate, so both see the same machine load
        ours.append(measure(args.length_m, 1, schemes, args.loop_closure))
        theirs.append(baseline(args.baseline, "bench_full_car.py", ["--length-m", str(args.length_m)]))
    current, base = summarise(best(ours)), summarise(best(theirs))
    print(json.dumps({**current, "repeats": args.repeats,
                      "baseline": {"ref": args.baseline, **base},
                      "speedup_over_baseline": speedups(current, base)}, indent=2))


if __name__ == "__main__":
    main()
