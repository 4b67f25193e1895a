"""The vehicle's steering, powertrain, brakes and aerodynamics, as generalised forces on its state.

.. pydrake_system::

    name: VehicleLoads
    input_ports:
    - state
    - steering_wheel_angle_rad
    - drive_torque_Nm        (requested at the wheels, both rear together)
    - brake_torque_Nm        (requested, all four wheels together)
    output_ports:
    - generalized_force      (to the plant, N or N m per generalised velocity)
    - wheel_torque_Nm        (4, vehicle corner order: drive + brake about each axle)
    - road_wheel_angle_reference_rad  (2: front left, front right)

``state`` is the MultibodyPlant's [q; v]. One System for the four parts (one Python callback per
step; ``vehicle_dynamics.yaml`` holds their numbers):

* **Steering:** road-wheel angle delta = steering-wheel angle / ratio (limited to the maximum),
  each front wheel's reference blended from parallel steer towards full Ackermann by
  ``ackermann_fraction`` (full: tan(delta_i) = L tan(delta) / (L -+ t/2 tan(delta)), the inner
  wheel on the turn's centre); the rack and column a spring-damper about each steer joint:
  k (delta_i,ref - delta_i) - c delta_i'.
* **Powertrain:** the request limited to [0, max torque] and to max power / the rear wheels'
  mean speed, split equally between the rear wheels (an open differential).
* **Brakes:** the request limited to [0, max], split front / rear by ``front_fraction`` and
  equally left / right, each opposing its wheel's spin: T tanh(Omega / knee) (smooth at a stop).
  An ideal anti-lock system keeps each wheel from locking: with the wheel's braking slip
  s = 1 - Omega R / u (R its unloaded radius, u the body's forward speed), its torque is scaled
  by clip(1 - (s - s_on) / band, 0, 1), so a wheel settles where its brake torque meets its
  tyre's force below the slip of peak grip; off below ``abs_min_speed_m_per_s``.
* **Aerodynamics:** drag 1/2 rho Cd A U^2 against the heading at the centre of pressure's height,
  lift 1/2 rho Cl A U^2 at each axle (U the body's forward speed; still air), as the generalised
  forces of those forces on the body's x, y, heave and pitch joints (small pitch and roll).

Double and AutoDiffXd.
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
import pydrake.math
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, cached_part, declare_cached, sclip

from savgs_drake.params import VehicleDynamics


@dc.dataclass(frozen=True)
class VehicleLayout:
    """The state indices and dimensions :class:`VehicleLoads` needs."""

    nq: int
    nv: int
    x_v: int
    y_v: int
    yaw_q: int
    heave_v: int
    pitch_v: int
    steer_q: tuple
    """Front left, front right."""
    steer_v: tuple
    spin_v: tuple
    """The four wheels, corner order (front left, front right, rear left, rear right)."""
    wheelbase_m: float
    track_front_m: float
    cm_to_front_m: float
    cm_to_rear_m: float
    cm_height_m: float
    rolling_radius_m: tuple = (0.341,) * 4
    """The wheels' unloaded radii, corner order: the anti-lock system's slip estimate."""


def ackermann_angles(delta, fraction, wheelbase_m, track_m, o=math):
    """(left, right) road-wheel angles for the mean angle ``delta`` (positive: to the left)."""
    t = o.tan(delta)
    left = o.atan(wheelbase_m * t / (wheelbase_m - track_m / 2 * t))
    right = o.atan(wheelbase_m * t / (wheelbase_m + track_m / 2 * t))
    return delta + fraction * (left - delta), delta + fraction * (right - delta)


@TemplateSystem.define("VehicleLoads_", T_list=SCALARS)
def VehicleLoads_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, params: VehicleDynamics, layout: VehicleLayout, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (params, layout)
            self.params, self.layout = params, layout
            self._m = math if T is float else pydrake.math
            self._inputs = (self.DeclareVectorInputPort("state", layout.nq + layout.nv),
                            self.DeclareVectorInputPort("steering_wheel_angle_rad", 1),
                            self.DeclareVectorInputPort("drive_torque_Nm", 1),
                            self.DeclareVectorInputPort("brake_torque_Nm", 1))
            self._cache = declare_cached(self, "vehicle loads", self._calc_all)
            self.DeclareVectorOutputPort("generalized_force", layout.nv, cached_part(self._cache, 0))
            self.DeclareVectorOutputPort("wheel_torque_Nm", 4, cached_part(self._cache, 1))
            self.DeclareVectorOutputPort("road_wheel_angle_reference_rad", 2,
                                         cached_part(self._cache, 2))

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def _calc_all(self, context):
            m, p, L = self._m, self.params, self.layout
            x = self._inputs[0].Eval(context)
            q, v = x[:L.nq], x[L.nq:]
            zero = 0.0 * x[0]
            Q = [zero] * L.nv
            # Steering: the rack's references and its compliance at each kingpin.
            limit = math.radians(p.steering.max_road_wheel_angle_deg)
            delta = sclip(self._inputs[1].Eval(context)[0] / p.steering.ratio, -limit, limit)
            refs = ackermann_angles(delta, p.steering.ackermann_fraction, L.wheelbase_m,
                                    L.track_front_m, m)
            for ref, iq, iv in zip(refs, L.steer_q, L.steer_v, strict=True):
                Q[iv] += p.steering.stiffness_Nm_per_rad * (ref - q[iq]) \
                    - p.steering.damping_Nms_per_rad * v[iv]
            # Powertrain (rear, open differential) and brakes.
            spins = [v[i] for i in L.spin_v]
            rear_speed = (spins[2] + spins[3]) / 2
            drive = sclip(self._inputs[2].Eval(context)[0], 0.0, p.powertrain.max_wheel_torque_Nm)
            if rear_speed > 1e-3 and drive * rear_speed > p.powertrain.max_power_W:
                drive = p.powertrain.max_power_W / rear_speed
            brake = sclip(self._inputs[3].Eval(context)[0], 0.0, p.brakes.max_torque_Nm)
            share = (p.brakes.front_fraction / 2, p.brakes.front_fraction / 2,
                     (1 - p.brakes.front_fraction) / 2, (1 - p.brakes.front_fraction) / 2)
            b = p.brakes
            yaw = q[L.yaw_q]
            c, s = m.cos(yaw), m.sin(yaw)
            u = v[L.x_v] * c + v[L.y_v] * s
            torques = []
            for k in range(4):
                release = 1.0
                if u > b.abs_min_speed_m_per_s:
                    slip = 1.0 - spins[k] * L.rolling_radius_m[k] / u
                    release = sclip(1.0 - (slip - b.abs_slip_on) / b.abs_slip_band, 0.0, 1.0)
                t = (drive / 2 if k >= 2 else zero) \
                    - brake * share[k] * release * m.tanh(spins[k] / b.speed_knee_rad_per_s)
                torques.append(t)
                Q[L.spin_v[k]] += t
            # Aerodynamics on the body (still air).
            a = p.aerodynamics
            pressure = 0.5 * a.air_density_kg_per_m3 * u * (u if u >= 0 else -u)
            drag = a.drag_area_m2 * pressure
            lift_f, lift_r = a.lift_area_front_m2 * pressure, a.lift_area_rear_m2 * pressure
            Q[L.x_v] += -drag * c
            Q[L.y_v] += -drag * s
            Q[L.heave_v] += lift_f + lift_r
            # Pitch positive nose down (about the heading's lateral axis): drag above the CM and
            # front lift raise the nose, rear lift lowers it.
            Q[L.pitch_v] += -drag * (a.centre_of_pressure_height_m - L.cm_height_m) \
                - lift_f * L.cm_to_front_m + lift_r * L.cm_to_rear_m
            return np.array(Q), np.array(torques), np.array(list(refs))

    return Impl


VehicleLoads = VehicleLoads_[None]
