"""Equivalent properties from the plant kinematics beside the thesis (seed 3.1.9, 6.1.2)."""

import math

import numpy as np
import pytest
from savgs_drake.systems.corner_plant import make_corner_plant

from savgs_drake import thesis
from savgs_drake.analysis.kinematics import CornerKinematics, equivalent_properties


@pytest.fixture(scope="module")
def handles(corner_params):
    return {c: make_corner_plant(p)[1] for c, p in corner_params.items()}


def test_equivalent_properties_reproduce_the_thesis(corner_name, handles):
    eq = equivalent_properties(handles[corner_name], 90.0)
    ref = thesis.EQUIVALENT_PROPERTIES[corner_name]
    # Achieved relative errors (front / rear): alpha 1.7e-7 / 6.1e-7, k_eq 6.0e-7 / 1.06e-6,
    # c_eq 1.09e-5 / 4.6e-6 (the hardpoints and dampers are calibrated to these values);
    # each tolerance is about 3x the worse corner.
    assert eq.alpha_m_per_rad == pytest.approx(ref["alpha_m_per_rad"], rel=2e-6)
    assert eq.k_eq_N_per_m == pytest.approx(ref["k_eq_N_per_m"], rel=3e-6)
    assert eq.c_eq_Ns_per_m == pytest.approx(ref["c_eq_Ns_per_m"], rel=3e-5)


def test_alpha_is_a_hump_and_beta_its_integral(corner_name, handles):
    eq = equivalent_properties(handles[corner_name], 90.0, table_step_deg=2.0)
    a = np.array(eq.alpha_table["alpha_m_per_rad"])
    angles = np.array(eq.alpha_table["angle_deg"])
    peak = a.max()
    # Zeros at 0 and 180 deg (the strut's shortest and longest): achieved |alpha| / peak 3.2e-16.
    assert abs(a[0]) < 1e-12 * peak and abs(a[-1]) < 1e-12 * peak
    assert 80.0 <= angles[np.argmax(a)] <= 100.0
    assert np.all(a[1:-1] > 0)
    beta = np.array(eq.beta_table["beta_m"])
    assert np.all(np.diff(beta) > 0)
    # beta(180) ~ strut length change over half a turn / R_SD ~ 2 r_SL / R_SD: an approximation
    # (R_SD taken at 90 deg); achieved 0.24 % (front) / 0.27 % (rear), allowed 0.8 % (3x).
    r = handles[corner_name].params.link.length_m
    assert beta[-1] == pytest.approx(2 * r / eq.installation_ratio, rel=8e-3)


def test_installation_ratio_matches_finite_difference_of_strut_length(handles):
    kin = CornerKinematics(handles["rear"])
    q0 = kin.configuration(0.0)
    d = 1e-5
    qp, qm = kin.configuration(d), kin.configuration(-d)
    dl = kin.strut_length(qp) - kin.strut_length(qm)
    dz = kin.wheel_centre(qp)[2] - kin.wheel_centre(qm)[2]
    assert kin.installation_ratio(q0) == pytest.approx(-dl / dz, rel=1e-6)
    dth = 1e-5
    link = math.radians(90.0)
    dl_link = (kin.strut_length(kin.configuration(0.0, link + dth))
               - kin.strut_length(kin.configuration(0.0, link - dth))) / (2 * dth)
    assert kin.alpha(q0) == pytest.approx(dl_link / kin.installation_ratio(q0), rel=1e-6)


def test_loop_closes_over_the_travel(handles):
    kin = CornerKinematics(handles["front"])
    for lw in (-0.15, 0.0, 0.15):
        q = kin.configuration(lw, math.radians(40.0))
        assert np.linalg.norm(kin.loop_residual(q)) < 1e-10


def test_angle_out_of_range(handles):
    with pytest.raises(ValueError, match=r"angle_deg = 181.0 is outside the allowed range \[0, 180\]"):
        equivalent_properties(handles["rear"], 181.0)
