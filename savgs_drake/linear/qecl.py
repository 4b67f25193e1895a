"""The hand-derived equivalent quarter-car model (QECL, seed 3.1.9), from its equations of motion.

Two masses joined by the equivalent spring k_eq and damper c_eq in series with the equivalent linear
actuator z_lin (z_lin rate = alpha * link rate), on a tyre k_t, c_t. Written from the equations of
motion rather than the printed matrix (which has typos, see seed README):

    m_s zdd_s = -k_eq (dl_s - z_lin) - c_eq (dl_s' - z_lin') + F_ext
    m_u zdd_u = +k_eq (dl_s - z_lin) + c_eq (dl_s' - z_lin') + k_t dl_t + c_t dl_t'

with dl_s = z_s - z_u (suspension deflection, extension positive) and dl_t = z_r - z_u (tyre
deflection, compression positive). States [zd_s, zd_u, dl_s, dl_t, z_lin]; inputs [zd_r, F_ext,
zd_lin]; outputs [dl_t, zdd_s, dl_s] (SI).
"""

import dataclasses as dc

import numpy as np

from savgs_drake.analysis.kinematics import equivalent_properties
from savgs_drake.atomic import atomic_save_npz
from savgs_drake.linear import lti
from savgs_drake.params import Corner, load_corner
from savgs_drake.systems.corner_plant import make_corner_plant

STATE_NAMES = ["sprung_velocity_m_per_s", "unsprung_velocity_m_per_s", "suspension_deflection_m",
               "tyre_deflection_m", "z_lin_m"]
INPUT_NAMES = ["road_height_rate_m_per_s", "external_force_N", "z_lin_rate_m_per_s"]
OUTPUT_NAMES = ["tyre_deflection_m", "sprung_acceleration_m_per_s2", "suspension_deflection_m"]


def qecl(m_s, m_u, k_eq, c_eq, k_t, c_t):
    """(A, B, C, D) of the QECL for the given masses and equivalent properties (SI)."""
    A = np.zeros((5, 5))
    B = np.zeros((5, 3))
    # Sprung: suspension force f_s = -k_eq (dl_s - z_lin) - c_eq (zd_s - zd_u - zd_lin).
    A[0] = [-c_eq / m_s, c_eq / m_s, -k_eq / m_s, 0.0, k_eq / m_s]
    B[0] = [0.0, 1.0 / m_s, c_eq / m_s]
    # Unsprung: -f_s + k_t dl_t + c_t (zd_r - zd_u).
    A[1] = [c_eq / m_u, -(c_eq + c_t) / m_u, k_eq / m_u, k_t / m_u, -k_eq / m_u]
    B[1] = [c_t / m_u, 0.0, -c_eq / m_u]
    A[2] = [1.0, -1.0, 0.0, 0.0, 0.0]
    A[3] = [0.0, -1.0, 0.0, 0.0, 0.0]
    B[3] = [1.0, 0.0, 0.0]
    B[4] = [0.0, 0.0, 1.0]
    C = np.vstack([np.eye(5)[3], A[0], np.eye(5)[2]])
    D = np.vstack([np.zeros(3), B[0], np.zeros(3)])
    return A, B, C, D


@dc.dataclass
class Qecl:
    """The QECL of one corner with the parameters it was built from (SI)."""

    corner: str
    parameters: dict
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray

    def modes(self):
        return lti.modes(self.A, drop_zero=True)

    def as_json(self):
        return {"corner": self.corner, "parameters": self.parameters, "states": STATE_NAMES,
                "inputs": INPUT_NAMES, "outputs": OUTPUT_NAMES, "modes": self.modes()}

    def save(self, path):
        atomic_save_npz(path, A=self.A, B=self.B, C=self.C, D=self.D,
                        state_names=np.array(STATE_NAMES), input_names=np.array(INPUT_NAMES),
                        output_names=np.array(OUTPUT_NAMES))


def corner_qecl(corner: "str | Corner" = "rear", angle_deg: float = 90.0) -> Qecl:
    """The QECL of the quarter-car ``corner`` (a name or its :class:`~savgs_drake.params.Corner`:
    its masses and tyre, k_eq, c_eq and alpha from the Drake kinematics at ``angle_deg``)."""
    params = corner if isinstance(corner, Corner) else load_corner(corner)
    eq = equivalent_properties(make_corner_plant(params)[1], angle_deg, table_step_deg=90.0)
    p = {"ms": params.sprung_mass_kg, "mu": params.unsprung_mass_kg, "k_eq": eq.k_eq_N_per_m,
         "c_eq": eq.c_eq_Ns_per_m, "kt": params.tyre.stiffness_N_per_m,
         "ct": params.tyre.damping_Ns_per_m, "alpha": eq.alpha_m_per_rad, "angle_deg": angle_deg}
    A, B, C, D = qecl(p["ms"], p["mu"], p["k_eq"], p["c_eq"], p["kt"], p["ct"])
    return Qecl(corner, p, A, B, C, D)
