"""Manoeuvres on the full car: the passive car's steady roll against statics, the PID schemes'
closed loops, and the CLI (PID-SAVGS in a steady corner is checked by the chapter-7 test)."""

import json

import numpy as np
import pytest
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig

from savgs_drake.cli import main
from savgs_drake.linear.fecl import fecl_parameters
from savgs_drake.params import load_vehicle
from savgs_drake.studies.closed_loop import closed_loop
from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car
from savgs_drake.testing import assert_stable


def _run(scheme, manoeuvre, ay):
    cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="flat"), manoeuvre=manoeuvre,
                        lateral_acceleration_m_per_s2=ay)
    return simulate_full_car(cfg, prepare_full_car(cfg)).metrics


def test_passive_steady_roll_is_the_static_roll_of_its_stiffness_and_load_transfer():
    """phi = m_s h a_y / K_phi: the D'Alembert roll moment about the ground over the roll
    stiffness of the four wheel rates (the kinematic k_eq in series with the tyre) at half-track
    lever arms (the body rolls about an axis through its CM, so gravity adds no moment)."""
    ay = 4.0
    p, v = fecl_parameters(), load_vehicle()

    def series(k, kt):
        return k * kt / (k + kt)

    k_phi = (series(p.k_f, p.kt_f) * p.t_f**2 + series(p.k_r, p.kt_r) * p.t_r**2) / 2
    expected = np.degrees(v.sprung_mass_kg * v.cm_height_m * ay / k_phi)
    m = _run("passive", "steady-cornering", ay)
    assert m["roll_angle_steady_deg"] == pytest.approx(expected, rel=0.03)  # left turn: left up
    assert all(lo == pytest.approx(90.0, abs=0.1) and hi == pytest.approx(90.0, abs=0.1)
               for lo, hi in m["link_angle_range_deg"])  # the passive links stay held (0.1 deg)


@pytest.mark.parametrize("scheme", ["pid-savgs", "fe-pid-savgs"])
def test_pid_schemes_are_stable_at_their_trim(scheme):
    """Every mode decays but one integrator at rest: with equal front and rear gains nothing drives
    the warp combination of the four PID increments."""
    cl = closed_loop("full", scheme, damper_model="nonlinear")
    assert_stable(cl)
    assert cl.marginal_integrators == 1


def test_cli_manoeuvre_json_and_npz(tmp_path, capsys):
    out = tmp_path / "run.npz"
    assert main(["simulate", "--car", "full", "--scheme", "passive", "--manoeuvre", "step-steer",
                 "--lateral-acceleration-m-per-s2", "3", "--json", "--save", str(out)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["manoeuvre"] == "step-steer" and data["roll_angle_peak_deg"] > 0.3
    with np.load(out) as z:
        assert {"time_s", "roll_angle_rad", "pitch_angle_rad", "heave_m"} <= set(z.files)
        assert np.degrees(np.max(z["roll_angle_rad"] - z["roll_angle_rad"][0])) == pytest.approx(
            data["roll_angle_peak_deg"], rel=1e-6)
    assert main(["simulate", "--car", "full", "--manoeuvre", "step-steer", "--road", "A"]) != 0
    assert "manoeuvres run on the flat road" in capsys.readouterr().err
