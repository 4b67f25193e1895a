"""Reference values published in the thesis (seed), for comparison only, never used as results.

Line numbers refer to ``shared/seed/000_155a1ccb7774eb52.txt``.
"""

import numpy as np

EQUIVALENT_PROPERTIES = {
    # seed 6.1.2 (lines 2228-2246): k_eq, c_eq at Delta theta_SL = 90 deg; alpha peaks (Fig 6.3).
    "front": {"alpha_m_per_rad": 0.025, "k_eq_N_per_m": 35409.0, "c_eq_Ns_per_m": 1492.5},
    "rear": {"alpha_m_per_rad": 0.0185, "k_eq_N_per_m": 58963.0, "c_eq_Ns_per_m": 2027.4},
}

QCL_MODES = [
    # Modes of the published QCL A matrix (seed 4.3.1), rear corner at 90 deg.
    {"frequency_hz": 1.69, "damping_ratio": 0.116},
    {"frequency_hz": 12.06, "damping_ratio": 0.197},
]

# QCL, seed 4.3.1 (lines 1513-1530), AutoSim coordinates (compare transfer functions, not states).
# Inputs: road height rate, external force [N], link speed [rad/s]; outputs: tyre deflection,
# sprung acceleration [m/s^2], suspension deflection.
#
# Units. Table 4.1 says deflections and road height are in cm. Read that way, five of the nine
# channels sit 35-56 dB away from our linearisation (1-10 Hz medians), e.g. acceleration per road
# rate +35 dB; read as SI (m, m/s), seven of nine agree within 5 dB and only the force column is
# off (-16 dB). ``qcl()`` therefore defaults to the SI reading; ``qcl(units="table4.1")`` gives the
# literal Table 4.1 reading. Both are scaled explicitly here, never elsewhere.
QCL_A = np.array([[-1.227, 10.54, 0, 0], [-10.54, -1.227, 0, 0],
                  [0, 0, -14.91, 74.28], [0, 0, -74.28, -14.91]])
QCL_B = np.array([[-9.104, -0.001107, 0.1716], [-46.1, 0.0008234, 0.8578],
                  [35.47, -0.0009173, 2.434], [324.4, 0.003702, 0.5751]])
QCL_C = np.array([[0.0005323, -0.003532, 0.0006099, 0.002529],
                  [0.3827, -2.429, 0.5959, -0.1897],
                  [0.002177, 0.01821, 0.0005254, 0.002592]])
QCL_D = np.array([[0, 0, 0], [0.05637, 0.002535, -0.06168], [0, 0, 0]])
QCL_UNITS = ("si", "table4.1")


def qcl(units: str = "si"):
    """The QCL as (A, B, C, D) with SI inputs and outputs, under the chosen reading of its units."""
    if units not in QCL_UNITS:
        raise ValueError(f"units = {units!r} is not one of {list(QCL_UNITS)}")
    if units == "si":
        return QCL_A.copy(), QCL_B.copy(), QCL_C.copy(), QCL_D.copy()
    cm = 1e-2
    u_scale = np.array([cm, 1.0, 1.0])      # SI input = QCL input * u_scale (cm/s -> m/s)
    y_scale = np.array([cm, 1.0, cm])       # SI output = QCL output * y_scale (cm -> m)
    B = QCL_B / u_scale[np.newaxis, :]
    C = QCL_C * y_scale[:, np.newaxis]
    D = QCL_D / u_scale[np.newaxis, :] * y_scale[:, np.newaxis]
    return QCL_A.copy(), B, C, D
