"""The hand-derived equivalent models: FECL (seed 3.1.10) and QECL (seed 3.1.9)."""

import json

import numpy as np
import pytest
from savgs_drake.systems.full_car_plant import CORNERS

from savgs_drake.cli import main
from savgs_drake.linear import lti
from savgs_drake.linear.fecl import THESIS_A_SPARSITY, fecl, sparsity_differences
from savgs_drake.linear.full_car import linearise_full_car
from savgs_drake.linear.qecl import corner_qecl
from savgs_drake.linear.seven_dof import seven_dof
from savgs_drake.params import load_vehicle

PARAMETER_KEYS = {"ms", "Ixx", "Iyy", "a_f", "a_r", "t_f", "t_r", "mu_f", "mu_r", "k_f", "c_f", "k_r",
                  "c_r", "kt_f", "ct_f", "kt_r", "ct_r", "alpha_f", "alpha_r"}


@pytest.fixture(scope="module")
def model():
    return fecl()


def test_shapes_order_and_the_printed_sparsity(model):
    assert (model.A.shape, model.B.shape, model.C.shape, model.D.shape) == (
        (19, 19), (19, 10), (15, 19), (15, 10))
    assert model.states[0] == "heave_rate_m_per_s" and model.states[-1] == "rear_right_z_lin_m"
    assert model.inputs[4:6] == ["pitch_torque_Nm", "roll_torque_Nm"]
    assert model.outputs[-3:] == ["heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
                                  "roll_acceleration_rad_per_s2"]
    # Derived from the equations of motion, the pattern is the thesis's listing, entry by entry.
    assert sparsity_differences(model.A, THESIS_A_SPARSITY) == []


def test_modes_are_those_of_an_independent_second_order_7dof_model(model):
    """seven_dof builds M, K, C from the same equivalent properties as second-order matrices;
    the FECL's first-order, thesis-ordered form must have the same modes."""
    ours = [(m["frequency_hz"], m["damping_ratio"]) for m in model.modes()]
    ref = [(m["frequency_hz"], m["damping_ratio"]) for m in seven_dof().modes()]
    np.testing.assert_allclose(ours, ref, rtol=1e-9)
    assert len(ours) == 7  # heave, pitch, roll, four wheel hops (z_lin are integrators)


def test_symmetric_inputs_do_not_roll_and_an_extending_actuator_lifts_its_corner(model):
    G = lti.frequency_response(model.ss(), [0.5, 2.0, 8.0])
    out = {n: model.outputs.index(f"{n}_acceleration_{u}") for n, u in
           (("heave", "m_per_s2"), ("pitch", "rad_per_s2"), ("roll", "rad_per_s2"))}
    pair = [model.inputs.index(f"front_{s}_road_height_rate_m_per_s") for s in ("left", "right")]
    np.testing.assert_allclose(G[out["roll"], pair[0]] + G[out["roll"], pair[1]], 0.0, atol=1e-12)
    lin = [model.inputs.index(f"front_{s}_z_lin_rate_m_per_s") for s in ("left", "right")]
    np.testing.assert_allclose(G[out["roll"], lin[0]] + G[out["roll"], lin[1]], 0.0, atol=1e-12)
    # The front-left actuator extending (through its damper, instantly): the body heaves up, rolls
    # left side up and pitches nose up (our pitch is nose down), Drake's axes.
    D = model.D[:, lin[0]]
    assert D[out["heave"]] > 0 and D[out["roll"]] > 0 and D[out["pitch"]] < 0


def test_against_the_drake_fcl(model):
    """Frequency responses, 0.3-25 Hz, from each corner's road rate and its actuator (z_lin rate =
    -alpha x link rate) to the body accelerations and its own tyre deflection, in magnitude and
    sign (the real part of their ratio at 0.5-2 Hz is positive). Tolerances: heave and
    pitch 1.5 dB, own tyre deflection 2 dB, roll 3 dB (the FECL's roll mode is 3.10 Hz, the Drake
    car's 2.82 Hz; the heave and pitch modes agree within 0.6 % and 1.7 %)."""
    fcl = linearise_full_car(90.0)
    f = np.logspace(np.log10(0.3), np.log10(25.0), 50)
    Ge, Gd = lti.frequency_response(model.ss(), f), lti.frequency_response(fcl.ss(), f)
    p = model.parameters
    tol = {"heave_acceleration_m_per_s2": 1.5, "pitch_acceleration_rad_per_s2": 1.5,
           "roll_acceleration_rad_per_s2": 3.0}
    for c in CORNERS:
        alpha = -(p.alpha_f if c.startswith("front") else p.alpha_r)
        for out, bound in (tol | {f"{c}_tyre_deflection_m": 2.0}).items():
            for e_in, d_in, scale in ((f"{c}_road_height_rate_m_per_s",) * 2 + (1.0,),
                                      (f"{c}_z_lin_rate_m_per_s", f"{c}_link_rate_rad_per_s", alpha)):
                a = Ge[model.outputs.index(out), model.inputs.index(e_in)]
                b = Gd[fcl.outputs.index(out), fcl.inputs.index(d_in)] / scale
                err = np.max(np.abs(20 * np.log10(np.abs(a) / np.abs(b))))
                assert err < bound, (c, out, e_in, err)
                assert np.all(np.real(a / b)[(f > 0.5) & (f < 2.0)] > 0), (c, out, e_in)


def test_cli_fecl_and_qecl(capsys, tmp_path):
    path = tmp_path / "fecl.npz"
    assert main(["fecl", "--json", "--save", str(path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data["parameters"]) == PARAMETER_KEYS
    # Vehicle data from vehicle_gt.yaml; k_eq from the kinematics of the full car's corners (their
    # static load, 43 % of the body on the rear axle, not the quarter car's 313 kg: a little softer).
    assert data["parameters"]["ms"] == load_vehicle().sprung_mass_kg
    assert data["parameters"]["k_r"] == pytest.approx(corner_qecl("rear").parameters["k_eq"], rel=0.01)
    with np.load(path) as npz:
        assert npz["A"].shape == (19, 19) and npz["D"].shape == (15, 10)
        assert list(npz["input_names"])[-1] == "rear_right_z_lin_rate_m_per_s"
    assert main(["qecl", "--corner", "front", "--json"]) == 0
    q = json.loads(capsys.readouterr().out)
    assert q["corner"] == "front" and len(q["modes"]) == 2
    with pytest.raises(SystemExit) as stop:  # the parser refuses it before any work
        main(["fecl", "--save", str(tmp_path / "x.txt")])
    assert stop.value.code == 2
    assert "must end in .npz" in capsys.readouterr().err
