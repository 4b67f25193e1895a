"""A linear 7-DOF full car (heave, pitch, roll, four wheel hops) with the corners' equivalent
springs and dampers: the textbook reference for the Drake FCL.

States x = [q, q'], q = [z, theta, phi, z_u1..4] (Drake's axes: z up, theta about +y with the nose
down, phi about +x with the left side up); inputs u = [z_r1..4, z_r1'..4'] (road heights and rates
under the tyres, corners in seed 3.1.3 order); outputs the heave, pitch and roll accelerations.
Springs k_eq and dampers c_eq (seed 3.1.9) act between the body point above each wheel,
z - x theta + y phi, and the wheel; the tyres (k_t, c_t) between wheel and road. Every parameter
comes from the Drake plant's kinematics at the trim and the YAML data (never Table 3.5's c_s);
``damper_Ns_per_m`` may replace the linear strut coefficient per axle (e.g. a road equivalent).
"""

import dataclasses as dc
import functools

import control
import numpy as np

from savgs_drake.analysis.kinematics import equivalent_properties
from savgs_drake.linear import lti
from savgs_drake.params import load_corner, load_vehicle
from savgs_drake.systems.corner_plant import make_corner_plant
from savgs_drake.systems.full_car_plant import CORNERS, corner_layout, full_car_corner_params

OUTPUTS = ("heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
           "roll_acceleration_rad_per_s2")


@dc.dataclass
class SevenDof:
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    Kt: np.ndarray
    """Tyre stiffness input matrix (road heights -> generalised forces)."""
    Ct: np.ndarray
    """Tyre damping input matrix (road rates -> generalised forces)."""

    def ss(self) -> control.StateSpace:
        n = self.M.shape[0]
        Minv = np.linalg.inv(self.M)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ self.K, -Minv @ self.C]])
        B = np.vstack([np.zeros((n, 8)), Minv @ np.hstack([self.Kt, self.Ct])])
        C = A[n:n + 3, :]
        D = B[n:n + 3, :]
        return control.ss(A, B, C, D, inputs=[f"{c}_road_height_m" for c in CORNERS]
                          + [f"{c}_road_height_rate_m_per_s" for c in CORNERS], outputs=list(OUTPUTS))

    def modes(self):
        return lti.modes(self.ss().A, drop_zero=True)


@functools.cache
def _car():
    """Vehicle, full-car corner parameters and the corners' equivalent properties at 90 deg (from
    the Drake kinematics; built once per process)."""
    v = load_vehicle()
    params = full_car_corner_params(v, load_corner("front"), load_corner("rear"))
    eq = {a: equivalent_properties(make_corner_plant(params[a])[1], 90.0, table_step_deg=90.0)
          for a in ("front", "rear")}
    return v, params, eq


def seven_dof(damper_Ns_per_m: dict | None = None) -> SevenDof:
    """The 7-DOF model of the GT with our calibrated corners at the 90 deg trim."""
    v, params, eq = _car()
    layout = corner_layout(v)
    n = 7
    M = np.diag([v.sprung_mass_kg, v.Iyy_kg_m2, v.Ixx_kg_m2]
                + [params[c.split("_")[0]].unsprung_mass_kg for c in CORNERS])
    K, C = np.zeros((n, n)), np.zeros((n, n))
    Kt, Ct = np.zeros((n, 4)), np.zeros((n, 4))
    for i, c in enumerate(CORNERS):
        a = c.split("_")[0]
        x, y = layout[c]
        d = np.zeros(n)
        d[:3] = [1.0, -x, y]
        d[3 + i] = -1.0
        c_eq = eq[a].c_eq_Ns_per_m
        if damper_Ns_per_m is not None:
            c_eq *= damper_Ns_per_m[a] / params[a].damper.linear_Ns_per_m
        K += eq[a].k_eq_N_per_m * np.outer(d, d)
        C += c_eq * np.outer(d, d)
        K[3 + i, 3 + i] += params[a].tyre.stiffness_N_per_m
        C[3 + i, 3 + i] += params[a].tyre.damping_Ns_per_m
        Kt[3 + i, i] = params[a].tyre.stiffness_N_per_m
        Ct[3 + i, i] = params[a].tyre.damping_Ns_per_m
    return SevenDof(M, K, C, Kt, Ct)


def body_response(model: SevenDof, time_s, road_heights: dict, road_rates: dict) -> dict:
    """Heave, pitch and roll accelerations of the 7-DOF model driven by logged road signals."""
    u = np.vstack([road_heights[c] for c in CORNERS] + [road_rates[c] for c in CORNERS])
    return dict(zip(OUTPUTS, lti.sampled_response(model.ss(), time_s, u), strict=True))
