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
    K, gamma_opt, gamma = solve_hinf(p, 1, 1, gamma_max=1e3, relax=None)
    np.testing.assert_allclose(K.A, [[-3]], atol=1e-6)
    np.testing.assert_allclose(K.B, [[1]], atol=1e-6)
    np.testing.assert_allclose(K.C, [[-1]], atol=1e-6)
    np.testing.assert_allclose(K.D, [[0]], atol=1e-6)


@pytest.fixture(scope="module")
def design(linear_corners):
    return design_quarter_car(linear_corners["rear"])


def test_closed_loop_is_stable_and_its_norm_is_gamma(design):
    norm = closed_loop_hinf_norm(design)
    # The central controller at the relaxed gamma reaches a norm just below it.
    assert design.gamma_opt < norm <= design.gamma * 1.001
    assert norm == pytest.approx(design.gamma, rel=0.05)
    # An independent dense frequency sweep agrees.
    CL = lft(design.P, design.K_inf, 2, 1)
    f = np.logspace(-2, 4, 3000)
    sweep = max(np.linalg.svd(CL(2j * np.pi * x), compute_uv=False)[0] for x in f)
    assert sweep == pytest.approx(norm, rel=0.01)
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


def _loop_response(lin, weights, f_hz):
    d = design_quarter_car(lin, weights)
    G0 = control.ss(lin.A, lin.B[:, :3], lin.C[:3], lin.D[:3, :3])
    G = with_link_washout(G0, weights.link_washout_hz) if weights.link_washout_hz else G0
    Gu = actuation_model(G, 18.0, 0.0015)
    Gn = control.ss(Gu.A, Gu.B, Gu.C, Gu.D, inputs=["r", "f", "u"], outputs=["t", "a", "s"])
    Kn = control.ss(d.K.A, d.K.B, d.K.C, d.K.D, inputs=["a", "s"], outputs=["u"])
    CL = control.interconnect([Gn, Kn], inplist=["r", "f"], outlist=["t", "a", "s", "u"])
    c, o = CL(2j * np.pi * f_hz)[:, 0], G0(2j * np.pi * f_hz)[:, 0]
    return 20 * np.log10(abs(c[1]) / abs(o[1])), abs(c[3])


def test_why_the_thesis_weights_are_retuned(linear_corners):
    """On our plant with the measured inner loop, the seed 4.3.3 weights amplify body acceleration
    at 5 Hz and ask for several times the link rate of the retuned weights above 5 Hz."""
    lin = linear_corners["rear"]
    thesis = load_weights(models_dir() / "hinf_quarter_car_thesis.yaml")
    ours = load_weights()
    acc_t, u_t = _loop_response(lin, thesis, 5.0)
    acc_o, u_o = _loop_response(lin, ours, 5.0)
    assert acc_t > 3.0 and acc_o < 1.0
    assert _loop_response(lin, thesis, 12.0)[1] > 5 * _loop_response(lin, ours, 12.0)[1]
    assert _loop_response(lin, ours, 2.0)[0] < -10.0  # the body mode is strongly reduced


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


def test_full_car_design_reaches_its_gamma_and_beats_open_loop():
    from savgs_drake.diagrams.full_car import full_car_design

    from savgs_drake.hinf import sweep_hinf_norm
    from savgs_drake.hinf_full_car import closed_loop_norm

    d = full_car_design()
    norm = closed_loop_norm(d)
    assert d.gamma_opt <= norm <= d.gamma * 1.001
    P = d.P
    open_loop = sweep_hinf_norm(control.ss(P.A, P.B[:, :13], P.C[:15], P.D[:15, :13]))
    assert norm < 0.6 * open_loop
    assert d.K.ninputs == 7 and d.K.noutputs == 4 and np.allclose(d.K.D, 0.0)
