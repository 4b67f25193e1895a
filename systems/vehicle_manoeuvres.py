"""The vehicle's manoeuvres: what its virtual driver does, and the linear model that sizes them.

The chapter-7 manoeuvres keep the full car's definitions (:mod:`savgs_drake.systems.
manoeuvre_sources`: speeds, radii, timing, windows), the single-track model there built from the
vehicle itself (:func:`linear_single_track`). On the vehicle the driver closes the loops:

* ``steady-cornering`` (ISO 4138, constant radius): the circle of 100 m followed by pure pursuit
  (entered from a tangent straight through a clothoid), at the speed of the target a_y;
* ``step-steer`` (ISO 7401): the steering-wheel step of the full car's profile, open loop, sized
  on the linear model for the target a_y at 100 km/h, or of the road-wheel angle given
  (:func:`savgs_drake.studies.vehicle.size_step_steer` finds the one the vehicle needs);
* ``accel-brake``: the speed profile (1 -> 75 km/h, hold, the emergency stop), straight ahead;
* ``brake-in-turn`` (ISO 7975): the circle at 7 m/s^2 (or the a_y given), then braking with the
  steering wheel held;
* ``lane-change`` (ISO 3888-2, beyond the thesis): the obstacle-avoidance course, its lanes sized
  for the GT (width w = front track + tyre width), at ``LANE_CHANGE_SPEED_KMH`` (ours; the
  standard asks for the highest speed passed) along the path of least peak curvature through
  the lanes (:func:`lane_change_path`); the body's :class:`Footprint` is checked against them;
* ``straight``: an ISO road case: straight at the road's speed.
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
from savgs_drake.systems.corner_plant import TYRE_WIDTH_M
from savgs_drake.systems.full_car_plant import BODY_OVERHANG_M
from savgs_drake.systems.magic_formula_tyres import slip_stiffness
from savgs_drake.systems.manoeuvre_sources import (
    BRAKE_IN_TURN_LATERAL_M_PER_S2,
    MANOEUVRES,
    RADIUS_M,
    START_S,
    manoeuvre_profile,
)
from savgs_drake.systems.single_track import SingleTrackModel
from savgs_drake.systems.virtual_driver import DriverPlan

from savgs_drake import validate as check
from savgs_drake.params import (
    GRAVITY_M_PER_S2,
    SingleTrackParams,
    Vehicle,
    VehicleDynamics,
    load_corner,
)

VEHICLE_MANOEUVRES = MANOEUVRES + ("lane-change",)
LANE_CHANGE_SPEED_KMH = 50.0
"""The lane change's entry speed, ours (ISO 3888-2 asks for the highest speed passed)."""
LANE_MARGIN_M = 0.1
"""How far inside its lanes the lane change's path keeps the body."""
PLAN_YAW_RAD = math.radians(25.0)
"""The yaw the lane change's path allows for at a lane's ends (its peak is ~16 deg at 50 km/h)."""
PATH_STEP_M = 0.5
STEADY_DRIVER = {"path_frequency_rad_per_s": 1.5, "path_damping": 1.0, "preview_time_s": 0.3}
"""The circle's driver, ours: slower and looking further ahead than :class:`DriverPlan`'s
defaults (the lane change's), which at 26.5 m/s on the circle leave a weakly damped weave
(a_y +-0.5 m/s^2 over the last 3 s at 5 m/s^2, and a spin at 7); this one holds 7 m/s^2."""
CLOTHOID_M = 30.0
"""How long the circle's entry ramps its curvature up, ours (a step in curvature makes the
driver overshoot the target a_y)."""


def static_tyre_loads_N(vehicle: Vehicle) -> tuple:
    """(front, rear) static load of one tyre, N (Table 3.5)."""
    check.instance("vehicle", vehicle, Vehicle)
    g = GRAVITY_M_PER_S2
    return ((vehicle.corner_sprung_mass_front_kg + vehicle.unsprung_mass_front_kg) * g,
            (vehicle.corner_sprung_mass_rear_kg + vehicle.unsprung_mass_rear_kg) * g)


def linear_single_track(vehicle: Vehicle, dynamics: VehicleDynamics) -> SingleTrackModel:
    """The single-track model of the vehicle: its mass, yaw inertia and axles, each axle's
    cornering stiffness twice the Magic Formula's slope at its static tyre load, the steering
    ratio of ``dynamics``."""
    check.instance("vehicle", vehicle, Vehicle)
    check.instance("dynamics", dynamics, VehicleDynamics)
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
    footprint: Footprint | None = None
    """The body's rectangle the lanes are checked against (lane change only)."""
    circle_centre_xy: tuple | None = None
    """Where the circle's centre is, m (on a circle)."""

    @property
    def duration_s(self) -> float:
        return self.plan.duration_s


def _circle_path(radius, sign, length, lead):
    """A tangent straight of ``lead`` m along the x axis ending at the origin (heading +x), a
    clothoid of ``CLOTHOID_M`` (the curvature ramped), then the circle of ``radius`` to the left
    (``sign`` +1) or right, ``length`` m of path from the origin in all: (path, the circle's
    centre)."""
    s = np.arange(0.0, length, PATH_STEP_M)
    kappa = sign * np.minimum(s / CLOTHOID_M, 1.0) / radius
    heading = np.concatenate([[0.0], np.cumsum((kappa[1:] + kappa[:-1]) / 2 * PATH_STEP_M)])
    xy = np.zeros((len(s), 2))
    xy[1:, 0] = np.cumsum((np.cos(heading[1:]) + np.cos(heading[:-1])) / 2 * PATH_STEP_M)
    xy[1:, 1] = np.cumsum((np.sin(heading[1:]) + np.sin(heading[:-1])) / 2 * PATH_STEP_M)
    end = xy[-1] + sign * radius * np.array([-math.sin(heading[-1]), math.cos(heading[-1])])
    straight = np.arange(-lead, 0.0, PATH_STEP_M)
    return np.vstack([np.column_stack([straight, np.zeros_like(straight)]), xy]), end


def _straight_path(length, lead=20.0):
    x = np.arange(-lead, length, PATH_STEP_M)
    return np.column_stack([x, np.zeros_like(x)])


def vehicle_width_m(vehicle: Vehicle) -> float:
    """The GT's width over its front tyres: the front track plus one tyre's width."""
    check.instance("vehicle", vehicle, Vehicle)
    return vehicle.track_front_m + TYRE_WIDTH_M


def lane_change_lanes(vehicle: Vehicle) -> tuple:
    """ISO 3888-2's five sections for a vehicle of width w: (x_start, x_end, y_centre, width).
    Lane 1 is 1.1 w + 0.25 wide, lane 3 w + 1 wide with its right edge 1 m left of lane 1's left
    edge, lane 5 1.3 w + 0.25 (at least 3 m), lanes 1 and 5 on one line."""
    w = vehicle_width_m(vehicle)
    w1, w3, w5 = 1.1 * w + 0.25, w + 1.0, max(1.3 * w + 0.25, 3.0)
    y3 = w1 / 2 + 1.0 + w3 / 2
    return ((0.0, 12.0, 0.0, w1), (25.5, 36.5, y3, w3), (49.0, 61.0, 0.0, w5))


@dc.dataclass(frozen=True)
class Footprint:
    """The body's plan-view rectangle in its own axes (x forward, y left, from the centre of
    mass), m: what must stay between the cones."""

    front_m: float
    rear_m: float
    width_m: float

    @classmethod
    def of(cls, vehicle: Vehicle) -> Footprint:
        """The GT's: from each axle ``BODY_OVERHANG_M`` on, as wide as :func:`vehicle_width_m`."""
        check.instance("vehicle", vehicle, Vehicle)
        a = vehicle.wheelbase_m * (1.0 - vehicle.front_weight_fraction)
        return cls(a + BODY_OVERHANG_M, vehicle.wheelbase_m - a + BODY_OVERHANG_M,
                   vehicle_width_m(vehicle))

    def corners(self, x, y, yaw) -> np.ndarray:
        """The rectangle's corners in the world at the poses (arrays of T): (T, 4, 2), in order
        around it."""
        c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
        fx = np.array([self.front_m, self.front_m, -self.rear_m, -self.rear_m])
        fy = np.array([self.width_m, -self.width_m, -self.width_m, self.width_m]) / 2
        return np.stack([x[:, None] + c * fx - s * fy, y[:, None] + s * fx + c * fy], axis=-1)


def lane_change_path(vehicle: Vehicle, dynamics: VehicleDynamics, speed_m_per_s: float,
                     margin_m: float = LANE_MARGIN_M) -> tuple:
    """The centre of mass's path through the ISO 3888-2 course that needs the least lateral
    acceleration: (path (N, 2), its peak curvature 1/m).

    A linear programme on y(x) sampled every ``PATH_STEP_M``: minimise the peak curvature |y''|
    subject to the body's :class:`Footprint` staying ``margin_m`` inside every lane (each station s
    of the body at y + s y', small yaw, no sideslip), the curvature's rate within what the
    driver's steering-wheel rate (:class:`DriverPlan`'s) gives at this speed
    (d kappa / dx <= rate / (ratio L U)), and straight, on the lanes' line, before and after the
    course."""
    from scipy import sparse
    from scipy.optimize import linprog

    check.instance("vehicle", vehicle, Vehicle)
    check.instance("dynamics", dynamics, VehicleDynamics)
    check.positive("speed_m_per_s", speed_m_per_s)
    check.non_negative("margin_m", margin_m)

    lanes, body = lane_change_lanes(vehicle), Footprint.of(vehicle)
    dx = PATH_STEP_M
    x = np.arange(-30.0, lanes[-1][1] + 40.0, dx)
    n = len(x)
    inner = np.arange(1, n - 1)
    # y'' at the inner points, and (one more column) the peak curvature t: |y''| <= t.
    d2 = sparse.diags([np.ones(n - 2), -2 * np.ones(n - 2), np.ones(n - 2)], [0, 1, 2],
                      shape=(n - 2, n)).tocsr() / dx**2
    t_col = sparse.csr_matrix(np.ones((n - 2, 1)))
    rows = [sparse.hstack([d2, -t_col]), sparse.hstack([-d2, -t_col])]
    bounds = [np.zeros(n - 2), np.zeros(n - 2)]
    rate = DriverPlan.max_steering_wheel_rate_rad_per_s / (
        dynamics.steering.ratio * vehicle.wheelbase_m * speed_m_per_s) * dx
    d3 = d2[1:] - d2[:-1]
    zero = sparse.csr_matrix((n - 3, 1))
    rows += [sparse.hstack([d3, zero]), sparse.hstack([-d3, zero])]
    bounds += [np.full(n - 3, rate), np.full(n - 3, rate)]
    # Each body station s at x + s: y + s (y_{i+1} - y_{i-1}) / (2 dx) inside the lane.
    # A yawed side reaches a lane's ends from up to w / 2 sin(psi) beyond them: the stations are
    # held in their lanes that much longer (yaw up to PLAN_YAW_RAD).
    stations = np.arange(-body.rear_m, body.front_m + 1e-9, dx)
    reach = body.width_m / 2 * math.sin(PLAN_YAW_RAD)
    r, c, v, upper, lower = [], [], [], [], []
    k = 0
    for i in inner:
        for s in stations:
            for x0, x1, centre, width in lanes:
                if x0 - reach <= x[i] + s <= x1 + reach:
                    half = (width - body.width_m) / 2 - margin_m
                    r += [k, k, k]
                    c += [i, i + 1, i - 1]
                    v += [1.0, s / (2 * dx), -s / (2 * dx)]
                    upper.append(centre + half)
                    lower.append(centre - half)
                    k += 1
    band = sparse.csr_matrix((v, (r, c)), shape=(k, n + 1))
    rows += [band, -band]
    bounds += [np.array(upper), -np.array(lower)]
    ends = np.r_[0:4, n - 4:n]
    eq = sparse.csr_matrix((np.ones(len(ends)), (np.arange(len(ends)), ends)),
                           shape=(len(ends), n + 1))
    cost = np.zeros(n + 1)
    cost[-1] = 1.0
    res = linprog(cost, A_ub=sparse.vstack(rows).tocsr(), b_ub=np.concatenate(bounds),
                  A_eq=eq, b_eq=np.zeros(len(ends)), bounds=[(None, None)] * (n + 1),
                  method="highs")
    if res.status != 0:
        raise ValueError(f"the lane change at {speed_m_per_s * 3.6:g} km/h has no path through "
                         f"its lanes with margin_m = {margin_m:g} ({res.message})")
    return np.column_stack([x, res.x[:n]]), float(res.x[-1])


def vehicle_manoeuvre(kind: str, vehicle: Vehicle, dynamics: VehicleDynamics, *,
                      lateral_acceleration_m_per_s2: float = 5.0,
                      brake_in_turn_lateral_m_per_s2: float = BRAKE_IN_TURN_LATERAL_M_PER_S2,
                      step_steer_road_wheel_rad: float | None = None,
                      speed_kmh: float | None = None, duration_s: float = 10.0,
                      wheel_radius_m: float | None = None) -> VehicleManoeuvre:
    """The manoeuvre ``kind`` (``VEHICLE_MANOEUVRES`` or ``straight``) of the module docstring;
    ``speed_kmh`` is the straight run's and the lane change's (None: 100 km/h and
    ``LANE_CHANGE_SPEED_KMH``), ``duration_s`` the straight run's; ``wheel_radius_m`` the driver's
    rolling radius (the packaged rear corner's tyre radius by default)."""
    if kind != "straight":
        check.choice("manoeuvre", kind, VEHICLE_MANOEUVRES)
    check.instance("vehicle", vehicle, Vehicle)
    check.instance("dynamics", dynamics, VehicleDynamics)
    check.number("lateral_acceleration_m_per_s2", lateral_acceleration_m_per_s2)
    check.number("brake_in_turn_lateral_m_per_s2", brake_in_turn_lateral_m_per_s2)
    check.optional_number("step_steer_road_wheel_rad", step_steer_road_wheel_rad,
                          -math.pi / 2, math.pi / 2, allowed="[-pi/2, pi/2]")
    check.optional_number("speed_kmh", speed_kmh, 1.0, 300.0)
    check.positive("duration_s", duration_s)
    check.optional_number("wheel_radius_m", wheel_radius_m, 0.0, 2.0, low_open=True)
    wheel = dynamics.wheel
    radius = wheel_radius_m or load_corner("rear").tyre.radius_m
    mass = (vehicle.sprung_mass_kg + 2 * (vehicle.unsprung_mass_front_kg
                                          + vehicle.unsprung_mass_rear_kg)
            + 4 * wheel.spin_inertia_kg_m2 / radius**2)
    model = linear_single_track(vehicle, dynamics)
    common = dict(understeer_rad_per_m_per_s2=model.understeer_gradient_rad_per_m_per_s2(),
                  mass_kg=mass, rolling_radius_m=radius, wheelbase_m=vehicle.wheelbase_m,
                  steering_ratio=dynamics.steering.ratio,
                  max_drive_torque_Nm=dynamics.powertrain.max_wheel_torque_Nm,
                  max_brake_torque_Nm=dynamics.brakes.max_torque_Nm)
    if kind == "straight":
        U = (speed_kmh if speed_kmh is not None else 100.0) / 3.6
        t = np.array([0.0, duration_s])
        plan = DriverPlan(t, np.full(2, U), np.zeros(2), path_xy=_straight_path(U * duration_s + 50),
                          **common)
        return VehicleManoeuvre(kind, plan, U, {"road": (0.0, duration_s)})
    if kind == "lane-change":
        U = (speed_kmh if speed_kmh is not None else LANE_CHANGE_SPEED_KMH) / 3.6
        lanes = lane_change_lanes(vehicle)
        path, _ = lane_change_path(vehicle, dynamics, U)
        T = (path[-1, 0] - 10.0 - path[0, 0]) / U
        t = np.array([0.0, T])
        plan = DriverPlan(t, np.full(2, U), np.zeros(2), path_xy=path, **common)
        return VehicleManoeuvre(kind, plan, U, {"course": (0.0, T)}, lanes, start_x_m=-20.0,
                                footprint=Footprint.of(vehicle))
    if kind not in MANOEUVRES:
        raise ValueError(f"manoeuvre = {kind!r} is not one of {list(VEHICLE_MANOEUVRES)}")
    profile = manoeuvre_profile(kind, model, lateral_acceleration_m_per_s2=lateral_acceleration_m_per_s2,
                                brake_in_turn_lateral_m_per_s2=brake_in_turn_lateral_m_per_s2,
                                step_steer_road_wheel_rad=step_steer_road_wheel_rad)
    t, U = profile.time_s, profile.speed_m_per_s
    a = profile.longitudinal_acceleration_m_per_s2
    if kind in ("steady-cornering", "brake-in-turn"):
        sign = 1.0 if (kind == "brake-in-turn" or lateral_acceleration_m_per_s2 > 0) else -1.0
        lead = U[0] * START_S
        length = float(np.trapezoid(U, t)) + 50.0
        path, centre = _circle_path(RADIUS_M, sign, length, lead + 30.0)
        hold = profile.windows_s["braking"][0] if kind == "brake-in-turn" else math.inf
        plan = DriverPlan(t, U, a, path_xy=path, hold_steering_from_s=hold, **STEADY_DRIVER,
                          **common)
        return VehicleManoeuvre(kind, plan, float(U[0]), dict(profile.windows_s), start_x_m=-lead,
                                circle_centre_xy=tuple(centre))
    plan = DriverPlan(t, U, a, steering_wheel_angle_rad=profile.steer_angle_rad
                      * dynamics.steering.ratio, **common)
    return VehicleManoeuvre(kind, plan, float(U[0]), dict(profile.windows_s))
