"""The attitude PID (seed 7.1.2) through its ports: corner signs, gains from YAML, limits, AutoDiff."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from savgs_drake.systems.attitude_pid import AttitudePid

from savgs_drake.params import load_attitude_pid

H = 1e-3
TRIM = (-0.02, 0.001, 0.0)
LO, HI = -math.radians(90), math.radians(70)


def _run(pose_offset, duration_s=0.1, gains=None, lo=LO, hi=HI, rate=(0.0, 0.0, 0.0)):
    pid = AttitudePid(gains or load_attitude_pid(), time_step_s=H, trim_pose=TRIM,
                      increment_min_rad=lo, increment_max_rad=hi)
    ctx = pid.CreateDefaultContext()
    pid.GetInputPort("body_pose").FixValue(ctx, np.add(TRIM, pose_offset))
    pid.GetInputPort("body_rate").FixValue(ctx, np.array(rate, float))
    pid.GetInputPort("body_acceleration").FixValue(ctx, np.zeros(3))
    sim = Simulator(pid, ctx)
    sim.AdvanceTo(duration_s)
    return pid.GetOutputPort("link_angle_reference_increment_rad").Eval(ctx)


def test_each_motion_moves_the_corners_that_oppose_it():
    """Order front_left, front_right, rear_left, rear_right. On our car a larger link angle
    retracts the equivalent actuator, lowering that corner."""
    up = _run((0.01, 0.0, 0.0))
    assert np.all(up > 0)  # body high: all retract
    nose_down = _run((0.0, 0.01, 0.0))
    assert nose_down[0] < 0 and nose_down[1] < 0 and nose_down[2] > 0 and nose_down[3] > 0
    left_up = _run((0.0, 0.0, 0.01))
    assert left_up[0] > 0 and left_up[2] > 0 and left_up[1] < 0 and left_up[3] < 0
    assert np.allclose(_run((0.0, 0.0, 0.0)), 0.0)


def test_the_rates_follow_the_yaml_gains():
    """Printed form: increment rate = p x rate + i x displacement + d x acceleration (LF 5 ms)."""
    g = load_attitude_pid()
    x, T = 0.002, 0.2
    roll = _run((0.0, 0.0, x), duration_s=T)
    lag = g.filter_time_constant_s  # the LF delays a step by tau
    assert roll[0] == pytest.approx(g.roll.front.i * x * (T - lag), rel=0.02)
    assert roll[2] == pytest.approx(g.roll.rear.i * x * (T - lag), rel=0.02)
    rate = _run((0.0, 0.0, 0.0), duration_s=T, rate=(0.0, 0.0, x))
    assert rate[0] == pytest.approx(g.roll.front.p * x * (T - lag), rel=0.02)


def test_increments_stay_in_range_and_unwind_at_once():
    lo, hi = LO, HI
    big = _run((0.0, 0.0, 0.05), duration_s=2.0, lo=lo, hi=hi)
    assert big.max() == pytest.approx(hi) and big.min() == pytest.approx(lo)
    # Anti-windup: from the limit, the opposite error moves the increment back within one sample.
    pid = AttitudePid(load_attitude_pid(), time_step_s=H, trim_pose=TRIM, increment_min_rad=lo,
                      increment_max_rad=hi)
    ctx = pid.CreateDefaultContext()
    for name, value in (("body_pose", np.add(TRIM, (0, 0, 0.05))), ("body_rate", np.zeros(3)),
                        ("body_acceleration", np.zeros(3))):
        pid.GetInputPort(name).FixValue(ctx, value)
    sim = Simulator(pid, ctx)
    sim.AdvanceTo(2.0)
    pid.GetInputPort("body_pose").FixValue(ctx, np.add(TRIM, (0, 0, -0.05)))
    sim.AdvanceTo(2.05)
    out = pid.GetOutputPort("link_angle_reference_increment_rad").Eval(ctx)
    assert out[0] < hi - 0.05 and out[1] > lo + 0.05


def test_converts_to_autodiff():
    pid = AttitudePid(load_attitude_pid(), time_step_s=H, trim_pose=TRIM,
                      increment_min_rad=-1.0, increment_max_rad=1.0)
    assert pid.ToAutoDiffXd().num_input_ports() == 3
