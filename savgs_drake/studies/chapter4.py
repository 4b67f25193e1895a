"""``savgs-drake reproduce chapter4``: the thesis's quarter-car study, passive beside QA-SAVGS.

Runs the 2 Hz sine (0.01 m), the random road (approach 1) on several seeds, the smoothed bump
(0.05 m, 2 m, 5.56 m/s), the one-cycle force and the random force, for both schemes, and the
random-road frontier against the H2 bound; :func:`study_chapter4` returns the runs, their summary
and the targets met or missed (:class:`savgs_drake.studies.results.ChapterResult`).
:mod:`savgs_drake.reporting.chapter4` writes ``report.md`` (tables beside seed Tables 4.2, 4.3 and
the 2 Hz amplitude reductions), ``metrics.json`` and the figures of seed Figs 4.6-4.16. Every
number is from this run.
"""

import copy
import dataclasses as dc

import numpy as np

from savgs_drake import thesis
from savgs_drake.analysis import metrics
from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.studies.damper_calibration import equivalent_coefficient
from savgs_drake.studies.designs import prepare_quarter_car, scheme_design
from savgs_drake.studies.inner_loop import SimulationDiverged
from savgs_drake.studies.parallel import Runner
from savgs_drake.studies.quarter_car import (
    DEFAULT_DURATIONS_S,
    QuarterCarRun,
    case_config,
    simulate_quarter_car,
)
from savgs_drake.studies.results import ChapterResult, Check, explain, short_record
from savgs_drake.studies.robust import MU_FREQUENCIES, mu_case
from savgs_drake.synthesis.h2_bound import h2_frontier
from savgs_drake.synthesis.hinf import design_quarter_car, load_weights
from savgs_drake.synthesis.recipes import design_damper_Ns_per_m, design_linearisation

THESIS = {"random": thesis.CHAPTER4_RANDOM,
          "sine": {"acc_amplitude_m_per_s2": thesis.CHAPTER4_SINE_REDUCTION_PCT,
                   "tyre_deflection_amplitude_m": thesis.CHAPTER4_SINE_REDUCTION_PCT}}
TARGET_RCI_PCT = 30.0
"""Issue 8's random-road target (every seed, records >= 30 s), with RHI not worse than passive;
the thesis's 49.7 % with 27.3 % does not follow from its own model (see the frontier)."""
FRONTIER_ACT3_SCALES = (0.75, 1.0, 1.5, 2.0, 3.0)
"""The weight sweep of the frontier: the link-rate weight W_act3 scaled around the design's."""
FRONTIER_BUDGETS_RAD_PER_S = (1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0)
CASES = ("sine", "random", "bump", "force-sine", "force-random")


def run_case(scheme: str, road: str, *, seed: int = 0, duration_s: float | None = None,
             hinf_weights: str = "", design=None, trim=None, damper_scale: float = 1.0,
             payload_kg: float = 0.0, check_scored: bool = False, **road_kwargs) -> QuarterCarRun:
    """One scheme on one of the chapter-4 cases with its default duration; ``design`` and ``trim``
    are computed (:func:`savgs_drake.studies.designs.prepare_quarter_car`) when not given.
    ``check_scored``: refuse (ParameterError) a record too short for the case's metrics, before
    any work (the CLI's check; otherwise those figures are None)."""
    config = case_config(scheme, road, seed=seed, duration_s=duration_s, hinf_weights=hinf_weights,
                         damper_scale=damper_scale, payload_kg=payload_kg, check_scored=check_scored,
                         **road_kwargs)
    return simulate_quarter_car(config, prepare_quarter_car(config, design=design, trim=trim))


@dc.dataclass
class Chapter4Setup:
    """What every chapter-4 case shares, computed once by the caller: the synthesis plant's damper
    (the road equivalent), the synthesis plant and the QA-SAVGS design."""

    damper_Ns_per_m: float
    linearisation: object
    design: object
    h2_design: object = None
    """H2-SAVGS's design (:mod:`savgs_drake.synthesis.h2_design`), on the same synthesis plant."""


def chapter4_setup(corner: str = "rear") -> Chapter4Setup:
    c = design_damper_Ns_per_m(corner)
    lin = design_linearisation(corner, c)
    return Chapter4Setup(c, lin, scheme_design("qa-savgs", "quarter", corner=corner).design,
                         scheme_design("h2-savgs", "quarter", corner=corner).design)


def run_chapter4(seeds=(0, 1, 2), durations=None, *, runner: Runner | None = None,
                 setup: Chapter4Setup | None = None):
    """Simulate every case for both schemes with ``runner`` (serial when None); ``durations``: the
    record per case (the default ones when None). Returns {case: {"passive": [runs], "qa-savgs":
    [runs]}}."""
    runner = runner or Runner()
    durations = durations or {}
    design = (setup or chapter4_setup()).design
    cases = [(scheme, case, seed, durations.get(case), design if scheme == "qa-savgs" else None)
             for case in CASES for seed in (seeds if case == "random" else (seeds[0],))
             for scheme in ("passive", "qa-savgs")]
    runner.log(f"{len(cases)} runs on {runner.where()}")
    results = runner.map(_case, cases, desc="chapter 4")
    runs = {case: {"passive": [], "qa-savgs": []} for case in CASES}
    for (scheme, case, *_), run in zip(cases, results, strict=True):
        runs[case][scheme].append(run)
    return runs


def _case(scheme, case, seed, duration_s, design=None):
    """One chapter-4 run (a top-level function, so dask workers can run it)."""
    return run_case(scheme, case, seed=seed, duration_s=duration_s, design=design)


def _frontier_case(scale, seed, duration_s, passive, linearisation):
    """QA-SAVGS with W_act3 scaled by ``scale`` on the random road, scored against the ``passive``
    metrics of the same road (a dask-able case), designed on ``linearisation``."""
    w = copy.deepcopy(load_weights(None))
    w.w_act3.gain *= scale
    design = design_quarter_car(linearisation, w)
    try:
        run = run_case("qa-savgs", "random", seed=seed, duration_s=duration_s, design=design)
    except SimulationDiverged as err:
        return {"act3_scale": scale, "gamma": design.gamma, "diverged": str(err)}
    return {"act3_scale": scale, "gamma": design.gamma, "diverged": None,
            **_random_road_row(run, passive)}


def _random_road_row(run, passive) -> dict:
    """A random-road run's RCI and RHI improvements on the ``passive`` metrics of the same road,
    its rms link rate, limits and link-angle range."""
    m = run.metrics
    return {"rci_improvement_pct": improvement_pct(passive["rci_m_per_s2"], m["rci_m_per_s2"]),
            "rhi_improvement_pct": improvement_pct(passive["rhi_m"], m["rhi_m"]),
            "link_rate_rms_rad_per_s": metrics.rms(run.signals["link_speed_rad_per_s"]),
            "limits_violated": m["limits_violated"],
            "link_angle_range_deg": [m["link_angle_min_deg"], m["link_angle_max_deg"]]}


def _beside_case(scheme, seed, duration_s, passive, design, linearisation):
    """``scheme`` on the random road of ``seed``, scored against that road's ``passive`` metrics,
    with the H2 bound at the rms link rate it measured (a dask-able case)."""
    run = run_case(scheme, "random", seed=seed, duration_s=duration_s, design=design)
    row = _random_road_row(run, passive)
    return {"seed": seed, **row,
            "h2_bound_rci_pct": h2_at(row["link_rate_rms_rad_per_s"], linearisation),
            "power_mean_W": run.metrics["power_mean_W"]}


BESIDE = ("h2-savgs", "fuzzy-savgs", "mpc-savgs")
"""The schemes run beside QA-SAVGS on the random roads and placed on the frontier (issue 22)."""
LIMIT_BUMPS_M = (0.05, 0.08, 0.10)
"""Bump heights where H2-SAVGS's links reach their stops: MPC-SAVGS beside it (issue 22)."""
LIMIT_SCHEMES = ("h2-savgs", "mpc-savgs")


def beside_designs(setup: Chapter4Setup) -> dict:
    """The designs of :data:`BESIDE`, by scheme (H2-SAVGS's from ``setup``)."""
    return {"h2-savgs": setup.h2_design,
            **{s: scheme_design(s, "quarter").design for s in BESIDE if s != "h2-savgs"}}


def _limit_case(scheme, height_m, duration_s, design):
    run = run_case(scheme, "bump", bump_height_m=height_m, duration_s=duration_s, design=design)
    m = run.metrics
    return {k: m[k] for k in ("rci_m_per_s2", "rhi_m", "max_abs_acc_m_per_s2", "link_angle_min_deg",
                              "link_angle_max_deg", "max_abs_torque_Nm", "power_mean_W",
                              "limits_violated")}


def run_limits(designs, duration_s=None, *, runner: Runner | None = None) -> list:
    """H2-SAVGS and MPC-SAVGS on the bumps of :data:`LIMIT_BUMPS_M` (the chapter's bump, taller),
    where the links reach their stops: one row per height, each scheme's improvements on the
    passive car's over the same bump, its link range and peak torque. ``duration_s``: the bump's
    record (its default when None)."""
    runner = runner or Runner()
    cases = [(s, h, duration_s, designs.get(s)) for h in LIMIT_BUMPS_M
             for s in ("passive",) + LIMIT_SCHEMES]
    runner.log(f"[limits] {len(cases)} bump runs")
    got = dict(zip([(s, h) for s, h, *_ in cases], runner.map(_limit_case, cases, desc="limits"),
                   strict=True))
    rows = []
    for h in LIMIT_BUMPS_M:
        p = got[("passive", h)]
        row = {"bump_height_m": h}
        for s in LIMIT_SCHEMES:
            m = got[(s, h)]
            row[s] = {"rci_improvement_pct": improvement_pct(p["rci_m_per_s2"], m["rci_m_per_s2"]),
                      "rhi_improvement_pct": improvement_pct(p["rhi_m"], m["rhi_m"]),
                      "peak_acc_improvement_pct": improvement_pct(p["max_abs_acc_m_per_s2"],
                                                                  m["max_abs_acc_m_per_s2"]),
                      "link_angle_range_deg": [m["link_angle_min_deg"], m["link_angle_max_deg"]],
                      "max_abs_torque_Nm": m["max_abs_torque_Nm"], "power_mean_W": m["power_mean_W"],
                      "limits_violated": m["limits_violated"]}
        rows.append(row)
    return rows


def run_beside(runs, durations=None, *, runner: Runner | None = None,
               setup: Chapter4Setup | None = None) -> dict:
    """Each scheme of :data:`BESIDE` on every random-road seed of ``runs`` (the chapter's, for
    their passive metrics): scheme -> {``design``: its design's own figures (H2-SAVGS's on the
    synthesis plant; None for the fuzzy rules), ``rows``: one per seed}."""
    runner = runner or Runner()
    setup = setup or chapter4_setup()
    passive = runs["random"]["passive"]
    designs = beside_designs(setup)
    cases = [(s, p.config.road.seed, (durations or {}).get("random"), p.metrics, designs[s],
              setup.linearisation) for s in BESIDE for p in passive]
    runner.log(f"[{', '.join(BESIDE)}] {len(cases)} random-road runs")
    rows = runner.map(_beside_case, cases, desc="beside")
    return {s: {"design": designs[s].as_json() if hasattr(designs[s], "as_json") else None,
                "rows": [r for (name, *_), r in zip(cases, rows, strict=True) if name == s]}
            for s in BESIDE}


def run_frontier(seed=0, duration_s=None, *, passive=None, runner: Runner | None = None,
                 setup: Chapter4Setup | None = None):
    """The random-road frontier: QA-SAVGS designs over a sweep of the link-rate weight (each one
    simulated on the nonlinear corner, seed ``seed``) beside the H2 bound of the same synthesis
    plant (:mod:`savgs_drake.synthesis.h2_bound`): the best RCI any linear controller with these two
    measurements reaches at each rms link rate, with RHI not worse than passive, and without.
    ``passive``: the passive metrics of that road and seed, when the caller has them."""
    runner = runner or Runner()
    runner.log(f"[frontier] W_act3 x {list(FRONTIER_ACT3_SCALES)}")
    setup = setup or chapter4_setup()
    lin = setup.linearisation
    passive = passive or run_case("passive", "random", seed=seed, duration_s=duration_s).metrics
    sweep = runner.map(_frontier_case, [(k, seed, duration_s, passive, lin)
                                        for k in FRONTIER_ACT3_SCALES], desc="frontier")
    runner.log("[frontier] H2 bound")
    keys = ("budget_rad_per_s", "rci_improvement_pct", "rhi_improvement_pct", "budget_binding",
            "rhi_floor_met")
    bound = {name: [{k: fp.as_json()[k] for k in keys} for fp in h2_frontier(
        lin, FRONTIER_BUDGETS_RAD_PER_S, rhi_floor_pct=floor)]
        for name, floor in (("rhi_not_worse", 0.0), ("no_rhi_floor", None))}
    return {"seed": seed, "duration_s": duration_s or DEFAULT_DURATIONS_S["random"],
            "design_damper_Ns_per_m": setup.damper_Ns_per_m, "sweep": sweep, "h2": bound}


def h2_at(rate_rad_per_s: float, linearisation) -> float:
    """The H2 bound's RCI improvement (%) at one rms link rate, RHI not worse than passive, on the
    synthesis plant ``linearisation``."""
    (fp,) = h2_frontier(linearisation, (rate_rad_per_s,), rhi_floor_pct=0.0)
    return fp.rci_improvement_pct


def damper_equivalents(runs):
    """Per seed, the passive nonlinear damper's equivalent coefficient on the random road."""
    out = []
    for run in runs["random"]["passive"]:
        c_eq = equivalent_coefficient(run.signals["strut_rate_m_per_s"], run.signals["damper_force_N"])
        out.append({"seed": run.config.road.seed, "equivalent_Ns_per_m": c_eq,
                    "strut_rate_rms_m_per_s": metrics.rms(run.signals["strut_rate_m_per_s"])})
    return out


def summarise(runs):
    """Per case and seed: both schemes' metrics and QA-SAVGS's improvements on passive."""
    out = {}
    for case, by_scheme in runs.items():
        rows = []
        for p, a in zip(by_scheme["passive"], by_scheme["qa-savgs"], strict=True):
            imp = {k: improvement_pct(p.metrics[k], a.metrics[k])
                   for k in ("rci_m_per_s2", "max_abs_acc_m_per_s2", "rhi_m", "tyre_deflection_p2p_m",
                             "wk_rms_m_per_s2", "suspension_travel_range_m",
                             "acc_amplitude_m_per_s2", "tyre_deflection_amplitude_m",
                             "acc_settling_time_s")
                   if k in p.metrics and p.metrics[k]}
            rows.append({"seed": p.config.road.seed, "passive": p.metrics,
                         "qa-savgs": a.metrics, "improvement_pct": imp})
        out[case] = rows
    return out


def _short(summary, case):
    """The short-record reason of a check on ``case`` (None on the case's full record)."""
    return short_record(min(r["passive"]["duration_s"] for r in summary[case]), DEFAULT_DURATIONS_S[case])


def limit_checks(rows, short_reason=None) -> list:
    """Issue 22's MPC target on the quarter car: where the links reach their stops (the taller
    bumps), MPC-SAVGS beats H2-SAVGS in RCI and RHI, bump by bump (``short_reason``: the bump's
    record is shorter than its default)."""
    res = []
    for r in rows:
        h2, mpc = r["h2-savgs"], r["mpc-savgs"]
        res.append(Check(
            f"{r['bump_height_m'] * 100:.0f} cm bump: MPC-SAVGS beats H2-SAVGS in RCI and RHI "
            "where the links reach their stops",
            f"RCI {mpc['rci_improvement_pct']:.1f}% vs {h2['rci_improvement_pct']:.1f}%, RHI "
            f"{mpc['rhi_improvement_pct']:.1f}% vs {h2['rhi_improvement_pct']:.1f}%; links "
            "{:.0f}..{:.0f} vs {:.0f}..{:.0f} deg".format(*mpc["link_angle_range_deg"],
                                                          *h2["link_angle_range_deg"]),
            mpc["rci_improvement_pct"] > h2["rci_improvement_pct"]
            and mpc["rhi_improvement_pct"] > h2["rhi_improvement_pct"], short_reason))
        broken = [s for s in LIMIT_SCHEMES if r[s]["limits_violated"]]
        if broken:
            res.append(Check(f"{r['bump_height_m'] * 100:.0f} cm bump: no actuator limit broken",
                             ", ".join(broken), False))
    return res


def checks(summary, chosen=None, h2=None) -> list:
    """The issue's targets as :class:`Check`, each with the measured value, met or missed, and the
    reason of a miss: a record shorter than the case's default one (the records the targets are
    stated on; :func:`savgs_drake.studies.results.short_record`) for the figures of a record (rms,
    amplitudes, settling, mean power), or a recorded miss. A limit broken or a link out of range
    is a miss on any record. ``chosen``: the design's mean figures beside the H2 bound
    (:func:`study_chapter4`), for the stretch target; ``h2``: H2-SAVGS's runs
    (:func:`run_beside`), for its targets (issue 22)."""
    res = []
    rnd = summary["random"]
    rci = [r["improvement_pct"]["rci_m_per_s2"] for r in rnd]
    rhi = [r["improvement_pct"]["rhi_m"] for r in rnd]
    dur = min(r["passive"]["duration_s"] for r in rnd)
    res.append(Check(f"random road RCI improvement >= {TARGET_RCI_PCT:.0f}% (every seed, {dur:.0f} s)",
                     ", ".join(f"{v:.1f}%" for v in rci), all(v >= TARGET_RCI_PCT for v in rci),
                     _short(summary, "random")))
    res.append(Check("random road RHI not worse than passive (every seed)",
                     ", ".join(f"{v:+.1f}%" for v in rhi), all(v >= 0.0 for v in rhi),
                     _short(summary, "random")))
    sine = summary["sine"][0]
    for key, target in THESIS["sine"].items():
        v = sine["improvement_pct"][key]
        res.append(Check(f"2 Hz sine {key} reduction >= {target:.0f}%", f"{v:.1f}%", v >= target,
                         _short(summary, "sine")))
    lo, hi = sine["qa-savgs"]["link_angle_min_deg"], sine["qa-savgs"]["link_angle_max_deg"]
    res.append(Check("2 Hz sine: link within +-30 deg of trim", f"{lo:.1f}..{hi:.1f} deg",
                     lo >= 60.0 and hi <= 120.0))
    b = summary["bump"][0]
    ta, tp = b["qa-savgs"]["acc_settling_time_s"], b["passive"]["acc_settling_time_s"]
    res.append(Check("bump settles faster than passive (|a| < 5% of peak)",
                     f"{ta:.2f} s vs {tp:.2f} s", ta < tp, _short(summary, "bump")))
    broken = [f"{c}" for c, rows in summary.items() for r in rows if r["qa-savgs"]["limits_violated"]]
    res.append(Check("no actuator limit broken", "none" if not broken else ", ".join(broken), not broken))
    for case in ("bump", "random", "force-sine", "force-random"):
        p = max(r["qa-savgs"]["power_mean_W"] for r in summary[case])
        res.append(Check(f"{case}: mean electrical power < 220 W", f"{p:.1f} W", p < 220.0,
                         _short(summary, case)))
    if h2 is not None:
        rows = h2["rows"]
        res.append(Check(
            f"H2-SAVGS random road RCI >= {TARGET_RCI_PCT:.0f}% with RHI not worse than passive "
            "(every seed)", ", ".join(f"{r['rci_improvement_pct']:.1f}% / {r['rhi_improvement_pct']:+.1f}%"
                                      for r in rows),
            all(r["rci_improvement_pct"] >= TARGET_RCI_PCT and r["rhi_improvement_pct"] >= 0.0
                for r in rows), _short(summary, "random")))
        gaps = [r["h2_bound_rci_pct"] - r["rci_improvement_pct"] for r in rows]
        res.append(Check(
            "H2-SAVGS within 3 points of the H2 bound at its own rms link rate (every seed)",
            ", ".join(f"{g:.1f} points below at {r['link_rate_rms_rad_per_s']:.2f} rad/s"
                      for g, r in zip(gaps, rows, strict=True)),
            all(g <= 3.0 for g in gaps), _short(summary, "random")))
        broken = [r["seed"] for r in rows if r["limits_violated"]]
        res.append(Check("H2-SAVGS: no actuator limit broken", "none" if not broken else
                         ", ".join(f"seed {s}" for s in broken), not broken))
    if chosen is not None:
        gap = chosen["h2_bound_rci_pct"] - chosen["rci_pct"]
        res.append(Check(
            f"stretch: mean RCI within 2 points of the H2 bound at the design's rms link rate "
            f"({chosen['link_rate_rms_rad_per_s']:.2f} rad/s: {chosen['h2_bound_rci_pct']:.1f}%)",
            f"{chosen['rci_pct']:.1f}% ({gap:.1f} points below)", gap <= 2.0, _short(summary, "random")))
    return explain("chapter4", res)


def chosen_design(runs, summary, linearisation) -> dict:
    """The chosen design's mean RCI and RHI improvements and rms link rate over the random-road
    seeds, and the H2 bound at that link rate on ``linearisation``."""
    rnd = summary["random"]
    chosen = {"rci_pct": float(np.mean([r["improvement_pct"]["rci_m_per_s2"] for r in rnd])),
              "rhi_pct": float(np.mean([r["improvement_pct"]["rhi_m"] for r in rnd])),
              "link_rate_rms_rad_per_s": float(np.mean([metrics.rms(a.signals["link_speed_rad_per_s"])
                                                        for a in runs["random"]["qa-savgs"]]))}
    chosen["h2_bound_rci_pct"] = h2_at(chosen["link_rate_rms_rad_per_s"], linearisation)
    return chosen


def study_chapter4(*, seeds=(0, 1, 2), durations=None, runner: Runner | None = None,
                   setup: Chapter4Setup | None = None) -> ChapterResult:
    """Chapter 4: every case for both schemes, the frontier, H2-SAVGS on the random roads and the
    targets. ``setup``: the rear corner's :func:`chapter4_setup`, computed here when None.
    ``data``: ``design``, ``setup``, ``seeds``, ``frontier``, ``chosen`` (:func:`chosen_design`),
    ``beside`` (:func:`run_beside`: H2-, FUZZY- and MPC-SAVGS), ``limits`` (:func:`run_limits`)
    ``damper_equivalents`` and ``mu`` (QA-SAVGS's :func:`savgs_drake.studies.robust.mu_case`)."""
    runner = runner or Runner()
    runner.log("design: QA-SAVGS on the road-equivalent linearisation (from the design cache "
               "unless an input changed)")
    setup = setup or chapter4_setup("rear")
    runs = run_chapter4(seeds, durations, runner=runner, setup=setup)
    summary = summarise(runs)
    # The sweep's passive reference is the chapter's own passive run of that seed and road.
    frontier = run_frontier(seeds[0], (durations or {}).get("random"),
                            passive=runs["random"]["passive"][0].metrics, runner=runner, setup=setup)
    chosen = chosen_design(runs, summary, setup.linearisation)
    beside = run_beside(runs, durations, runner=runner, setup=setup)
    limits = run_limits(beside_designs(setup), (durations or {}).get("bump"), runner=runner)
    runner.log("mu analysis of QA-SAVGS on the rear corner's QECL")
    mu = mu_case("qa-savgs", "quarter", None, None, MU_FREQUENCIES)
    data = {"design": setup.design, "setup": setup, "seeds": tuple(seeds), "frontier": frontier,
            "chosen": chosen, "beside": beside, "limits": limits,
            "damper_equivalents": damper_equivalents(runs), "mu": {"qa-savgs": mu}}
    return ChapterResult("chapter4", runs, summary,
                         checks(summary, chosen, beside["h2-savgs"])
                         + explain("chapter4", limit_checks(limits, _short(summary, "bump"))),
                         data)
