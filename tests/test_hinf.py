"""H-infinity synthesis: a reference answer, gamma = closed-loop norm, bounded search, weights."""

import control
import numpy as np
import pytest

from savgs_drake.params import ParameterError, models_dir
from savgs_drake.synthesis.hinf import (
    GAMMA_TOL,
    InfeasibleSynthesis,
    actuation_model,
    closed_loop_hinf_norm,
    design_quarter_car,
    feedthrough_bound,
    generalised_plant,
    hinf_norm,
    lft,
    load_weights,
    peak_gain,
    solve_hinf,
    with_link_washout,
)


def test_tiny_reference_plant_matches_octave():
    # python-control's robust_test reference (Octave hinfsyn, also SB10AD).
    p = control.ss(-1, [[1, 1]], [[1], [1]], [[0, 1], [1, 0]])
    sol = solve_hinf(p, 1, 1, gamma_max=1e3, relax=None)
    K = sol.K
    assert sol.gamma == sol.gamma_opt and sol.closed_loop.verifies(sol.gamma)
    np.testing.assert_allclose(K.A, [[-3]], atol=1e-6)
    np.testing.assert_allclose(K.B, [[1]], atol=1e-6)
    np.testing.assert_allclose(K.C, [[-1]], atol=1e-6)
    np.testing.assert_allclose(K.D, [[0]], atol=1e-6)


@pytest.fixture(scope="module")
def design(linear_corners):
    return design_quarter_car(linear_corners["rear"])


def test_closed_loop_is_stable_and_its_norm_is_gamma(design):
    norm = closed_loop_hinf_norm(design)
    assert norm == design.closed_loop.norm and design.as_json()["verified"]
    # The controller at the relaxed gamma (the stable part of the central one) stays below it:
    # 1.1 x gamma_opt, then 2 % steps up until the stable part verifies (two here).
    assert design.gamma_opt / (1 + GAMMA_TOL) < norm < design.gamma
    assert design.gamma == pytest.approx(1.1 * 1.02**2 * design.gamma_opt)
    # The central controller has two slow right-half-plane poles; the implemented one none.
    assert design.unstable_poles_dropped == 2
    assert np.all(design.K_inf.poles().real < 0) and np.all(design.K.poles().real < 0)
    # slycot's ab13dd and an independent dense frequency sweep agree.
    CL = lft(design.P, design.K_inf, 2, 1)
    assert design.closed_loop.ab13dd_agrees
    assert float(control.norm(CL, p="inf")) == pytest.approx(norm, rel=1e-3)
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
    with pytest.raises(InfeasibleSynthesis, match=r"quarter car \(rear corner\).* gamma <= gamma_max = 1:"):
        design_quarter_car(linear_corners["rear"], w)


def test_units_are_scaled_to_the_thesis_cm(linear_corners):
    w = load_weights()
    P, G = generalised_plant(linear_corners["rear"], w)
    assert P.ninputs == 5 and P.noutputs == 6
    # The SI plant is returned unscaled: its DC tyre deflection per unit force is ~ -1/k_t (m/N).
    assert abs(G(0)[0, 1]) == pytest.approx(1 / 275_000, rel=0.05)


def test_bad_weights_are_rejected(packaged_yaml):
    f = packaged_yaml("hinf_quarter_car", "w_perf1: {gain: 1.0, zeros: [], poles: [1.0]}")
    with pytest.raises(ParameterError, match=r"hinf_quarter_car\.yaml: w_perf1\.poles"):
        load_weights(f)


def test_full_car_design_reaches_its_gamma_and_beats_open_loop(f_design):
    d = f_design
    norm = closed_loop_hinf_norm(d)
    assert norm == d.closed_loop.norm and d.closed_loop.ab13dd_agrees
    assert d.gamma_opt / (1 + GAMMA_TOL) <= norm < d.gamma
    P = d.P
    open_loop = hinf_norm(control.ss(P.A, P.B[:, :13], P.C[:15], P.D[:15, :13]))
    assert norm < 0.6 * open_loop
    assert d.K.ninputs == 7 and d.K.noutputs == 4 and np.allclose(d.K.D, 0.0)


def test_thesis_qcl_with_thesis_weights_is_verified_at_its_true_optimum():
    """sb10ad's own bisection (job 1) accepts gammas far below the optimum on the printed QCL; the
    verified bisection finds the optimum (about 2.55) and a controller that reaches its gamma."""
    from slycot import sb10ad

    from savgs_drake.synthesis.design import thesis_qcl_corner

    w = load_weights(models_dir() / "hinf_quarter_car_thesis.yaml")
    d = design_quarter_car(thesis_qcl_corner(), w)
    assert d.gamma_opt == pytest.approx(2.55, rel=0.01)
    assert d.closed_loop.verifies(d.gamma) and closed_loop_hinf_norm(d) < d.gamma
    assert d.gamma_opt / (1 + GAMMA_TOL) < d.closed_loop.norm
    P = d.P
    est = sb10ad(P.nstates, 5, 6, 1, 2, 1e3, P.A, P.B, P.C, P.D, job=1, gtol=1e-4)
    K_est = control.ss(*est[1:5])
    assert est[0] < 0.9 * d.gamma_opt and hinf_norm(lft(P, K_est, 2, 1)) > d.gamma_opt


def test_peak_gain_finds_a_narrow_resonance_and_rejects_unstable_systems():
    w0, zeta = 2 * np.pi * 37.0, 1e-4
    sys = control.ss(control.tf([w0**2], [1, 2 * zeta * w0, w0**2]))
    g = peak_gain(sys)
    assert g.norm == pytest.approx(1 / (2 * zeta * np.sqrt(1 - zeta**2)), rel=1e-6)
    assert g.frequency_rad_per_s == pytest.approx(w0 * np.sqrt(1 - 2 * zeta**2), rel=1e-6)
    assert g.stable and g.ab13dd_agrees
    assert hinf_norm(control.ss(control.tf([1], [1, -1]))) == np.inf
    # The feedthrough alone: D = 3 beside a small stable part.
    assert hinf_norm(control.ss(-1.0, 1.0, 0.1, 3.0)) == pytest.approx(3.1, rel=1e-9)


def test_feedthrough_bound_is_the_part_of_d11_no_controller_reaches():
    # z = [w + u, 2 w], y = w + n: the second output is out of reach of u.
    D = np.array([[1.0, 0.0, 1.0], [2.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    P = control.ss(-np.eye(1), np.ones((1, 3)), np.ones((3, 1)), D)
    assert feedthrough_bound(P, nmeas=1, ncon=1) == pytest.approx(2.0)
