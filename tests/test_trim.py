"""Trim: static equilibrium of the corner with the link held at an angle."""

import math

import numpy as np
import pytest

from savgs_drake.analysis.trim import TrimError, holding_torque_setter, trim, trim_context, zero_inputs


@pytest.mark.parametrize("angle", [0.0, 45.0, 90.0, 160.0])
def test_tyre_carries_the_weight_and_residual_is_tiny(corner_name, angle):
    res = trim(corner_name, angle)
    assert res.residual < 1e-8
    assert res.tyre_force_N[res.model] == pytest.approx(res.supported_weight_N, rel=1e-9)


def test_holding_torque_is_strut_force_times_lever(corner_params):
    res = trim(corner_params["rear"], 90.0)
    h = res.handles
    f_sd = res.diagram.GetOutputPort("strut_force_N").Eval(res.context)[0]
    # Lever of the strut line about G at 90 deg, from the hardpoints.
    F = h.geometry.link_tip(math.pi / 2)
    E = h.geometry.E
    u = (F - E) / np.linalg.norm(F - E)
    lever = np.cross(F - h.geometry.G, u)[0]
    # Gravity on the 0.2 kg link adds a few mN m.
    assert res.link_torque_Nm["rear"] == pytest.approx(-f_sd * lever, abs=0.05)


def test_velocity_and_torque_drives_trim_alike():
    a = trim("front", 120.0, link_drive="velocity")
    b = trim("front", 120.0, link_drive="torque")
    assert a.link_torque_Nm["front"] == pytest.approx(b.link_torque_Nm["front"], rel=1e-9)


def test_bad_angle_and_no_convergence_are_reported(corner_params):
    with pytest.raises(ValueError, match=r"angle_deg = -5 is outside the allowed range \[0, 180\]"):
        trim("rear", -5)
    from savgs_drake.systems.corner_plant import make_corner_plant

    diagram, handles = make_corner_plant(corner_params["rear"])
    context = diagram.CreateDefaultContext()
    zero_inputs(diagram, context)
    with pytest.raises(TrimError, match="no static equilibrium"):
        trim_context(diagram, context, handles, 90.0, holding_torque_setter(diagram, handles),
                     max_iter=1, tol=0.0)


def test_trim_ships_to_workers_without_its_drake_objects_and_names_a_mismatch():
    import pickle

    res = trim("rear", 90.0)
    back = pickle.loads(pickle.dumps(res))
    assert back.diagram is None and back.context is None and back.handles is None
    assert np.array_equal(back.state, res.state) and back.outputs == res.outputs
    assert res.outputs["suspension_deflection_m"] > 0
    with pytest.raises(ValueError, match="does not match the diagram's"):
        res.check_matches("front", "linear", 90.0)


def test_the_residual_is_the_force_balance_and_an_unbalanced_trim_is_refused():
    """The step's acceleration residual reads 0 at any accepted trim (SAP rounds it away); the
    reported residual is the vertical force balance, and a configuration whose tyres do not carry
    the supported weight is a failed trim, never a result (issue 12, item 15)."""
    import dataclasses as dc

    from savgs_drake.analysis.trim import _balanced

    res = trim("rear", 90.0)
    assert res.as_json()["residual"] == res.residual < 1e-9
    light = dc.replace(res, tyre_force_N={"rear": res.tyre_force_N["rear"] * (1 - 1e-4)})
    assert light.residual == pytest.approx(1e-4, rel=1e-6)
    with pytest.raises(TrimError, match="relative imbalance 0.0001"):
        _balanced(light)


def test_a_geometry_whose_strut_lengthens_in_jounce_is_refused():
    """R_SD < 0 (the pivot G below the strut eye E, so the strut lengthens as the wheel rises)
    used to trim "OK"; it is a corner that cannot carry the car (issue 12, item 5)."""
    import dataclasses as dc

    from savgs_drake.params import ParameterError, load_corner

    rear = load_corner("rear")
    E = rear.hardpoints_m.E
    flipped = dc.replace(rear, hardpoints_m=dc.replace(rear.hardpoints_m, G=[E[0], E[1] - 0.3]))
    with pytest.raises(ParameterError, match=r"installation ratio R_SD = -"):
        trim(flipped.validate(), 90.0)
