"""Suspension deflection sensor: vertical distance from the sprung reference point to H."""

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import (
    SCALARS,
    declare_cached,
    point_velocity,
    poses_value,
    velocities_value,
)


@TemplateSystem.define("SuspensionSensor_", T_list=SCALARS)
def SuspensionSensor_(T):
    class Impl(LeafSystem_[T]):
        """Suspension deflection as the thesis defines it (seed 4.2): the vertical component of the
        distance between the centres of the sprung and unsprung masses.

        .. pydrake_system::

            name: SuspensionSensor
            input_ports:
            - body_poses
            - body_spatial_velocities
            output_ports:
            - suspension_deflection_m
            - suspension_deflection_rate_m_per_s

        ``suspension_deflection_m`` = z_S - z_H (m), positive when the body is above the wheel centre;
        it decreases in bump (compression). S is ``p_ChassisS`` on the chassis, H is ``p_HubH`` on
        the hub.
        """

        def _construct(self, chassis_index, p_ChassisS, hub_index, p_HubH, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (chassis_index, np.asarray(p_ChassisS, float), hub_index,
                          np.asarray(p_HubH, float))
            self.DeclareAbstractInputPort("body_poses", poses_value(T))
            self.DeclareAbstractInputPort("body_spatial_velocities", velocities_value(T))
            self._cache = declare_cached(self, "kinematics", self._points_calc)
            self.DeclareVectorOutputPort("suspension_deflection_m", 1, self._calc_deflection)
            self.DeclareVectorOutputPort(
                "suspension_deflection_rate_m_per_s", 1, self._calc_rate)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def _points(self, context):
            return self._cache.Eval(context)

        def _points_calc(self, context):
            chassis, p_CS, hub, p_HH = self._args
            poses = self.get_input_port(0).Eval(context)
            vels = self.get_input_port(1).Eval(context)
            p_WS, v_WS = point_velocity(poses[int(chassis)], vels[int(chassis)], p_CS)
            p_WH, v_WH = point_velocity(poses[int(hub)], vels[int(hub)], p_HH)
            return p_WS[2] - p_WH[2], v_WS[2] - v_WH[2]

        def _calc_deflection(self, context, output):
            output.SetAtIndex(0, self._points(context)[0])

        def _calc_rate(self, context, output):
            output.SetAtIndex(0, self._points(context)[1])

    return Impl


SuspensionSensor = SuspensionSensor_[None]
