"""The Magic Formula tyre against its own formula's properties (Pacejka 2012, sect. 4.3.2) on
slip and load sweeps, for the packaged data set (Appendix 3's 205/60R15)."""

import math

import numpy as np
import pytest
from savgs_drake.systems.magic_formula_tyres import (
    NUMPY_OPS,
    magic_formula,
    relaxation_lengths,
    slip_stiffness,
)

from savgs_drake.params import load_vehicle_dynamics

LOADS_N = (2000.0, 4000.0, 6500.0)


@pytest.fixture(scope="module")
def tyre():
    return load_vehicle_dynamics().tyre()


@pytest.mark.parametrize("fz", LOADS_N)
def test_slopes_at_the_curves_centres_are_the_slip_stiffnesses(tyre, fz):
    """dFx/dkappa at kappa = -S_Hx is K_xk and dFy/dtan(alpha) at -S_Hy is K_ya, the closed
    forms (4.E15), (4.E25), at every load (B C D = K by construction)."""
    kxk, kya = slip_stiffness(tyre, fz)
    dfz = (fz - tyre.nominal_load_N) / tyre.nominal_load_N
    h = 1e-7
    k0 = -(tyre.phx1 + tyre.phx2 * dfz)
    slope_x = (magic_formula(tyre, fz, k0 + h, 0.0)[0] - magic_formula(tyre, fz, k0 - h, 0.0)[0]) / (2 * h)
    a0 = -(tyre.phy1 + tyre.phy2 * dfz)
    slope_y = (magic_formula(tyre, fz, 0.0, a0 + h)[1] - magic_formula(tyre, fz, 0.0, a0 - h)[1]) / (2 * h)
    assert slope_x == pytest.approx(kxk, rel=1e-6)
    assert slope_y == pytest.approx(kya, rel=1e-6)
    assert kya < 0 < kxk  # ISO: the side force opposes a positive slip angle


def test_the_book_figures_at_the_nominal_load(tyre):
    """Appendix 3 at Fz0 = 4000 N: K_xk = 4000 pKx1 = 86748 N, K_ya = pKy1 Fz0 sin(pKy4
    atan(1 / pKy2)), and the relaxation lengths K / c (MF 6.1): 0.2423 m and |K_ya| / 102673."""
    kxk, kya = slip_stiffness(tyre, 4000.0)
    assert kxk == pytest.approx(86748.0, rel=1e-12)
    assert kya == pytest.approx(-15.324 * 4000 * math.sin(2.0005 * math.atan(1 / 1.715)), rel=1e-12)
    sk, sa = relaxation_lengths(tyre, 4000.0)
    assert sk == pytest.approx(0.2423, abs=1e-4)
    assert sa == pytest.approx(-kya / 102673.0, rel=1e-12)


@pytest.mark.parametrize("fz", LOADS_N)
def test_peaks_are_mu_fz_and_friction_falls_with_load(tyre, fz):
    """Swept over slip, the largest forces are D + S_V with D = mu Fz (C > 1), mu = pD1 + pD2
    dfz: the friction coefficient falls as the load rises (load sensitivity)."""
    s = np.linspace(0.0, 0.6, 30001)
    n = len(s)
    fx = magic_formula(tyre, np.full(n, fz), s, np.zeros(n), NUMPY_OPS)[0]
    fy = magic_formula(tyre, np.full(n, fz), np.zeros(n), s, NUMPY_OPS)[1]
    dfz = (fz - tyre.nominal_load_N) / tyre.nominal_load_N
    mux, muy = tyre.pdx1 + tyre.pdx2 * dfz, tyre.pdy1 + tyre.pdy2 * dfz
    assert fx.max() == pytest.approx(mux * fz + fz * (tyre.pvx1 + tyre.pvx2 * dfz), rel=1e-5)
    assert fy.min() == pytest.approx(-muy * fz + fz * (tyre.pvy1 + tyre.pvy2 * dfz), rel=1e-5)
    light, heavy = (tyre.pdy1 + tyre.pdy2 * (f - 4000.0) / 4000.0 for f in (2000.0, 6500.0))
    assert heavy < light


def test_combined_slip_reduces_each_force(tyre):
    """With both slips each force is below its value without the other slip, and the resultant
    stays within the friction's scale."""
    for s in (-0.2, -0.03, 0.01, 0.08, 0.4):
        fx0, _ = magic_formula(tyre, 4000.0, s, 0.0)
        _, fy0 = magic_formula(tyre, 4000.0, 0.0, s)
        fx, _ = magic_formula(tyre, 4000.0, s, 0.05)
        _, fy = magic_formula(tyre, 4000.0, 0.1, s)
        assert abs(fx) < abs(fx0)
        assert abs(fy) < abs(fy0)
    fx, fy = magic_formula(tyre, 4000.0, 0.3, math.tan(0.3))
    assert math.hypot(fx, fy) < 1.1 * tyre.pdx1 * 4000.0
