"""Whole closed loops linearised at their trims (``linearise --closed-loop``)."""

import json

import numpy as np
import pytest
from pydrake.systems.framework import InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize
from savgs_drake.diagrams.quarter_car import QuarterCarConfig, RoadConfig, make_quarter_car_diagram

from savgs_drake.cli import main
from savgs_drake.linear.closed_loop import linearise_diagram
from savgs_drake.linear.lti import modes
from savgs_drake.studies.closed_loop import closed_loop
from savgs_drake.studies.designs import prepare_quarter_car


def test_jacobian_of_the_discrete_update_is_drakes_linearize_where_that_applies():
    """On a one-group diagram (the passive corner) Drake's Linearize applies: the same A."""
    config = QuarterCarConfig(scheme="passive", road=RoadConfig(kind="flat", duration_s=1.0))
    diagram, handles = make_quarter_car_diagram(config, prepare_quarter_car(config))
    context = diagram.CreateDefaultContext()
    handles.start(context)
    ours = linearise_diagram(diagram, context)
    drake = Linearize(diagram, context, input_port_index=InputPortSelection.kNoInput,
                      output_port_index=OutputPortSelection.kNoOutput,
                      equilibrium_check_tolerance=1e-6).A()
    np.testing.assert_allclose(ours, drake, atol=1e-9)


def test_a_state_off_the_trim_is_refused():
    config = QuarterCarConfig(scheme="passive", road=RoadConfig(kind="flat", duration_s=1.0))
    diagram, handles = make_quarter_car_diagram(config, prepare_quarter_car(config))
    context = diagram.CreateDefaultContext()  # not started: the design pose, not the trim
    with pytest.raises(ValueError, match="not an equilibrium"):
        linearise_diagram(diagram, context)


def _nearest(poles, targets):
    return [float(np.min(np.abs(poles - t)) / abs(t)) for t in targets]


def test_f_savgs_closed_loop_is_stable_and_its_wheel_hop_band_is_the_synthesis_models(f_design):
    """F-SAVGS on the full car with the synthesis model's damper (the nonlinear curve at rest: its
    slope there, c0, is the synthesis plant's coefficient): the sampled nonlinear loop (plant,
    four inner loops and actuators, H-infinity controller, integrators) is stable at its trim,
    and every closed-loop pole of the synthesis LFT F_l(P, K) in the wheel-hop band (10-12 Hz,
    where the inner loops track) has a Drake pole within 5 % (measured 1.0-4.6 %: the 18 Hz lag
    stands for inner loops that carry the stiffer damper's load). Below 3 Hz they part: the
    implemented integrators leak (the 0.5 Hz washout), the synthesis model's do not."""
    design = f_design
    cl = closed_loop("full", "f-savgs", damper_model="nonlinear", design=design)
    assert cl.stable and cl.max_abs_eigenvalue > 0.99
    drake = np.log(cl.eigenvalues[np.abs(cl.eigenvalues) > 1e-12].astype(complex)) / cl.time_step_s
    syn = design.P.lft(design.K_inf, nu=design.n_controls, ny=design.n_measurements)
    band = [m for m in modes(syn.A) if 10.0 < m["frequency_hz"] < 12.0 and m["damping_ratio"] < 0.9]
    assert len(band) >= 5
    targets = [2 * np.pi * m["frequency_hz"] * complex(-m["damping_ratio"],
                                                       np.sqrt(1 - m["damping_ratio"] ** 2))
               for m in band]
    assert max(_nearest(drake, targets)) < 0.05


def test_cli_closed_loop_json(capsys):
    assert main(["linearise", "--closed-loop", "--car", "quarter", "--scheme", "passive",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) == {"car", "scheme", "n_states", "time_step_s", "stable",
                         "max_abs_eigenvalue", "marginal_integrators", "modes"}
    assert data["stable"] and data["n_states"] == 10 and len(data["modes"]) == 5
    zetas = [m["damping_ratio"] for m in data["modes"]]
    assert zetas == sorted(zetas)
    # The body mode of the passive corner (nonlinear damper at rest: its steepest slope).
    assert any(1.5 < m["frequency_hz"] < 3.0 for m in data["modes"])
    assert main(["linearise", "--closed-loop", "--car", "full", "--scheme", "qa-savgs"]) == 2
    assert "--scheme = 'qa-savgs' is not one of" in capsys.readouterr().err
    assert main(["linearise", "--closed-loop", "--car", "quarter", "--scheme", "passive",
                 "--margins"]) == 2
    assert "--margins: --scheme = 'passive' drives no links" in capsys.readouterr().err


def test_cli_closed_loop_margins_json(capsys):
    """``--margins``: one row per link-reference loop and one for all at once; margins that do
    not exist are null."""
    assert main(["linearise", "--closed-loop", "--car", "quarter", "--scheme", "qa-savgs",
                 "--margins", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    corner, every = data["loop_margins"]
    assert corner["loop"] == "corner" and every["loop"] == "all"
    assert set(corner) == {"loop", "gain_margin_db", "phase_margin_deg", "crossover_hz",
                           "delay_margin_ms", "disk_margin", "disk_gain_margin_db",
                           "disk_phase_margin_deg"}
    assert every["gain_margin_db"] is None and every["disk_margin"] == corner["disk_margin"]
    # The disk's gain and phase follow from its size (balanced disk, skew 0).
    a = corner["disk_margin"]
    assert corner["disk_gain_margin_db"] == pytest.approx(20 * np.log10((2 + a) / (2 - a)))
    assert 0.4 < a and corner["delay_margin_ms"] > 5.0
