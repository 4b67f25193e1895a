"""SAVGS actuator: PMSM (Kollmorgen AKM33H) + 40:1 epicyclic gearbox + converters, seed Table 3.6.

Loss model (the thesis lists the loss terms, Table 5.5, but not their equations; these are ours,
written from the Table 3.6 parameters). Motor-side speed w_m = N w_l, electrical w_e = p w_m:

* drive: field-oriented control with i_d = 0 and an ideal inner current loop, so the input is the
  commanded q-axis current (A). The drive limits it to the peak current and to what the DC bus can
  impose: |v| = |(R i_q + w_e psi, -w_e L i_q)| <= V_dc / sqrt(3) (space-vector modulation);
* electromagnetic torque T_em = 3/2 p psi i_q (amplitude-invariant dq, psi = magnet flux linkage);
* copper loss P_cu = 3/2 R i_q^2 (R = dq resistance);
* core loss: the 250 Ohm core resistance sits across the back-EMF w_e psi, which the shaft drives:
  a drag T_core = c_core w_m with c_core = 3/2 p^2 psi^2 / R_c, P_core = c_core w_m^2;
* stray loss: the stray-loss coefficient k_st (Vs/rad) read as a current-proportional torque loss
  opposing motion, T_stray = 3/2 p k_st |i_q| tanh(w_m / w_s), P_stray = T_stray w_m >= 0;
* mechanical loss: static friction T_s tanh(w_m / w_s) plus winding damping b_w w_m
  (w_s = 1 rad/s smooths the Coulomb friction, so the model stays differentiable);
* gearbox: efficiency eta in both power directions: T_l = eta N T_m when the motor drives the link
  (T_m w_m >= 0, standstill included), T_l = N T_m / eta when the link drives the motor;
* converters: DC-AC and DC-DC efficiencies in both directions: P_bus = P_ac / (eta_ac eta_dc) when
  drawing, P_ac eta_ac eta_dc when regenerating; P_ac = 3/2 (v_d i_d + v_q i_q) = P_cu + T_em w_m.

Energy balances by construction at every instant: P_bus = T_l w_l + P_cu + P_core + P_stray
+ P_mech + P_gear + P_conv. Rotor and gearbox inertia are in the link's reflected 0.16 kg m^2 (Table
3.6), so the actuator has no state of its own.

:class:`PmsmModel` holds the equations (float or AutoDiffXd); the inner
controller and the monitor use it too. :class:`PmsmActuator` is the Drake System. (Traced into a Drake
``SymbolicVectorSystem`` the equations took about 30 us per evaluation, slower than this Python
System, so that form was dropped.)
"""

import math
import typing

import pydrake.math
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, declare_cached, sabs, smax, smin

from savgs_drake.params import Actuator

FRICTION_SMOOTHING_RAD_PER_S = 1.0
LOSS_NAMES = ("copper", "core", "stray", "mechanical", "gearbox", "converters")


def _drives(torque, speed) -> bool:
    """Whether the motor drives the link (torque and speed of one sign, standstill included): by
    the signs, not the product, whose underflow at a subnormal speed would flip the answer between
    the forward model and its inverse."""
    return torque == 0 or speed == 0 or (torque > 0) == (speed > 0)


class OperatingPoint(typing.NamedTuple):
    """Everything the actuator model computes for one (current command, link speed)."""

    current_A: object
    voltage_V: object
    link_torque_Nm: object
    motor_torque_Nm: object
    electrical_power_W: object
    losses_W: tuple  # in LOSS_NAMES order

    @property
    def loss_power_W(self):
        return sum(self.losses_W)


class PmsmModel:
    """The actuator equations of the module docstring, for float or AutoDiffXd scalars."""

    def __init__(self, params: Actuator, T=float):
        self.p = a = params.validate()
        # Plain math for doubles (fast), Drake's overloads for AutoDiffXd.
        lib = math if T is float else pydrake.math
        self._sqrt, self._tanh = lib.sqrt, lib.tanh
        self.kt = 1.5 * a.pole_pairs * a.magnet_flux_Vs_per_rad      # N m / A
        self.k_stray = 1.5 * a.pole_pairs * a.stray_loss_Vs_per_rad  # N m / A
        self.c_core = 1.5 * a.pole_pairs**2 * a.magnet_flux_Vs_per_rad**2 / a.core_resistance_ohm
        self.v_max = a.dc_voltage_V / math.sqrt(3.0)
        self.eta_conv = a.dcac_efficiency * a.dcdc_efficiency
        # The parameters the per-step equations read, as plain attributes (and the constant
        # factors their products start with, which leaves every result bit for bit the same).
        self._R, self._L, self._psi = a.resistance_ohm, a.inductance_H, a.magnet_flux_Vs_per_rad
        self._N, self._eta = a.gear_ratio, a.gear_efficiency
        self._eta_N = a.gear_efficiency * a.gear_ratio
        self._p_N = a.pole_pairs * a.gear_ratio            # w_e = p N w_l
        self._friction, self._damping = a.static_friction_Nm, a.winding_damping_Nms_per_rad
        self._peak = a.current_peak_A

    # -- helpers -----------------------------------------------------------------------------
    def _spin(self, w_m):
        return self._tanh(w_m / FRICTION_SMOOTHING_RAD_PER_S)

    def _shaft_losses(self, i_q, w_m):
        """Core, stray and mechanical drag torques on the motor shaft (signed, oppose w_m)."""
        s = self._spin(w_m)
        return (self.c_core * w_m, self.k_stray * sabs(i_q) * s,
                self._friction * s + self._damping * w_m)

    def voltage(self, i_q, w_l):
        w_e = self._p_N * w_l
        v_q = self._R * i_q + w_e * self._psi
        v_d = -w_e * self._L * i_q
        return self._sqrt(v_q * v_q + v_d * v_d)

    def current_limits(self, w_l):
        """(i_min, i_max): peak current and the bus voltage limit at link speed ``w_l``."""
        w_e = self._p_N * w_l
        R, L, psi = self._R, self._L, self._psi
        # |v|^2 = (R^2 + (w_e L)^2) i^2 + 2 R w_e psi i + (w_e psi)^2 <= v_max^2
        qa = R * R + (w_e * L) ** 2
        qb = 2 * R * w_e * psi
        qc = (w_e * psi) ** 2 - self.v_max**2
        disc = qb * qb - 4 * qa * qc
        if disc <= 0:  # the back-EMF alone exceeds the bus: no current can be driven
            return 0.0 * w_l, 0.0 * w_l
        root = self._sqrt(disc)
        lo, hi = (-qb - root) / (2 * qa), (-qb + root) / (2 * qa)
        return smax(lo, -self._peak), smin(hi, self._peak)

    def _torques(self, i_q, w_m):
        """Shaft loss torques, motor torque and link torque for current ``i_q`` (inside the
        limits) at motor speed ``w_m``."""
        t_core, t_stray, t_mech = self._shaft_losses(i_q, w_m)
        t_m = self.kt * i_q - t_core - t_stray - t_mech
        if _drives(t_m, w_m):
            t_l = self._eta_N * t_m
        else:
            t_l = self._N * t_m / self._eta
        return t_core, t_stray, t_mech, t_m, t_l

    def link_torque(self, i_q, w_l):
        """Link torque for a current ``i_q`` already inside the drive's limits (the torque part of
        :meth:`evaluate` alone)."""
        return self._torques(i_q, self._N * w_l)[4]

    # -- forward model -----------------------------------------------------------------------
    def evaluate(self, i_command, w_l, current_limits=None) -> OperatingPoint:
        """The operating point for a current command at link speed ``w_l``; ``current_limits``
        may pass :meth:`current_limits` of ``w_l`` when the caller already has it."""
        lo, hi = current_limits if current_limits is not None else self.current_limits(w_l)
        i_q = smin(smax(i_command, lo), hi)
        w_m = self._N * w_l
        t_em = self.kt * i_q
        t_core, t_stray, t_mech, t_m, t_l = self._torques(i_q, w_m)
        p_cu = 1.5 * self._R * i_q * i_q
        p_ac = p_cu + t_em * w_m
        p_bus = p_ac / self.eta_conv if p_ac >= 0 else p_ac * self.eta_conv
        losses = (p_cu, t_core * w_m, t_stray * w_m, t_mech * w_m, t_m * w_m - t_l * w_l,
                  p_bus - p_ac)
        return OperatingPoint(i_q, self.voltage(i_q, w_l), t_l, t_m, p_bus, losses)

    # -- inverse maps used by the inner controller -----------------------------------------
    def current_for_torque(self, t_l, w_l):
        """The q-axis current that gives link torque ``t_l`` at link speed ``w_l`` (exact inverse of
        :meth:`evaluate` inside the current limits)."""
        w_m = self._N * w_l
        if _drives(t_l, w_m):
            t_m = t_l / self._eta_N
        else:
            t_m = t_l * self._eta / self._N
        s = self._spin(w_m)
        rhs = t_m + self.c_core * w_m + self._friction * s + self._damping * w_m
        # kt i - k_stray |i| s = rhs
        if rhs >= 0:
            return rhs / (self.kt - self.k_stray * s)
        return rhs / (self.kt + self.k_stray * s)

    def current_range_for_power(self, w_l, p_min, p_max, i_wanted):
        """The current interval, containing or nearest ``i_wanted``, in which the bus power stays in
        [p_min, p_max] at link speed ``w_l``: P_ac = 3/2 R i^2 + 3/2 w_e psi i is quadratic in i."""
        w_e = self._p_N * w_l
        qa = 1.5 * self._R
        qb = 1.5 * w_e * self._psi
        # P_ac <= p_max * eta: always two real roots (p_max > 0).
        qc = -p_max * self.eta_conv
        root = self._sqrt(qb * qb - 4 * qa * qc)
        lo, hi = (-qb - root) / (2 * qa), (-qb + root) / (2 * qa)
        # P_ac >= p_min / eta (p_min < 0): forbidden band (s1, s2) when the discriminant is > 0.
        qc = -p_min / self.eta_conv
        disc = qb * qb - 4 * qa * qc
        if disc > 0:
            r = self._sqrt(disc)
            s1, s2 = (-qb - r) / (2 * qa), (-qb + r) / (2 * qa)
            if s1 < i_wanted < s2:
                # Too much regeneration: back off to the band edge nearer zero current.
                edge = s2 if sabs(s2) < sabs(s1) else s1
                return edge, edge
            if i_wanted <= s1:
                hi = smin(hi, s1)
            else:
                lo = smax(lo, s2)
        return lo, hi


@TemplateSystem.define("PmsmActuator_", T_list=SCALARS)
def PmsmActuator_(T):
    class Impl(LeafSystem_[T]):
        """PMSM + gearbox + converters of one corner, from commanded q-axis current.

        .. pydrake_system::

            name: PmsmActuator
            input_ports:
            - current_command_A
            - link_speed_rad_per_s
            output_ports:
            - link_torque_Nm
            - q_current_A
            - phase_current_A
            - voltage_V
            - electrical_power_W
            - mechanical_power_W
            - losses_W

        ``electrical_power_W`` is drawn from the DC bus (negative when regenerating);
        ``mechanical_power_W`` = link torque x link speed; ``losses_W`` holds the six loss powers
        in ``LOSS_NAMES`` order. ``q_current_A`` is the q-axis current the drive delivers (after
        its current and voltage limits), ``phase_current_A`` the phase current amplitude
        (i_d = 0). All values are instantaneous at the sample; the current is held over the plant
        step. The operating point is computed once per input change and shared by the outputs.
        """

        def _construct(self, params: Actuator, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._params = params
            self.model = PmsmModel(params, T)
            self.DeclareVectorInputPort("current_command_A", 1)
            self.DeclareVectorInputPort("link_speed_rad_per_s", 1)
            self._point = declare_cached(self, "operating point", self._calc_point)
            for name, fn in (("link_torque_Nm", lambda op, w: op.link_torque_Nm),
                             ("q_current_A", lambda op, w: op.current_A),
                             ("phase_current_A", lambda op, w: sabs(op.current_A)),
                             ("voltage_V", lambda op, w: op.voltage_V),
                             ("electrical_power_W", lambda op, w: op.electrical_power_W),
                             ("mechanical_power_W", lambda op, w: op.link_torque_Nm * w)):
                self.DeclareVectorOutputPort(name, 1, self._scalar_output(fn))
            self.DeclareVectorOutputPort("losses_W", len(LOSS_NAMES), self._calc_losses)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._params, converter=converter)

        def _calc_point(self, context):
            w = self.get_input_port(1).Eval(context)[0]
            return self.model.evaluate(self.get_input_port(0).Eval(context)[0], w), w

        def _scalar_output(self, fn):
            def calc(context, output):
                output.SetAtIndex(0, fn(*self._point.Eval(context)))
            return calc

        def _calc_losses(self, context, output):
            for k, value in enumerate(self._point.Eval(context)[0].losses_W):
                output.SetAtIndex(k, value)

    return Impl


PmsmActuator = PmsmActuator_[None]
