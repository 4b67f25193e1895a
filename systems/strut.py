"""The SAVGS strut: spring and damper between E (lower wishbone) and F (single-link tip)."""

import numpy as np
from pydrake.math import tanh
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import (
    SCALARS,
    declare_cached,
    point_force,
    point_velocity,
    poses_value,
    spatial_forces_value,
    velocities_value,
)

from savgs_drake.params import Damper

DAMPER_MODELS = ("linear", "nonlinear")


def damper_force(T, params: Damper, rate, model: str):
    """Damper force along the strut (positive pushes E and F apart) for extension rate ``rate``.

    ``linear``: -c v. ``nonlinear``: the digressive curve of :class:`savgs_drake.params.Damper`,
    -c0 ((1 - r) v_k tanh(v / v_k) + r v) with c0 = c / 0.41. ``rate`` may be a numpy array
    (double) for curve studies.
    """
    if model == "linear":
        return -params.linear_Ns_per_m * rate
    vk = params.knee_speed_m_per_s
    r = params.high_speed_slope_ratio
    c0 = params.c0_Ns_per_m
    if isinstance(rate, np.ndarray):
        return -c0 * ((1 - r) * vk * np.tanh(rate / vk) + r * rate)
    return -c0 * ((1 - r) * vk * tanh(rate / vk) + r * rate)


@TemplateSystem.define("Strut_", T_list=SCALARS)
def Strut_(T):
    class Impl(LeafSystem_[T]):
        """Linear spring in parallel with a damper, acting along the line E-F (seed Table 3.3).

        .. pydrake_system::

            name: Strut
            input_ports:
            - body_poses
            - body_spatial_velocities
            output_ports:
            - spatial_force
            - strut_length_m
            - strut_rate_m_per_s
            - strut_force_N
            - damper_force_N

        ``strut_force_N`` is the total force, compression positive (pushes E and F apart):
        k_s (free_length - l) plus ``damper_force_N``, the damper's part (``damper_model``
        ``linear`` or ``nonlinear``; it opposes ``strut_rate_m_per_s``, the extension rate).
        E is fixed to ``lower_body`` at ``p_LE`` and F to ``upper_body`` at ``p_UF`` (body frames, m).
        """

        def _construct(self, stiffness, free_length, damper: Damper, damper_model,
                       lower_body, p_LE, upper_body, p_UF, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if damper_model not in DAMPER_MODELS:
                raise ValueError(f"damper_model = {damper_model!r} is not one of {DAMPER_MODELS}")
            self._args = (stiffness, free_length, damper, damper_model,
                          lower_body, np.asarray(p_LE, float), upper_body, np.asarray(p_UF, float))
            self.DeclareAbstractInputPort("body_poses", poses_value(T))
            self.DeclareAbstractInputPort("body_spatial_velocities", velocities_value(T))
            self._cache = declare_cached(self, "kinematics", self._kinematics_calc)
            self.DeclareAbstractOutputPort(
                "spatial_force", lambda: spatial_forces_value(T), self._calc_spatial_force)
            self.DeclareVectorOutputPort("strut_length_m", 1, self._calc_length)
            self.DeclareVectorOutputPort("strut_rate_m_per_s", 1, self._calc_rate)
            self.DeclareVectorOutputPort("strut_force_N", 1, self._calc_force)
            self.DeclareVectorOutputPort("damper_force_N", 1, self._calc_damper_force)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def _kinematics(self, context):
            return self._cache.Eval(context)

        def _kinematics_calc(self, context):
            _, _, _, _, lower, p_LE, upper, p_UF = self._args
            poses = self.get_input_port(0).Eval(context)
            vels = self.get_input_port(1).Eval(context)
            p_WE, v_WE = point_velocity(poses[int(lower)], vels[int(lower)], p_LE)
            p_WF, v_WF = point_velocity(poses[int(upper)], vels[int(upper)], p_UF)
            d = p_WF - p_WE
            length = np.sqrt(d.dot(d))
            u = d / length
            rate = u.dot(v_WF - v_WE)
            return p_WE, p_WF, u, length, rate

        def _total_force(self, length, rate):
            k, l0, damper, model = self._args[:4]
            return k * (l0 - length) + damper_force(T, damper, rate, model)

        def _calc_length(self, context, output):
            output.SetAtIndex(0, self._kinematics(context)[3])

        def _calc_rate(self, context, output):
            output.SetAtIndex(0, self._kinematics(context)[4])

        def _calc_force(self, context, output):
            *_, length, rate = self._kinematics(context)
            output.SetAtIndex(0, self._total_force(length, rate))

        def _calc_damper_force(self, context, output):
            _, _, damper, model = self._args[:4]
            output.SetAtIndex(0, damper_force(T, damper, self._kinematics(context)[4], model))

        def _calc_spatial_force(self, context, output):
            _, _, u, length, rate = self._kinematics(context)
            _, _, _, _, lower, p_LE, upper, p_UF = self._args
            f = self._total_force(length, rate)
            output.set_value([point_force(T, upper, p_UF, f * u),
                              point_force(T, lower, p_LE, -f * u)])

    return Impl


Strut = Strut_[None]
