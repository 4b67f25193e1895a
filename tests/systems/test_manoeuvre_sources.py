"""Manoeuvre sources against their definitions (ISO 4138, ISO 7401, seed Fig 7.7, ISO 7975)."""

import math

import numpy as np
import pytest
from savgs_drake.systems.manoeuvre_sources import manoeuvre_profile, manoeuvre_source
from savgs_drake.systems.single_track import SingleTrackModel

from savgs_drake.params import load_single_track, load_vehicle


@pytest.fixture(scope="module")
def model():
    return SingleTrackModel.of(load_vehicle(), load_single_track())


def test_single_track_is_the_gt(model):
    v = load_vehicle()
    assert model.mass_kg == pytest.approx(v.sprung_mass_kg + 2 * (v.unsprung_mass_front_kg
                                                                  + v.unsprung_mass_rear_kg))
    # CM from the weight split: a m_front... static moments balance.
    assert model.a_m * v.front_weight_fraction == pytest.approx(model.b_m * (1 - v.front_weight_fraction))
    assert model.understeer_gradient_rad_per_m_per_s2() > 0  # understeer


@pytest.mark.parametrize("ay", [1.0, 5.0, 10.0])
def test_steady_cornering_holds_radius_speed_and_lateral_acceleration(model, ay):
    p = manoeuvre_profile("steady-cornering", model, lateral_acceleration_m_per_s2=ay)
    U = p.speed_m_per_s
    assert np.allclose(U, math.sqrt(ay * 100.0))
    steady = p.time_s >= p.windows_s["steady"][0]
    assert np.allclose(p.lateral_acceleration_m_per_s2[steady], ay, rtol=2e-3)
    # on the 100 m circle: a_y = U^2 / R = U r
    assert np.allclose(p.yaw_rate_rad_per_s[steady] * U[steady], ay, rtol=2e-3)
    assert np.all(p.longitudinal_acceleration_m_per_s2 == 0.0)


def test_step_steer_turns_the_wheel_at_500_deg_per_s(model):
    p = manoeuvre_profile("step-steer", model, lateral_acceleration_m_per_s2=6.0)
    assert np.allclose(p.speed_m_per_s, 100 / 3.6)
    wheel_rate = np.degrees(np.gradient(p.steer_angle_rad, p.time_s)) * model.steering_ratio
    moving = wheel_rate > 1.0
    assert np.median(wheel_rate[moving]) == pytest.approx(500.0, rel=1e-3)
    assert p.lateral_acceleration_m_per_s2[-1] == pytest.approx(6.0, rel=5e-3)
    assert p.lateral_acceleration_m_per_s2.max() < 6.0 * 1.1  # a damped transient


def test_accel_brake_follows_the_seed_profile(model):
    p = manoeuvre_profile("accel-brake", model)
    t, U = p.time_s, p.speed_m_per_s * 3.6
    t0 = p.windows_s["acceleration"][0]
    assert U[0] == pytest.approx(1.0)
    assert np.interp(t0 + 5.7, t, U) == pytest.approx(75.0, abs=1e-6)
    hold = (t >= t0 + 5.7) & (t <= t0 + 5.7 + 2.8)
    assert np.allclose(U[hold], 75.0)
    assert U[-1] == pytest.approx(0.0, abs=1e-6)
    assert p.longitudinal_acceleration_m_per_s2.min() == pytest.approx(-8.0, rel=1e-3)
    assert np.all(p.lateral_acceleration_m_per_s2 == 0.0)


def test_brake_in_turn_brakes_at_6_from_a_7_m_per_s2_turn(model):
    p = manoeuvre_profile("brake-in-turn", model)
    lo, hi = p.windows_s["steady"]
    steady = (p.time_s >= lo) & (p.time_s <= hi)
    assert np.allclose(p.lateral_acceleration_m_per_s2[steady], 7.0, rtol=2e-3)
    assert p.longitudinal_acceleration_m_per_s2.min() == pytest.approx(-6.0, rel=1e-3)
    assert p.speed_m_per_s[-1] == pytest.approx(3.0, abs=1e-6)
    assert p.lateral_acceleration_m_per_s2[-1] < 1.0  # the held wheel at 3 m/s


def test_the_source_outputs_the_profile(model):
    p = manoeuvre_profile("brake-in-turn", model)
    src = manoeuvre_source(p)
    ctx = src.CreateDefaultContext()
    for t in (0.0, 2.0, 5.0, p.duration_s + 1.0):
        ctx.SetTime(t)
        k = min(int(round(t / 1e-3)), len(p.time_s) - 1)
        assert src.GetOutputPort("lateral_acceleration_m_per_s2").Eval(ctx)[0] == pytest.approx(
            p.lateral_acceleration_m_per_s2[k], abs=1e-9)
        assert src.GetOutputPort("longitudinal_acceleration_m_per_s2").Eval(ctx)[0] == pytest.approx(
            p.longitudinal_acceleration_m_per_s2[k], abs=1e-9)
    assert src.ToAutoDiffXd().num_output_ports() == 2


@pytest.mark.parametrize("kind, ay, needle", [("slalom", 5.0, "manoeuvre = 'slalom'"),
                                              ("step-steer", 12.0, "lateral_acceleration_m_per_s2 = 12.0")])
def test_bad_input_is_named(model, kind, ay, needle):
    with pytest.raises(ValueError, match=needle):
        manoeuvre_profile(kind, model, lateral_acceleration_m_per_s2=ay)
