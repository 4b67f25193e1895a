"""Benchmark: the quarter car (rear corner), simulated seconds per wall second of the simulation
alone, the best of ``--repeats`` runs:

* ``held_corner`` / ``actuated_corner``: the corner with its link held by the ideal velocity drive,
  and with the actuator + inner position loop, on a 1 cm road step from the trim
  (``actuator_overhead_fraction``). (Before this version the bare corner had a constant link torque,
  under which the road step sets the link spinning: not a comparable case, so its key is gone.)
* every quarter-car scheme of the registry (``passive``, ``qa_savgs``, and any the user
  registered) on the random road, taken in turn, and each controller's wall time over the
  passive car's (``<scheme>_over_passive_wall_time``; ``qa_over_passive_wall_time`` too).

Run: ``python benchmarks/bench_actuator.py [--seconds 5] [--repeats 5] [--baseline REF]``; prints
JSON. ``--baseline REF`` also runs commit REF's own benchmark in the same session
(``benchmarks/_baseline.py``) and reports the speed-ups of the rates both print.
"""

import argparse
import json
import math
import time

from pydrake.systems.analysis import Simulator
from savgs_drake.diagrams import schemes as registry
from savgs_drake.diagrams.quarter_car import QuarterCarConfig, RoadConfig, make_quarter_car_diagram
from savgs_drake.systems.actuated_corner import make_actuated_corner, start_at_trim

from savgs_drake.analysis.trim import trim
from savgs_drake.params import load_actuator, load_corner, load_inner_loop
from savgs_drake.studies.designs import prepare_quarter_car


def _advance(diagram, context, seconds):
    sim = Simulator(diagram, context)
    sim.Initialize()
    t0 = time.perf_counter()
    sim.AdvanceTo(seconds)
    return seconds / (time.perf_counter() - t0)


def _held(params, seconds):
    tr = trim(params, 90.0, link_drive="velocity", damper_model="nonlinear")
    tr.diagram.GetInputPort("road_height_m").FixValue(tr.context, [0.01])
    return _advance(tr.diagram, tr.context, seconds)


def _actuated(params, seconds, tr):
    diagram, handles = make_actuated_corner(params, load_actuator(), load_inner_loop("chapter4"))
    context = diagram.CreateDefaultContext()
    for name, value in (("road_height_m", 0.01), ("road_height_rate_m_per_s", 0.0),
                        ("external_force_N", 0.0), ("link_angle_reference_rad", math.pi / 2)):
        diagram.GetInputPort(name).FixValue(context, [value])
    start_at_trim(handles, context, tr)
    return _advance(diagram, context, seconds)


def _scheme(config, prepared):
    diagram, handles = make_quarter_car_diagram(config, prepared)
    context = diagram.CreateDefaultContext()
    handles.start(context)
    return _advance(diagram, context, config.road.duration_s)


def measure(seconds: float, repeats: int) -> dict:
    params = load_corner("rear")
    tr = trim(params, 90.0, link_drive="torque", damper_model="nonlinear")
    held = max(_held(params, seconds) for _ in range(repeats))
    act = max(_actuated(params, seconds, tr) for _ in range(repeats))
    cases = {}
    for scheme in registry.names("quarter"):  # every quarter-car scheme, the user's too
        cfg = QuarterCarConfig(scheme=scheme, road=RoadConfig(kind="random", duration_s=seconds))
        cases[scheme.replace("-", "_")] = (cfg, prepare_quarter_car(cfg))  # trim, design outside
    rates = dict.fromkeys(cases, 0.0)
    for _ in range(repeats):  # in turn, so that every scheme sees the same load
        for key, case in cases.items():
            rates[key] = max(rates[key], _scheme(*case))
    out = {"simulated_s": seconds, "repeats": repeats,
           "held_corner_sim_s_per_wall_s": held, "actuated_corner_sim_s_per_wall_s": act,
           "actuator_overhead_fraction": held / act - 1.0}
    out.update({f"{k}_sim_s_per_wall_s": r for k, r in rates.items()})
    out.update({f"{k}_over_passive_wall_time": rates["passive"] / r for k, r in rates.items()
                if k != "passive"})
    out["qa_over_passive_wall_time"] = rates["passive"] / rates["qa_savgs"]
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--baseline", metavar="REF", help="git commit to compare with")
    args = parser.parse_args(argv)
    current = measure(args.seconds, args.repeats)
    if args.baseline is None:
        print(json.dumps(current, indent=2))
        return
    from _baseline import baseline, speedups

    base = baseline(args.baseline, "bench_actuator.py",
                    ["--seconds", str(args.seconds), "--repeats", str(args.repeats)])
    print(json.dumps({**current, "baseline": {"ref": args.baseline, **base},
                      "speedup_over_baseline": speedups(current, base)}, indent=2))


if __name__ == "__main__":
    main()
