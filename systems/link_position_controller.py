"""Inner single-link position controller with dynamic saturations (the K_slp of seed Fig 4.2).

Cascade, link side, sampled with the plant (discrete, period h):

1. reference clamp: theta_ref* = clip(theta_ref, angle_min + g, angle_max - g), g the angle guard
   (0.1 deg: the holding error under road loads stays inside the limits);
2. position loop: w_ref = K_theta (theta_ref* - theta), K_theta = 2 pi f_pos, limited to
   +-(w_max - margin) and to the braking curve sqrt(2 a (angle_max - g - theta)) near the angle
   limits;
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

import pydrake.math
from savgs_drake.systems._scalar import sclip, smax, smin, value_of
from savgs_drake.systems.pmsm_actuator import PmsmModel

from savgs_drake.params import Actuator, InnerLoop

SPEED_GUARD_FRACTION = 0.25
"""The one-step speed guard acts at w_max - SPEED_GUARD_FRACTION * margin."""


class InnerLoopLaw:
    """The cascade of the module docstring for one link, on float or AutoDiffXd scalars: what
    :class:`savgs_drake.systems.link_drives.LinkDrives_` evaluates per corner at each sample."""

    def __init__(self, inner: InnerLoop, actuator: Actuator, link_inertia_kg_m2: float,
                 time_step_s: float, T=float):
        inner.validate()
        self.model = PmsmModel(actuator, T)
        self._sqrt = math.sqrt if T is float else pydrake.math.sqrt
        lim = inner.limits
        self._J = link_inertia_kg_m2
        self._h = time_step_s
        self._k_theta = 2 * math.pi * inner.position_bandwidth_hz
        self._k_w = link_inertia_kg_m2 * 2 * math.pi * inner.speed_bandwidth_hz
        self._k_i = self._k_w * 2 * math.pi * inner.speed_bandwidth_hz * inner.speed_integral_ratio
        self._theta_min, self._theta_max = map(math.radians, inner.reference_range_deg())
        self._w_ref_max = lim.link_speed_rad_per_s - inner.speed_margin_rad_per_s
        self._w_guard = lim.link_speed_rad_per_s - SPEED_GUARD_FRACTION * inner.speed_margin_rad_per_s
        self._a_brake = inner.braking_deceleration_rad_per_s2
        self._margin = inner.prediction_margin
        self._lim = lim

    def command(self, theta_ref, theta, w, state):
        """The sample's output for reference ``theta_ref``, angle ``theta``, speed ``w`` and the
        discrete ``state`` [integral, previous speed, previous torque]. Returns
        ``(operating_point, torque_reference, clamped_reference, speed_error, saturated)``:
        the actuator's :class:`OperatingPoint` for the current commanded (``current_A``)."""
        integral, w_prev, t_prev = state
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
        t_out = m.link_torque(i, w)
        w_next = w + self._h * (t_out + t_load) / self._J
        i = self._power_clip(i, w_next, band, 1.0 - self._margin)
        op = m.evaluate(i, w, drive)
        # The power clip moves the torque towards zero only; the torque limit still holds.
        saturated = abs(value_of(op.link_torque_Nm - t_pi)) > 1e-6
        return op, t_cmd, theta_ref_c, e, saturated

    def next_state(self, state, op, w, e, saturated):
        """The discrete state after the sample: integral (conditional integration), speed and
        torque."""
        integral = state[0] if saturated else state[0] + self._h * self._k_i * e
        return integral, w, op.link_torque_Nm

    def _power_clip(self, i, w_power, band, scale=1.0):
        """Clip ``i`` to the band where the bus power at speed ``w_power`` is inside the limits
        (times ``scale``), and to the drive's current ``band``."""
        lim = self._lim
        p_lo, p_hi = self.model.current_range_for_power(w_power, scale * lim.power_min_W,
                                                        scale * lim.power_max_W, i)
        return sclip(sclip(i, p_lo, p_hi), *band)
