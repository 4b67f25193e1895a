"""H-infinity synthesis: a reference answer, gamma = closed-loop norm, bounded search, weights."""

import control
import numpy as np
import pytest

from savgs_drake.hinf import (
    InfeasibleSynthesis,
    actuation_model,
    closed_loop_hinf_norm,
    design_quarter_car,
    generalised_plant,
    lft,
    load_weights,
    solve_hinf,
    with_link_washout,
)
from savgs_drake.params import ParameterError, models_dir


def test_tiny_reference_plant_matches_octave():
    # python-control's robust_test reference (Octave hinfsyn, also SB10AD).
    p = control.ss(-1, [[1, 1]], [[1], [1]], [[0, 1], [1, 0]])
    K, gamma = solve_hinf(p, 1, 1, gamma_max=1e3)
    np.testing.assert_allclose(K.A, [[-3]], atol=1e-6)
    np.testing.assert_allclose(K.B, [[1]], atol=1e-6)
    np.testing.assert_allclose(K.C, [[-1]], atol=1e-6)
    np.testing.assert_allclose(K.D, [[0]], atol=1e-6)


@pytest.fixture(scope="module")
def design(linear_corners):
    return design_quarter_car(linear_corners["rear"])


def test_closed_loop_is_stable_and_its_norm_is_gamma(design):
    norm = closed_loop_hinf_norm(design)
    assert norm == pytest.approx(design.gamma, rel=0.01)
    # An independent dense frequency sweep agrees.
    CL = lft(design.P, design.K_inf, 2, 1)
    f = np.logspace(-2, 4, 3000)
    sweep = max(np.linalg.svd(CL(2j * np.pi * x), compute_uv=False)[0] for x in f)
    assert sweep == pytest.approx(design.gamma, rel=0.01)
    assert design.order == design.K.nstates and design.K.ninputs == 2 and design.K.noutputs == 1
    assert np.allclose(design.K.D, 0.0)  # strictly proper: no algebraic loop in the diagram


@pytest.mark.parametrize("lag_hz, delay_s", [(18.0, 0.0015), (12.0, 0.005)])
def test_implemented_loop_is_stable_with_lag_and_delay_margins(design, linear_corners, lag_hz, delay_s):
    """Nominal (18 Hz inner loop, 1.5 ms) and with margin (12 Hz, 5 ms)."""
    lin = linear_corners["rear"]
    G = with_link_washout(control.ss(lin.A, lin.B[:, :3], lin.C[:3], lin.D[:3, :3]),
                          design.weights.link_washout_hz)
    Gu = actuation_model(G, lag_hz, delay_s)
    Gn = control.ss(Gu.A, Gu.B, Gu.C, Gu.D, inputs=["r", "f", "u"], outputs=["t", "a", "s"])
    Kn = control.ss(design.K.A, design.K.B, design.K.C, design.K.D, inputs=["a", "s"], outputs=["u"])
    CL = control.interconnect([Gn, Kn], inplist=["r", "f"], outlist=["t", "a", "s"])
    assert np.max(np.linalg.eigvals(CL.A).real) < 0


def test_thesis_weights_fail_once_the_inner_loop_lag_is_in_the_loop(linear_corners):
    """Why the toolbox retunes: the seed 4.3.3 controller destabilises the loop with our 18 Hz
    inner loop."""
    lin = linear_corners["rear"]
    d = design_quarter_car(lin, load_weights(models_dir() / "hinf_quarter_car_thesis.yaml"))
    G = control.ss(lin.A, lin.B[:, :3], lin.C[:3], lin.D[:3, :3])
    Gu = actuation_model(G, 18.0, 0.0)
    Gn = control.ss(Gu.A, Gu.B, Gu.C, Gu.D, inputs=["r", "f", "u"], outputs=["t", "a", "s"])
    Kn = control.ss(d.K.A, d.K.B, d.K.C, d.K.D, inputs=["a", "s"], outputs=["u"])
    CL = control.interconnect([Gn, Kn], inplist=["r", "f"], outlist=["t", "a", "s"])
    assert np.max(np.linalg.eigvals(CL.A).real) > 0


def test_infeasible_bound_is_a_clear_error(linear_corners):
    w = load_weights()
    w.gamma_max = 1.0
    w.w_perf2.gain *= 1e4  # unattainable at gamma < 1
    with pytest.raises(InfeasibleSynthesis, match="gamma < 1"):
        design_quarter_car(linear_corners["rear"], w)


def test_units_are_scaled_to_the_thesis_cm(linear_corners):
    w = load_weights()
    P, G = generalised_plant(linear_corners["rear"], w)
    assert P.ninputs == 5 and P.noutputs == 6
    # The SI plant is returned unscaled: its DC tyre deflection per unit force is ~ -1/k_t (m/N).
    assert abs(G(0)[0, 1]) == pytest.approx(1 / 275_000, rel=0.05)


def test_bad_weights_are_rejected(tmp_path):
    f = tmp_path / "w.yaml"
    f.write_text("w_perf1: {gain: 1.0, zeros: [], poles: [1.0]}\n")
    with pytest.raises(ParameterError, match="w_perf1.poles"):
        load_weights(f)
