"""FE-SAVGS (seed 6.2-6.3): verified synthesis on the FECL and the scheme on the Drake car."""

import numpy as np
import pytest
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig

from savgs_drake.params import models_dir
from savgs_drake.studies.closed_loop import closed_loop
from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car
from savgs_drake.synthesis.hinf import GAMMA_TOL
from savgs_drake.synthesis.hinf_fe_savgs import design_fe_savgs, fecl_closed_loop, load_fe_weights
from savgs_drake.synthesis.recipes import AXLES, Q2_DESIGN_RELAXATION, AxleDesigns, quarter_car_design
from savgs_drake.testing import assert_stable


@pytest.fixture(scope="module")
def design(fe_design):
    return fe_design


def test_synthesis_reaches_its_gamma(design):
    d = design.hinf
    assert d.closed_loop.verifies(d.gamma) and d.closed_loop.ab13dd_agrees
    assert d.gamma_opt / (1 + GAMMA_TOL) <= d.closed_loop.norm < d.gamma
    assert d.K.ninputs == 11 and d.K.noutputs == 4 and np.allclose(d.K.D, 0.0)
    # The published set (no loop delay, W_act / 3) is also solvable with the same regularisations.
    thesis = design_fe_savgs(design.fecl, load_fe_weights(models_dir() / "hinf_fe_savgs_thesis.yaml"))
    assert thesis.closed_loop.verifies(thesis.gamma)


@pytest.mark.parametrize("damper_model", ["linear", "nonlinear"])
def test_closed_loop_on_the_drake_car_is_stable_at_its_trim(design, damper_model):
    """The sampled loop (plant, inner loops, conversions, controller, integrators), linearised at
    the trim; the nonlinear damper enters with its steepest slope (at rest)."""
    cl = closed_loop("full", "fe-savgs", damper_model=damper_model, design=design)
    assert_stable(cl)


def test_a_short_road_keeps_every_limit(design):
    config = FullCarConfig(scheme="fe-savgs", road=FullCarRoadConfig(kind="A", length_m=60.0))
    m = simulate_full_car(config, prepare_full_car(config, design=design)).metrics
    assert not m["limits_violated"], m["violations"]
    assert all(0.0 <= lo and hi <= 160.0 for lo, hi in m["link_angle_range_deg"])


def _z_lin_range_m(table):
    beta = np.array(table.beta_m)
    sel = np.degrees(table.angle_rad) <= 160.0
    b0 = np.interp(table.trim_angle_rad, table.angle_rad, beta)
    return (b0 - beta[sel]).min(), (b0 - beta[sel]).max()


def test_the_linear_design_asks_z_lin_a_link_can_give_on_road_a_but_not_on_road_c(design):
    """Why W_trk is 3000 x the published one: the design on its own FECL, driven by ISO road
    rates, keeps the equivalent actuators inside what a link gives over 0..160 deg on road A; on
    road C (4 x rougher) it asks for more, which is where FE-SAVGS on the car falls behind."""
    import control
    from savgs_drake.diagrams.full_car import road_profiles

    from savgs_drake.params import load_vehicle

    cl = fecl_closed_loop(design.fecl, design.hinf)
    assert np.max(np.linalg.eigvals(cl.A).real) < 0.0
    reach = min(min(-lo, hi) for lo, hi in map(_z_lin_range_m, design.tables.values()))
    assert 0.015 < reach < 0.03  # rear: -0.017..+0.019 m
    peaks = {}
    for road in ("A", "C"):
        t, z, _ = road_profiles(FullCarRoadConfig(kind=road, length_m=200.0),
                                load_vehicle().wheelbase_m)
        rates = np.gradient(z, t[1] - t[0], axis=1)
        inputs = np.vstack([rates, np.zeros((2, len(t)))])
        y = control.forced_response(control.sample_system(cl, t[1] - t[0], "foh"), t, inputs).outputs
        peaks[road] = np.abs(y[3:7]).max()
    assert peaks["A"] < 0.9 * reach < peaks["C"]


def _attitude_compliance_ratio(design, t_s):
    """Pitch and roll angle per N m of a step of pitch / roll torque on the design's own linear
    loop (FECL + controller), over the passive FECL's (z_lin held), at the times ``t_s``."""
    import control

    cl = fecl_closed_loop(design.fecl, design.hinf)
    m = design.fecl
    passive = control.ss(m.A, m.B[:, 4:6], np.eye(len(m.states))[[1, 2]], np.zeros((2, 2)))
    t = np.linspace(0.0, 4.0, 4001)
    idx = np.round(np.asarray(t_s) / (t[1] - t[0])).astype(int)
    ratios = {}
    for k, (name, inp) in enumerate((("pitch", 4), ("roll", 5))):
        # angle = integral of the rate output (the torque step's response)
        ours = np.cumsum(control.step_response(cl, t, input=inp).outputs[-2 + k]) * (t[1] - t[0])
        ref = np.cumsum(control.step_response(passive, t, input=k).outputs[k]) * (t[1] - t[0])
        ratios[name] = ours[idx] / ref[idx]
    return ratios


def test_the_design_keeps_the_quasi_static_attitude_of_the_passive_car(design):
    """Why W_trk is 30000 x the published one: a design that minimises body accelerations alone
    yields to a lasting roll or pitch moment (cornering, braking) - with W_trk x 3000 its own loop
    rolled 9.8 x the passive car per N m 2 s after a step of roll torque. A tracking weight that
    binds at low frequency keeps the response within 2 x of passive after 1 s."""
    for name, ratio in _attitude_compliance_ratio(design, [1.0, 2.0, 4.0]).items():
        assert np.all((0.5 < ratio) & (ratio < 2.0)), (name, ratio)


def test_the_fe_pid_design_does_not_yield_to_a_manoeuvre_moment(design, fe_pid_design):
    """FE-PID-SAVGS's own FE design (W_trk x 150000, ``hinf_fe_pid_savgs.yaml``): in the 0.5-4 s
    a step steer or a braking takes to build its roll or pitch, the chapter-6 design rolls more
    than 1.5 x the passive car per N m (measured 2.1 x at 0.5 s), which the attitude PID cannot
    undo through the z_lin references; this one stays within 1.2 x (measured 1.01 x roll, 0.86 x
    pitch)."""
    t = [0.5, 1.0, 2.0, 4.0]
    ours = _attitude_compliance_ratio(fe_pid_design.fe, t)
    chapter6 = _attitude_compliance_ratio(design, t)
    assert chapter6["roll"][0] > 1.5, chapter6
    for name, ratio in ours.items():
        assert np.all((0.5 < ratio) & (ratio < 1.2)), (name, ratio)


def test_q2_savgs_is_q1_savgs_through_the_equivalent_model_at_the_trim(q2_design):
    """Q2-SAVGS designs each axle on its QECL (hand-derived, road-equivalent damper) and applies
    it through alpha^-1; the same weights and gamma on the Drake linearisation with the same
    damper (Q1-SAVGS's recipe but for the damper) give the full car's closed loop the same slow
    modes: at the trim alpha^-1 is the design's own scaling and the corner models agree (modes
    within 0.3 %). Both are stable (the controllers are their central ones' stable parts; the
    central ones drifted at +0.1..+0.9 /s), their modes of 1-3 rad/s within 5 %. A short road
    keeps every limit. (Away from the trim the two differ: alpha(theta) falls towards the hump's
    ends.)"""
    q2 = q2_design
    assert all(h.closed_loop.verifies(h.gamma) for h in q2.hinf.values())
    q1 = AxleDesigns(*(quarter_car_design(axle, relax=Q2_DESIGN_RELAXATION) for axle in AXLES))
    slow = {}
    for scheme, design in (("q1-savgs", q1), ("q2-savgs", q2)):
        cl = closed_loop("full", scheme, design=design)
        assert cl.stable
        s = np.log(cl.eigenvalues[np.abs(cl.eigenvalues) > 1e-12].astype(complex)) / cl.time_step_s
        slow[scheme] = np.sort(s[np.abs(s) < 3.0].real)
    assert len(slow["q1-savgs"]) == len(slow["q2-savgs"]) >= 3
    fast = np.abs(slow["q1-savgs"]) > 1.0
    np.testing.assert_allclose(slow["q2-savgs"][fast], slow["q1-savgs"][fast], rtol=0.05)
    # The slowest (the links' drift back to the trim, 0.04-0.4 /s) within 20 % (measured 14.5 %).
    np.testing.assert_allclose(slow["q2-savgs"][~fast], slow["q1-savgs"][~fast], rtol=0.2)
    road = FullCarRoadConfig(kind="A", length_m=40.0, seed=2)
    config = FullCarConfig(scheme="q2-savgs", road=road)
    assert not simulate_full_car(config, prepare_full_car(config, design=q2)).metrics["limits_violated"]
