"""Vertical point-contact tyre of one corner."""

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import (
    SCALARS,
    declare_cached,
    point_force,
    point_velocity,
    poses_value,
    spatial_forces_value,
    to_body,
    velocities_value,
)

from savgs_drake.params import Tyre as TyreParams


@TemplateSystem.define("Tyre_", T_list=SCALARS)
def Tyre_(T):
    class Impl(LeafSystem_[T]):
        """Linear vertical tyre spring-damper between the road and the contact point I below H.

        .. pydrake_system::

            name: Tyre
            input_ports:
            - road_height_m
            - road_height_rate_m_per_s
            - body_poses
            - body_spatial_velocities
            output_ports:
            - spatial_force
            - tyre_deflection_m
            - tyre_force_N

        The contact point I is one unloaded radius below the wheel centre H (seed Table 3.3: the tyre
        acts between the road and I). Deflection delta = z_road - z_I (compression positive); the
        vertical force k_t delta + c_t d(delta)/dt is applied at I and is never negative: the tyre lifts
        off and never pulls (seed 3.1.5). A vertical-only force at the contact point avoids the
        negative lateral stiffness of a strut-on-a-post tyre.

        ``hub_body_index`` and ``p_HubH`` (H in the hub frame, m) locate the wheel centre.
        """

        def _construct(self, params: TyreParams, hub_body_index, p_HubH, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._params = params
            self._hub = hub_body_index
            self._p_HubH = np.asarray(p_HubH, dtype=float)
            self.DeclareVectorInputPort("road_height_m", 1)
            self.DeclareVectorInputPort("road_height_rate_m_per_s", 1)
            self.DeclareAbstractInputPort("body_poses", poses_value(T))
            self.DeclareAbstractInputPort("body_spatial_velocities", velocities_value(T))
            self._cache = declare_cached(self, "kinematics", self._kinematics_calc)
            self.DeclareAbstractOutputPort(
                "spatial_force", lambda: spatial_forces_value(T), self._calc_spatial_force)
            self.DeclareVectorOutputPort("tyre_deflection_m", 1, self._calc_deflection)
            self.DeclareVectorOutputPort("tyre_force_N", 1, self._calc_force)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._params, other._hub, other._p_HubH, converter=converter)

        def _kinematics(self, context):
            return self._cache.Eval(context)

        def _kinematics_calc(self, context):
            X_WB = self.GetInputPort("body_poses").Eval(context)[int(self._hub)]
            V_WB = self.GetInputPort("body_spatial_velocities").Eval(context)[int(self._hub)]
            p_WH, v_WH = point_velocity(X_WB, V_WB, self._p_HubH)
            z_road = self.get_input_port(0).Eval(context)[0]
            zdot_road = self.get_input_port(1).Eval(context)[0]
            deflection = z_road - (p_WH[2] - self._params.radius_m)
            rate = zdot_road - v_WH[2]
            return X_WB, p_WH, deflection, rate

        def _force(self, deflection, rate):
            p = self._params
            if deflection <= 0.0:
                return T(0.0)
            f = p.stiffness_N_per_m * deflection + p.damping_Ns_per_m * rate
            return f if f > 0.0 else T(0.0)

        def _calc_deflection(self, context, output):
            output.SetAtIndex(0, self._kinematics(context)[2])

        def _calc_force(self, context, output):
            _, _, d, r = self._kinematics(context)
            output.SetAtIndex(0, self._force(d, r))

        def _calc_spatial_force(self, context, output):
            X_WB, p_WH, d, r = self._kinematics(context)
            p_WI = np.array([p_WH[0], p_WH[1], p_WH[2] - self._params.radius_m])
            p_BI = to_body(X_WB, p_WI)
            f = self._force(d, r)
            output.set_value([point_force(T, self._hub, p_BI, [T(0.0), T(0.0), f])])

    return Impl


Tyre = Tyre_[None]
