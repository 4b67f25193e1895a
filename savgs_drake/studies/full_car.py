"""Run a full-car scheme and score it with the chapter-5 metrics (``simulate --car full``)."""

import dataclasses as dc

import numpy as np
from pydrake.systems.analysis import Simulator

from savgs_drake import validate as check
from savgs_drake.analysis import metrics as mt
from savgs_drake.analysis.monitor import (
    OperatingPoints,
    check_limits,
    check_travel,
    operating_points,
    suspension_travel_m,
)
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig, make_full_car_diagram
from savgs_drake.diagrams.rig import Prepared
from savgs_drake.faults import check_fault_times
from savgs_drake.progress import simulation_progress
from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.quarter_car import raise_if_diverged
from savgs_drake.systems.fault_supervisor import supervisor_report
from savgs_drake.systems.full_car_plant import CORNERS


@dc.dataclass
class FullCarRun:
    config: object
    time_s: np.ndarray
    signals: dict
    metrics: dict


def simulate_full_car(config, prepared: Prepared, *, road=None, make_diagram=None,
                      manoeuvre_figures=None) -> FullCarRun:
    """Simulate a full-car scheme from the trim and compute the chapter-5 metrics. ``prepared``:
    the parameters, the car's trim and the scheme's design
    (:func:`savgs_drake.studies.designs.prepare_full_car` makes it); ``road``: another road System
    (:func:`make_full_car_diagram`). ``make_diagram`` and ``manoeuvre_figures`` (the car's
    builder and its manoeuvre metrics, ``(manoeuvre, time_s, signals, trim) -> dict``): the full
    car's by default, the vehicle's for :func:`savgs_drake.studies.vehicle.simulate_vehicle`."""
    check.instance("config", config, FullCarConfig)
    check.instance("prepared", prepared, Prepared, "a Prepared (prepare_full_car(config) makes one)")
    for name, f in (("make_diagram", make_diagram), ("manoeuvre_figures", manoeuvre_figures)):
        if f is not None and not callable(f):
            raise check.ParameterTypeError(f"{name} = {f!r} is not a function or None")
    make_diagram = make_diagram or make_full_car_diagram
    manoeuvre_figures = manoeuvre_figures or manoeuvre_metrics
    diagram, handles = make_diagram(config, prepared, road=road)
    check_fault_times(config.faults, handles.car_handles.time_step_s, handles.duration_s)
    trim = prepared.trim
    context = diagram.CreateDefaultContext()
    handles.start(context)
    simulator = Simulator(diagram, context)
    with simulation_progress(simulator, handles.duration_s, f"{config.scheme}"):
        handles.advance(simulator, handles.duration_s)
    pts = operating_points(handles.loggers, context)
    sig, t = pts.signals, pts.time_s
    raise_if_diverged(f"{config.scheme} on {config.road.kind}", sig, [f"{c}_" for c in CORNERS])
    road = config.road
    m = {"scheme": config.scheme, "road": road.kind, "seed": road.seed,
         "speed_kmh": road.bump_speed_kmh if road.kind == "bump-left" else road.speed_kmh,
         "duration_s": handles.duration_s}
    if handles.supervisor is not None:
        m["faults"] = [str(f) for f in config.faults]
        m.update(supervisor_report(handles.supervisor, context, CORNERS, handles.sensors.signals()))
    if handles.manoeuvre is not None:
        m.update(manoeuvre_figures(handles.manoeuvre, t, sig, trim))
    m.update(mt.full_car_ride_metrics(t, sig, CORNERS))
    if handles.drives is None:
        m.update(power_mean_W=[0.0] * 4, power_peak_W=[0.0] * 4, limits_violated=False,
                 violations=[])
    else:
        actuator, inner = prepared.params.actuator, prepared.params.inner
        violations, means, peaks = [], [], []
        for c in CORNERS:
            sub = OperatingPoints(t, {k.removeprefix(f"{c}_"): v for k, v in sig.items()
                                      if k.startswith(f"{c}_")})
            rep = check_limits(sub, inner.limits, actuator)
            violations += [f"{c}: {v}" for v in rep.violations]
            means.append(float(np.mean(sub["electrical_power_W"])))
            peaks.append(rep.max_power_W)  # the check's: sampled and end-of-step power
        m.update(power_mean_W=means, power_peak_W=peaks, limits_violated=bool(violations),
                 violations=violations)
    m.update(full_car_travel_metrics(t, sig, prepared.params, m["violations"]))
    return FullCarRun(config, t, sig, m)


def full_car_travel_metrics(time_s, signals, params, violations) -> dict:
    """Every corner's suspension travel against its stops (the quarter car's
    :func:`~savgs_drake.studies.quarter_car.travel_metrics`, per corner in ``CORNERS`` order):
    the travel of the wheel centre relative to the body, from the logged deflection and the
    body's pitch and roll (:func:`~savgs_drake.analysis.monitor.suspension_travel_m`)."""
    violations = list(violations)
    bump, rebound = [], []
    for c in CORNERS:
        corner = params.front if c.startswith("front") else params.rear
        travel, height = suspension_travel_m(
            corner, signals[f"{c}_suspension_deflection_m"], signals["pitch_angle_rad"],
            signals["roll_angle_rad"], mirror=1.0 if c.endswith("left") else -1.0)
        violations += check_travel(c, time_s, travel, height, corner)
        bump.append(float(np.max(travel)))
        rebound.append(float(-np.min(travel)))
    return {"limits_violated": bool(violations), "violations": violations,
            "suspension_travel_bump_m": bump, "suspension_travel_rebound_m": rebound}


def _peak(x):
    """The signed value of ``x`` where ``|x|`` is largest."""
    return float(x[np.argmax(np.abs(x))])


def attitude_figures(kind, windows, time_s, signals, trim) -> dict:
    """The body's attitude over a manoeuvre's named ``windows`` (seed 7.2.3-7.2.5), in deg from
    the trim's pose, signed in Drake's axes (pitch positive nose down, roll positive left side
    up): ``roll_angle_steady_deg`` (mean over ``steady``), ``roll_angle_peak_deg`` (step steer,
    over ``transient``), ``pitch_angle_peak_deg`` (over ``acceleration``),
    ``pitch_angle_peak_braking_deg`` (over ``braking``; in a turn ``roll_angle_peak_braking_deg``
    too) and ``pitch_angle_peak_after_stop_deg`` (over ``after_stop``)."""
    pitch = np.degrees(signals["pitch_angle_rad"] - trim.outputs["pitch_rad"])
    roll = np.degrees(signals["roll_angle_rad"] - trim.outputs["roll_rad"])

    def within(name):
        lo, hi = windows[name]
        return (time_s >= lo) & (time_s <= hi)

    out = {}
    if "steady" in windows:
        out["roll_angle_steady_deg"] = float(np.mean(roll[within("steady")]))
    if kind == "step-steer":
        out["roll_angle_peak_deg"] = _peak(roll[within("transient")])
    if "acceleration" in windows:
        out["pitch_angle_peak_deg"] = _peak(pitch[within("acceleration")])
    if "braking" in windows:
        out["pitch_angle_peak_braking_deg"] = _peak(pitch[within("braking")])
        if kind == "brake-in-turn":
            out["roll_angle_peak_braking_deg"] = _peak(roll[within("braking")])
    if "after_stop" in windows:
        out["pitch_angle_peak_after_stop_deg"] = _peak(pitch[within("after_stop")])
    return out


def manoeuvre_metrics(profile, time_s, signals, trim) -> dict:
    """The full car's figures of a manoeuvre: ``manoeuvre``, the profile's peak accelerations
    and the :func:`attitude_figures` of its windows."""
    return {"manoeuvre": profile.kind,
            "lateral_acceleration_peak_m_per_s2": _peak(profile.lateral_acceleration_m_per_s2),
            "longitudinal_acceleration_peak_m_per_s2":
                _peak(profile.longitudinal_acceleration_m_per_s2),
            **attitude_figures(profile.kind, profile.windows_s, time_s, signals, trim)}


def manoeuvre_case(manoeuvre, lateral_acceleration_m_per_s2, scheme, design=None) -> FullCarRun:
    """One manoeuvre run on the flat road from the passive trim (a top-level function of plain
    arguments, for dask workers: chapter 7)."""
    cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="flat"), manoeuvre=manoeuvre,
                        lateral_acceleration_m_per_s2=lateral_acceleration_m_per_s2 or 5.0)
    return simulate_full_car(cfg, prepare_full_car(cfg, design=design))


def road_case(road, seed, scheme, length_m, bump_duration_s, design=None) -> FullCarRun:
    """One study run: ``scheme`` on ISO road ``road`` (``seed``, ``length_m`` at 100 km/h) or on
    ``bump-left`` (``bump_duration_s``), from the passive trim, with ``design``. A top-level
    function of plain arguments, so dask workers can run it (chapters 5 and 6)."""
    if road == "bump-left":
        cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="bump-left",
                                                                   bump_duration_s=bump_duration_s))
    else:
        cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind=road, seed=seed,
                                                                   length_m=length_m))
    return simulate_full_car(cfg, prepare_full_car(cfg, design=design))
