"""D-K iteration: the D fits reproduce a scaling they can represent, and the accepted controller
lowers the measured mixed mu_RP of the design it started from, with its loop stable."""

import control
import numpy as np
import pytest

from savgs_drake.analysis.robust import UncertaintyRequest, analyse, quarter_car_case
from savgs_drake.linear.qecl import corner_qecl
from savgs_drake.linear.uncertainty import load_uncertainty
from savgs_drake.studies.designs import scheme_design
from savgs_drake.synthesis.mu_synthesis import D_FIT_TOL, dk_iteration, fit_d_scale
from savgs_drake.synthesis.recipes import design_corner


def test_a_d_scale_of_second_order_is_fitted_in_its_band():
    w = 2 * np.pi * np.geomspace(1e-3, 150.0, 32)
    true = control.tf([3.0, 3.0 * 2.0], [1.0, 40.0]) * control.tf([1.0, 90.0], [1.0, 300.0])
    d = np.abs(true(1j * w))
    D = fit_d_scale(w, d, np.ones_like(w))
    assert D.nstates <= 2
    assert np.max(np.abs(np.log10(np.abs(D(1j * w)).ravel() / d))) < D_FIT_TOL
    poles, zeros = control.poles(D), control.zeros(D)
    for x in (*poles, *zeros):  # stable, minimum phase, within the grid's band
        assert x.real < 0 and w[0] * 0.999 <= -x.real <= w[-1] * 1.001


def test_dk_lowers_the_quarter_cars_mixed_mu_rp():
    design = scheme_design("qa-savgs", "quarter").design
    case = quarter_car_case("qa-savgs", design, corner_qecl(design_corner("rear")).parameters,
                            UncertaintyRequest(load_uncertainty()))
    mu = dk_iteration(case, design.K_inf, gamma_max=design.weights.gamma_max, iterations=1)
    first, step = mu.steps
    assert step.accepted and step.mu_rp_peak < first.mu_rp_peak * 0.99
    assert mu.K.nstates == step.controller_order > design.K_inf.nstates
    # Measured again, independently of the iteration's own figures, on a finer grid.
    grid = np.geomspace(0.05, 200.0, 60)
    before = analyse(case, grid)
    after = analyse(case.with_controller(mu.K), grid)
    assert after.nominally_stable
    assert after.rp_peak[0] < before.rp_peak[0]
    assert after.rs_peak[0] < before.rs_peak[0]
    assert mu.nominal_norm == pytest.approx(after.nominal_performance * case.gamma, rel=1e-9)
