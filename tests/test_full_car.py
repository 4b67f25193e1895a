"""FCL: Drake's full-car linearisation against a 7-DOF linear model of the same car."""

import numpy as np
import pytest

from savgs_drake.linear.full_car import FCL_INPUTS, FCL_OUTPUTS, linearise_full_car
from savgs_drake.linear.seven_dof import seven_dof


@pytest.fixture(scope="module")
def fcl():
    return linearise_full_car(90.0)


def seven_dof_modes():
    """Heave/pitch/roll + four wheels, springs k_eq and dampers c_eq from our corner kinematics."""
    return seven_dof().modes()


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
