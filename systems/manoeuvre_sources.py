"""Manoeuvre sources: the longitudinal and lateral accelerations that load the full car (seed 7.2).

.. pydrake_system::

    name: manoeuvre source
    output_ports:
    - longitudinal_acceleration_m_per_s2
    - lateral_acceleration_m_per_s2

Each manoeuvre is a forward speed U(t) and a road-wheel steer angle delta(t) (both first-order
hold at 1 ms knots); the lateral acceleration is the single-track model's
(:mod:`savgs_drake.systems.single_track`), simulated by Drake once when the profile is made, and
the longitudinal one is U'(t). The source is a Drake ``TrajectorySource`` (first-order hold), so
the car's diagram stays discrete and converts to AutoDiffXd. The road under the car is flat.

* ``steady-cornering`` (ISO 4138, constant radius): R = 100 m at U = sqrt(a_y R) (10-31.6 m/s for
  a_y = 1-10 m/s^2), the steer ramped (1 s, from t = 0.5 s) to the model's steady angle for a_y
  and held; the last second is the steady state.
* ``step-steer`` (ISO 7401): 100 km/h, the steering wheel turned at 500 deg/s from t = 0.5 s to the
  angle that holds a_y on the model (the passive car's a_y: the model does not see the
  suspension).
* ``accel-brake`` (seed Fig 7.7): 1 -> 75 km/h in 5.7 s, 75 km/h for 2.8 s, then an emergency stop
  at 8 m/s^2 (ours: the thesis gives no rate), 2 s at rest; a_x ramps in 0.1 s at each change
  (ours), and no steer (a_y = 0).
* ``brake-in-turn`` (ISO 7975): R = 100 m at the speed of 7 m/s^2 (26.5 m/s, the seed's "100
  km/h, 27 m/s"), steady from t = 1.5 s, braking at 6 m/s^2 from t = 4.5 s down to 3 m/s with the
  steering wheel held (the model's a_y falls with U), then 1 s at 3 m/s.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial
from savgs_drake.systems.road_sources import SOURCE_STEP_S, trajectory_source
from savgs_drake.systems.single_track import SingleTrack, SingleTrackModel

from savgs_drake import validate as check
from savgs_drake.errors import ParameterError

MANOEUVRES = ("steady-cornering", "step-steer", "accel-brake", "brake-in-turn")
RADIUS_M = 100.0
STEP_STEER_SPEED_M_PER_S = 100.0 / 3.6
STEERING_WHEEL_RATE_RAD_PER_S = math.radians(500.0)
BRAKE_IN_TURN_LATERAL_M_PER_S2 = 7.0
BRAKE_IN_TURN_DECELERATION_M_PER_S2 = 6.0
BRAKE_IN_TURN_END_SPEED_M_PER_S = 3.0
EMERGENCY_DECELERATION_M_PER_S2 = 8.0
JERK_RAMP_S = 0.1
START_S = 0.5


@dc.dataclass(frozen=True)
class ManoeuvreProfile:
    """A manoeuvre sampled at the source step: SI, a_y positive to the left, a_x forward."""

    kind: str
    time_s: np.ndarray
    speed_m_per_s: np.ndarray
    steer_angle_rad: np.ndarray
    """Road wheel (steering wheel / steering ratio)."""
    longitudinal_acceleration_m_per_s2: np.ndarray
    lateral_acceleration_m_per_s2: np.ndarray
    yaw_rate_rad_per_s: np.ndarray
    windows_s: dict
    """Named time windows the metrics use (e.g. ``steady``, ``acceleration``, ``braking``)."""

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])


def _ramp(t, t0, t1, v0, v1):
    """v0 before t0, v1 after t1, linear between."""
    return v0 + (v1 - v0) * np.clip((t - t0) / (t1 - t0), 0.0, 1.0)


def _speed_from_acceleration(t, ax, u0):
    return u0 + np.concatenate([[0.0], np.cumsum(0.5 * (ax[1:] + ax[:-1]) * np.diff(t))])


def _simulate_single_track(model: SingleTrackModel, t, steer, speed):
    builder = DiagramBuilder()
    track = builder.AddSystem(SingleTrack(model))
    hold = PiecewisePolynomial.FirstOrderHold
    d = builder.AddSystem(trajectory_source(hold(t, steer[None, :]), "steer_angle_rad"))
    u = builder.AddSystem(trajectory_source(hold(t, speed[None, :]), "speed_m_per_s"))
    builder.Connect(d.get_output_port(), track.GetInputPort("steer_angle_rad"))
    builder.Connect(u.get_output_port(), track.GetInputPort("speed_m_per_s"))
    ay = LogVectorOutput(track.GetOutputPort("lateral_acceleration_m_per_s2"), builder, SOURCE_STEP_S)
    r = LogVectorOutput(track.GetOutputPort("yaw_rate_rad_per_s"), builder, SOURCE_STEP_S)
    diagram = builder.Build()
    sim = Simulator(diagram)
    sim.get_mutable_integrator().set_target_accuracy(1e-8)
    sim.AdvanceTo(t[-1])
    ctx = sim.get_context()
    logs = [log.FindLog(ctx) for log in (ay, r)]
    return [np.interp(t, log.sample_times(), log.data()[0]) for log in logs]


LATERAL_ACCELERATION_RANGE_M_PER_S2 = (0.5, 10.0)
"""The allowed |target lateral acceleration| of ``steady-cornering`` and ``step-steer`` (m/s^2)."""
TARGETED_MANOEUVRES = ("steady-cornering", "step-steer")
"""The manoeuvres that take a target lateral acceleration."""


def check_lateral_acceleration(kind: str, value: float,
                               name: str = "lateral_acceleration_m_per_s2") -> float:
    """``value`` if ``kind`` takes no target or ``value`` is in
    ``LATERAL_ACCELERATION_RANGE_M_PER_S2`` (either sign); ParameterError naming ``name`` otherwise
    (cheap: a config checks it before any profile is built)."""
    low, high = LATERAL_ACCELERATION_RANGE_M_PER_S2
    if kind in TARGETED_MANOEUVRES and not low <= abs(value) <= high:
        raise ParameterError(f"{name} = {value!r} is outside the allowed range "
                             f"{low:g} <= |a_y| <= {high:g}")
    return value


def manoeuvre_profile(kind: str, model: SingleTrackModel, *,
                      lateral_acceleration_m_per_s2: float = 5.0,
                      brake_in_turn_lateral_m_per_s2: float = BRAKE_IN_TURN_LATERAL_M_PER_S2,
                      step_steer_road_wheel_rad: float | None = None) -> ManoeuvreProfile:
    """The manoeuvre ``kind`` of the module docstring (``lateral_acceleration_m_per_s2``: the
    target of ``steady-cornering`` and ``step-steer``, 0.5-10 m/s^2; positive: a left turn;
    ``brake_in_turn_lateral_m_per_s2`` the lateral acceleration ``brake-in-turn`` brakes from;
    ``step_steer_road_wheel_rad`` the step's road-wheel angle, found by the caller (None: the
    model's steady steer for the target))."""
    if kind not in MANOEUVRES:
        raise ValueError(f"manoeuvre = {kind!r} is not one of {list(MANOEUVRES)}")
    check.instance("model", model, SingleTrackModel)
    check.number("lateral_acceleration_m_per_s2", lateral_acceleration_m_per_s2)
    check.number("brake_in_turn_lateral_m_per_s2", brake_in_turn_lateral_m_per_s2)
    check.optional_number("step_steer_road_wheel_rad", step_steer_road_wheel_rad,
                          -math.pi / 2, math.pi / 2, allowed="[-pi/2, pi/2]")
    ay_target = check_lateral_acceleration(kind, float(lateral_acceleration_m_per_s2))
    h = SOURCE_STEP_S
    if kind == "steady-cornering":
        U = math.sqrt(abs(ay_target) * RADIUS_M)
        t = np.arange(0.0, 8.0 + h / 2, h)
        speed = np.full_like(t, U)
        steer = _ramp(t, START_S, START_S + 1.0, 0.0, model.steady_steer_rad(ay_target, U))
        windows = {"steady": (t[-1] - 1.0, t[-1])}
    elif kind == "step-steer":
        U = STEP_STEER_SPEED_M_PER_S
        t = np.arange(0.0, 4.0 + h / 2, h)
        speed = np.full_like(t, U)
        target = model.steady_steer_rad(ay_target, U) if step_steer_road_wheel_rad is None \
            else float(step_steer_road_wheel_rad)
        ramp_s = abs(target) * model.steering_ratio / STEERING_WHEEL_RATE_RAD_PER_S
        steer = _ramp(t, START_S, START_S + ramp_s, 0.0, target)
        windows = {"transient": (START_S, t[-1])}
    elif kind == "accel-brake":
        u0, u1 = 1.0 / 3.6, 75.0 / 3.6
        a_acc = (u1 - u0) / (5.7 - JERK_RAMP_S)  # the two half ramps lose 0.1 s of it
        t_acc_end = START_S + 5.7
        t_brake = t_acc_end + 2.8
        t_stop = t_brake + u1 / EMERGENCY_DECELERATION_M_PER_S2 + JERK_RAMP_S
        t = np.arange(0.0, t_stop + 2.0 + h / 2, h)
        ax = (_ramp(t, START_S, START_S + JERK_RAMP_S, 0.0, a_acc)
              - _ramp(t, t_acc_end - JERK_RAMP_S, t_acc_end, 0.0, a_acc)
              - _ramp(t, t_brake, t_brake + JERK_RAMP_S, 0.0, EMERGENCY_DECELERATION_M_PER_S2)
              + _ramp(t, t_stop - JERK_RAMP_S, t_stop, 0.0, EMERGENCY_DECELERATION_M_PER_S2))
        speed = np.maximum(_speed_from_acceleration(t, ax, u0), 0.0)
        zeros = np.zeros_like(t)
        return ManoeuvreProfile(kind, t, speed, zeros, ax, zeros.copy(), zeros.copy(),
                                {"acceleration": (START_S, t_acc_end), "braking": (t_brake, t_stop),
                                 "after_stop": (t_stop, t[-1])})
    else:  # brake-in-turn
        if not 0.5 <= brake_in_turn_lateral_m_per_s2 <= 10.0:
            raise ValueError(f"brake_in_turn_lateral_m_per_s2 = {brake_in_turn_lateral_m_per_s2!r} "
                             "is outside the allowed range 0.5..10")
        U0 = math.sqrt(brake_in_turn_lateral_m_per_s2 * RADIUS_M)
        t_brake = 4.5
        t_end = (t_brake + (U0 - BRAKE_IN_TURN_END_SPEED_M_PER_S) / BRAKE_IN_TURN_DECELERATION_M_PER_S2
                 + JERK_RAMP_S)
        t = np.arange(0.0, t_end + 1.0 + h / 2, h)
        d = BRAKE_IN_TURN_DECELERATION_M_PER_S2
        ax = (-_ramp(t, t_brake, t_brake + JERK_RAMP_S, 0.0, d)
              + _ramp(t, t_end - JERK_RAMP_S, t_end, 0.0, d))
        speed = _speed_from_acceleration(t, ax, U0)
        steer = _ramp(t, START_S, START_S + 1.0, 0.0,
                      model.steady_steer_rad(brake_in_turn_lateral_m_per_s2, U0))
        windows = {"steady": (t_brake - 1.0, t_brake), "braking": (t_brake, t_end)}
    ax = np.gradient(speed, h)
    ay, r = _simulate_single_track(model, t, steer, speed)
    return ManoeuvreProfile(kind, t, speed, steer, ax, ay, r, windows)


def manoeuvre_source(profile: ManoeuvreProfile):
    """The Drake source of ``profile``: a Diagram with the two acceleration output ports (first-order
    hold between the samples, the end values held beyond them)."""
    check.instance("profile", profile, ManoeuvreProfile, "a ManoeuvreProfile (manoeuvre_profile makes one)")
    builder = DiagramBuilder()
    values = np.vstack([profile.longitudinal_acceleration_m_per_s2,
                        profile.lateral_acceleration_m_per_s2])
    src = builder.AddNamedSystem("trajectory", TrajectorySource(
        PiecewisePolynomial.FirstOrderHold(profile.time_s, values)))
    split = builder.AddNamedSystem("by_axis", Demultiplexer(2, 1))
    builder.Connect(src.get_output_port(), split.get_input_port())
    builder.ExportOutput(split.get_output_port(0), "longitudinal_acceleration_m_per_s2")
    builder.ExportOutput(split.get_output_port(1), "lateral_acceleration_m_per_s2")
    diagram = builder.Build()
    diagram.set_name(f"{profile.kind}_source")
    return diagram
