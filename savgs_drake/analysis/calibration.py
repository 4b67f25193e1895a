"""Calibrate our (unpublished) hardpoints to the thesis's equivalent properties at the 90 deg trim.

The thesis gives no suspension coordinates, only the equivalent properties of seed 6.1.2 (alpha
peaks 25 / 18.5 mm/rad, k_eq 35409 / 58963 N/m, c_eq 1492.5 / 2027.4 Ns/m). The wishbones A-B, C-D
and the wheel centre H are a plausible GT double wishbone; two coordinates are then solved for:

* the position of the strut's bottom eye E along the lower wishbone A-B sets the installation ratio
  R_SD and with it alpha = r_SL / R_SD at 90 deg;
* the lateral position of the link pivot G sets the strut inclination and with it dR_SD/dz_H, hence
  the geometric stiffness term of k_eq.

c_eq cannot then be met with the published damper coefficient (planar geometry with R_SD fixed by
alpha gives c_s R^2 ~ 75-80 % above the thesis's c_eq), so the damper coefficient is calibrated as an
effective coefficient c_eff = c_eq / R_SD^2; the Table 3.5 value is kept for reference only, in
:data:`savgs_drake.thesis.TABLE_3_5_DAMPER_NS_PER_M`.
"""

import copy
import dataclasses as dc

import numpy as np
from scipy.optimize import least_squares

from savgs_drake import thesis
from savgs_drake.analysis.kinematics import equivalent_properties
from savgs_drake.params import Corner
from savgs_drake.systems.corner_plant import make_corner_plant


@dc.dataclass
class CalibrationResult:
    params: Corner
    alpha_m_per_rad: float
    k_eq_N_per_m: float
    c_eq_Ns_per_m: float
    installation_ratio: float
    cost: float


def _with(params: Corner, e_fraction: float, g_y: float, digits: int = 15) -> Corner:
    p = copy.deepcopy(params)
    hp = p.hardpoints_m
    A, B = np.array(hp.A), np.array(hp.B)
    hp.E = [round(float(v), digits) for v in A + e_fraction * (B - A)]
    hp.G = [round(float(g_y), digits), hp.G[1]]
    return p


def calibrate(params: Corner, *, x0=(0.7, -0.30)) -> CalibrationResult:
    """Solve E (fraction along A-B) and G_y so alpha and k_eq at 90 deg hit the thesis values,
    then set the effective damper coefficient from c_eq."""
    target = thesis.EQUIVALENT_PROPERTIES[params.name]

    def residual(x):
        _, h = make_corner_plant(_with(params, *x))
        e = equivalent_properties(h, 90.0, table_step_deg=90.0)
        return [e.alpha_m_per_rad / target["alpha_m_per_rad"] - 1.0,
                e.k_eq_N_per_m / target["k_eq_N_per_m"] - 1.0]

    sol = least_squares(residual, x0, bounds=([0.2, -0.6], [0.95, -0.05]), x_scale=[0.1, 0.1], diff_step=1e-6)
    p = _with(params, *sol.x, digits=6)  # millimetre-and-better precision, as the YAML holds
    _, h = make_corner_plant(p)
    e = equivalent_properties(h, 90.0, table_step_deg=90.0)
    p.damper.linear_Ns_per_m = round(target["c_eq_Ns_per_m"] / e.installation_ratio**2, 1)
    _, h = make_corner_plant(p)
    e = equivalent_properties(h, 90.0, table_step_deg=90.0)
    return CalibrationResult(p, e.alpha_m_per_rad, e.k_eq_N_per_m, e.c_eq_Ns_per_m,
                             e.installation_ratio, float(sol.cost))
