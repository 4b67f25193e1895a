"""MPC-SAVGS (issue 22): the QP keeps its constraints, it is H2-SAVGS while none binds, and on a
bump that drives H2-SAVGS's links to their stops it keeps them off, run after run the same."""

import dataclasses as dc
import math

import numpy as np
import pytest
from savgs_drake.diagrams.schemes import DesignRequest, design_for
from savgs_drake.systems.mpc_link_reference import MpcLinkReference

from savgs_drake.params import ParameterError
from savgs_drake.studies.chapter4 import run_case
from savgs_drake.studies.closed_loop import closed_loop
from savgs_drake.synthesis.mpc_design import load_mpc_params

TRIM = math.radians(90.0)
LO, HI = math.radians(10.0), math.radians(170.0)
RATE_MAX = 13.0


@pytest.fixture(scope="module")
def mpc():
    return design_for("mpc-savgs", DesignRequest(car="quarter")).design


def _controller(design):
    return MpcLinkReference(design, time_step_s=design.params.block_s, trim_deflection_m=0.0,
                            trim_angle_rad=TRIM, angle_min_rad=LO, angle_max_rad=HI,
                            link_rate_max_rad_per_s=RATE_MAX)


def test_qp_keeps_the_reference_in_range_and_the_commands_within_the_speed_limit(mpc):
    """From a state whose H2 plan drives the reference past the range's end within the horizon,
    the QP's plan keeps every predicted reference inside (no slack needed) and every command
    within the limit, at some cost; from the trim it leaves H2-SAVGS's plan (all zero moves)."""
    ctl = _controller(mpc)
    n = mpc.n_states
    bound = HI - TRIM - math.radians(mpc.params.angle_margin_deg)
    F = np.append(np.asarray(mpc.F)[0], 0.0)
    z = 8.0 * F / (F @ F)  # an estimate whose command is +8 rad/s
    z[n - 1] = bound - 0.05  # the reference 0.05 rad short of the bound
    assert not ctl.feasible(z)
    plan = ctl.solve(z, np.zeros(mpc.H.shape[0] + 1))
    c, slack = plan[:-1], plan[-1]
    r = mpc.angle_free @ z + mpc.angle_rows @ c
    u = mpc.command_free @ z + mpc.command_rows @ c
    assert slack < 1e-5 and r.max() <= bound + 1e-4 and np.abs(u).max() <= RATE_MAX + 1e-4
    assert (mpc.angle_free @ z).max() > bound + 0.1  # H2-SAVGS's own plan would have passed it
    assert c @ mpc.H @ c > 0
    assert ctl.qp_steps == 1 and ctl.failures == 0 and len(ctl.solve_times_s) == 1
    assert ctl.feasible(np.zeros(n)) and not ctl.solve(np.zeros(n), plan).any()


def test_at_the_trim_the_loop_is_h2_savgs():
    """The closed loop linearised at the trim (no constraint active, c = 0) has H2-SAVGS's
    modes: its own states are H2-SAVGS's controller and integrator, and its plan states are
    deadbeat (z = 0)."""
    ours = closed_loop("quarter", "mpc-savgs").eigenvalues
    h2 = closed_loop("quarter", "h2-savgs").eigenvalues
    moving, h2_moving = ours[np.abs(ours) > 1e-9], h2[np.abs(h2) > 1e-9]
    plan_states = design_for("mpc-savgs", DesignRequest(car="quarter")).design.H.shape[0] + 2
    assert len(ours) - len(moving) == len(h2) - len(h2_moving) + plan_states
    np.testing.assert_allclose(np.sort_complex(moving), np.sort_complex(h2_moving), atol=1e-7)


def test_on_a_tall_bump_mpc_keeps_the_links_off_their_stops_and_repeats(mpc):
    """The 10 cm bump drives H2-SAVGS's links to their stops (0 and 180 deg); MPC-SAVGS keeps
    them inside, with a QP at some steps and none failed, and two runs are the same to the bit."""
    kw = dict(bump_height_m=0.10, duration_s=2.5)
    h2 = run_case("h2-savgs", "bump", **kw).metrics
    runs = [run_case("mpc-savgs", "bump", design=mpc, **kw) for _ in range(2)]
    m = runs[0].metrics
    assert h2["link_angle_min_deg"] < 2.0 and h2["link_angle_max_deg"] > 178.0
    assert m["link_angle_min_deg"] > 2.0 and m["link_angle_max_deg"] < 178.0
    assert not m["limits_violated"]
    slack = runs[0].signals["mpc_angle_slack_rad"]
    assert np.max(slack) < math.radians(5.0)
    for key, a in runs[0].signals.items():
        assert np.array_equal(a, runs[1].signals[key]), key


def test_bad_inputs_are_named(mpc):
    p = load_mpc_params()
    for key, bad in (("block_s", 0.0), ("horizon_blocks", 0), ("angle_margin_deg", 90.0),
                     ("angle_stride", p.horizon_blocks + 1), ("solver_tolerance", 1.0)):
        with pytest.raises(ParameterError, match=key):
            dc.replace(p, **{key: bad}).validate()
    with pytest.raises(ValueError, match="time_step_s = 0.002"):
        MpcLinkReference(mpc, time_step_s=0.002, trim_deflection_m=0.0, trim_angle_rad=TRIM,
                         angle_min_rad=LO, angle_max_rad=HI, link_rate_max_rad_per_s=RATE_MAX)
    wide = dc.replace(mpc, params=dc.replace(mpc.params, angle_margin_deg=45.0))
    with pytest.raises(ValueError, match="angle_margin_deg = 45.0 leaves no room"):
        MpcLinkReference(wide, time_step_s=0.001, trim_deflection_m=0.0, trim_angle_rad=TRIM,
                         angle_min_rad=math.radians(60.0), angle_max_rad=math.radians(120.0),
                         link_rate_max_rad_per_s=RATE_MAX)
    with pytest.raises(ValueError, match="trim_angle_rad"):
        MpcLinkReference(mpc, time_step_s=0.001, trim_deflection_m=0.0, trim_angle_rad=3.5,
                         angle_min_rad=LO, angle_max_rad=HI, link_rate_max_rad_per_s=RATE_MAX)
