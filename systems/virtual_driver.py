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
* **Steering:** the plan's steering-wheel angle in time (open loop: ISO 7401's step), or pure
  pursuit of the plan's path (a polyline for the centre of mass): the point a look-ahead
  distance L_d = max(L_min, t_p u) along the path from the nearest one, at angle eta from the
  heading, gives the road-wheel angle atan(2 L sin(eta) / L_d) (L the wheelbase), times the
  steering ratio. From ``hold_steering_from_s`` on (ISO 7975's brake in a turn) the steering
  wheel is held where it was.

Double and AutoDiffXd (the path search runs on values).
"""

from __future__ import annotations

import dataclasses as dc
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
    look_ahead_time_s: float = 0.6
    min_look_ahead_m: float = 6.0
    speed_gain_per_s: float = 2.0
    speed_integral_gain_per_s2: float = 1.0
    mass_kg: float = 1600.0
    """m_e: the vehicle's mass with its wheels' spin inertia."""
    rolling_radius_m: float = 0.34
    wheelbase_m: float = 2.6
    steering_ratio: float = 16.0
    max_drive_torque_Nm: float = math.inf
    max_brake_torque_Nm: float = math.inf

    def __post_init__(self):
        if (self.steering_wheel_angle_rad is None) == (self.path_xy is None):
            raise ValueError("a DriverPlan steers open loop or along a path: give exactly one of "
                             "steering_wheel_angle_rad and path_xy")

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])

    def steering_at(self, t: float) -> float:
        return float(np.interp(t, self.time_s, self.steering_wheel_angle_rad))

    def pursuit_steer(self, x, y, yaw, u) -> float:
        """The road-wheel angle of pure pursuit at the pose (values)."""
        path = self.path_xy
        d2 = (path[:, 0] - x) ** 2 + (path[:, 1] - y) ** 2
        i = int(np.argmin(d2))
        look = max(self.min_look_ahead_m, self.look_ahead_time_s * u)
        seg = np.hypot(np.diff(path[i:, 0]), np.diff(path[i:, 1]))
        j = i + int(np.searchsorted(np.cumsum(seg), look))
        j = min(j, len(path) - 1)
        dx, dy = path[j, 0] - x, path[j, 1] - y
        eta = math.atan2(dy, dx) - yaw
        dist = math.hypot(dx, dy)
        return math.atan2(2 * self.wheelbase_m * math.sin(eta), max(dist, 1e-3))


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
                steer = p.steering_ratio * p.pursuit_steer(*(value_of(m[k]) for k in range(4))) \
                    + 0.0 * m[0]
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
