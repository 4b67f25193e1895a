"""Robustness of the full-car schemes to payload and damper spread (issue 12).

The designs stay the nominal car's; the simulated car carries ``payload share x sprung mass`` more
at its sprung centre of mass (springs set for the nominal car, so it sits lower) and dampers
scaled by ``damper scale``. At each point of ``BOX`` (the nominal car and the four corners of
payload 0..+20 %, dampers 0.8..1.2):

* the scheme's closed loop, linearised at the varied car's own trim
  (:func:`savgs_drake.studies.closed_loop.closed_loop`) with the road-equivalent damper (the
  calibrated c, road C's equivalent, times the scale): stable or not, the slowest mode's time
  constant (tau = -h / ln|z| of the largest |z| that is not a held integrator; negative: a
  growth time) and the least damping ratio of the oscillatory modes above 0.5 Hz. Those are the
  robust analysis: how far the closed-loop poles move over the box, next to where they start.
  Beside it, whether the loop is stable with the digressive damper linearised at rest, its
  steepest slope (c0 = c / 0.41, 2.4 x c): the stiffest damper the car ever has, briefly, at each
  reversal of a strut's speed;
* the scheme and the passive car with the same variation on one ISO road: rms heave, pitch and
  roll accelerations, the scheme's improvement on that passive car, and the actuator limits.

The poles are sampled at the box's corners, not bounded over it (a structured-singular-value
bound is not computed here).
"""

import math

import numpy as np

from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig
from savgs_drake.params import load_vehicle
from savgs_drake.studies.closed_loop import closed_loop
from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car
from savgs_drake.studies.parallel import Runner
from savgs_drake.studies.results import Check, short_record
from savgs_drake.studies.robust import MU_FREQUENCIES, mu_case, robust_schemes

BOX = ((0.0, 1.0), (0.0, 0.8), (0.0, 1.2), (0.2, 0.8), (0.2, 1.2))
"""(payload share of the sprung mass, damper scale): the nominal car, then the box's corners."""
BODY = ("heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2", "roll_acceleration_rad_per_s2")
OSCILLATORY_HZ = 0.5
ROBUSTNESS_LENGTH_M = 300.0
"""The road of the chapters' robustness table: the chapter's length, at most this."""


def pole_summary(cl) -> dict:
    """``stable``, the slowest mode's time constant (s; negative: growth) and the least damping
    ratio of the modes above ``OSCILLATORY_HZ`` of a :class:`ClosedLoop`."""
    r = float(np.max(np.abs(cl.moving_eigenvalues)))
    tau = -cl.time_step_s / math.log(r) if r != 1.0 else math.inf
    osc = [m["damping_ratio"] for m in cl.modes(None) if m["frequency_hz"] > OSCILLATORY_HZ]
    return {"stable": cl.stable, "max_abs_eigenvalue": r, "slowest_time_constant_s": tau,
            "least_damping_ratio": float(min(osc)) if osc else None}


def variation_case(scheme, payload_kg, damper_scale, road, seed, length_m, design=None,
                   poles=True) -> dict:
    """One scheme at one variation on ISO road ``road`` (a top-level function of plain arguments,
    for dask workers): the road figures and, for SAVGS schemes (unless ``poles`` is False), the
    closed loop's poles."""
    cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind=road, seed=seed, length_m=length_m),
                        payload_kg=payload_kg, damper_scale=damper_scale)
    prepared = prepare_full_car(cfg, design=design)
    m = simulate_full_car(cfg, prepared).metrics
    design = prepared.design
    out = {"scheme": scheme, "payload_kg": payload_kg, "damper_scale": damper_scale,
           "rms": {k: m[f"rms_{k}"] for k in BODY}, "limits_violated": m["limits_violated"],
           "violations": m["violations"], "link_angle_range_deg": m["link_angle_range_deg"]}
    if design is not None and poles:
        for key, damper in (("poles", "linear"), ("poles_at_rest", "nonlinear")):
            out[key] = pole_summary(closed_loop("full", scheme, damper_model=damper, design=design,
                                                payload_kg=payload_kg, damper_scale=damper_scale))
    return out


def robustness_rows(schemes, designs, *, road="A", seed=0, length_m=300.0,
                    runner: Runner | None = None) -> list:
    """Every SAVGS scheme of ``schemes`` (with ``designs[scheme]``) and the passive car at every
    ``BOX`` point on road ``road``, run by ``runner`` (serial when None): one row per scheme and
    point, with ``improvement_pct`` (heave, pitch, roll) on the passive car with the same
    variation."""
    sprung = load_vehicle().sprung_mass_kg
    rows = variation_rows(schemes, designs, [(share * sprung, scale) for share, scale in BOX],
                          road=road, seed=seed, length_m=length_m, runner=runner, desc="robustness")
    for r in rows:
        r["payload_share"] = r["payload_kg"] / sprung
    return rows


def variation_rows(schemes, designs, points, *, road, seed, length_m, runner: Runner | None = None,
                   poles=True, desc="variations") -> list:
    """Every SAVGS scheme of ``schemes`` and the passive car at every (payload kg, damper scale)
    of ``points`` (:func:`variation_case`, run by ``runner``): one row per scheme and point, with
    ``passive_rms`` and ``improvement_pct`` (heave, pitch, roll) on the passive car with the same
    variation."""
    savgs = [s for s in schemes if s != "passive"]
    cases = [(s, p, d, road, seed, length_m, designs.get(s), poles) for p, d in points
             for s in ("passive", *savgs)]
    results = (runner or Runner()).map(variation_case, cases, desc=desc)
    passive = {(r["payload_kg"], r["damper_scale"]): r for r in results if r["scheme"] == "passive"}
    rows = []
    for r in results:
        if r["scheme"] == "passive":
            continue
        p = passive[(r["payload_kg"], r["damper_scale"])]
        r["passive_rms"] = p["rms"]
        r["improvement_pct"] = {k.split("_")[0]: improvement_pct(p["rms"][k], r["rms"][k]) for k in BODY}
        rows.append(r)
    return rows


def robustness_checks(rows, *, length_m=None) -> list:
    """Per scheme, over the box: :class:`Check` of 'better than the same passive car in heave and
    within the limits everywhere' and of 'closed loop stable everywhere'. ``length_m``: the road
    of the rows; a heave miss on a road shorter than ``ROBUSTNESS_LENGTH_M`` is not judged (a
    broken limit is a miss on any road)."""
    out = []
    short = None if length_m is None else short_record(length_m, ROBUSTNESS_LENGTH_M, "m")
    for s in dict.fromkeys(r["scheme"] for r in rows):
        mine = [r for r in rows if r["scheme"] == s]
        worst = min(mine, key=lambda r: r["improvement_pct"]["heave"])
        broken = [r for r in mine if r["limits_violated"]]
        out.append(Check(f"{s}: beats the passive car with the same payload / damper in rms heave, "
                         "within the limits, over the box",
                         f"least heave improvement {worst['improvement_pct']['heave']:+.1f} % "
                         f"(payload {worst['payload_kg']:.0f} kg, damper x{worst['damper_scale']:g}); "
                         f"limits broken at {len(broken)} of {len(mine)} points",
                         worst["improvement_pct"]["heave"] > 0.0 and not broken,
                         None if broken else short))
        unstable = [r for r in mine if not r["poles"]["stable"]]
        nominal = mine[0]  # BOX starts with the nominal car
        top = max(r["poles"]["max_abs_eigenvalue"] for r in mine)
        at_rest = [r for r in mine if not r["poles_at_rest"]["stable"]]
        out.append(Check(f"{s}: linearised closed loop (road-equivalent damper) stable over the box",
                         f"unstable at {len(unstable)} of {len(mine)} points; max |z| {top:.7f} "
                         f"(nominal {nominal['poles']['max_abs_eigenvalue']:.7f}); with the damper at "
                         f"rest unstable at {len(at_rest)} of {len(mine)}", not unstable))
    return out


def robustness_section(schemes, designs, *, seeds, length_m, runner: Runner | None = None) -> dict:
    """What a chapter adds (chapters 5-7) for its ``schemes`` on road A, the chapter's first seed,
    ``min(length_m, ROBUSTNESS_LENGTH_M)``: ``rows`` (:func:`robustness_rows`), ``checks``
    (:func:`robustness_checks`), the ``road``, ``seed`` and ``length_m`` they ran on, and ``mu``:
    the mu analysis of each scheme that has one (:func:`savgs_drake.studies.robust.mu_case`,
    ``uncertainty.yaml``'s box) (:func:`savgs_drake.reporting.robustness.robustness_markdown`
    formats them)."""
    runner = runner or Runner()
    length = min(length_m, ROBUSTNESS_LENGTH_M)
    savgs = [s for s in schemes if s != "passive"]
    runner.log(f"robustness: {len(savgs)} scheme(s) and passive at {len(BOX)} payload / damper points")
    rows = robustness_rows(savgs, designs, seed=seeds[0], length_m=length, runner=runner)
    with_mu = [s for s in savgs if s in robust_schemes("full")]
    mu = []
    if with_mu:
        runner.log(f"robustness: mu of {', '.join(with_mu)}")
        mu = runner.map(mu_case, [(s, "full", None, None, MU_FREQUENCIES) for s in with_mu], desc="mu")
    return {"rows": rows, "checks": robustness_checks(rows, length_m=length), "road": "A",
            "seed": seeds[0], "length_m": length, "mu": {m["scheme"]: m for m in mu}}
