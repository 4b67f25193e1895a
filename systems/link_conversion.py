"""The alpha / beta conversion between the equivalent linear actuators and the single links (seed 6.3).

.. pydrake_system::

    name: LinkConversion
    input_ports:
    - z_lin_rate_m_per_s
    - link_angle_rad
    output_ports:
    - link_rate_rad_per_s
    - z_lin_m

One entry per corner on every port. The equivalent models (QECL, FECL) act through z_lin, the
equivalent actuator's extension; the car has link angles. From the Drake kinematics (each corner's
``alpha_table`` and ``beta_table`` of :func:`savgs_drake.analysis.kinematics.equivalent_properties`,
linearly interpolated):

* ``link_rate_rad_per_s`` = -z_lin rate / alpha(theta): the link rate that gives the commanded
  z_lin rate at the present angle (seed Fig 6.9's alpha^-1);
* ``z_lin_m`` = -(beta(theta) - beta(theta_trim)): the actuator displacement from the trim, what
  the FECL's z_lin states hold.

The minus sign is the thesis's (eq. 3.2: alpha = -(1/R_SD) dl_SD/dtheta): a larger link angle moves
F away from E, stretching the spring at a fixed suspension pose, which is the equivalent actuator
*retracting*. Measured on the Drake car: its response to a link rate is that of the FECL to
-alpha x link rate (test).

Safe where alpha vanishes (0 and 180 deg, the ends of the hump): the divisor never drops below
``alpha_floor_fraction`` x the corner's peak alpha, so the rate stays finite and of the right sign;
and at the angle limits (0..160 deg from chapter 5 on, seed 6.3) a rate that would drive the link
further out is zero. The inner loop enforces the limits again (clamped reference, braking curve).
Double and AutoDiffXd.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, value_of

ALPHA_FLOOR_FRACTION = 0.1
"""Smallest divisor, as a fraction of the corner's peak alpha (ours: near the hump's ends the
exact inverse would ask for unbounded link rates)."""


@dc.dataclass(frozen=True)
class ConversionTable:
    """One corner's alpha(theta) (m/rad) and beta(theta) (m) on a uniform angle grid (rad)."""

    angle_rad: tuple
    alpha_m_per_rad: tuple
    beta_m: tuple
    trim_angle_rad: float

    @staticmethod
    def from_equivalent(eq, trim_angle_deg: float = 90.0):
        """From :class:`savgs_drake.analysis.kinematics.EquivalentProperties` tables."""
        a, b = eq.alpha_table, eq.beta_table
        angles = np.radians(a["angle_deg"])
        if not np.allclose(np.diff(angles), angles[1] - angles[0]):
            raise ValueError("the alpha table must be on a uniform angle grid")
        return ConversionTable(tuple(angles), tuple(a["alpha_m_per_rad"]), tuple(b["beta_m"]),
                               math.radians(trim_angle_deg))


def _interp(table_x, table_y, x):
    """Linear interpolation (clamped) that keeps AutoDiffXd derivatives."""
    x0, dx = table_x[0], table_x[1] - table_x[0]
    last = len(table_x) - 2
    k = math.floor((value_of(x) - x0) / dx)
    k = 0 if k < 0 else (last if k > last else k)
    t = (x - table_x[k]) / dx
    return table_y[k] + (table_y[k + 1] - table_y[k]) * t


@TemplateSystem.define("LinkConversion_", T_list=SCALARS)
def LinkConversion_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, tables, angle_min_rad: float, angle_max_rad: float,
                       alpha_floor_fraction: float = ALPHA_FLOOR_FRACTION, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._args = (tuple(tables), float(angle_min_rad), float(angle_max_rad),
                          float(alpha_floor_fraction))
            self.tables = self._args[0]
            if not 0.0 < alpha_floor_fraction < 1.0:
                raise ValueError(f"alpha_floor_fraction = {alpha_floor_fraction!r} is outside the "
                                 "allowed range (0, 1)")
            self._floor = [alpha_floor_fraction * max(t.alpha_m_per_rad) for t in self.tables]
            self._beta0 = [float(np.interp(t.trim_angle_rad, t.angle_rad, t.beta_m))
                           for t in self.tables]
            n = len(self.tables)
            self.DeclareVectorInputPort("z_lin_rate_m_per_s", n)
            self.DeclareVectorInputPort("link_angle_rad", n)
            self.DeclareVectorOutputPort("link_rate_rad_per_s", n, self._calc_rate)
            self.DeclareVectorOutputPort("z_lin_m", n, self._calc_z_lin)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, *other._args, converter=converter)

        def _calc_rate(self, context, output):
            zd = self.get_input_port(0).Eval(context).tolist()
            theta = self.get_input_port(1).Eval(context).tolist()
            _, lo, hi, _ = self._args
            out = []
            for k, tab in enumerate(self.tables):
                alpha = _interp(tab.angle_rad, tab.alpha_m_per_rad, theta[k])
                if alpha < self._floor[k]:
                    alpha = 0.0 * alpha + self._floor[k]
                rate = -zd[k] / alpha
                if (theta[k] >= hi and rate > 0) or (theta[k] <= lo and rate < 0):  # outward
                    rate = 0.0 * rate
                out.append(rate)
            output.SetFromVector(np.array(out))

        def _calc_z_lin(self, context, output):
            theta = self.get_input_port(1).Eval(context).tolist()
            output.SetFromVector(np.array([self._beta0[k] - _interp(t.angle_rad, t.beta_m, theta[k])
                                           for k, t in enumerate(self.tables)]))

    return Impl


LinkConversion = LinkConversion_[None]
