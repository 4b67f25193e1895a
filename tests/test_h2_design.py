"""H2-SAVGS (issue 22): the H2 bound's frontier controller, made robust, designed and run."""

import json

import numpy as np
import pytest
from savgs_drake.diagrams.schemes import DesignRequest, design_for

from savgs_drake.cli import main
from savgs_drake.synthesis.h2_bound import H2Options, H2Problem
from savgs_drake.synthesis.h2_design import H2Weights, load_h2_weights
from savgs_drake.synthesis.recipes import design_linearisation


@pytest.fixture(scope="module")
def h2_design():
    return design_for("h2-savgs", DesignRequest(car="quarter")).design


def test_design_is_verified_on_its_synthesis_plant(h2_design):
    """The Lyapunov cost of the closed loop equals the Riccati optimum, the loop is stable, the
    budget binds at the packaged rms link rate with RHI not worse than passive, and the controller
    itself is stable and strictly proper (order 10: plant, actuation, road filter, roll-off)."""
    d, w = h2_design, load_h2_weights()
    assert d.verified and d.frontier.budget_binding and d.frontier.rhi_floor_met
    p = d.frontier.point
    assert p.active.link_rate_rad_per_s == pytest.approx(w.link_rate_budget_rad_per_s, rel=1e-3)
    assert p.rhi_improvement_pct >= w.rhi_floor_pct - 1e-6 and p.rci_improvement_pct > 30.0
    assert d.K.nstates == 10 and np.allclose(d.K.D, 0.0) and np.all(d.K.poles().real < 0)
    assert d.h2_norm == pytest.approx(np.sqrt(p.cost))


def test_roll_off_weights_the_command_and_leaves_the_bound_alone():
    """The roll-off is one more plant state; without it the problem is the bound's, to the bit."""
    lin = design_linearisation("rear")
    bound, rolled = H2Problem(lin), H2Problem(lin, H2Options(command_rolloff_hz=(4.0, 120.0)))
    assert rolled.A.shape[0] == bound.A.shape[0] + 1
    np.testing.assert_array_equal(bound.solve(0.01).controller.A, H2Problem(lin).solve(0.01).controller.A)
    # At the same rho the weighted command costs more, so the design asks less link rate.
    assert (rolled.solve(0.01).active.link_rate_rad_per_s
            < bound.solve(0.01).active.link_rate_rad_per_s)
    with pytest.raises(ValueError, match="command_rolloff_hz"):
        H2Options(command_rolloff_hz=(120.0, 4.0)).validate()


def test_bad_weights_are_refused():
    with pytest.raises(ValueError, match="link_rate_budget_rad_per_s"):
        H2Weights(0.0, 0.0, 0.3, 4.0, 120.0, 1e3, 1e-7).validate()
    with pytest.raises(ValueError, match="command_rolloff_pole_hz"):
        H2Weights(4.0, 0.0, 0.3, 4.0, 2.0, 1e3, 1e-7).validate()


def test_cli_design_and_simulate(tmp_path, capsys):
    """``design --scheme h2-savgs`` prints the H2 norm, order and verification and saves the
    controller; ``simulate`` runs it (JSON and every logged signal)."""
    path = tmp_path / "k.npz"
    assert main(["design", "--car", "quarter", "--scheme", "h2-savgs", "--json", "--save",
                 str(path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["verified"] and data["order"] == 10 and data["scheme"] == "h2-savgs"
    assert data["cost"] == pytest.approx(data["cost_riccati"], rel=1e-6)
    assert np.load(path)["K_A"].shape == (10, 10)
    save = tmp_path / "run.npz"
    assert main(["simulate", "--car", "quarter", "--scheme", "h2-savgs", "--road", "random",
                 "--duration", "3", "--json", "--save", str(save)]) == 0
    run = json.loads(capsys.readouterr().out)
    assert not run["limits_violated"] and run["scheme"] == "h2-savgs"
    assert {"time_s", "link_speed_rad_per_s", "sprung_acceleration_m_per_s2"} <= set(np.load(save).files)


def test_stable_part_and_margins_refuse_what_they_cannot_do():
    """A discrete system has no continuous stable part here; a margin needs one name per loop and
    a frequency grid below Nyquist; the relaxation of the synthesis is at least 1."""
    import control

    from savgs_drake.linear.lti import stable_part
    from savgs_drake.studies.closed_loop import loop_margins
    from savgs_drake.synthesis.hinf import solve_hinf

    with pytest.raises(ValueError, match="continuous-time"):
        stable_part(control.ss([[0.5]], [[1.0]], [[1.0]], [[0.0]], 1e-3))
    H = control.ss([[0.5]], [[1.0]], [[1.0]], [[0.0]], 1e-3)
    with pytest.raises(ValueError, match="one name per loop"):
        loop_margins(H, ["a", "b"])
    with pytest.raises(ValueError, match="f_max_hz = 600"):
        loop_margins(H, ["a"], f_max_hz=600.0)
    with pytest.raises(ValueError, match="relax = 0.5"):
        solve_hinf(control.ss([[-1.0]], [[1.0, 1.0]], [[1.0], [1.0]], [[0.0, 0.0], [0.0, 0.0]]),
                   1, 1, gamma_max=10.0, relax=0.5)


def test_full_car_h2_design_is_verified_and_rolls_off():
    """F-H2-SAVGS: a stable controller, a stable synthesis loop with a finite H2 norm (the torque
    inputs left out, so D11 = 0), and the link-rate weight's roll-off: the controller's gain from
    the body accelerations to the link rates falls above 100 Hz."""
    from savgs_drake.synthesis.h2_full_car import TORQUE_INPUTS

    d = design_for("f-h2-savgs", DesignRequest(car="full")).design
    assert d.verified and d.as_json()["controller_unstable_poles"] == 0
    nz = d.P.noutputs - d.n_measurements
    nd = d.P.ninputs - d.n_controls
    assert np.allclose(d.P.D[:nz, :nd], 0.0) and d.P.ninputs == 17 - len(TORQUE_INPUTS)
    gain = [np.linalg.norm(d.K(2j * np.pi * f)[:, 4:], 2) for f in (10.0, 300.0)]
    assert gain[1] < gain[0]
