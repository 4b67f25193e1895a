"""Reference values published in the thesis (seed), for comparison only, never used as results.

Line numbers refer to ``shared/seed/000_155a1ccb7774eb52.txt``.
"""

import numpy as np

EQUIVALENT_PROPERTIES = {
    # seed 6.1.2 (lines 2228-2246): k_eq, c_eq at Delta theta_SL = 90 deg; alpha peaks (Fig 6.3).
    "front": {"alpha_m_per_rad": 0.025, "k_eq_N_per_m": 35409.0, "c_eq_Ns_per_m": 1492.5},
    "rear": {"alpha_m_per_rad": 0.0185, "k_eq_N_per_m": 58963.0, "c_eq_Ns_per_m": 2027.4},
}

# Damper coefficients (reference only: our damper is calibrated to c_eq instead, see params.Damper).
TABLE_3_5_DAMPER_NS_PER_M = {"front": 5321.0, "rear": 9937.0}
"""Table 3.5's linear damper coefficient c_s (= 0.41 c0, Table 3.4), per axle; with our geometry it
over-predicts c_eq of seed 6.1.2 (the corner report shows by how much)."""
FIG_3_6_DAMPER_C0_NS_PER_M = {"front": 12980.0, "rear": 24236.0}
"""Fig 3.6 caption: maximum slope c0 of the nonlinear damper curve, per axle (ours: c / 0.41)."""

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


# Chapter 4 (seed 4.4.1, Tables 4.2-4.3, lines 1647-1787): the quarter car on the approach-1 road.
# (passive, QA-SAVGS, improvement %), SI.
CHAPTER4_RANDOM = {"rci_m_per_s2": (1.4330, 0.7213, 49.7),
                   "max_abs_acc_m_per_s2": (4.2013, 2.0718, 50.7),
                   "rhi_m": (0.0022, 0.0016, 27.3),
                   "tyre_deflection_p2p_m": (0.0137, 0.0106, 22.6)}
CHAPTER4_SINE_REDUCTION_PCT = 65.0
"""2 Hz sine: body acceleration and tyre deflection amplitudes reduced by about 65 % (4.4.1)."""

# Chapter 5 (seed 5.4.2, Tables 5.2-5.3, lines 2021-2096).
CHAPTER5_RCI = {  # Table 5.2: passive, Q1-SAVGS, F-SAVGS corner rms accelerations (m/s^2), FL FR RL RR
    "A": {"passive": [0.78463, 0.81504, 0.68165, 0.68165],
          "q1-savgs": [0.64993, 0.68897, 0.55994, 0.55994],
          "f-savgs": [0.5716, 0.5915, 0.3998, 0.3998]},
    "C": {"passive": [2.0773, 2.1384, 2.1439, None], "q1-savgs": [1.8014, 1.8529, 1.7108, None],
          "f-savgs": [1.8741, 1.8741, 1.6411, None]},
}
CHAPTER5_F_SAVGS_RCI_IMPROVEMENT_A_PCT = [27.14, 27.14, 41.35, 41.25]
"""Road A, F-SAVGS RCI improvement per corner (Table 5.2)."""
CHAPTER5_F_SAVGS_RCI_IMPROVEMENT_C_PCT = {"front": 13.0, "rear": 23.0}
"""Road C, F-SAVGS RCI improvement per axle (Table 5.2; its last row is missing)."""
CHAPTER5_TYRE_PEAK_CM_C = {"passive": [3.18, 2.97, 3.02, 3.02], "q1-savgs": [3.30, 3.00, 2.80, 2.89],
                           "f-savgs": [3.12, 3.05, 2.96, 2.97]}
"""Table 5.3, road C, peak tyre deflections (cm)."""
CHAPTER5_BUMP_REDUCTION_PCT = {"rms_pitch": 44.0, "rms_roll": 67.0}
"""Left bump, F-SAVGS rms pitch and roll acceleration reductions (5.4.3)."""

# Table 7.2 (lines 2562-2600): passive rms on road A, 1 km at 100 km/h.
TABLE_7_2_PASSIVE_A = {"heave_acceleration_m_per_s2": 0.3171, "pitch_acceleration_rad_per_s2": 0.3743,
                       "roll_acceleration_rad_per_s2": 0.9395}

CHAPTER6_FE_SAVGS_ROAD_A_IMPROVEMENT_PCT = {"heave": 46.0, "pitch": 26.0, "roll": 12.5}
"""Seed 6.4 / Table 7.2, FE-SAVGS on ISO road A against passive: z_CM'' rms 0.3171 -> 0.1704 m/s^2
(46 %), theta'' 26 %, phi'' 12.5 % (the issue's reading of the table)."""
CHAPTER6_HEAVE_PSD_2HZ_REDUCTION_DB = {"fe-savgs": {"A": 12.6, "C": 11.3},
                                       "f-savgs": {"A": 8.0, "C": 6.5}}
"""Seed 6.4.1 (Fig 6.10): heave acceleration PSD near 2 Hz, reduction against passive (dB)."""

CHAPTER7_FE_PID_ROAD_A_IMPROVEMENT_PCT = 39.55
"""Table 7.2, FE-PID-SAVGS on ISO road A: z_CM'' rms 0.3171 -> 0.1917 m/s^2."""
CHAPTER7_TARGETS = {
    "steady_cornering_roll_reduction_pct": {"up_to_5": 90.0, "at_10": 50.0},
    "step_steer_peak_roll_reduction_pct": {"up_to_5": 70.0, "up_to_10": 50.0},
    "braking_pitch_correction_pct": 50.0,
    "road_c_mean_power_per_actuator_W": 452.0,
}
"""Seed 7.2.3-7.2.6 (Figs 7.5, 7.6, 7.8; the power in 7.2.6), as the issue states them."""
