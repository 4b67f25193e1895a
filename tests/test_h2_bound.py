"""H2 (LQG) bound on random-road ride comfort: passive covariance against independent answers,
the synthesis against slycot's sb10hd, monotone frontier, passive limit, insensitivity to the
measurement noise and the road roll-off, and the independent reference (issue 8)."""

import copy
import math

import control
import numpy as np
import pytest
from savgs_drake.systems.corner_plant import make_corner_plant

from savgs_drake.analysis.kinematics import equivalent_properties
from savgs_drake.linear.corner import linearise
from savgs_drake.synthesis.h2_bound import FrontierPoint, H2Options, H2Problem, h2_frontier, h2_point

BUDGETS = (3.0, 4.0, 5.0)


@pytest.fixture(scope="module")
def lin(linear_corners):
    return linear_corners["rear"]


@pytest.fixture(scope="module")
def lin_damped(corner_params):
    """The rear corner linearised with 2.3 x the damper coefficient (2.3 c_eq)."""
    params = copy.deepcopy(corner_params["rear"])
    params.damper.linear_Ns_per_m *= 2.3
    return linearise(params)


@pytest.fixture(scope="module")
def problem(lin):
    return H2Problem(lin)


@pytest.fixture(scope="module")
def free(problem):
    """mu = 0 at 2 .. 6 rad/s rms link rate (RHI whatever it is)."""
    return [problem.frontier_point(b, None) for b in (2.0, *BUDGETS, 6.0)]


@pytest.fixture(scope="module")
def floored(problem):
    """RHI not worse than passive at 3 / 4 / 5 rad/s."""
    return [problem.frontier_point(b, 0.0) for b in BUDGETS]


def _road_rate_psd(options, f_hz):
    """Two-sided PSD of the road rate the plant receives: q w^2 / (w^2 + a^2) |low-pass|^2."""
    a = options.road.alpha_rad_s_per_m2 * options.road.speed_m_per_s
    w, wc = 2 * np.pi * f_hz, 2 * np.pi * options.road_rolloff_hz
    return options.road_rate_intensity * w**2 / (w**2 + a**2) * wc**2 / (w**2 + wc**2)


def _rms_by_frequency_integral(H, options, f_hz):
    """sqrt(2 int_0^inf |H|^2 S df) for each row of H[output, frequency]."""
    S = _road_rate_psd(options, f_hz)
    return np.sqrt(2 * np.trapezoid(np.abs(H) ** 2 * S, f_hz, axis=-1))


F_HZ = np.logspace(-4, 4.5, 6000)


def test_passive_covariance_matches_a_frequency_domain_integral(lin, problem):
    """Lyapunov on the assembled plant + road filter vs the linearisation's own frequency response
    times the road PSD (no state-space assembly in common)."""
    G = lin.frequency_response(F_HZ)  # [output, input, f]
    rows = [lin.outputs.index(n) for n in ("tyre_deflection_m", "sprung_acceleration_m_per_s2",
                                          "suspension_deflection_m")]
    tyre, acc, susp = _rms_by_frequency_integral(G[rows, 0], problem.options, F_HZ)
    p = problem.passive
    assert p.acc_m_per_s2 == pytest.approx(acc, rel=2e-3)
    assert p.tyre_deflection_m == pytest.approx(tyre, rel=2e-3)
    assert p.suspension_deflection_m == pytest.approx(susp, rel=2e-3)
    assert p.link_rate_rad_per_s == 0.0 and p.link_rate_command_rad_per_s == 0.0


def test_passive_covariance_matches_a_hand_built_two_mass_car(corner_params, problem):
    """The stationary 2-mass quarter car with our k_eq, c_eq (seed eq. 3.4) and the tyre: within
    2 % (measured 0.2 %: the Drake plant also carries wishbones and link)."""
    params = corner_params["rear"]
    eq = equivalent_properties(make_corner_plant(params)[1], 90.0)
    ms, mu = params.sprung_mass_kg, params.unsprung_mass_kg
    k, c = eq.k_eq_N_per_m, eq.c_eq_Ns_per_m
    kt, ct = params.tyre.stiffness_N_per_m, params.tyre.damping_Ns_per_m
    # x = [z_s - z_u, z_s', z_u - z_r, z_u'], input road rate.
    A = np.array([[0, 1, 0, -1], [-k / ms, -c / ms, 0, c / ms], [0, 0, 0, 1],
                  [k / mu, c / mu, -kt / mu, -(c + ct) / mu]])
    B = np.array([[0.0], [0.0], [-1.0], [ct / mu]])
    C = np.array([[0, 0, -1, 0], [-k / ms, -c / ms, 0, c / ms], [1, 0, 0, 0]])
    car = control.ss(A, B, C, np.zeros((3, 1)))
    f = F_HZ[::4]
    H = np.stack([car(2j * np.pi * x)[:, 0] for x in f], axis=-1)
    tyre, acc, susp = _rms_by_frequency_integral(H, problem.options, f)
    p = problem.passive
    assert p.acc_m_per_s2 == pytest.approx(acc, rel=0.02)
    assert p.tyre_deflection_m == pytest.approx(tyre, rel=0.02)
    assert p.suspension_deflection_m == pytest.approx(susp, rel=0.02)


@pytest.mark.parametrize("rho, mu", [(0.03, 0.0), (0.01, 1e5), (1e-4, 1e6)])
def test_controller_is_h2_optimal_against_slycot_sb10hd(problem, rho, mu):
    """Our two-Riccati controller and python-control's h2syn give the same closed-loop cost, both
    computed by Lyapunov on the plant with the controller; the Riccati cost agrees too."""
    ours = problem.solve(rho, mu)
    K = control.h2syn(problem.generalised_plant(rho, mu), nmeas=2, ncon=1)
    theirs = problem.cost(problem.rms(*problem.closed_loop(K)), rho, mu)
    assert ours.cost == pytest.approx(theirs, rel=1e-6)
    assert ours.cost == pytest.approx(ours.cost_riccati, rel=1e-6)
    assert ours.controller.nstates == problem.A.shape[0]
    assert np.allclose(ours.controller.D, 0.0)


def test_ideal_drive_with_link_rate_feedthrough(lin):
    """Without lag and delay the link rate feeds the acceleration directly (D12, D22 != 0): the
    Lyapunov cost still equals the Riccati optimum, and the bound is no worse than with them."""
    ideal = H2Problem(lin, H2Options(inner_loop_lag_hz=0.0, loop_delay_s=0.0))
    assert np.abs(ideal.D22).max() > 0.01
    p = ideal.solve(0.03)
    assert p.cost == pytest.approx(p.cost_riccati, rel=1e-6)
    assert ideal.frontier_point(4.0, None).rci_improvement_pct >= \
        h2_frontier(lin, (4.0,), None)[0].rci_improvement_pct - 0.1


def test_budget_on_the_command_instead(lin, free):
    """link_rate = "command": rho weights u alone and the budget limits u; the actual link rate
    is then below the budget, and the bound at the same number is lower."""
    f = H2Problem(lin, H2Options(link_rate="command")).frontier_point(4.0, None)
    assert f.point.active.link_rate_command_rad_per_s == pytest.approx(4.0, rel=1e-4)
    assert f.point.active.link_rate_rad_per_s < 4.0
    assert f.point.cost == pytest.approx(f.point.cost_riccati, rel=1e-6)
    assert f.rci_improvement_pct < free[2].rci_improvement_pct


def test_state_space_and_linear_corner_give_the_same_bound(lin):
    a, b = h2_point(lin, 0.03), h2_point(lin.ss(), 0.03)
    unnamed = h2_point(control.ss(lin.A, lin.B, lin.C, lin.D), 0.03)  # linearise's order
    assert a.active.acc_m_per_s2 == pytest.approx(b.active.acc_m_per_s2, rel=1e-9)
    assert a.active.acc_m_per_s2 == pytest.approx(unnamed.active.acc_m_per_s2, rel=1e-9)


def test_large_rho_tends_to_passive(problem):
    p = problem.solve(1e8)
    assert abs(p.rci_improvement_pct) < 0.01 and abs(p.rhi_improvement_pct) < 0.01
    assert p.active.link_rate_rad_per_s < 1e-3
    # and link rate falls monotonically with rho
    rates = [problem.solve(r).active.link_rate_rad_per_s for r in np.logspace(-5, 3, 17)]
    assert np.all(np.diff(rates) < 0)


def test_bound_improves_with_the_budget(free, floored):
    assert np.all(np.diff([f.rci_improvement_pct for f in free]) > 1.0)
    for f in free:
        assert f.point.mu == 0.0 and f.budget_binding
        assert f.point.active.link_rate_rad_per_s == pytest.approx(f.budget_rad_per_s, rel=1e-4)
    assert np.all(np.diff([f.rci_improvement_pct for f in floored]) >= -1e-3)
    for f, g in zip(floored, free[1:4], strict=True):
        assert isinstance(f, FrontierPoint) and f.rhi_floor_met
        assert f.rhi_improvement_pct >= -1e-3
        assert f.rci_improvement_pct <= g.rci_improvement_pct + 1e-6  # the floor costs comfort
        assert f.point.active.link_rate_rad_per_s <= f.budget_rad_per_s * (1 + 1e-4)


@pytest.mark.parametrize("scale", [1e-2, 1e2])
def test_bound_is_insensitive_to_the_measurement_noise(lin, free, scale):
    o = H2Options()
    ref = free[1:4]
    moved = h2_frontier(lin, BUDGETS, None, H2Options(acc_noise=o.acc_noise * scale,
                                                      deflection_noise=o.deflection_noise * scale))
    for a, b in zip(ref, moved, strict=True):
        assert b.rci_improvement_pct == pytest.approx(a.rci_improvement_pct, abs=1.5)
        assert b.rhi_improvement_pct == pytest.approx(a.rhi_improvement_pct, abs=1.0)


@pytest.mark.parametrize("rolloff_hz", [100.0, 3000.0])
def test_bound_is_insensitive_to_the_road_rolloff(lin, problem, free, rolloff_hz):
    """The low-pass that removes the white part of the road rate (D11) changes nothing that
    matters: passive acceleration < 0.5 %, tyre deflection < 3 %, RCI and RHI < 0.5 pp."""
    ref, moved = problem, H2Problem(lin, H2Options(road_rolloff_hz=rolloff_hz))
    assert moved.passive.acc_m_per_s2 == pytest.approx(ref.passive.acc_m_per_s2, rel=5e-3)
    assert moved.passive.tyre_deflection_m == pytest.approx(ref.passive.tyre_deflection_m, rel=0.03)
    for p in free[1:4]:
        q = moved.frontier_point(p.budget_rad_per_s, None)
        assert q.rci_improvement_pct == pytest.approx(p.rci_improvement_pct, abs=0.5)
        assert q.rhi_improvement_pct == pytest.approx(p.rhi_improvement_pct, abs=0.5)


def test_deflection_weight_keeps_the_link_near_the_trim_for_free(lin, free):
    p = free[2].point
    assert math.degrees(p.active.link_angle_rad) < 25.0
    assert p.active.suspension_deflection_m < 1.2 * p.passive.suspension_deflection_m
    light = h2_frontier(lin, (4.0,), None, H2Options(deflection_weight=1.0))[0]
    assert light.rci_improvement_pct == pytest.approx(p.rci_improvement_pct, abs=0.2)


@pytest.mark.parametrize("which, reference_pct", [("c_eq", (32.0, 39.0, 45.0)),
                                                   ("2.3 c_eq", (26.0, 33.0, 40.0))])
def test_reference_bound(free, lin_damped, which, reference_pct):
    """The independent measurement: on our plant + 18 Hz + 1.5 ms, RCI about 32 / 39 / 45 % at
    3 / 4 / 5 rad/s rms link rate with RHI between -3 and +6 % (26 / 33 / 40 % at 2.3 c_eq). We
    agree on RCI within 1.5 pp at mu = 0; our RHI spans -7 .. +5 %."""
    points = free[1:4] if which == "c_eq" else h2_frontier(lin_damped, BUDGETS, None)
    for f, ref in zip(points, reference_pct, strict=True):
        assert f.rci_improvement_pct == pytest.approx(ref, abs=1.5)
        assert -8.0 <= f.rhi_improvement_pct <= 6.0
    if which == "2.3 c_eq":  # the more damped plant leaves less to gain
        for a, b in zip(free[1:4], points, strict=True):
            assert b.rci_improvement_pct < a.rci_improvement_pct - 4.0


def test_bad_arguments_raise(lin, problem):
    with pytest.raises(ValueError, match="link_rate"):
        H2Problem(lin, H2Options(link_rate="torque"))
    with pytest.raises(ValueError, match="acc_noise"):
        H2Problem(lin, H2Options(acc_noise=0.0))
    with pytest.raises(ValueError, match="rho"):
        problem.solve(0.0)
    with pytest.raises(ValueError, match="budget"):
        problem.at_budget(-1.0)
