"""The vehicle's manoeuvres: what its virtual driver does, and the linear model that sizes them.

The chapter-7 manoeuvres keep the full car's definitions (:mod:`savgs_drake.systems.
manoeuvre_sources`: speeds, radii, timing, windows), the single-track model there built from the
vehicle itself (:func:`linear_single_track`). On the vehicle the driver closes the loops:

* ``steady-cornering`` (ISO 4138, constant radius): the circle of 100 m followed by pure pursuit
  (entered from a tangent straight), at the speed of the target a_y;
* ``step-steer`` (ISO 7401): the steering-wheel step of the full car's profile, open loop, sized
  on the linear model for the target a_y at 100 km/h (the achieved a_y is reported);
* ``accel-brake``: the speed profile (1 -> 75 km/h, hold, the emergency stop), straight ahead;
* ``brake-in-turn`` (ISO 7975): the circle at 7 m/s^2, then braking with the steering wheel held;
* ``lane-change`` (ISO 3888-2, beyond the thesis): the obstacle-avoidance course, its lanes sized
  for the GT (width w = front track + tyre width), followed by pure pursuit at 80 km/h (ours; the
  standard asks for the highest speed passed);
* ``straight``: an ISO road case: straight at the road's speed.
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
from savgs_drake.systems.corner_plant import TYRE_WIDTH_M
from savgs_drake.systems.magic_formula_tyres import slip_stiffness
from savgs_drake.systems.manoeuvre_sources import (
    MANOEUVRES,
    RADIUS_M,
    START_S,
    manoeuvre_profile,
)
from savgs_drake.systems.single_track import SingleTrackModel
from savgs_drake.systems.virtual_driver import DriverPlan

from savgs_drake.params import (
    GRAVITY_M_PER_S2,
    SingleTrackParams,
    Vehicle,
    VehicleDynamics,
    load_corner,
)

VEHICLE_MANOEUVRES = MANOEUVRES + ("lane-change",)
LANE_CHANGE_SPEED_M_PER_S = 80.0 / 3.6
PATH_STEP_M = 0.5


def static_tyre_loads_N(vehicle: Vehicle) -> tuple:
    """(front, rear) static load of one tyre, N (Table 3.5)."""
    g = GRAVITY_M_PER_S2
    return ((vehicle.corner_sprung_mass_front_kg + vehicle.unsprung_mass_front_kg) * g,
            (vehicle.corner_sprung_mass_rear_kg + vehicle.unsprung_mass_rear_kg) * g)


def linear_single_track(vehicle: Vehicle, dynamics: VehicleDynamics) -> SingleTrackModel:
    """The single-track model of the vehicle: its mass, yaw inertia and axles, each axle's
    cornering stiffness twice the Magic Formula's slope at its static tyre load, the steering
    ratio of ``dynamics``."""
    tyre = dynamics.tyre()
    front, rear = (2 * -slip_stiffness(tyre, fz)[1] for fz in static_tyre_loads_N(vehicle))
    return SingleTrackModel.of(vehicle, SingleTrackParams(front, rear, dynamics.steering.ratio))


@dc.dataclass(frozen=True)
class VehicleManoeuvre:
    """A manoeuvre for the vehicle: the driver's plan, the initial speed, the named time windows
    the metrics read, and (lane change) the course's lanes."""

    kind: str
    plan: DriverPlan
    initial_speed_m_per_s: float
    windows_s: dict
    lanes: tuple = ()
    """(x_start, x_end, y_centre, width) of each ISO 3888-2 section, m."""
    start_x_m: float = 0.0
    """Where the centre of mass starts, on the x axis (heading +x)."""
    vehicle_width_m: float = 0.0
    """The width the lanes are sized for (:func:`vehicle_width_m`; lane change only)."""

    @property
    def duration_s(self) -> float:
        return self.plan.duration_s


def _circle_path(radius, sign, length, lead):
    """A tangent straight of ``lead`` m ending at the origin (heading +x), then the circle of
    ``radius`` to the left (``sign`` +1) or right, ``length`` m of it."""
    straight = np.arange(-lead, 0.0, PATH_STEP_M)
    s = np.arange(0.0, length, PATH_STEP_M)
    theta = s / radius
    circle = np.column_stack([radius * np.sin(theta), sign * radius * (1 - np.cos(theta))])
    return np.vstack([np.column_stack([straight, np.zeros_like(straight)]), circle])


def _straight_path(length, lead=20.0):
    x = np.arange(-lead, length, PATH_STEP_M)
    return np.column_stack([x, np.zeros_like(x)])


def vehicle_width_m(vehicle: Vehicle) -> float:
    """The GT's width over its front tyres: the front track plus one tyre's width."""
    return vehicle.track_front_m + TYRE_WIDTH_M


def lane_change_lanes(vehicle: Vehicle) -> tuple:
    """ISO 3888-2's five sections for a vehicle of width w: (x_start, x_end, y_centre, width).
    Lane 1 is 1.1 w + 0.25 wide, lane 3 w + 1 wide with its right edge 1 m left of lane 1's left
    edge, lane 5 1.3 w + 0.25 (at least 3 m), lanes 1 and 5 on one line."""
    w = vehicle_width_m(vehicle)
    w1, w3, w5 = 1.1 * w + 0.25, w + 1.0, max(1.3 * w + 0.25, 3.0)
    y3 = w1 / 2 + 1.0 + w3 / 2
    return ((0.0, 12.0, 0.0, w1), (25.5, 36.5, y3, w3), (49.0, 61.0, 0.0, w5))


def _lane_change_path(lanes, length_after=40.0):
    """The centre line through the lanes, cosine transitions between them."""
    (x1a, x1b, _, _), (x3a, x3b, y3, _), (x5a, x5b, _, _) = lanes
    x = np.arange(-30.0, x5b + length_after, PATH_STEP_M)
    y = np.zeros_like(x)
    up = (x > x1b) & (x < x3a)
    y[up] = y3 * 0.5 * (1 - np.cos(math.pi * (x[up] - x1b) / (x3a - x1b)))
    y[(x >= x3a) & (x <= x3b)] = y3
    down = (x > x3b) & (x < x5a)
    y[down] = y3 * 0.5 * (1 + np.cos(math.pi * (x[down] - x3b) / (x5a - x3b)))
    return np.column_stack([x, y])


def vehicle_manoeuvre(kind: str, vehicle: Vehicle, dynamics: VehicleDynamics, *,
                      lateral_acceleration_m_per_s2: float = 5.0,
                      speed_kmh: float = 100.0, duration_s: float = 10.0,
                      wheel_radius_m: float | None = None) -> VehicleManoeuvre:
    """The manoeuvre ``kind`` (``VEHICLE_MANOEUVRES`` or ``straight``) of the module docstring;
    ``speed_kmh`` and ``duration_s`` are the straight run's; ``wheel_radius_m`` the driver's
    rolling radius (the packaged rear corner's tyre radius by default)."""
    wheel = dynamics.wheel
    radius = wheel_radius_m or load_corner("rear").tyre.radius_m
    mass = (vehicle.sprung_mass_kg + 2 * (vehicle.unsprung_mass_front_kg
                                          + vehicle.unsprung_mass_rear_kg)
            + 4 * wheel.spin_inertia_kg_m2 / radius**2)
    common = dict(mass_kg=mass, rolling_radius_m=radius, wheelbase_m=vehicle.wheelbase_m,
                  steering_ratio=dynamics.steering.ratio,
                  max_drive_torque_Nm=dynamics.powertrain.max_wheel_torque_Nm,
                  max_brake_torque_Nm=dynamics.brakes.max_torque_Nm)
    if kind == "straight":
        U = speed_kmh / 3.6
        t = np.array([0.0, duration_s])
        plan = DriverPlan(t, np.full(2, U), np.zeros(2), path_xy=_straight_path(U * duration_s + 50),
                          **common)
        return VehicleManoeuvre(kind, plan, U, {"road": (0.0, duration_s)})
    if kind == "lane-change":
        U = LANE_CHANGE_SPEED_M_PER_S
        lanes = lane_change_lanes(vehicle)
        path = _lane_change_path(lanes)
        T = (path[-1, 0] - 10.0 - path[0, 0]) / U
        t = np.array([0.0, T])
        plan = DriverPlan(t, np.full(2, U), np.zeros(2), path_xy=path, **common)
        return VehicleManoeuvre(kind, plan, U, {"course": (0.0, T)}, lanes, start_x_m=-20.0,
                                vehicle_width_m=vehicle_width_m(vehicle))
    if kind not in MANOEUVRES:
        raise ValueError(f"manoeuvre = {kind!r} is not one of {list(VEHICLE_MANOEUVRES)}")
    model = linear_single_track(vehicle, dynamics)
    profile = manoeuvre_profile(kind, model, lateral_acceleration_m_per_s2=lateral_acceleration_m_per_s2)
    t, U = profile.time_s, profile.speed_m_per_s
    a = profile.longitudinal_acceleration_m_per_s2
    if kind in ("steady-cornering", "brake-in-turn"):
        sign = 1.0 if (kind == "brake-in-turn" or lateral_acceleration_m_per_s2 > 0) else -1.0
        lead = U[0] * START_S
        length = float(np.trapezoid(U, t)) + 50.0
        path = _circle_path(RADIUS_M, sign, length, lead + 30.0)
        hold = profile.windows_s["braking"][0] if kind == "brake-in-turn" else math.inf
        plan = DriverPlan(t, U, a, path_xy=path, hold_steering_from_s=hold, **common)
        return VehicleManoeuvre(kind, plan, float(U[0]), dict(profile.windows_s), start_x_m=-lead)
    plan = DriverPlan(t, U, a, steering_wheel_angle_rad=profile.steer_angle_rad
                      * dynamics.steering.ratio, **common)
    return VehicleManoeuvre(kind, plan, float(U[0]), dict(profile.windows_s))
