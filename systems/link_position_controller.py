"""Inner single-link position controller with dynamic saturations (the K_slp of seed Fig 4.2).

Cascade, link side, sampled with the plant (discrete, period h):

1. reference clamp: theta_ref* = clip(theta_ref, angle_min, angle_max);
2. position loop: w_ref = K_theta (theta_ref* - theta), K_theta = 2 pi f_pos, limited to
   +-(w_max - margin) and to the braking curve sqrt(2 a (theta_max - theta)) near the angle limits;
3. speed loop: PI, T_ref = K_w (w_ref - w) + integral, K_w = J 2 pi f_speed, conditional
   integration as anti-windup;
4. dynamic torque saturation: a one-step speed guard (predicts w at the next sample from the link
   inertia and the load torque estimated from the last sample) and +-T_max;
5. current: the exact inverse of the actuator model gives i_q for T_ref; i_q is then clipped to the
   peak current, to what the bus voltage allows and to the current band in which the DC-bus power
   stays inside [P_min, P_max] (quadratic in i_q, solved in closed form) both at the sampled speed
   and at the speed predicted for the end of the step (the current is held over the step).

Because the actuator has no state, the torque, current and power that the actuator produces at a
sample are exactly what the controller predicted: the limits hold at every sample, not on average.
"""

import math

import numpy as np
import pydrake.math
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, declare_cached, sclip, smax, smin, value_of
from savgs_drake.systems.pmsm_actuator import PmsmModel

from savgs_drake.params import Actuator, InnerLoop

SPEED_GUARD_FRACTION = 0.25
"""The one-step speed guard acts at w_max - SPEED_GUARD_FRACTION * margin."""


@TemplateSystem.define("LinkPositionController_", T_list=SCALARS)
def LinkPositionController_(T):
    class Impl(LeafSystem_[T]):
        """Single-link position controller producing the actuator's q-axis current command.

        .. pydrake_system::

            name: LinkPositionController
            input_ports:
            - link_angle_reference_rad
            - link_angle_rad
            - link_speed_rad_per_s
            output_ports:
            - current_command_A
            - torque_reference_Nm
            - angle_reference_clamped_rad

        Discrete state (period ``time_step_s``): [speed-loop integral (N m), previous link speed,
        previous link torque]. :meth:`set_holding_torque` preloads the integral with the trim
        holding torque so a run can start in equilibrium.
        """

        def _construct(self, inner: InnerLoop, actuator: Actuator, link_inertia_kg_m2: float,
                       time_step_s: float, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (inner, actuator, link_inertia_kg_m2, time_step_s)
            inner.validate()
            self.model = PmsmModel(actuator, T)
            self._sqrt = math.sqrt if T is float else pydrake.math.sqrt
            lim = inner.limits
            self._J = link_inertia_kg_m2
            self._h = time_step_s
            self._k_theta = 2 * math.pi * inner.position_bandwidth_hz
            self._k_w = link_inertia_kg_m2 * 2 * math.pi * inner.speed_bandwidth_hz
            self._k_i = self._k_w * 2 * math.pi * inner.speed_bandwidth_hz * inner.speed_integral_ratio
            self._theta_min = math.radians(lim.angle_min_deg)
            self._theta_max = math.radians(lim.angle_max_deg)
            self._w_ref_max = lim.link_speed_rad_per_s - inner.speed_margin_rad_per_s
            self._w_guard = lim.link_speed_rad_per_s - SPEED_GUARD_FRACTION * inner.speed_margin_rad_per_s
            self._a_brake = inner.braking_deceleration_rad_per_s2
            self._margin = inner.prediction_margin
            self._lim = lim
            self.DeclareVectorInputPort("link_angle_reference_rad", 1)
            self.DeclareVectorInputPort("link_angle_rad", 1)
            self.DeclareVectorInputPort("link_speed_rad_per_s", 1)
            self._state = self.DeclareDiscreteState(3)
            self._cached_law = declare_cached(self, "control law", self._law)
            self.DeclarePeriodicDiscreteUpdateEvent(time_step_s, 0.0, self._update)
            self.DeclareVectorOutputPort("current_command_A", 1, self._out(0))
            self.DeclareVectorOutputPort("torque_reference_Nm", 1, self._out(1))
            self.DeclareVectorOutputPort("angle_reference_clamped_rad", 1, self._out(2))

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def set_holding_torque(self, context, torque_Nm):
            """Preload the integral (and the previous torque) with the trim holding torque."""
            x = context.get_mutable_discrete_state(self._state)
            x.SetAtIndex(0, torque_Nm)
            x.SetAtIndex(2, torque_Nm)

        def _law(self, context):
            theta_ref = self.get_input_port(0).Eval(context)[0]
            theta = self.get_input_port(1).Eval(context)[0]
            w = self.get_input_port(2).Eval(context)[0]
            integral, w_prev, t_prev = context.get_discrete_state(self._state).value()
            theta_ref_c = sclip(theta_ref, self._theta_min, self._theta_max)
            w_ref = sclip(self._k_theta * (theta_ref_c - theta), -self._w_ref_max, self._w_ref_max)
            up = self._theta_max - theta
            dn = theta - self._theta_min
            w_up = self._sqrt(2 * self._a_brake * up) if up > 0 else 0.0 * up
            w_dn = -self._sqrt(2 * self._a_brake * dn) if dn > 0 else 0.0 * dn
            w_ref = sclip(w_ref, w_dn, w_up)
            e = w_ref - w
            t_pi = self._k_w * e + integral
            # One-step speed guard with the load torque seen over the last sample.
            t_load = self._J * (w - w_prev) / self._h - t_prev
            t_hi = self._J * (self._w_guard - w) / self._h - t_load
            t_lo = self._J * (-self._w_guard - w) / self._h - t_load
            t_cmd = sclip(t_pi, t_lo, t_hi) if t_lo < t_hi else t_pi
            t_cmd = sclip(t_cmd, -self._lim.torque_Nm, self._lim.torque_Nm)
            m = self.model
            drive = m.current_limits(w)
            lim = self._lim
            band = (smax(drive[0], -lim.current_A), smin(drive[1], lim.current_A))
            i = sclip(m.current_for_torque(t_cmd, w), *band)
            i = self._power_clip(i, w, band)
            # The current is held over the step while the speed moves: keep the power inside the
            # (slightly tightened) limits at the predicted end-of-step speed too.
            t_out = m.evaluate(i, w, drive).link_torque_Nm
            w_next = w + self._h * (t_out + t_load) / self._J
            i = self._power_clip(i, w_next, band, 1.0 - self._margin)
            t_out = m.evaluate(i, w, drive).link_torque_Nm
            # The power clip moves the torque towards zero only; the torque limit still holds.
            saturated = abs(value_of(t_out - t_pi)) > 1e-6
            return i, t_out, theta_ref_c, e, saturated, w

        def _power_clip(self, i, w_power, band, scale=1.0):
            """Clip ``i`` to the band where the bus power at speed ``w_power`` is inside the limits
            (times ``scale``), and to the drive's current ``band``."""
            lim = self._lim
            p_lo, p_hi = self.model.current_range_for_power(w_power, scale * lim.power_min_W,
                                                            scale * lim.power_max_W, i)
            return sclip(sclip(i, p_lo, p_hi), *band)

        def _out(self, k):
            def calc(context, output):
                output.SetAtIndex(0, self._cached_law.Eval(context)[k])
            return calc

        def _update(self, context, discrete_state):
            i, t_out, _, e, saturated, w = self._cached_law.Eval(context)
            integral = context.get_discrete_state(self._state).value()[0]
            if not saturated:
                integral = integral + self._h * self._k_i * e
            discrete_state.get_mutable_vector(self._state).SetFromVector(
                np.array([integral, w, t_out], dtype=object if T is not float else float))

    return Impl


LinkPositionController = LinkPositionController_[None]
