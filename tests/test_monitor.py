"""Limit monitor and envelope: breaches are flagged, the envelope respects every limit."""

import numpy as np
import pytest
from savgs_drake.systems.pmsm_actuator import LOSS_NAMES, PmsmModel

from savgs_drake.analysis.monitor import OperatingPoints, check_limits, envelope, windowed_rms
from savgs_drake.params import load_actuator, load_inner_loop

ACT = load_actuator()
LIM = load_inner_loop("full_car").limits


def _points(torque, speed, current, t=None):
    t = np.arange(len(torque)) * 1e-3 if t is None else t
    m = PmsmModel(ACT)
    ops = [m.evaluate(i, w) for i, w in zip(current, speed, strict=True)]
    sig = {"link_torque_Nm": np.asarray(torque), "link_speed_rad_per_s": np.asarray(speed),
           "q_current_A": np.asarray(current), "phase_current_A": np.abs(current),
           "electrical_power_W": np.array([o.electrical_power_W for o in ops]),
           "voltage_V": np.array([o.voltage_V for o in ops]),
           "link_angle_rad": np.full(len(t), 1.5), "losses_W": np.zeros((len(LOSS_NAMES), len(t)))}
    return OperatingPoints(t, sig)


def test_quiet_run_has_no_violation():
    rep = check_limits(_points([10.0, 20.0, 15.0], [0.0, 1.0, 2.0], [1.0, 2.0, 1.5]), LIM, ACT)
    assert rep.violations == [] and not rep.limits_violated


@pytest.mark.parametrize("torque, speed, current, needle", [
    ([10.0, 250.0], [0.0, 0.0], [1.0, 1.0], "link torque 250"),
    ([10.0, 10.0], [0.0, 13.5], [0.5, 0.5], "link speed 13.5"),
    ([100.0, 100.0], [5.0, 5.0], [1.0, 8.0], "electrical power (driving)"),
    ([0.0, 0.0], [0.0, 0.0], [0.0, 22.0], "phase current (peak) 22"),
])
def test_each_breach_is_named_with_its_time(torque, speed, current, needle):
    rep = check_limits(_points(torque, speed, current), LIM, ACT)
    assert rep.limits_violated
    assert any(needle in v for v in rep.violations), rep.violations
    assert any("first at t = 0.0010 s" in v for v in rep.violations)


def test_continuous_current_is_judged_over_the_thermal_window():
    t = np.arange(0.0, 120.0, 0.01)
    i = np.where(t < 70.0, 9.0, 2.0)
    assert windowed_rms(t, i, 60.0) == pytest.approx(9.0, rel=1e-3)
    assert windowed_rms(t[:100], i[:100], 60.0) is None
    rep = check_limits(_points(np.zeros_like(t), np.zeros_like(t), i, t), LIM, ACT)
    assert any("rms over 60 s" in v for v in rep.violations)


def test_envelope_stays_inside_torque_speed_and_power_limits():
    w, lo, hi = envelope(LIM, ACT, n=41)
    m = PmsmModel(ACT)
    assert np.all(hi <= LIM.torque_Nm + 1e-9) and np.all(lo >= -LIM.torque_Nm - 1e-9)
    for wk, t in zip(w, hi, strict=True):
        p = m.evaluate(m.current_for_torque(t, wk), wk).electrical_power_W
        assert p <= LIM.power_max_W + 1.0
    # Driving at top speed is power-limited well below the torque limit.
    assert hi[-1] < 0.2 * LIM.torque_Nm


def test_one_logbook_logger_reads_back_as_one_logger_per_port():
    """A LogBook's single logger gives every port's samples exactly as a logger of its own would:
    named rows, a one-row signal, a block of rows; adding after build() and a wrong row count are
    refused."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import LogVectorOutput, Sine

    from savgs_drake.analysis.monitor import LogBook, RowsLog, operating_points

    builder = DiagramBuilder()
    two = builder.AddSystem(Sine([1.0, 2.0], [3.0, 5.0], [0.0, 0.5]))
    three = builder.AddSystem(Sine([0.5, 1.5, 2.5], [2.0, 7.0, 1.0], [0.1, 0.2, 0.3]))
    one = builder.AddSystem(Sine([4.0], [11.0], [0.0]))
    book = LogBook(builder)
    book.add("pair", two.get_output_port(0), ["a", "b"])
    book.add("block", three.get_output_port(0))
    book.add("single", one.get_output_port(0))
    with pytest.raises(ValueError, match="has 2 rows, names has 1"):
        book.add("bad", two.get_output_port(0), ["a"])
    own = {"pair": RowsLog(LogVectorOutput(two.get_output_port(0), builder), ("a", "b")),
           "block": LogVectorOutput(three.get_output_port(0), builder),
           "single": LogVectorOutput(one.get_output_port(0), builder)}
    logs = book.build()
    with pytest.raises(RuntimeError, match="already built"):
        book.add("late", one.get_output_port(0))
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    sim = Simulator(diagram, ctx)
    sim.get_mutable_integrator().set_fixed_step_mode(True)
    sim.get_mutable_integrator().set_maximum_step_size(1e-3)
    sim.AdvanceTo(0.05)
    merged, separate = operating_points(logs, ctx), operating_points(own, ctx)
    np.testing.assert_array_equal(merged.time_s, separate.time_s)
    assert merged.signals.keys() == separate.signals.keys() == {"a", "b", "block", "single"}
    for name in ("a", "b", "block", "single"):
        np.testing.assert_array_equal(merged[name], separate[name])
    assert merged["block"].shape == (3, len(merged.time_s)) and merged["single"].ndim == 1
