"""The vehicle's motion in the ground plane, in its heading frame, from the plant's state.

.. pydrake_system::

    name: VehicleMotion
    input_ports:
    - state
    - generalized_acceleration
    output_ports:
    - vehicle_motion: [x m, y m, yaw rad, forward speed m/s, lateral speed m/s, yaw rate rad/s,
      longitudinal acceleration m/s^2, lateral acceleration m/s^2]
    - vehicle_kinematics: its first six (the state's alone: what a controller may read without
      an algebraic loop through the accelerations)

The body's x, y and yaw joints (``gt_vehicle_body.sdf``) carry the centre of mass's ground-plane
motion (the pitch and roll joints turn about it); speeds and accelerations are turned into the
heading frame (x forward, y left): u = x' cos(psi) + y' sin(psi), v = -x' sin(psi) + y' cos(psi),
and the same for the accelerations (a_y = v' + u r: the centripetal part included). Double and
AutoDiffXd.
"""

import math

import numpy as np
import pydrake.math
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS

SIGNALS = ("x_m", "y_m", "yaw_rad", "forward_speed_m_per_s", "lateral_speed_m_per_s",
           "yaw_rate_rad_per_s", "longitudinal_acceleration_m_per_s2",
           "lateral_acceleration_m_per_s2")


@TemplateSystem.define("VehicleMotion_", T_list=SCALARS)
def VehicleMotion_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, x_q, y_q, yaw_q, x_v, y_v, yaw_v, nq, nv, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (x_q, y_q, yaw_q, x_v, y_v, yaw_v, nq, nv)
            self._m = math if T is float else pydrake.math
            self._state = self.DeclareVectorInputPort("state", nq + nv)
            self._acc = self.DeclareVectorInputPort("generalized_acceleration", nv)
            self.DeclareVectorOutputPort("vehicle_motion", len(SIGNALS), self._calc)
            self.DeclareVectorOutputPort(
                "vehicle_kinematics", 6, self._calc_kinematics,
                prerequisites_of_calc={self.input_port_ticket(self._state.get_index())})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def _ground(self, context):
            """The state's six entries, and the heading's (cos, sin)."""
            x_q, y_q, yaw_q, x_v, y_v, yaw_v, nq, _ = self._args
            s = self._state.Eval(context)
            yaw = s[yaw_q]
            c, sn = self._m.cos(yaw), self._m.sin(yaw)
            xd, yd = s[nq + x_v], s[nq + y_v]
            return [s[x_q], s[y_q], yaw, xd * c + yd * sn, -xd * sn + yd * c, s[nq + yaw_v]], c, sn

        def _calc_kinematics(self, context, output):
            output.SetFromVector(np.array(self._ground(context)[0]))

        def _calc(self, context, output):
            x_v, y_v = self._args[3], self._args[4]
            ground, c, sn = self._ground(context)
            a = self._acc.Eval(context)
            ax, ay = a[x_v], a[y_v]
            output.SetFromVector(np.array(ground + [ax * c + ay * sn, -ax * sn + ay * c]))

    return Impl


VehicleMotion = VehicleMotion_[None]
