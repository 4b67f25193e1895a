"""The virtual driver through its law and its ports: the path follower's feedback signs and gains,
its curvature feed-forward on a circle, and the hands' lock and rate."""

import math

import numpy as np
import pytest
from savgs_drake.systems.virtual_driver import DriverPlan, VirtualDriver

U = 20.0


def _plan(path, **kw):
    t = np.array([0.0, 10.0])
    return DriverPlan(t, np.full(2, U), np.zeros(2), path_xy=path, **kw)


def _straight():
    x = np.arange(-50.0, 500.0, 0.5)
    return np.column_stack([x, np.zeros_like(x)])


def test_an_offset_left_of_a_straight_path_steers_right_by_the_second_order_gain():
    plan = _plan(_straight())
    delta = plan.path_steer(10.0, 0.5, 0.0, U, 0.0)
    w = plan.path_frequency_rad_per_s
    assert delta == pytest.approx(-plan.wheelbase_m / U**2 * w**2 * 0.5, rel=1e-9)
    # A course error alone (heading left, on the line): the damping term, also to the right.
    delta = plan.path_steer(10.0, 0.0, 0.02, U, 0.0)
    assert delta == pytest.approx(-plan.wheelbase_m / U**2 * 2 * plan.path_damping * w * U * 0.02,
                                  rel=1e-6)


def test_on_a_circle_the_feed_forward_is_the_steady_single_track_steer():
    radius, k_us = 100.0, 0.0015
    s = np.arange(0.0, 600.0, 0.5)
    path = np.column_stack([radius * np.sin(s / radius), radius * (1 - np.cos(s / radius))])
    plan = _plan(path, understeer_rad_per_m_per_s2=k_us)
    theta = 2.0  # on the path, moving along it
    delta = plan.path_steer(radius * math.sin(theta), radius * (1 - math.cos(theta)), theta, U, 0.0)
    assert delta == pytest.approx((plan.wheelbase_m + k_us * U**2) / radius, rel=2e-3)


def test_the_hands_keep_the_lock_and_the_rate():
    plan = _plan(_straight())
    driver = VirtualDriver(plan, 1e-3)
    ctx = driver.CreateDefaultContext()
    # Far off the path: the law asks for more than the lock, the hands move at their rate.
    driver.GetInputPort("vehicle_kinematics").FixValue(ctx, [0.0, 30.0, 0.0, U, 0.0, 0.0])
    out = driver.GetOutputPort("steering_wheel_angle_rad")
    first = out.Eval(ctx)[0]
    assert first == pytest.approx(-plan.max_steering_wheel_rate_rad_per_s * 1e-3, rel=1e-9)
    state = ctx.get_mutable_discrete_state(0)
    state.SetAtIndex(1, -plan.max_steering_wheel_angle_rad)
    assert out.Eval(ctx)[0] == pytest.approx(-plan.max_steering_wheel_angle_rad)
