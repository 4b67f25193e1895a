"""Benchmark: simulated seconds per wall second of one rear corner, bare (constant link torque)
and with the actuator + inner position loop, on a 1 cm road step from the trim.

Run: ``python benchmarks/bench_actuator.py [--seconds 5] [--repeats 5]``; prints JSON with the best
of the repeats (the least disturbed by other load) and the overhead ratio.
"""

import argparse
import json
import math
import time

from pydrake.systems.analysis import Simulator
from savgs_drake.systems.actuated_corner import make_actuated_corner, start_at_trim

from savgs_drake.params import load_actuator, load_corner, load_inner_loop
from savgs_drake.trim import trim


def _bare(params, seconds):
    tr = trim(params, 90.0, link_drive="torque", damper_model="nonlinear")
    tr.diagram.GetInputPort("road_height_m").FixValue(tr.context, [0.01])
    sim = Simulator(tr.diagram, tr.context)
    sim.Initialize()
    t0 = time.perf_counter()
    sim.AdvanceTo(seconds)
    return time.perf_counter() - t0


def _actuated(params, seconds):
    diagram, handles = make_actuated_corner(params, load_actuator(), load_inner_loop("chapter4"))
    context = diagram.CreateDefaultContext()
    for name, value in (("road_height_m", 0.01), ("road_height_rate_m_per_s", 0.0),
                        ("external_force_N", 0.0), ("link_angle_reference_rad", math.pi / 2)):
        diagram.GetInputPort(name).FixValue(context, [value])
    start_at_trim(handles, context, 90.0)
    sim = Simulator(diagram, context)
    sim.Initialize()
    t0 = time.perf_counter()
    sim.AdvanceTo(seconds)
    return time.perf_counter() - t0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    params = load_corner("rear")
    bare = min(_bare(params, args.seconds) for _ in range(args.repeats))
    act = min(_actuated(params, args.seconds) for _ in range(args.repeats))
    print(json.dumps({"simulated_s": args.seconds,
                      "bare_corner_sim_s_per_wall_s": args.seconds / bare,
                      "actuated_corner_sim_s_per_wall_s": args.seconds / act,
                      "actuator_overhead_fraction": act / bare - 1.0}, indent=2))


if __name__ == "__main__":
    main()
