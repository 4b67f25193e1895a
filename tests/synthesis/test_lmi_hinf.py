"""LMI H-infinity synthesis: it reaches the Riccati bisection's optimum, moves the closed-loop poles
into a region the Riccati design leaves, holds one controller over a payload polytope, and refuses
what it cannot do. Every norm is re-measured here on F_l(P, K), not read from the solution."""

import dataclasses as dc

import control
import numpy as np
import pytest

from savgs_drake.linear.corner import LinearCorner
from savgs_drake.linear.qecl import OUTPUT_NAMES, corner_qecl, qecl
from savgs_drake.synthesis.hinf import (
    InfeasibleSynthesis,
    generalised_plant,
    lft,
    load_weights,
    peak_gain,
    solve_hinf,
)
from savgs_drake.synthesis.lmi_hinf import SOLVERS, PoleRegion, lmi_hinf
from savgs_drake.synthesis.recipes import design_corner, design_linearisation

PAYLOAD_KG = 100.0


def closed_loop(P, K, nmeas=2, ncon=1):
    cl = lft(P, K, nmeas, ncon)
    return peak_gain(cl), np.linalg.eigvals(cl.A)


def damping(poles):
    return float(np.min(-poles.real / np.abs(poles)))


@pytest.fixture(scope="module")
def quarter_car():
    """The QA-SAVGS generalised plant (the Riccati design's, 15 states) and its Riccati optimum."""
    w = load_weights()
    P = generalised_plant(design_linearisation("rear"), w)[0]
    return P, solve_hinf(P, 2, 1, w.gamma_max, relax=None)


@pytest.fixture(scope="module")
def lmi_design(quarter_car):
    return lmi_hinf(quarter_car[0], 2, 1)


def small_plant():
    """Two states, x1 (at -1) not reachable from u; z = [x1 + x2, u], y = x1 + x2 + w1."""
    return control.ss(np.diag([-1.0, -2.0]), [[1.0, 0.0], [1.0, 1.0]],
                      [[1.0, 1.0], [0.0, 0.0], [1.0, 1.0]], [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]])


def qecl_plant(payload_kg, weights=None):
    """The QA-SAVGS generalised plant on the rear corner's QECL (physical states, so the vertices
    share their coordinates) with ``payload_kg`` more sprung mass; its input is the link rate
    (z_lin rate = alpha x link rate)."""
    p = corner_qecl(design_corner("rear")).parameters
    A, B, C, D = qecl(p["ms"] + payload_kg, p["mu"], p["k_eq"], p["c_eq"], p["kt"], p["ct"])
    S = np.diag([1.0, 1.0, p["alpha"]])
    lin = LinearCorner("rear", 90.0, A, B @ S, C, D @ S, ["road_rate", "force", "link_rate"],
                       OUTPUT_NAMES, discrete=())
    return generalised_plant(lin, weights or load_weights())[0]


def test_the_lmi_design_reaches_the_riccati_optimum(quarter_car, lmi_design):
    P, riccati = quarter_car
    gain, _ = closed_loop(P, lmi_design.K)
    assert gain.stable and gain.ab13dd_agrees
    assert gain.norm == pytest.approx(lmi_design.gamma, rel=1e-9)
    assert gain.norm == pytest.approx(riccati.gamma_opt, rel=0.01)
    assert gain.norm <= lmi_design.gamma_lmi * 1.001


@pytest.mark.parametrize("solver", sorted(SOLVERS))
def test_every_solver_reaches_the_optimum_of_a_small_plant(solver):
    """CSDP gets the LMIs' dual, Clarabel and SCS the primal: one optimum (the Riccati
    bisection's to 1e-6)."""
    P = small_plant()
    riccati = solve_hinf(P, 1, 1, 100.0, relax=None, tol=1e-6)
    sol = lmi_hinf(P, 1, 1, solver=solver)
    gain, _ = closed_loop(P, sol.K, 1, 1)
    assert gain.stable and gain.norm == pytest.approx(riccati.gamma_opt, rel=1e-5)
    assert sol.gamma_lmi == pytest.approx(riccati.gamma_opt, rel=1e-4)


def test_a_damping_floor_the_riccati_design_breaks_is_met_at_a_price(quarter_car, lmi_design):
    P, riccati = quarter_car
    region = PoleRegion(min_damping_ratio=0.5)
    assert damping(closed_loop(P, riccati.K)[1]) < region.min_damping_ratio
    sol = lmi_hinf(P, 2, 1, pole_region=region)
    gain, poles = closed_loop(P, sol.K)
    assert gain.stable and damping(poles) >= region.min_damping_ratio - 1e-6
    assert sol.min_damping_ratio == pytest.approx(damping(poles))
    price = gain.norm / lmi_design.gamma - 1
    assert gain.norm >= lmi_design.gamma, f"the damping floor's price: {100 * price:+.1f} % gamma"
    assert gain.norm <= sol.gamma_lmi * 1.001


def test_one_controller_holds_the_payload_polytope():
    """Nominal and +100 kg sprung mass: the lag and the delay put the link rate into the actuator
    states only and W_act1, W_act2 are strictly proper, so B2, C2, D12, D21 are the vertices'
    common part and A, B1 vary. The bound holds at both vertices and inside the hull (the
    midpoint of the two realisations), where no LMI was posed."""
    P0, P1 = qecl_plant(0.0), qecl_plant(PAYLOAD_KG)
    assert not np.allclose(P0.A, P1.A) and not np.allclose(P0.B, P1.B)
    sol = lmi_hinf(P0, 2, 1, vertices=[P1])
    middle = control.ss((P0.A + P1.A) / 2, (P0.B + P1.B) / 2, (P0.C + P1.C) / 2, (P0.D + P1.D) / 2)
    norms = []
    for P in (P0, P1, middle):
        gain, _ = closed_loop(P, sol.K)
        assert gain.stable and gain.norm <= sol.gamma_lmi * 1.001
        norms.append(gain.norm)
    assert norms[:2] == pytest.approx(list(sol.vertex_norms), rel=1e-9)
    assert sol.gamma == norms[0]


def test_a_payload_polytope_without_the_inner_loop_lag_is_refused():
    """With an ideal link velocity the link rate drives the sprung mass directly (c_eq / m_s):
    B2 depends on the payload and common controller variables would give no single controller."""
    ideal = dc.replace(load_weights(), inner_loop_lag_hz=0.0)
    with pytest.raises(ValueError, match=r"vertices\[0\]\.B2 differs from P's"):
        lmi_hinf(qecl_plant(0.0, ideal), 2, 1, vertices=[qecl_plant(PAYLOAD_KG, ideal)])


def test_vertices_of_other_dimensions_are_refused(quarter_car):
    with pytest.raises(ValueError, match=r"vertices\[0\] has 5 states"):
        lmi_hinf(quarter_car[0], 2, 1, vertices=[control.rss(5, 6, 5)])


def test_a_region_no_controller_reaches_is_infeasible():
    """x1 at -1 is not reachable from u: no controller brings it into the disk of radius 0.5."""
    P = small_plant()
    for solver in ("csdp", "clarabel"):
        with pytest.raises(InfeasibleSynthesis, match=rf"no solution of the LMIs.*{solver} returns k"):
            lmi_hinf(P, 1, 1, solver=solver, pole_region=PoleRegion(0.0, max_speed_rad_per_s=0.5))


def test_an_unknown_solver_is_named_with_the_allowed_ones():
    with pytest.raises(ValueError, match=r"solver = 'mosek' is not one of \['clarabel', 'csdp', 'scs'\]"):
        lmi_hinf(small_plant(), 1, 1, solver="mosek")


@pytest.mark.parametrize("kwargs, field", [({"min_damping_ratio": 1.0}, "min_damping_ratio"),
                                           ({"min_damping_ratio": 0.2, "max_speed_rad_per_s": 0.0},
                                            "max_speed_rad_per_s"),
                                           ({"min_damping_ratio": 0.2, "min_decay_rad_per_s": -1.0},
                                            "min_decay_rad_per_s")])
def test_a_bad_pole_region_is_refused(kwargs, field):
    with pytest.raises(ValueError, match=field):
        PoleRegion(**kwargs)
