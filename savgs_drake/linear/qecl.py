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

import numpy as np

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
