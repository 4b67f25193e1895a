"""FUZZY-SAVGS's controller: a Sugeno blend of skyhook and groundhook link-rate laws (issue 22).

.. pydrake_system::

    name: FuzzyLinkReference
    input_ports:
    - sprung_acceleration_m_per_s2
    - suspension_deflection_m
    output_ports:
    - link_angle_reference_rad
    - skyhook_share

Inputs as the quarter car's ports (the deflection's trim value is subtracted here). Estimates,
updated at the sample period h (forward Euler):

* body speed v_b: the sprung acceleration integrated with a leak (``body_speed_leak_hz``);
* deflection rate v_d: the deflection's derivative through a first-order low-pass
  (``rate_filter_hz``); the wheel speed is v_w = v_b + v_d (the deflection grows as the wheel
  rises towards the body; measured through the ports).

Memberships of "small": mu_b = exp(-(v_b / s_b)^2 / 2), mu_w = exp(-(v_w / s_w)^2 / 2) (squares:
smooth through the trim, so the loop linearises); "large" is 1 - mu. The four rules' weights are
the products of the memberships (they sum to one) and their consequents the skyhook share beta of
the blend (``rules``), so

    beta = sum_i w_i beta_i,    link rate = beta g_sky v_b - (1 - beta) g_gh v_w.

Signs, ours: a larger link angle retracts the equivalent actuator (z_lin rate = -alpha x link
rate), so the skyhook law raises the angle while the body rises (the actuator pulls it down) and
the groundhook law lowers it while the wheel rises (the actuator pushes it down). The link rate
is integrated into the reference with a washout back to the trim angle and clamped to the inner
loop's range. Output ``skyhook_share``: beta. Discrete, double and AutoDiffXd.
"""

import math

import numpy as np
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, sclip

from savgs_drake.params import FuzzyBlend


@TemplateSystem.define("FuzzyLinkReference_", T_list=SCALARS)
def FuzzyLinkReference_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, blend: FuzzyBlend, *, time_step_s: float, trim_deflection_m: float,
                       trim_angle_rad: float, angle_min_rad: float, angle_max_rad: float,
                       converter=None):
            LeafSystem_[T].__init__(self, converter)
            blend.validate()
            if not (math.isfinite(time_step_s) and time_step_s > 0):
                raise ValueError(f"time_step_s = {time_step_s!r} is outside the allowed range (0, inf)")
            if not angle_min_rad <= trim_angle_rad <= angle_max_rad:
                raise ValueError(f"trim_angle_rad = {trim_angle_rad!r} is outside [angle_min_rad, "
                                 f"angle_max_rad] = [{angle_min_rad!r}, {angle_max_rad!r}]")
            # Forward Euler at the step: each first-order filter must stay well inside h w < 2.
            for key, hz in (("rate_filter_hz", blend.rate_filter_hz),
                            ("body_speed_leak_hz", blend.body_speed_leak_hz)):
                if 2 * math.pi * hz * time_step_s >= 1.0:
                    raise ValueError(f"{key} = {hz!r} is too high for time_step_s = {time_step_s!r}: "
                                     f"allowed below {1.0 / (2 * math.pi * time_step_s):.4g} Hz")
            self._args = (blend, float(time_step_s), float(trim_deflection_m), float(trim_angle_rad),
                          float(angle_min_rad), float(angle_max_rad))
            self._h = float(time_step_s)
            self._leak = 2 * math.pi * blend.body_speed_leak_hz
            self._wf = 2 * math.pi * blend.rate_filter_hz
            self._washout = 2 * math.pi * blend.link_washout_hz
            r = blend.rules
            self._rules = (r.body_small_wheel_small, r.body_large_wheel_small,
                           r.body_small_wheel_large, r.body_large_wheel_large)
            self._inputs = [self.DeclareVectorInputPort(name, 1) for name in
                            ("sprung_acceleration_m_per_s2", "suspension_deflection_m")]
            # State: body speed, filtered deflection (deviation), link-angle reference.
            self.DeclareDiscreteState(BasicVector_[T](np.array([0.0, 0.0, trim_angle_rad])))
            self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._update)
            self.DeclareVectorOutputPort("link_angle_reference_rad", 1, self._calc_reference,
                                         {self.xd_ticket()})
            self.DeclareVectorOutputPort("skyhook_share", 1, self._calc_share,
                                         {self.xd_ticket(), self.all_input_ports_ticket()})

        def _construct_copy(self, other, converter=None):
            b, h, d0, theta0, lo, hi = other._args
            Impl._construct(self, b, time_step_s=h, trim_deflection_m=d0, trim_angle_rad=theta0,
                            angle_min_rad=lo, angle_max_rad=hi, converter=converter)

        def _speeds(self, context):
            """(v_b, v_w, deflection deviation) from the state and the inputs."""
            s = context.get_discrete_state_vector().CopyToVector()
            d = self._inputs[1].Eval(context)[0] - self._args[2]
            rate = self._wf * (d - s[1])
            return s[0], s[0] + rate, d

        def share(self, v_b, v_w):
            """beta, the rules' weighted skyhook share."""
            blend = self._args[0]
            mb = np.exp(-0.5 * (v_b / blend.body_speed_scale_m_per_s) ** 2)  # float or AutoDiffXd
            mw = np.exp(-0.5 * (v_w / blend.wheel_speed_scale_m_per_s) ** 2)
            ss, ls, sl, ll = self._rules
            return mb * mw * ss + (1 - mb) * mw * ls + mb * (1 - mw) * sl + (1 - mb) * (1 - mw) * ll

        def _update(self, context, discrete_state):
            s = context.get_discrete_state_vector().CopyToVector()
            a = self._inputs[0].Eval(context)[0]
            v_b, v_w, d = self._speeds(context)
            blend, h = self._args[0], self._h
            beta = self.share(v_b, v_w)
            rate = (beta * blend.skyhook_gain_rad_per_m * v_b
                    - (1 - beta) * blend.groundhook_gain_rad_per_m * v_w)
            theta = s[2] + h * (rate - self._washout * (s[2] - self._args[3]))
            new = [s[0] + h * (a - self._leak * s[0]), s[1] + h * self._wf * (d - s[1]),
                   sclip(theta, self._args[4], self._args[5])]
            discrete_state.get_mutable_vector().SetFromVector(np.array(new))

        def _calc_reference(self, context, output):
            output.SetFromVector(context.get_discrete_state_vector().CopyToVector()[2:])

        def _calc_share(self, context, output):
            v_b, v_w, _ = self._speeds(context)
            output.SetFromVector(np.array([self.share(v_b, v_w)]))

    return Impl


FuzzyLinkReference = FuzzyLinkReference_[None]
