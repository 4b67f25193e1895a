"""Every shipped design is stable at its trim over the operating box, and its loops keep margins
(``savgs_drake.studies.stability``; issue 22)."""

import numpy as np
import pytest
from savgs_drake.diagrams import schemes

from savgs_drake.studies.closed_loop import closed_loop, loop_margins, open_loop
from savgs_drake.studies.stability import road_equivalent_scale, stability_sweep


def _shipped(car):
    return [n for n in schemes.names(car)
            if schemes.get(n).add.__module__.startswith("savgs_drake.diagrams.schemes.")]


CASES = [(car, name) for car in ("quarter", "full") for name in _shipped(car)]
CORNER_NAMES = {"quarter": ["corner"], "full": ["front_left", "front_right", "rear_left", "rear_right"]}


@pytest.fixture(scope="session")
def road_scales():
    return {f"road-{r}": road_equivalent_scale(r) for r in ("A", "C")}


def test_road_equivalents_lie_between_the_blow_off_and_the_slope_at_rest(road_scales):
    """Road C's equivalent is c (the knee is calibrated so, on road C); road A's strokes are slow,
    so its dampers work near their slope at rest (c0 = 2.44 c; measured 2.16 c)."""
    assert road_scales["road-C"] == pytest.approx(1.0, abs=0.1)
    assert 1.8 < road_scales["road-A"] < 1 / 0.41


@pytest.mark.parametrize("car, scheme", CASES)
def test_closed_loop_is_stable_over_the_box(car, scheme, road_scales):
    """At rest and at roads A and C's damper equivalents, x0.8..1.2, payload 0 and +20 %: every
    mode decays (only the PID's warp integrator may be held), with some damping left."""
    points = stability_sweep(car, [scheme], road_scales=road_scales)
    assert len(points) == 18
    bad = [p for p in points if not p.stable]
    assert not bad, [(p.damper, p.damper_scale, p.payload_kg, p.max_abs_eigenvalue) for p in bad]
    assert all(p.marginal_integrators <= (1 if "pid" in scheme else 0) for p in points)
    zetas = [p.least_damping_ratio for p in points if p.least_damping_ratio is not None]
    assert min(zetas) > 0.03


def test_broken_loop_closes_into_the_closed_loop():
    """The loop broken at the link references (H: drives' references -> scheme's), closed again
    by r_drive = r_scheme, has the closed-loop linearisation's eigenvalues."""
    H = open_loop("quarter", "qa-savgs")
    n = H.ninputs
    A = H.A + H.B @ np.linalg.solve(np.eye(n) - H.D, H.C)
    ours = np.sort_complex(np.linalg.eigvals(A))
    drake = np.sort_complex(closed_loop("quarter", "qa-savgs").eigenvalues)
    np.testing.assert_allclose(ours, drake, atol=1e-8)


@pytest.mark.parametrize("car, scheme", [c for c in CASES if schemes.get(c[1]).actuated])
def test_every_loop_keeps_its_disk_margin(car, scheme):
    """Loop at a time (the others closed) each corner's disk margin is at least 0.4 (+-3.6 dB,
    +-22 deg at once), and all loops perturbed together at least 0.2 (measured: 0.47-1.28 and
    0.22-0.69); a loop takes 2 ms of delay beyond the 1 ms step (measured from 2.5 ms, H2-SAVGS's
    crossover near 100 Hz with the damper at rest)."""
    margins = loop_margins(open_loop(car, scheme), CORNER_NAMES[car])
    assert [m.loop for m in margins] == CORNER_NAMES[car] + ["all"]
    assert all(m.disk_margin >= 0.4 for m in margins[:-1]), [m.as_json() for m in margins]
    assert margins[-1].disk_margin >= 0.2
    for m in margins[:-1]:
        assert m.delay_margin_ms > 2.0 and abs(m.gain_margin_db) > 3.0
