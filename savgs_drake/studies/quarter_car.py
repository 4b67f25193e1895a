"""Run a quarter-car scheme and score it (the ``savgs-drake simulate --car quarter`` job)."""

import dataclasses as dc

import numpy as np
from pydrake.systems.analysis import Simulator

from savgs_drake import validate as check
from savgs_drake.analysis import metrics
from savgs_drake.analysis.monitor import check_limits, check_travel, operating_points, suspension_travel_m
from savgs_drake.diagrams.quarter_car import QuarterCarConfig, RoadConfig, make_quarter_car_diagram
from savgs_drake.diagrams.rig import Prepared
from savgs_drake.progress import simulation_progress
from savgs_drake.studies.inner_loop import SimulationDiverged, energy_balance

DIVERGENCE_BOUNDS = {"sprung_acceleration_m_per_s2": 500.0, "tyre_deflection_m": 0.5,
                     "suspension_deflection_m": 2.0}
"""Moves from the trim beyond which a run has left what the models describe (a tyre deflected
past its radius, 50 g on the body, a strut longer than the car), for the quarter and the full car:
a run that crosses one is reported as diverged, never scored."""


def raise_if_diverged(label: str, signals: dict, prefixes=("",)):
    """SimulationDiverged naming the first logged signal that is not finite, or the first of
    ``DIVERGENCE_BOUNDS`` (per prefix: ``front_left_`` ... on the full car) that moved from its
    first sample, the trim, beyond its bound."""
    for name, values in signals.items():
        if not np.all(np.isfinite(values)):
            raise SimulationDiverged(f"{label}: {name} is not finite")
    for prefix in prefixes:
        for name, bound in DIVERGENCE_BOUNDS.items():
            x = signals[prefix + name]
            worst = float(np.max(np.abs(x - x[0])))
            if worst > bound:
                raise SimulationDiverged(f"{label}: {prefix}{name} moved {worst:.3g} from the trim, "
                                         f"beyond the model's physical range +-{bound:g}")


DEFAULT_DURATIONS_S = {"sine": 6.0, "bump": 4.0, "random": 30.0, "force-sine": 4.0, "force-random": 10.0}
"""Default record per case; the random road's 30 s is the shortest the chapter-4 targets accept."""


def case_config(scheme: str, road: str, *, seed: int = 0, duration_s: float | None = None,
                hinf_weights: str = "", damper_scale: float = 1.0, payload_kg: float = 0.0,
                check_scored: bool = False, **road_kwargs) -> QuarterCarConfig:
    """The config of one chapter-4 case (``road``'s default duration unless ``duration_s``);
    ``check_scored``: refuse (ParameterError) a record too short for the case's metrics."""
    check.boolean("check_scored", check_scored)
    if duration_s is None:
        duration_s = DEFAULT_DURATIONS_S.get(road, 10.0) if isinstance(road, str) else 10.0
    rc = RoadConfig(kind=road, seed=seed, duration_s=duration_s, **road_kwargs)
    if check_scored:
        rc.check_scored()
    return QuarterCarConfig(scheme=scheme, road=rc, hinf_weights=hinf_weights,
                            damper_scale=damper_scale, payload_kg=payload_kg).validate()


@dc.dataclass
class QuarterCarRun:
    config: QuarterCarConfig
    time_s: np.ndarray
    signals: dict
    metrics: dict
    design: object = None


def simulate_quarter_car(config: QuarterCarConfig, prepared: Prepared, *, road=None,
                         force=None) -> QuarterCarRun:
    """Simulate ``config`` from the trim and compute every metric. ``prepared``: the parameters,
    the corner's trim and the scheme's design (:func:`savgs_drake.studies.designs.prepare_quarter_car`
    makes it); ``road``, ``force``: another road or load System (:func:`make_quarter_car_diagram`)."""
    diagram, handles = make_quarter_car_diagram(config, prepared, road=road, force=force)
    context = diagram.CreateDefaultContext()
    handles.start(context)
    sim = Simulator(diagram, context)
    with simulation_progress(sim, config.road.duration_s, f"{config.scheme}"):
        sim.AdvanceTo(config.road.duration_s)
    points = operating_points(handles.loggers, context)
    sig = points.signals
    raise_if_diverged(f"{config.scheme} on {config.road.kind}", sig)
    t = points.time_s
    m = metrics.ride_metrics(t, sig["sprung_acceleration_m_per_s2"], sig["tyre_deflection_m"],
                             sig["suspension_deflection_m"], sig["link_angle_rad"])
    m.update(_actuator_metrics(points, prepared.params, handles))
    m.update(travel_metrics(t, sig, prepared.params.corner, m["violations"]))
    road = config.road
    scored = road.duration_s >= road.min_duration_s  # else the figures below are None
    if road.kind == "sine" and not scored:
        m.update(acc_amplitude_m_per_s2=None, tyre_deflection_amplitude_m=None,
                 suspension_deflection_amplitude_m=None)
    elif road.kind == "sine":
        t_from = t[-1] / 2
        m["acc_amplitude_m_per_s2"] = metrics.fundamental_amplitude(
            t, sig["sprung_acceleration_m_per_s2"], road.sine_frequency_hz, t_from)
        m["tyre_deflection_amplitude_m"] = metrics.fundamental_amplitude(
            t, sig["tyre_deflection_m"], road.sine_frequency_hz, t_from)
        m["suspension_deflection_amplitude_m"] = metrics.fundamental_amplitude(
            t, sig["suspension_deflection_m"], road.sine_frequency_hz, t_from)
    if road.kind in ("bump", "force-sine"):
        m["acc_settling_time_s"] = metrics.settling_time(
            t, sig["sprung_acceleration_m_per_s2"], road.start_s) if scored else None
    m.update(scheme=config.scheme, road=road.kind, seed=road.seed, duration_s=road.duration_s)
    return QuarterCarRun(config, t, sig, m, handles.design)


def travel_metrics(time_s, signals, corner, violations) -> dict:
    """The suspension travel of a quarter-car run against its stops: the largest travel in bump
    and in rebound from the design pose (m), and ``limits_violated`` / ``violations`` with every
    breach of a stop (or the body's reference point below the wheel centre) added to
    ``violations``: the stops are limits of every run, passive or active."""
    travel, height = suspension_travel_m(corner, signals["suspension_deflection_m"])
    violations = violations + check_travel(corner.name, time_s, travel, height, corner)
    return {"limits_violated": bool(violations), "violations": violations,
            "suspension_travel_bump_m": float(np.max(travel)),
            "suspension_travel_rebound_m": float(-np.min(travel))}


def _actuator_metrics(points, params, handles):
    if handles.actuated is None:
        # Passive: the link is a rigid bracket; no actuator, no power, nothing to violate.
        return {"power_mean_W": 0.0, "power_peak_W": 0.0, "max_abs_torque_Nm": 0.0,
                "max_abs_link_speed_rad_per_s": 0.0, "limits_violated": False, "violations": [],
                "energy_balance_error": None}
    actuator, inner = params.actuator, params.inner
    lim = check_limits(points, inner.limits, actuator)
    p = points["electrical_power_W"]
    return {"power_mean_W": float(np.mean(p)), "power_peak_W": lim.max_power_W,
            "max_abs_torque_Nm": lim.max_abs_torque_Nm,
            "max_abs_link_speed_rad_per_s": lim.max_abs_link_speed_rad_per_s,
            "limits_violated": lim.limits_violated, "violations": lim.violations,
            "energy_balance_error": energy_balance(points, actuator)["relative_error"]}
