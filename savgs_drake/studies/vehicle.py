"""Run a scheme on the vehicle and score it (``simulate --car vehicle``): the full car's ride
metrics and the vehicle's handling figures."""

import math

import numpy as np

from savgs_drake.diagrams.vehicle import make_vehicle_diagram
from savgs_drake.params import GRAVITY_M_PER_S2
from savgs_drake.studies.full_car import FullCarRun, _peak, attitude_figures, simulate_full_car

RESPONSE_LEVEL = 0.9
"""ISO 7401's response time: from 50 % of the steering-wheel step to this share of the steady
yaw rate."""
STEADY_WINDOW_S = 1.0
SPUN_SIDESLIP_DEG = 15.0
"""A sideslip beyond this, ours, is a lost car: the run's figures describe a spin, not the
manoeuvre, and are not judged."""


def simulate_vehicle(config, prepared) -> FullCarRun:
    """:func:`simulate_full_car` on the vehicle (``prepared``:
    :func:`savgs_drake.studies.designs.prepare_vehicle`)."""
    return simulate_full_car(config, prepared, make_diagram=make_vehicle_diagram,
                             manoeuvre_figures=vehicle_manoeuvre_metrics)


def vehicle_manoeuvre_case(manoeuvre, lateral_acceleration_m_per_s2, scheme, design=None,
                           step_steer_road_wheel_rad=None, lane_change_speed_kmh=None):
    """One vehicle manoeuvre on the flat road (chapter 7 on the vehicle; plain arguments, for
    dask workers): ``lateral_acceleration_m_per_s2`` is the target of steady cornering and step
    steer, the a_y brake-in-turn brakes from (0: the thesis's 7 m/s^2), and ignored otherwise;
    ``step_steer_road_wheel_rad`` the step's angle (:func:`size_step_steer`; None: the linear
    model's); ``lane_change_speed_kmh`` the lane change's entry speed (None: its default)."""
    from savgs_drake.diagrams.full_car import FullCarRoadConfig
    from savgs_drake.diagrams.vehicle import VehicleConfig
    from savgs_drake.studies.designs import prepare_vehicle

    ay = lateral_acceleration_m_per_s2
    cfg = VehicleConfig(scheme=scheme, road=FullCarRoadConfig(kind="flat"), manoeuvre=manoeuvre)
    if manoeuvre == "brake-in-turn" and ay:
        cfg.brake_in_turn_lateral_m_per_s2 = ay
    elif manoeuvre in ("steady-cornering", "step-steer"):
        cfg.lateral_acceleration_m_per_s2 = ay
        cfg.step_steer_road_wheel_rad = step_steer_road_wheel_rad
    elif manoeuvre == "lane-change" and lane_change_speed_kmh is not None:
        cfg.lane_change_speed_kmh = float(lane_change_speed_kmh)
    return simulate_vehicle(cfg, prepare_vehicle(cfg, design=design))


def lane_change_limit_kmh(scheme, design=None, *, low_kmh=40.0, high_kmh=64.0, steps=4) -> dict:
    """ISO 3888-2's result: the highest entry speed at which ``scheme`` passes every lane, by
    bisection between ``low_kmh`` and ``high_kmh`` (``steps`` runs: resolution (high - low) /
    2^steps; it assumes one speed divides passing from failing). Returns ``passed_kmh`` (None if
    no speed tried passed), ``failed_kmh`` (None if none failed) and the ``runs`` [(speed,
    excursion m, spun), ...]."""
    lo, hi, runs = low_kmh, high_kmh, []
    passed = failed = None
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        m = vehicle_manoeuvre_case("lane-change", 0.0, scheme, design,
                                   lane_change_speed_kmh=mid).metrics
        runs.append((mid, m["lane_excursion_m"], m["spun"]))
        if m["gates_passed"]:
            lo, passed = mid, mid
        else:
            hi, failed = mid, mid
    return {"scheme": scheme, "passed_kmh": passed, "failed_kmh": failed, "runs": runs}


def size_step_steer(lateral_acceleration_m_per_s2, *, rel_tol=0.02, max_runs=5) -> dict:
    """The step steer's road-wheel angle that gives the passive vehicle the target steady a_y
    (the step's last second) within ``rel_tol``: secant iterations from the linear model's angle.
    Returns ``road_wheel_rad``, ``lateral_acceleration_steady_m_per_s2`` reached and the
    ``runs`` [(angle, a_y), ...]; raises ValueError when the vehicle spins or the target is not
    reached in ``max_runs``."""
    from savgs_drake.params import load_vehicle, load_vehicle_dynamics
    from savgs_drake.systems.manoeuvre_sources import STEP_STEER_SPEED_M_PER_S
    from savgs_drake.systems.vehicle_manoeuvres import linear_single_track

    target = float(lateral_acceleration_m_per_s2)
    model = linear_single_track(load_vehicle(), load_vehicle_dynamics())
    runs = []

    def reach(angle):
        m = vehicle_manoeuvre_case("step-steer", target, "passive",
                                   step_steer_road_wheel_rad=angle).metrics
        if m["spun"]:
            raise ValueError(f"lateral_acceleration_m_per_s2 = {target!r}: the passive vehicle "
                             f"spins at a road-wheel step of {math.degrees(angle):.2f} deg "
                             f"(sideslip {m['sideslip_peak_deg']:+.0f} deg); beyond its reach")
        runs.append((angle, m["lateral_acceleration_steady_m_per_s2"]))
        return runs[-1][1]

    a0 = model.steady_steer_rad(target, STEP_STEER_SPEED_M_PER_S)
    y0 = reach(a0)
    a1 = a0 * target / y0
    while abs(reach(a1) / target - 1) > rel_tol:
        if len(runs) >= max_runs:
            raise ValueError(f"lateral_acceleration_m_per_s2 = {target!r}: not reached within "
                             f"{rel_tol:.0%} in {max_runs} runs ({runs})")
        (a0, y0), (a1, y1) = runs[-2], runs[-1]
        a1 = a1 + (target - y1) * (a1 - a0) / (y1 - y0)
    return {"road_wheel_rad": a1, "lateral_acceleration_steady_m_per_s2": runs[-1][1],
            "runs": runs}


def vehicle_road_case(road, seed, scheme, length_m, design=None):
    """One vehicle run straight on ISO road ``road`` (``seed``, ``length_m`` at 100 km/h)."""
    from savgs_drake.diagrams.full_car import FullCarRoadConfig
    from savgs_drake.diagrams.vehicle import VehicleConfig
    from savgs_drake.studies.designs import prepare_vehicle

    cfg = VehicleConfig(scheme=scheme, road=FullCarRoadConfig(kind=road, seed=seed, length_m=length_m))
    return simulate_vehicle(cfg, prepare_vehicle(cfg, design=design))


def lane_excursion_m(manoeuvre, signals) -> float:
    """How far the body's footprint (:class:`Footprint`, the rectangle at the logged x, y and yaw)
    leaves the lanes of an ISO 3888-2 course at worst, m (<= 0: every cone passed). In each lane,
    at every step, the part of the rectangle between the lane's ends must lie within its edges:
    its extreme y is at a corner inside the lane's x range or where an edge crosses an end."""
    corners = manoeuvre.footprint.corners(signals["x_m"], signals["y_m"], signals["yaw_rad"])
    px, py = corners[..., 0], corners[..., 1]
    qx, qy = np.roll(px, -1, axis=1), np.roll(py, -1, axis=1)
    worst = -math.inf
    for x0, x1, centre, width in manoeuvre.lanes:
        candidates = [np.where((px >= x0) & (px <= x1), py, np.nan)]
        for end in (x0, x1):
            with np.errstate(divide="ignore", invalid="ignore"):
                f = (end - px) / (qx - px)
            candidates.append(np.where((f >= 0) & (f <= 1), py + f * (qy - py), np.nan))
        ys = np.concatenate(candidates, axis=1)
        if np.isfinite(ys).any():
            out = np.maximum(np.nanmax(ys, axis=1, initial=-np.inf) - (centre + width / 2),
                             (centre - width / 2) - np.nanmin(ys, axis=1, initial=np.inf))
            worst = max(worst, float(np.max(out)))
    return worst


def vehicle_manoeuvre_metrics(manoeuvre, time_s, signals, trim) -> dict:
    """The handling figures of a vehicle manoeuvre (SI but angles in deg; roll and pitch from
    the trim's pose, signed in Drake's axes: roll positive left side up, pitch nose down):

    * every manoeuvre: ``yaw_rate_peak_rad_per_s``, ``sideslip_peak_deg`` (atan(v / u) of the
      centre of mass), the measured ``lateral_acceleration_peak_m_per_s2`` and
      ``longitudinal_acceleration_peak_m_per_s2``;
    * a steady window (steady cornering, brake in a turn before braking):
      ``roll_angle_steady_deg``, ``lateral_acceleration_steady_m_per_s2``; steady cornering also
      ``understeer_gradient_deg_per_g``: (delta - L / R) / (a_y / g), delta the steering-wheel
      angle over the ratio, R the radius driven (the centre of mass's);
    * step steer: ``roll_angle_peak_deg``, ``lateral_acceleration_steady_m_per_s2`` (its last
      second) and ``yaw_rate_response_time_s`` (ISO 7401);
    * the full car's :func:`attitude_figures` of the windows (the pitch peaks accelerating,
      braking and after the stop);
    * lane change: ``lane_excursion_m`` (<= 0: every gate passed) and ``gates_passed``;
    * ``spun``: the sideslip's peak beyond ``SPUN_SIDESLIP_DEG``.
    """
    sig, t = signals, time_s
    u, v, r = sig["forward_speed_m_per_s"], sig["lateral_speed_m_per_s"], sig["yaw_rate_rad_per_s"]
    ay, ax = sig["lateral_acceleration_m_per_s2"], sig["longitudinal_acceleration_m_per_s2"]
    w = dict(manoeuvre.windows_s)
    if manoeuvre.kind == "step-steer":
        w["steady"] = (t[-1] - STEADY_WINDOW_S, t[-1])

    def within(name):
        lo, hi = w[name]
        return (t >= lo) & (t <= hi)

    moving = u > 1.0
    out = {"manoeuvre": manoeuvre.kind, "yaw_rate_peak_rad_per_s": _peak(r),
           "sideslip_peak_deg": _peak(np.degrees(np.arctan2(v[moving], u[moving]))) if moving.any()
           else 0.0,
           "lateral_acceleration_peak_m_per_s2": _peak(ay),
           "longitudinal_acceleration_peak_m_per_s2": _peak(ax),
           **attitude_figures(manoeuvre.kind, w, t, sig, trim)}
    out["spun"] = bool(abs(out["sideslip_peak_deg"]) > SPUN_SIDESLIP_DEG)
    if "steady" in w:
        out["lateral_acceleration_steady_m_per_s2"] = float(np.mean(ay[within("steady")]))
    if manoeuvre.kind == "steady-cornering":
        steady = within("steady")
        cx, cy = manoeuvre.circle_centre_xy
        radius = float(np.mean(np.hypot(sig["x_m"][steady] - cx, sig["y_m"][steady] - cy)))
        delta = float(np.mean(sig["steering_wheel_angle_rad"][steady])) / manoeuvre.plan.steering_ratio
        a_g = out["lateral_acceleration_steady_m_per_s2"] / GRAVITY_M_PER_S2
        out["radius_driven_m"] = radius
        out["understeer_gradient_deg_per_g"] = math.degrees(
            abs(delta) - manoeuvre.plan.wheelbase_m / radius) / abs(a_g)
    if manoeuvre.kind == "step-steer":
        out["yaw_rate_response_time_s"] = yaw_rate_response_time_s(
            t, sig["steering_wheel_angle_rad"], r)
    if manoeuvre.lanes:
        out["lane_excursion_m"] = lane_excursion_m(manoeuvre, sig)
        out["gates_passed"] = bool(out["lane_excursion_m"] <= 0.0)
    return out


def yaw_rate_response_time_s(time_s, steering, yaw_rate):
    """ISO 7401: from the instant the steering wheel is at half its final angle to the yaw rate's
    first reaching ``RESPONSE_LEVEL`` of its steady value (the last second's mean); None if it
    never does."""
    final = float(np.mean(steering[time_s >= time_s[-1] - STEADY_WINDOW_S]))
    steady = float(np.mean(yaw_rate[time_s >= time_s[-1] - STEADY_WINDOW_S]))
    if final == 0 or steady == 0:
        return None
    half = np.nonzero(steering / final >= 0.5)[0]
    reached = np.nonzero(yaw_rate / steady >= RESPONSE_LEVEL)[0]
    if not len(half) or not len(reached):
        return None
    return float(time_s[reached[0]] - time_s[half[0]])
