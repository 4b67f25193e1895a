"""``savgs-drake reproduce chapter4``: the thesis's quarter-car study, passive beside QA-SAVGS.

Runs the 2 Hz sine (0.01 m), the random road (approach 1) on several seeds, the smoothed bump
(0.05 m, 2 m, 5.56 m/s), the one-cycle force and the random force, for both schemes; writes
``report.md`` (tables beside seed Tables 4.2, 4.3 and the 2 Hz amplitude reductions),
``metrics.json`` and the figures of seed Figs 4.6-4.16. Every number is from this run.
"""

import copy
import dataclasses as dc
import json
from pathlib import Path

import control
import numpy as np

from savgs_drake import thesis
from savgs_drake.analysis import metrics
from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.analysis.monitor import OperatingPoints, plot_envelope
from savgs_drake.diagrams.quarter_car import QuarterCarConfig, RoadConfig
from savgs_drake.params import load_actuator, load_corner, load_inner_loop
from savgs_drake.reporting.atomic import atomic_savefig, atomic_write_text
from savgs_drake.reporting.html import write_report_html
from savgs_drake.studies.damper_calibration import equivalent_coefficient
from savgs_drake.studies.designs import (
    design_damper_Ns_per_m,
    design_linearisation,
    prepare_quarter_car,
    quarter_car_design,
)
from savgs_drake.studies.inner_loop import SimulationDiverged
from savgs_drake.studies.parallel import map_cases
from savgs_drake.studies.quarter_car import DEFAULT_DURATIONS_S, QuarterCarRun, simulate_quarter_car
from savgs_drake.synthesis.h2_bound import h2_frontier
from savgs_drake.synthesis.hinf import design_quarter_car, lft, load_weights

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
    rc = RoadConfig(kind=road, seed=seed, duration_s=duration_s or DEFAULT_DURATIONS_S.get(road, 10.0),
                    **road_kwargs)
    if check_scored:
        rc.check_scored()
    config = QuarterCarConfig(scheme=scheme, road=rc, hinf_weights=hinf_weights,
                              damper_scale=damper_scale, payload_kg=payload_kg)
    if trim is None or (design is None and scheme != "passive"):
        computed, design = prepare_quarter_car(config, design=design)
        trim = trim or computed
    return simulate_quarter_car(config, design=design, trim=trim)


@dc.dataclass
class Chapter4Setup:
    """What every chapter-4 case shares, computed once by the caller: the synthesis plant's damper
    (the road equivalent), the synthesis plant and the QA-SAVGS design."""

    damper_Ns_per_m: float
    linearisation: object
    design: object


def chapter4_setup(corner: str = "rear") -> Chapter4Setup:
    c = design_damper_Ns_per_m(corner)
    lin = design_linearisation(corner, c)
    return Chapter4Setup(c, lin, quarter_car_design(corner, linearisation=lin))


def _plt():
    import matplotlib.pyplot as plt  # the backend is the caller's (the CLI selects Agg)

    return plt


def run_chapter4(seeds=(0, 1, 2), progress=print, durations=None, *, workers=1, scheduler=None,
                 progress_bar=False, setup: Chapter4Setup | None = None):
    """Simulate every case for both schemes, on ``workers`` processes (or a dask ``scheduler``).
    Returns {case: {"passive": [runs], "qa-savgs": [runs]}}."""
    durations = durations or {}
    design = (setup or chapter4_setup()).design
    cases = [(scheme, case, seed, durations.get(case), design if scheme == "qa-savgs" else None)
             for case in CASES for seed in (seeds if case == "random" else (seeds[0],))
             for scheme in ("passive", "qa-savgs")]
    progress(f"{len(cases)} runs on {workers if scheduler is None else scheduler} worker(s)")
    results = map_cases(_case, cases, workers=workers, scheduler=scheduler, progress=progress_bar,
                        desc="chapter 4")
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
    m = run.metrics
    return {"act3_scale": scale, "gamma": design.gamma, "diverged": None,
            "rci_improvement_pct": improvement_pct(passive["rci_m_per_s2"], m["rci_m_per_s2"]),
            "rhi_improvement_pct": improvement_pct(passive["rhi_m"], m["rhi_m"]),
            "link_rate_rms_rad_per_s": metrics.rms(run.signals["link_speed_rad_per_s"]),
            "limits_violated": m["limits_violated"],
            "link_angle_range_deg": [m["link_angle_min_deg"], m["link_angle_max_deg"]]}


def run_frontier(seed=0, duration_s=None, progress=print, *, passive=None, workers=1,
                 scheduler=None, progress_bar=False, setup: Chapter4Setup | None = None):
    """The random-road frontier: QA-SAVGS designs over a sweep of the link-rate weight (each one
    simulated on the nonlinear corner, seed ``seed``) beside the H2 bound of the same synthesis
    plant (:mod:`savgs_drake.synthesis.h2_bound`): the best RCI any linear controller with these two
    measurements reaches at each rms link rate, with RHI not worse than passive, and without.
    ``passive``: the passive metrics of that road and seed, when the caller has them."""
    progress(f"[frontier] W_act3 x {list(FRONTIER_ACT3_SCALES)}")
    setup = setup or chapter4_setup()
    lin = setup.linearisation
    passive = passive or run_case("passive", "random", seed=seed, duration_s=duration_s).metrics
    sweep = map_cases(_frontier_case, [(k, seed, duration_s, passive, lin)
                                       for k in FRONTIER_ACT3_SCALES],
                      workers=workers, scheduler=scheduler, progress=progress_bar, desc="frontier")
    progress("[frontier] H2 bound")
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


def _frontier_plot(plt, frontier, chosen, path):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    sw = [p for p in frontier["sweep"] if not p["diverged"]]
    for name, style, label in (("rhi_not_worse", "-", "H2 bound, RHI not worse than passive"),
                               ("no_rhi_floor", "--", "H2 bound, RHI free")):
        b = frontier["h2"][name]
        axes[0].plot([p["budget_rad_per_s"] for p in b], [p["rci_improvement_pct"] for p in b],
                     style, color="k", label=label)
        axes[1].plot([p["rhi_improvement_pct"] for p in b], [p["rci_improvement_pct"] for p in b],
                     style, color="k", label=label)
    x = [p["link_rate_rms_rad_per_s"] for p in sw]
    axes[0].plot(x, [p["rci_improvement_pct"] for p in sw], "o", color="C0",
                 label=f"QA-SAVGS, W_act3 x {FRONTIER_ACT3_SCALES} (seed {frontier['seed']})")
    axes[1].plot([p["rhi_improvement_pct"] for p in sw], [p["rci_improvement_pct"] for p in sw], "o",
                 color="C0", label="QA-SAVGS weight sweep")
    for ax, xs in ((axes[0], chosen["link_rate_rms_rad_per_s"]), (axes[1], chosen["rhi_pct"])):
        ax.plot(xs, chosen["rci_pct"], "*", ms=14, color="C3", label="chosen design (mean over seeds)")
    tr = THESIS["random"]
    axes[0].axhline(tr["rci_m_per_s2"][2], color="C1", ls=":", label="thesis claim, RCI 49.7 %")
    axes[1].plot(tr["rhi_m"][2], tr["rci_m_per_s2"][2], "s", color="C1",
                 label="thesis claim (RHI 27.3 %, RCI 49.7 %)")
    axes[0].set_xlabel("rms link rate (rad/s)")
    axes[1].set_xlabel("RHI improvement (%)")
    for ax in axes:
        ax.set_ylabel("RCI improvement (%)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("random road frontier: QA-SAVGS designs and the H2 bound of the same plant")
    fig.tight_layout()
    _save(fig, path)


def summarise(runs):
    """Per-case metrics, improvements and the checks against the thesis's targets."""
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


def _checks(summary):
    """The issue's targets, each with the measured value and pass/fail."""
    checks = []
    rnd = summary["random"]
    rci = [r["improvement_pct"]["rci_m_per_s2"] for r in rnd]
    rhi = [r["improvement_pct"]["rhi_m"] for r in rnd]
    dur = min(r["passive"]["duration_s"] for r in rnd)
    checks.append((f"random road RCI improvement >= {TARGET_RCI_PCT:.0f}% (every seed, {dur:.0f} s)",
                   ", ".join(f"{v:.1f}%" for v in rci), all(v >= TARGET_RCI_PCT for v in rci)))
    checks.append(("random road RHI not worse than passive (every seed)",
                   ", ".join(f"{v:+.1f}%" for v in rhi), all(v >= 0.0 for v in rhi)))
    sine = summary["sine"][0]
    for key, target in THESIS["sine"].items():
        v = sine["improvement_pct"][key]
        checks.append((f"2 Hz sine {key} reduction >= {target:.0f}%", f"{v:.1f}%", v >= target))
    lo, hi = sine["qa-savgs"]["link_angle_min_deg"], sine["qa-savgs"]["link_angle_max_deg"]
    checks.append(("2 Hz sine: link within +-30 deg of trim", f"{lo:.1f}..{hi:.1f} deg",
                   lo >= 60.0 and hi <= 120.0))
    b = summary["bump"][0]
    ta, tp = b["qa-savgs"]["acc_settling_time_s"], b["passive"]["acc_settling_time_s"]
    checks.append(("bump settles faster than passive (|a| < 5% of peak)",
                   f"{ta:.2f} s vs {tp:.2f} s", ta < tp))
    broken = [f"{c}" for c, rows in summary.items() for r in rows if r["qa-savgs"]["limits_violated"]]
    checks.append(("no actuator limit broken", "none" if not broken else ", ".join(broken), not broken))
    for case in ("bump", "random", "force-sine", "force-random"):
        p = max(r["qa-savgs"]["power_mean_W"] for r in summary[case])
        checks.append((f"{case}: mean electrical power < 220 W", f"{p:.1f} W", p < 220.0))
    return checks


def _time_history(plt, case, p, a, path):
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    for run, label in ((p, "passive"), (a, "QA-SAVGS")):
        s = run.signals
        axes[0].plot(run.time_s, s["sprung_acceleration_m_per_s2"], label=label, lw=0.8)
        axes[1].plot(run.time_s, (s["tyre_deflection_m"] - s["tyre_deflection_m"][0]) * 1e3, lw=0.8)
        axes[2].plot(run.time_s, (s["suspension_deflection_m"] - s["suspension_deflection_m"][0]) * 1e3,
                     lw=0.8)
        axes[3].plot(run.time_s, np.degrees(s["link_angle_rad"]), lw=0.8)
    for ax, lab in zip(axes, ("body acc. (m/s^2)", "tyre defl. (mm)", "susp. defl. (mm)",
                              "link angle (deg)"), strict=True):
        ax.set_ylabel(lab)
        ax.grid(True, alpha=0.3)
    axes[0].legend()
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"quarter car, {case}")
    fig.tight_layout()
    _save(fig, path)


def _psd_plot(plt, case, p_runs, a_runs, path):
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for runs, label in ((p_runs, "passive"), (a_runs, "QA-SAVGS")):
        for k, name in enumerate(("sprung_acceleration_m_per_s2", "tyre_deflection_m",
                                  "suspension_deflection_m")):
            spectra = []
            for run in runs:
                f, pxx = metrics.psd(run.signals[name] - run.signals[name][0], run.time_s[1] - run.time_s[0])
                spectra.append(pxx)
            axes[k].semilogx(f, 10 * np.log10(np.mean(spectra, axis=0) + 1e-300), label=label)
    for ax, lab in zip(axes, ("acc. PSD (dB re 1 (m/s^2)^2/Hz)", "tyre defl. PSD (dB re 1 m^2/Hz)",
                              "susp. defl. PSD (dB re 1 m^2/Hz)"), strict=True):
        ax.set_ylabel(lab, fontsize=8)
        ax.set_xlim(0.3, 30)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend()
    axes[-1].set_xlabel("frequency (Hz)")
    fig.suptitle(f"PSDs, {case} (Welch, mean over seeds)")
    fig.tight_layout()
    _save(fig, path)


def _design_plots(plt, design, out):
    f = np.logspace(-1, 2.5, 400)
    K = design.K
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for j, name in enumerate(("from sprung acceleration", "from suspension deflection")):
        H = np.array([K(2j * np.pi * x)[0, j] for x in f])
        axes[j].semilogx(f, 20 * np.log10(np.abs(H)))
        axes[j].set_title(f"controller to link rate, {name}", fontsize=9)
        axes[j].set_xlabel("frequency (Hz)")
        axes[j].set_ylabel("dB")
        axes[j].grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    _save(fig, out / "fig4_7_controller_bode.png")
    G = design.plant_si
    fig, axes = plt.subplots(3, 3, figsize=(11, 8), sharex=True)
    for i in range(3):
        for j in range(3):
            H = np.array([G(2j * np.pi * x)[i, j] for x in f])
            axes[i, j].semilogx(f, 20 * np.log10(np.abs(H) + 1e-300))
            axes[i, j].grid(True, which="both", alpha=0.3)
    for j, n in enumerate(("road rate", "force", "link rate (through inner loop)")):
        axes[0, j].set_title(n, fontsize=9)
    for i, n in enumerate(("tyre defl.", "body acc.", "susp. defl.")):
        axes[i, 0].set_ylabel(f"{n} (dB)")
    fig.suptitle("synthesis plant (our linearisation, SI)")
    fig.tight_layout()
    _save(fig, out / "fig_plant_bode.png")
    Pzw = control.ss(design.P.A, design.P.B[:, :2], design.P.C[:3], design.P.D[:3, :2])
    CL = lft(design.P, design.K_inf, 2, 1)
    CLzw = control.ss(CL.A, CL.B[:, :2], CL.C[:3], CL.D[:3, :2])
    fig, ax = plt.subplots(figsize=(7, 4))
    for sys, style, label in ((Pzw, "-", "open loop"), (CLzw, ":", "closed loop")):
        sv = np.array([np.linalg.svd(sys(2j * np.pi * x), compute_uv=False) for x in f])
        for k in range(sv.shape[1]):
            ax.semilogx(f, 20 * np.log10(sv[:, k]), style, color=f"C{k}",
                        label=label if k == 0 else None)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("singular values (dB)")
    ax.set_title("weighted plant, open vs closed loop (seed Fig 4.6)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    _save(fig, out / "fig4_6_singular_values.png")


def _save(fig, path):
    atomic_savefig(fig, path, dpi=100)


def write_chapter4(out_dir, *, seeds=(0, 1, 2), progress=print, durations=None, workers=1,
                   scheduler=None, progress_bar=False, setup: Chapter4Setup | None = None):
    """Run chapter 4 and write report.md, metrics.json and figures into ``out_dir`` (``setup``:
    the rear corner's :func:`chapter4_setup`, computed here when None)."""
    plt = _plt()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    progress("design: road-equivalent damper, linearisation, H-infinity synthesis")
    setup = setup or chapter4_setup("rear")
    design = setup.design
    runs = run_chapter4(seeds, progress, durations, workers=workers, scheduler=scheduler,
                        progress_bar=progress_bar, setup=setup)
    summary = summarise(runs)
    # The sweep's passive reference is the chapter's own passive run of that seed and road.
    frontier = run_frontier(seeds[0], (durations or {}).get("random"), progress,
                            passive=runs["random"]["passive"][0].metrics, workers=workers,
                            scheduler=scheduler, progress_bar=progress_bar, setup=setup)
    rnd = summary["random"]
    chosen = {"rci_pct": float(np.mean([r["improvement_pct"]["rci_m_per_s2"] for r in rnd])),
              "rhi_pct": float(np.mean([r["improvement_pct"]["rhi_m"] for r in rnd])),
              "link_rate_rms_rad_per_s": float(np.mean([metrics.rms(a.signals["link_speed_rad_per_s"])
                                                        for a in runs["random"]["qa-savgs"]]))}
    chosen["h2_bound_rci_pct"] = h2_at(chosen["link_rate_rms_rad_per_s"], setup.linearisation)
    equivalents = damper_equivalents(runs)
    progress("figures")
    names = {"sine": "fig4_8_sine", "random": "fig4_10_random", "bump": "fig4_12_bump",
             "force-sine": "fig4_13_force_sine", "force-random": "fig_force_random"}
    for case in CASES:
        _time_history(plt, case, runs[case]["passive"][0], runs[case]["qa-savgs"][0],
                      out / f"{names[case]}.png")
    _psd_plot(plt, "random road", runs["random"]["passive"], runs["random"]["qa-savgs"],
              out / "fig4_11_random_psd.png")
    _psd_plot(plt, "random force", runs["force-random"]["passive"], runs["force-random"]["qa-savgs"],
              out / "fig4_15_force_random_psd.png")
    r0 = runs["random"]["passive"][0]
    fig, ax = plt.subplots(figsize=(7, 3))
    ax.plot(r0.time_s, r0.signals["road_height_m"] * 1e3)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("road height (mm)")
    ax.set_title("random road, approach 1, rigid-ring filtered (seed Fig 4.9), seed 0")
    fig.tight_layout()
    _save(fig, out / "fig4_9_road_profile.png")
    _design_plots(plt, design, out)
    _frontier_plot(plt, frontier, chosen, out / "fig_frontier.png")
    inner = load_inner_loop("chapter4")
    pts = [OperatingPoints(runs[c]["qa-savgs"][0].time_s, runs[c]["qa-savgs"][0].signals)
           for c in ("random", "force-random", "bump", "force-sine")]
    fig, ax = plt.subplots(figsize=(6.5, 5))
    plot_envelope(pts, inner.limits, load_actuator(), labels=["random road", "random force",
                                                              "bump", "force cycle"], ax=ax)
    fig.tight_layout()
    _save(fig, out / "fig4_16_envelope.png")
    checks = _checks(summary)
    gap = chosen["h2_bound_rci_pct"] - chosen["rci_pct"]
    checks.append((f"stretch: mean RCI within 2 points of the H2 bound at the design's rms link rate "
                   f"({chosen['link_rate_rms_rad_per_s']:.2f} rad/s: {chosen['h2_bound_rci_pct']:.1f}%)",
                   f"{chosen['rci_pct']:.1f}% ({gap:.1f} points below)", gap <= 2.0))
    report = _report_md(summary, checks, design, seeds, frontier, chosen, equivalents)
    atomic_write_text(out / "report.md", report)
    write_report_html(out, "Chapter 4 reproduced")
    data = {"design": design.as_json(), "summary": summary, "frontier": frontier, "chosen": chosen,
            "damper_equivalents": equivalents,
            "checks": [{"check": c, "measured": m, "pass": ok} for c, m, ok in checks]}
    atomic_write_text(out / "metrics.json", json.dumps(data, indent=2, default=float) + "\n")
    return data


def _report_md(summary, checks, design, seeds, frontier, chosen, equivalents):
    c_lin = frontier["design_damper_Ns_per_m"]
    c_cal = load_corner("rear").damper.linear_Ns_per_m
    lines = ["# Chapter 4 reproduced: quarter car, passive vs QA-SAVGS", "",
             f"H-infinity design on our linearisation: gamma = {design.gamma:.4f}, controller order "
             f"{design.order} (hinfsyn {design.K_inf.nstates}; thesis: 16 states). Weights: "
             "`systems/models/hinf_quarter_car.yaml` (retuned, see its header; the thesis's are in "
             "`hinf_quarter_car_thesis.yaml`).", "",
             "## The damper on this road", "",
             f"The synthesis plant's linear damper is the nonlinear damper's equivalent coefficient "
             f"-E[F v]/E[v^2] on this road, measured on a 60 s passive record of its own seed: "
             f"{c_lin:.0f} Ns/m = {c_lin / c_cal:.2f} x the coefficient c = {c_cal:.0f} Ns/m to which "
             "the curve is calibrated on ISO 8608 C (Table 3.4's rule, `savgs-drake calibrate-damper`):"
             " this road is smoother, so the digressive damper is stiffer here. On the evaluation runs:",
             "", "| seed | strut rate rms (m/s) | equivalent (Ns/m) | / c |", "|---|---|---|---|"]
    lines += [f"| {e['seed']} | {e['strut_rate_rms_m_per_s']:.4f} | {e['equivalent_Ns_per_m']:.0f} | "
              f"{e['equivalent_Ns_per_m'] / c_cal:.2f} |" for e in equivalents]
    lines += ["",
             f"## Random road (approach 1, 30.6 m/s), seeds {list(seeds)} (seed Tables 4.2, 4.3)", "",
             "| metric | seed | passive | QA-SAVGS | improvement | thesis passive | thesis SAVGS "
             "| thesis improvement |",
             "|---|---|---|---|---|---|---|---|"]
    for row in summary["random"]:
        for key, (tp, ta, ti) in THESIS["random"].items():
            lines.append(f"| {key} | {row['seed']} | {row['passive'][key]:.4f} | {row['qa-savgs'][key]:.4f} "
                         f"| {row['improvement_pct'][key]:+.1f}% | {tp} | {ta} | {ti}% |")
    s = summary["sine"][0]
    lines += ["", "## 2 Hz sine, 0.01 m (seed 4.4.1: about 65% reduction)", "",
              "| amplitude | passive | QA-SAVGS | reduction | thesis |", "|---|---|---|---|---|"]
    for key in ("acc_amplitude_m_per_s2", "tyre_deflection_amplitude_m", "suspension_deflection_amplitude_m"):
        lines.append(f"| {key} | {s['passive'][key]:.4g} | {s['qa-savgs'][key]:.4g} | "
                     f"{improvement_pct(s['passive'][key], s['qa-savgs'][key]):+.1f}% | "
                     f"{'~65%' if key != 'suspension_deflection_amplitude_m' else 'smaller'} |")
    lines += ["", "## Every case", "", "| case | seed | scheme | RCI | max abs acc | RHI | tyre p2p | Wk rms "
              "| susp. range | link deg | mean P (W) | peak P (W) | max abs T (N m) | limits |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for case, rows in summary.items():
        for row in rows:
            for scheme in ("passive", "qa-savgs"):
                m = row[scheme]
                lines.append(
                    f"| {case} | {row['seed']} | {scheme} | {m['rci_m_per_s2']:.3f} | "
                    f"{m['max_abs_acc_m_per_s2']:.3f} | {m['rhi_m'] * 1e3:.2f} mm | "
                    f"{m['tyre_deflection_p2p_m'] * 1e3:.2f} mm | {m['wk_rms_m_per_s2']:.3f} | "
                    f"{m['suspension_travel_range_m'] * 1e3:.1f} mm | "
                    f"{m['link_angle_min_deg']:.1f}..{m['link_angle_max_deg']:.1f} | "
                    f"{m['power_mean_W']:.1f} | {m['power_peak_W']:.1f} | {m['max_abs_torque_Nm']:.1f} | "
                    f"{'BROKEN' if m['limits_violated'] else 'ok'} |")
    lines += ["", "## The frontier: what any linear controller can do here", "",
              "The H2 bound (`savgs_drake.synthesis.h2_bound`): the synthesis plant of this design (the same "
              "linearisation, 18 Hz inner-loop lag and 1.5 ms delay) on the approach-1 road as an "
              "exact shaping filter, measuring sprung acceleration and suspension deflection like "
              "QA-SAVGS, with the cost E[a^2] + rho E[link rate^2] + mu E[tyre^2]; rho is tuned so "
              "that the rms link rate meets each budget and mu is the smallest that keeps RHI not "
              "worse than passive. Every number is a Lyapunov solve of the closed loop. The QA-SAVGS "
              f"points are this design with W_act3 scaled by {list(FRONTIER_ACT3_SCALES)}, each "
              f"simulated on the nonlinear corner (seed {frontier['seed']}, "
              f"{frontier['duration_s']:.0f} s).", "",
              "| rms link rate (rad/s) | H2 RCI, RHI not worse (%) | H2 RCI, RHI free (%) | "
              "H2 RHI when free (%) |", "|---|---|---|---|"]
    for a, b in zip(frontier["h2"]["rhi_not_worse"], frontier["h2"]["no_rhi_floor"], strict=True):
        lines.append(f"| {a['budget_rad_per_s']:.1f} | {a['rci_improvement_pct']:.1f}"
                     f"{'' if a['budget_binding'] else ' (budget not binding)'} | "
                     f"{b['rci_improvement_pct']:.1f} | {b['rhi_improvement_pct']:+.1f} |")
    lines += ["", "| W_act3 scale | gamma | rms link rate (rad/s) | RCI (%) | RHI (%) | link deg | limits |",
              "|---|---|---|---|---|---|---|"]
    for p in frontier["sweep"]:
        if p["diverged"]:
            lines.append(f"| {p['act3_scale']} | {p['gamma']:.4f} | diverged: {p['diverged']} | - | - | - "
                         "| - |")
            continue
        lo, hi = p["link_angle_range_deg"]
        lines.append(f"| {p['act3_scale']} | {p['gamma']:.4f} | {p['link_rate_rms_rad_per_s']:.2f} | "
                     f"{p['rci_improvement_pct']:+.1f} | {p['rhi_improvement_pct']:+.1f} | "
                     f"{lo:.0f}..{hi:.0f} | {'BROKEN' if p['limits_violated'] else 'ok'} |")
    tr = THESIS["random"]
    lines += ["", f"Chosen design (mean over seeds): RCI {chosen['rci_pct']:+.1f} %, RHI "
              f"{chosen['rhi_pct']:+.1f} % at {chosen['link_rate_rms_rad_per_s']:.2f} rad/s rms; the H2 "
              f"bound there is {chosen['h2_bound_rci_pct']:.1f} %. The thesis's claim, RCI "
              f"{tr['rci_m_per_s2'][2]} % together with RHI {tr['rhi_m'][2]} %, lies beyond this bound at "
              f"every rms link rate up to {FRONTIER_BUDGETS_RAD_PER_S[-1]:.0f} rad/s, so no linear "
              "controller with these measurements reaches it on this plant; the thesis's own QCL with "
              "its own weights gives 30-40 % with RHI about flat (seed README, known defects). "
              "![frontier](fig_frontier.png)"]
    lines += ["", "## Targets of the issue", "", "| target | measured | met |", "|---|---|---|"]
    lines += [f"| {c} | {m} | {'yes' if ok else 'NO'} |" for c, m, ok in checks]
    lines += ["", "## Figures", ""] + [f"![{n}]({n})" for n in (
        "fig_frontier.png", "fig4_6_singular_values.png", "fig4_7_controller_bode.png", "fig_plant_bode.png",
        "fig4_8_sine.png", "fig4_9_road_profile.png", "fig4_10_random.png", "fig4_11_random_psd.png",
        "fig4_12_bump.png", "fig4_13_force_sine.png", "fig_force_random.png",
        "fig4_15_force_random_psd.png", "fig4_16_envelope.png")]
    return "\n".join(lines) + "\n"
