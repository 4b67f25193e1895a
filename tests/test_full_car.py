"""FCL: Drake's full-car linearisation against a 7-DOF linear model of the same car."""

import numpy as np
import pytest
from savgs_drake.systems.corner_plant import make_corner_plant
from savgs_drake.systems.full_car_plant import CORNERS, corner_layout, full_car_corner_params

from savgs_drake import lti
from savgs_drake.full_car import FCL_INPUTS, FCL_OUTPUTS, linearise_full_car
from savgs_drake.kinematics import equivalent_properties
from savgs_drake.params import load_vehicle


@pytest.fixture(scope="module")
def fcl():
    return linearise_full_car(90.0)


def seven_dof_modes():
    """Heave/pitch/roll + four wheels, springs k_eq and dampers c_eq from our corner kinematics."""
    v = load_vehicle()
    params = full_car_corner_params(v, *(make_corner_plant(p)[1].params for p in
                                         (_load("front"), _load("rear"))))
    layout = corner_layout(v)
    eq = {a: equivalent_properties(make_corner_plant(params[a])[1], 90.0, table_step_deg=90.0)
          for a in ("front", "rear")}
    n = 7
    M = np.diag([v.sprung_mass_kg, v.Iyy_kg_m2, v.Ixx_kg_m2] + [params[c.split("_")[0]].unsprung_mass_kg
                                                                 for c in CORNERS])
    K, C = np.zeros((n, n)), np.zeros((n, n))
    for i, c in enumerate(CORNERS):
        a = c.split("_")[0]
        x, y = layout[c]
        # Spring between the body point (z - x theta + y phi) and wheel i.
        d = np.zeros(n)
        d[:3] = [1.0, -x, y]
        d[3 + i] = -1.0
        K += eq[a].k_eq_N_per_m * np.outer(d, d)
        C += eq[a].c_eq_Ns_per_m * np.outer(d, d)
        K[3 + i, 3 + i] += params[a].tyre.stiffness_N_per_m
        C[3 + i, 3 + i] += params[a].tyre.damping_Ns_per_m
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    return lti.modes(A, drop_zero=True)


def _load(name):
    from savgs_drake.params import load_corner

    return load_corner(name)


def test_fcl_names_and_stability(fcl):
    assert fcl.inputs == FCL_INPUTS and fcl.outputs == FCL_OUTPUTS
    assert len(fcl.inputs) == 10 and len(fcl.outputs) == 15
    assert np.all(np.linalg.eigvals(fcl.A).real <= 1e-9)


def test_fcl_modes_match_the_seven_dof_model(fcl):
    """Heave, pitch and the four wheel hops within 5 %; roll within 12 %: our roll mode is ~9 %
    lower because in roll the body drags the linkage sideways (camber and contact-point shift under
    vertical-only tyres), which a 7-DOF model with vertical wheel rates cannot see."""
    ours = [m for m in fcl.modes() if m["frequency_hz"] > 0.1]
    ref = seven_dof_modes()
    assert len(ours) == len(ref) == 7
    tolerance = [0.05, 0.05, 0.12, 0.05, 0.05, 0.05, 0.05]  # heave, pitch, roll, 4 wheel hops
    for m, r, tol in zip(ours, ref, tolerance, strict=True):
        assert m["frequency_hz"] == pytest.approx(r["frequency_hz"], rel=tol)
        assert m["damping_ratio"] == pytest.approx(r["damping_ratio"], rel=0.1)
