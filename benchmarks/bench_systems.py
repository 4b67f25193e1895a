"""Benchmark: what each per-step Python System of the full car costs, alone, in microseconds per
1 ms step (the best of ``--repeats`` batches): the work the simulator asks of it once per step
(its cached evaluation through the output ports the diagram reads, and its discrete update),
after an input or state change that invalidates its caches (the change's own cost taken off), at
an operating point near the trim.

* ``suspension_forces``: the strut, tyre and sensor of the four corners (``generalized_force`` and
  ``corner_signals``);
* ``link_drives``: the four inner loops and actuators (``link_torque_Nm``, ``drive_signals`` and
  the update), and ``inner_loop_law_x4``: the law alone, four plain Python calls;
* ``link_conversion``: FE-SAVGS's alpha / beta conversion (both outputs);
* ``attitude_pid``: the PID's update and output.

The sum beside a scheme's step time (``bench_full_car.py``: 1000 / rate us) says how much of the
step is Python. Run: ``python benchmarks/bench_systems.py [--repeats 5] [--steps 2000]``; prints
JSON.
"""

import argparse
import json
import math
import time

import numpy as np
from savgs_drake.diagrams import schemes as registry
from savgs_drake.systems.attitude_pid import AttitudePid
from savgs_drake.systems.full_car_plant import make_full_car_plant
from savgs_drake.systems.link_conversion import LinkConversion
from savgs_drake.systems.link_drives import LinkDrives

from savgs_drake.params import load_actuator, load_attitude_pid, load_inner_loop


def _per_step_us(touch, work, steps, repeats):
    """us per call of ``work`` after ``touch`` (which invalidates the caches), less ``touch``."""
    def batch(fn):
        t0 = time.perf_counter()
        for _ in range(steps):
            fn()
        return (time.perf_counter() - t0) / steps * 1e6

    base = min(batch(touch) for _ in range(repeats))
    return min(batch(lambda: (touch(), work())) for _ in range(repeats)) - base


def _discrete_touch(context):
    x = context.get_discrete_state_vector().CopyToVector()
    return lambda: context.SetDiscreteState(x)


def measure(steps: int, repeats: int) -> dict:
    out = {"steps": steps, "repeats": repeats}
    # SuspensionForces on the full car's state: links at 90 deg, the car a little off its pose.
    _, h = make_full_car_plant(damper_model="nonlinear")
    forces = h.forces
    fc = forces.CreateDefaultContext()
    nq, nv = h.plant.num_positions(), h.plant.num_velocities()
    x = np.concatenate([np.full(nq, 0.01), np.full(nv, 0.1)])
    for c in forces.corners:
        x[c.q[2]] = math.pi / 2
    forces.GetInputPort("road_height_m").FixValue(fc, np.full(4, 0.02))
    forces.GetInputPort("road_height_rate_m_per_s").FixValue(fc, np.zeros(4))
    state = forces.GetInputPort("state")
    outs = [forces.GetOutputPort(n) for n in ("generalized_force", "corner_signals")]
    out["suspension_forces_us"] = _per_step_us(
        lambda: state.FixValue(fc, x), lambda: [p.Eval(fc) for p in outs], steps, repeats)

    inner, actuator = load_inner_loop("full_car"), load_actuator()
    drives = LinkDrives(inner, actuator, [0.16, 0.16, 0.2, 0.2], 1e-3)
    dc_ = drives.CreateDefaultContext()
    drives.set_holding_torques(dc_, [-90.0, -90.0, -50.0, -50.0])
    for name, v in (("link_angle_reference_rad", 1.65), ("link_angle_rad", 1.6),
                    ("link_speed_rad_per_s", 0.4)):
        drives.GetInputPort(name).FixValue(dc_, np.full(4, v))
    ports = [drives.GetOutputPort(n) for n in ("link_torque_Nm", "drive_signals")]
    out["link_drives_us"] = _per_step_us(
        _discrete_touch(dc_),
        lambda: ([p.Eval(dc_) for p in ports], drives.EvalUniquePeriodicDiscreteUpdate(dc_)),
        steps, repeats)
    law = drives.laws[0]
    out["inner_loop_law_x4_us"] = _per_step_us(
        lambda: None, lambda: [law.command(1.65, 1.6, 0.4, (-90.0, 0.4, -90.0)) for _ in range(4)],
        steps, repeats)

    design = registry.design_for("fe-savgs", registry.DesignRequest(car="full")).design
    conv = LinkConversion([design.tables[a] for a in ("front", "front", "rear", "rear")],
                          0.0, math.radians(160.0))
    cc = conv.CreateDefaultContext()
    conv.GetInputPort("z_lin_rate_m_per_s").FixValue(cc, np.full(4, 0.01))
    angle, angles = conv.GetInputPort("link_angle_rad"), np.full(4, 1.6)
    conv_outs = [conv.GetOutputPort(n) for n in ("link_rate_rad_per_s", "z_lin_m")]
    out["link_conversion_us"] = _per_step_us(
        lambda: angle.FixValue(cc, angles), lambda: [p.Eval(cc) for p in conv_outs], steps, repeats)

    pid = AttitudePid(load_attitude_pid(), time_step_s=1e-3, trim_pose=[0.0, 0.0, 0.0],
                      increment_min_rad=-1.5, increment_max_rad=1.2)
    pc = pid.CreateDefaultContext()
    for name in ("body_pose", "body_rate", "body_acceleration"):
        pid.GetInputPort(name).FixValue(pc, [0.01, 0.002, 0.003])
    pid_out = pid.GetOutputPort("link_angle_reference_increment_rad")
    out["attitude_pid_us"] = _per_step_us(
        _discrete_touch(pc),
        lambda: (pid_out.Eval(pc), pid.EvalUniquePeriodicDiscreteUpdate(pc)),
        steps, repeats)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    print(json.dumps(measure(args.steps, args.repeats), indent=2))


if __name__ == "__main__":
    main()
