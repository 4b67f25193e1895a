"""The vehicle's loads through their ports: brakes split front/rear and released by the anti-lock
system beyond its slip, drive within its power, and the steering rack's references."""

import math

import numpy as np
import pytest
from savgs_drake.systems.vehicle_loads import VehicleLayout, VehicleLoads

from savgs_drake.params import load_vehicle_dynamics

R = 0.34
LAYOUT = VehicleLayout(nq=3, nv=10, x_v=0, y_v=1, yaw_q=0, heave_v=2, pitch_v=3, steer_q=(1, 2),
                       steer_v=(4, 5), spin_v=(6, 7, 8, 9), wheelbase_m=2.6, track_front_m=1.6,
                       cm_to_front_m=1.1, cm_to_rear_m=1.5, cm_height_m=0.45,
                       rolling_radius_m=(R,) * 4)


def _torques(u, slips, brake=0.0, drive=0.0, steer=0.0):
    dyn = load_vehicle_dynamics()
    loads = VehicleLoads(dyn, LAYOUT)
    ctx = loads.CreateDefaultContext()
    v = np.zeros(LAYOUT.nv)
    v[0] = u
    v[6:10] = (1.0 - np.asarray(slips)) * u / R
    loads.GetInputPort("state").FixValue(ctx, np.concatenate([np.zeros(LAYOUT.nq), v]))
    for name, value in (("steering_wheel_angle_rad", steer), ("drive_torque_Nm", drive),
                        ("brake_torque_Nm", brake)):
        loads.GetInputPort(name).FixValue(ctx, [value])
    return dyn, loads.GetOutputPort("wheel_torque_Nm").Eval(ctx), loads, ctx


def test_brakes_split_front_rear_and_oppose_the_spin():
    dyn, t, _, _ = _torques(20.0, [0.0] * 4, brake=2000.0)
    f = dyn.brakes.front_fraction
    assert t[:2] == pytest.approx([-1000.0 * f] * 2, rel=1e-6)
    assert t[2:] == pytest.approx([-1000.0 * (1 - f)] * 2, rel=1e-6)


def test_anti_lock_releases_a_wheel_beyond_its_slip_and_only_that_wheel():
    """A wheel slipping below ``abs_slip_on`` keeps its torque, one at the band's middle half of
    it, one beyond the band none; below the anti-lock speed a locked wheel keeps its torque."""
    b = load_vehicle_dynamics().brakes
    slips = [0.0, b.abs_slip_on, b.abs_slip_on + b.abs_slip_band / 2, b.abs_slip_on + 2 * b.abs_slip_band]
    dyn, t, _, _ = _torques(20.0, slips, brake=4000.0)
    share = np.array([dyn.brakes.front_fraction] * 2 + [1 - dyn.brakes.front_fraction] * 2) / 2
    full = -4000.0 * share
    assert t[0] == pytest.approx(full[0], rel=1e-3)
    assert t[1] == pytest.approx(full[1], rel=1e-3)
    assert t[2] == pytest.approx(full[2] / 2, rel=1e-2)
    assert t[3] == pytest.approx(0.0, abs=1e-9)
    slow = b.abs_min_speed_m_per_s * 0.5
    _, t, _, _ = _torques(slow, [0.0, 0.0, 0.0, 0.5], brake=4000.0)
    assert t[3] < 0.5 * full[3]  # engaged: opposing the (slowed) spin


def test_drive_is_limited_by_power_at_speed():
    dyn, t, _, _ = _torques(40.0, [0.0] * 4, drive=1e5)
    spin = 40.0 / R
    assert (t[2] + t[3]) * spin == pytest.approx(dyn.powertrain.max_power_W, rel=1e-6)
    assert t[0] == t[1] == 0.0


def test_the_rack_steers_the_inner_wheel_more():
    dyn, _, loads, ctx = _torques(10.0, [0.0] * 4, steer=math.radians(90))
    left, right = loads.GetOutputPort("road_wheel_angle_reference_rad").Eval(ctx)
    delta = math.radians(90) / dyn.steering.ratio
    assert right < delta < left  # a left turn: the left wheel is inside
