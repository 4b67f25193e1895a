"""The vehicle's virtual driver: speed control on drive and brake torque, and steering.

.. pydrake_system::

    name: VirtualDriver
    input_ports:
    - vehicle_kinematics    (the vehicle's: x, y, yaw, u, v, r)
    output_ports:
    - steering_wheel_angle_rad
    - drive_torque_Nm       (request, both rear wheels)
    - brake_torque_Nm       (request, all four wheels)

Discrete state (one step h): the speed error's integral and the steering wheel's last angle
(what it is held at).

* **Speed:** the wheel torque m_e R (a_ref + k_p e + k_i int e), e = U_ref - u, with the plan's
  reference speed U_ref(t) and acceleration a_ref(t) (feed-forward), m_e the vehicle's mass with
  its wheels' spin inertia (m + sum I_w / R^2); a positive torque is asked of the powertrain, a
  negative one of the brakes. The integral stops while a request is beyond its actuator's limit
  (anti-windup).
* **Steering:** the plan's steering-wheel angle in time (open loop: ISO 7401's step), or the
  plan's path followed (a polyline for the centre of mass, with its arc length s, heading
  psi_p(s) and curvature kappa(s)): the road-wheel angle

      delta = (L + K_us u^2) kappa(s* + u t_p) - (L / u^2) (w^2 e_y + 2 zeta w u e_psi),

  times the steering ratio: the curvature a preview time t_p ahead fed forward through the
  steady-state single-track gain (L the wheelbase, K_us the understeer gradient in rad per
  m/s^2), and the lateral error e_y (the centre of mass's offset from its projection s* on the
  path, left positive) and course error e_psi (the velocity's heading, yaw + sideslip, less
  psi_p(s*)) brought to zero as a second-order system of natural frequency w and damping zeta
  on the kinematic model (e_y'' = u^2 (delta / L - kappa)); the steering wheel stays within its
  lock and turns at most at the driver's rate. From ``hold_steering_from_s`` on
  (ISO 7975's brake in a turn) the steering wheel is held where it was.

Double and AutoDiffXd (the path search runs on values).
"""

from __future__ import annotations

import dataclasses as dc
import functools
import math

import numpy as np
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, declare_cached, value_of


@dc.dataclass(frozen=True)
class DriverPlan:
    """What the driver does (SI): references sampled at ``time_s`` (held beyond the ends)."""

    time_s: np.ndarray
    speed_m_per_s: np.ndarray
    acceleration_m_per_s2: np.ndarray
    steering_wheel_angle_rad: np.ndarray | None = None
    """Open-loop steering (None: follow ``path_xy``)."""
    path_xy: np.ndarray | None = None
    """(N, 2) polyline for the centre of mass, points ~0.5 m apart (None: open loop)."""
    hold_steering_from_s: float = math.inf
    preview_time_s: float = 0.15
    """t_p: how far ahead, in time, the path's curvature is fed forward (the vehicle's lag)."""
    path_frequency_rad_per_s: float = 2.0
    """w: the lateral error's closed-loop natural frequency."""
    path_damping: float = 1.0
    """zeta: its damping ratio."""
    understeer_rad_per_m_per_s2: float = 0.0
    """K_us: the feed-forward's understeer gradient (the single-track model's)."""
    max_steering_wheel_angle_rad: float = math.radians(540.0)
    """The steering wheel's lock, either way (following a path)."""
    max_steering_wheel_rate_rad_per_s: float = math.radians(600.0)
    """The fastest the driver turns the wheel (following a path): a skilled test driver's."""
    speed_gain_per_s: float = 2.0
    speed_integral_gain_per_s2: float = 1.0
    mass_kg: float = 1600.0
    """m_e: the vehicle's mass with its wheels' spin inertia."""
    rolling_radius_m: float = 0.34
    wheelbase_m: float = 2.6
    steering_ratio: float = 16.0
    max_drive_torque_Nm: float = math.inf
    max_brake_torque_Nm: float = math.inf

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])

    def steering_at(self, t: float) -> float:
        return float(np.interp(t, self.time_s, self.steering_wheel_angle_rad))

    def __post_init__(self):
        if (self.steering_wheel_angle_rad is None) == (self.path_xy is None):
            raise ValueError("a DriverPlan steers open loop or along a path: give exactly one of "
                             "steering_wheel_angle_rad and path_xy")

    @functools.cached_property
    def _path(self):
        """Per segment: start, unit direction; the vertices' arc length; heading and curvature at
        the vertices."""
        seg = np.diff(self.path_xy, axis=0)
        length = np.hypot(seg[:, 0], seg[:, 1])
        s = np.concatenate([[0.0], np.cumsum(length)])
        heading = np.interp(s, (s[:-1] + s[1:]) / 2, np.unwrap(np.arctan2(seg[:, 1], seg[:, 0])))
        return self.path_xy[:-1], seg / length[:, None], s, heading, np.gradient(heading, s)

    def path_steer(self, x, y, yaw, u, v) -> float:
        """The road-wheel angle that follows the path, from the pose and velocity (values)."""
        start, direction, s, heading, curvature = self._path
        rel = np.array([x, y]) - start
        along = np.clip(np.einsum("ij,ij->i", rel, direction), 0.0, np.diff(s))
        gap = rel - along[:, None] * direction
        i = int(np.argmin(np.einsum("ij,ij->i", gap, gap)))
        e_y = direction[i, 0] * rel[i, 1] - direction[i, 1] * rel[i, 0]
        here = s[i] + along[i]
        e_psi = yaw + math.atan2(v, max(u, 0.1)) - float(np.interp(here, s, heading))
        e_psi = (e_psi + math.pi) % (2 * math.pi) - math.pi
        u = max(u, 1.0)
        kappa = float(np.interp(here + u * self.preview_time_s, s, curvature))
        w, zeta = self.path_frequency_rad_per_s, self.path_damping
        L = self.wheelbase_m
        return (L + self.understeer_rad_per_m_per_s2 * u**2) * kappa \
            - L / u**2 * (w**2 * e_y + 2 * zeta * w * u * e_psi)


@TemplateSystem.define("VirtualDriver_", T_list=SCALARS)
def VirtualDriver_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, plan: DriverPlan, time_step_s: float, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (plan, float(time_step_s))
            self.plan, self.h = plan, float(time_step_s)
            self._motion = self.DeclareVectorInputPort("vehicle_kinematics", 6)
            # [speed error integral, last (held) steering-wheel angle]
            self.DeclareDiscreteState(BasicVector_[T](np.zeros(2)))
            self.DeclarePeriodicDiscreteUpdateEvent(self.h, 0.0, self._update)
            # One evaluation per step for the three outputs and the update (the path search and
            # the references' interpolation are the costly part).
            self._cache = declare_cached(self, "driver commands", self._commands, time=True)
            for k, name in enumerate(("steering_wheel_angle_rad", "drive_torque_Nm",
                                      "brake_torque_Nm")):
                self.DeclareVectorOutputPort(name, 1, self._output(k))

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def _commands(self, context):
            """(steering-wheel angle, drive request, brake request, wheel torque, speed error)."""
            p = self.plan
            t = value_of(context.get_time())  # the references are functions of time alone
            m = self._motion.Eval(context)
            integral, held = context.get_discrete_state(0).CopyToVector()
            e = float(np.interp(t, p.time_s, p.speed_m_per_s)) - m[3]
            a = float(np.interp(t, p.time_s, p.acceleration_m_per_s2))
            torque = p.mass_kg * p.rolling_radius_m * (
                a + p.speed_gain_per_s * e + p.speed_integral_gain_per_s2 * integral)
            if t >= p.hold_steering_from_s:
                steer = held
            elif p.path_xy is None:
                steer = p.steering_at(t) + 0.0 * m[0]
            else:
                # A driver's hands: the steering wheel within its lock, moved at most at the
                # driver's rate from where it was last step.
                rate = p.max_steering_wheel_rate_rad_per_s * self.h
                steer = float(np.clip(p.steering_ratio * p.path_steer(
                    *(value_of(m[k]) for k in range(5))), max(value_of(held) - rate,
                                                             -p.max_steering_wheel_angle_rad),
                    min(value_of(held) + rate, p.max_steering_wheel_angle_rad))) + 0.0 * m[0]
            zero = 0.0 * torque
            return (steer, torque if torque > 0 else zero, -torque if torque < 0 else zero,
                    torque, e)

        def _update(self, context, state):
            steer, _, _, torque, e = self._cache.Eval(context)
            integral = context.get_discrete_state(0).CopyToVector()[0]
            saturated = (torque > self.plan.max_drive_torque_Nm and e > 0) or \
                (-torque > self.plan.max_brake_torque_Nm and e < 0)
            # The steering wheel's angle is kept every step: once held, it is the held one.
            state.set_value(0, np.array([integral if saturated else integral + self.h * e, steer]))

        def _output(self, k):
            def calc(context, output):
                output.SetFromVector(np.array([self._cache.Eval(context)[k]]))
            return calc

    return Impl


VirtualDriver = VirtualDriver_[None]
