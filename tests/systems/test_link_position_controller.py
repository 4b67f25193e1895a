"""Inner position loop on the loaded corner: holding, tracking, limits, energy (through ports)."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from savgs_drake.systems.pmsm_actuator import PmsmModel

from savgs_drake.analysis.monitor import OperatingPoints
from savgs_drake.analysis.trim import trim
from savgs_drake.params import ParameterError, load_actuator, load_inner_loop
from savgs_drake.studies.inner_loop import (
    aggressive_reference,
    energy_balance,
    measure_bandwidth,
    run_reference,
    sine_response,
)

MID = math.pi / 2


def test_holds_the_trim_with_the_static_holding_torque():
    t = np.array([0.0, 1.0])
    run = run_reference(t, np.full(2, MID))
    torque = run.points["link_torque_Nm"]
    assert np.max(np.abs(run.points["link_angle_rad"] - MID)) < 1e-6
    assert torque[-1] == pytest.approx(trim("rear", 90.0).link_torque_Nm["rear"], rel=1e-6)
    assert not run.limits.limits_violated


def test_step_is_tracked_without_overshoot_or_breach():
    t = np.arange(0.0, 0.6, 1e-3)
    ref = np.where(t < 0.05, MID, MID + math.radians(30.0))
    run = run_reference(t, ref)
    theta = run.points["link_angle_rad"]
    ts = run.points.time_s
    assert abs(theta[ts > 0.3][-1] - ref[-1]) < math.radians(0.1)
    assert theta.max() < ref[-1] + math.radians(1.0)
    assert run.limits.max_abs_link_speed_rad_per_s <= 13.0 and not run.limits.limits_violated


def test_small_chirp_is_tracked_at_low_frequency():
    f = 3.0
    t = np.arange(0.0, 1.5, 5e-4)
    run = run_reference(t, MID + math.radians(2.0) * np.sin(2 * np.pi * f * t))
    g = sine_response(run.points, f, 0.5)
    assert abs(20 * np.log10(abs(g))) < 0.5
    assert not run.limits.limits_violated


def test_reference_is_clamped_to_the_design_range():
    t = np.array([0.0, 0.05, 1.2])
    run = run_reference(t, np.array([MID, math.radians(250.0), math.radians(250.0)]))
    guard = load_inner_loop().angle_guard_deg
    assert run.points["angle_reference_clamped_rad"].max() == pytest.approx(math.radians(160.0 - guard))
    assert 160.0 - guard - 0.05 < run.limits.link_angle_max_deg <= 160.0


def test_energy_balance_within_half_a_percent():
    """Bus energy from the drive's terminal quantities = the plant's link work + the model's
    losses (``energy_balance``: three separate sources). Achieved 0.27 % of the throughput on this
    run (the residual is the torque the plant receives, computed at the step's first speed, against
    the model's at the plant's mean step speed); 0.5 % allows under 2x."""
    t, ref = aggressive_reference(3, duration_s=3.0)
    points = run_reference(t, ref).points
    balance = energy_balance(points)
    assert balance["relative_error"] < 0.005
    assert balance["losses_J"] > 0.0
    # The terminal-quantity bus energy is the model's bus power at the plant's step speed.
    model = PmsmModel(load_actuator())
    dt = np.diff(points.time_s)
    w = np.diff(points["link_angle_rad"]) / dt
    e_model = sum(model.evaluate(i, wk).electrical_power_W * h
                  for i, wk, h in zip(points["q_current_A"][:-1], w, dt, strict=True))
    assert balance["electrical_energy_J"] == pytest.approx(e_model, rel=1e-9)
    # The check can fail: a plant receiving 25 % more torque than the drive accounts for, or a bus
    # power taken at the stale sampled speed (the logged port), breaks it.
    more = OperatingPoints(points.time_s,
                           {**points.signals, "link_torque_Nm": 1.25 * points["link_torque_Nm"]})
    assert energy_balance(more)["relative_error"] > 0.01
    stale = (balance["sampled_electrical_energy_J"] - balance["link_work_J"]
             - balance["sampled_losses_J"])
    assert abs(stale) > 0.05 * balance["electrical_energy_J"]  # achieved 13 %


def test_measured_bandwidth_is_about_18_hz():
    bw, f, gains = measure_bandwidth("rear", frequencies_hz=(1.0, 10.0, 15.0, 18.0, 21.0, 25.0))
    assert 16.0 < bw < 20.0
    assert abs(gains[0]) == pytest.approx(1.0, abs=0.01)


reference = st.builds(
    lambda kind, a, b, seed: (kind, a, b, seed),
    st.sampled_from(["steps", "chirp", "walk"]),
    st.floats(5.0, 120.0), st.floats(0.5, 30.0), st.integers(0, 2**31 - 1))


def _reference(kind, a, b, seed, t):
    rng = np.random.default_rng(seed)
    if kind == "steps":
        levels = MID + np.radians(rng.uniform(-a, a, 6))
        return levels[np.minimum((t / (t[-1] / 6)).astype(int), 5)]
    if kind == "chirp":
        phase = 2 * np.pi * (0.5 * t + (b - 0.5) * t**2 / (2 * t[-1]))
        return MID + np.radians(a) * np.sin(phase)
    return MID + np.cumsum(rng.normal(0.0, np.radians(a / 20), len(t)))


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(reference, st.sampled_from(["front", "rear"]), st.sampled_from(["full_car", "chapter4"]))
def test_no_limit_is_ever_exceeded_under_aggressive_references(ref, corner, profile):
    t = np.arange(0.0, 1.5, 1e-3)
    inner = load_inner_loop(profile)
    run = run_reference(t, _reference(*ref, t), corner=corner, inner=inner)
    assert run.limits.violations == []
    lim = inner.limits
    assert run.limits.max_abs_torque_Nm <= lim.torque_Nm * (1 + 1e-6)
    assert run.limits.max_abs_link_speed_rad_per_s <= lim.link_speed_rad_per_s
    assert lim.power_min_W * (1 + 1e-6) <= run.limits.min_power_W
    assert run.limits.max_power_W <= lim.power_max_W * (1 + 1e-6)
    assert lim.angle_min_deg <= run.limits.link_angle_min_deg
    assert run.limits.link_angle_max_deg <= lim.angle_max_deg


@pytest.mark.parametrize("text, needle", [
    ("limits: {power_min_W: 100}", "limits.power_min_W = 100.0"),
    ("limits: {power_max_W: -500}", "limits.power_max_W = -500.0"),
    ("limits: {torque_Nm: 0}", "limits.torque_Nm = 0.0"),
    ("limits: {angle_min_deg: 90, angle_max_deg: 45}", "limits.angle_max_deg = 45.0"),
    ("speed_margin_rad_per_s: 20", "speed_margin_rad_per_s = 20.0"),
])
def test_limits_with_the_wrong_sign_are_rejected(packaged_yaml, text, needle):
    f = packaged_yaml("inner_loop_full_car", text)
    with pytest.raises(ParameterError, match=needle.replace(".", r"\.")):
        load_inner_loop(f)
