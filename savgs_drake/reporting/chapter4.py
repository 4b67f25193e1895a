"""The chapter-4 report (:func:`savgs_drake.studies.chapter4.study_chapter4`'s result):
``report.md`` and ``report.html`` (tables beside seed Tables 4.2, 4.3, the 2 Hz amplitude
reductions, the frontier, the targets met or missed with the reason of each miss),
``metrics.json`` and the figures of seed Figs 4.6-4.16 and ``fig_frontier.png``."""


import control
import numpy as np

from savgs_drake.analysis import metrics
from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.analysis.monitor import OperatingPoints, plot_envelope
from savgs_drake.atomic import atomic_savefig
from savgs_drake.params import load_actuator, load_corner, load_inner_loop
from savgs_drake.reporting.figures import pyplot as _plt
from savgs_drake.reporting.html import report_dir, write_report
from savgs_drake.reporting.markdown import checks_table, table
from savgs_drake.reporting.robustness import mu_lines
from savgs_drake.studies.chapter4 import CASES, FRONTIER_ACT3_SCALES, FRONTIER_BUDGETS_RAD_PER_S, THESIS
from savgs_drake.studies.results import ChapterResult
from savgs_drake.synthesis.hinf import lft

FIGURES = ("fig4_6_singular_values.png", "fig4_7_controller_bode.png", "fig_plant_bode.png",
           "fig4_8_sine.png", "fig4_9_road_profile.png", "fig4_10_random.png", "fig4_11_random_psd.png",
           "fig4_12_bump.png", "fig4_13_force_sine.png", "fig_force_random.png",
           "fig4_15_force_random_psd.png", "fig4_16_envelope.png")
"""The figures listed at the report's end (``fig_frontier.png`` is shown in its section)."""


BESIDE_STYLE = {"h2-savgs": ("D", "C2", "H2-SAVGS"), "fuzzy-savgs": ("^", "C4", "FUZZY-SAVGS"),
                "mpc-savgs": ("v", "C5", "MPC-SAVGS")}


def _frontier_plot(plt, frontier, chosen, path, beside=None):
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
    for name, got in (beside or {}).items():
        marker, color, label = BESIDE_STYLE[name]
        rows = got["rows"]
        rci = [r["rci_improvement_pct"] for r in rows]
        axes[0].plot([r["link_rate_rms_rad_per_s"] for r in rows], rci, marker, color=color,
                     label=f"{label} (each seed)")
        axes[1].plot([r["rhi_improvement_pct"] for r in rows], rci, marker, color=color,
                     label=f"{label} (each seed)")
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
    fig.suptitle("random road frontier: QA-, H2- and FUZZY-SAVGS and the H2 bound of the same "
                 "plant")
    fig.tight_layout()
    _save(fig, path)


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


def write_chapter4(out_dir, result: ChapterResult) -> dict:
    """Write ``result``'s report.md, report.html, metrics.json and figures into ``out_dir``;
    returns what metrics.json holds."""
    plt, out = _plt(), report_dir(out_dir)
    runs, summary, d = result.runs, result.summary, result.data
    design, frontier, chosen = d["design"], d["frontier"], d["chosen"]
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
    _frontier_plot(plt, frontier, chosen, out / "fig_frontier.png", d.get("beside"))
    inner = load_inner_loop("chapter4")
    pts = [OperatingPoints(runs[c]["qa-savgs"][0].time_s, runs[c]["qa-savgs"][0].signals)
           for c in ("random", "force-random", "bump", "force-sine")]
    fig, ax = plt.subplots(figsize=(6.5, 5))
    plot_envelope(pts, inner.limits, load_actuator(), labels=["random road", "random force",
                                                              "bump", "force cycle"], ax=ax)
    fig.tight_layout()
    _save(fig, out / "fig4_16_envelope.png")
    report = _report_md(summary, result.checks, design, d["seeds"], frontier, chosen,
                        d["damper_equivalents"], d.get("beside"), d.get("limits"))
    mu = d.get("mu") or {}
    report += "\n".join(["", *mu_lines(mu, out, payload="the corner's payload 0..+20 %",
                                         model="the rear corner's QECL")])
    return write_report(out, "Chapter 4 reproduced", report,
                        {"design": design.as_json(), "summary": summary, "frontier": frontier,
                         "chosen": chosen, "beside": d.get("beside"), "limits": d.get("limits"),
                         "damper_equivalents": d["damper_equivalents"],
                         "mu": {s: m["json"] for s, m in mu.items()}},
                        result.checks)


def _beside_table(got) -> list:
    rows = [(r["seed"], f"{r['rci_improvement_pct']:+.1f}", f"{r['rhi_improvement_pct']:+.1f}",
             f"{r['link_rate_rms_rad_per_s']:.2f}", f"{r['h2_bound_rci_pct']:.1f}",
             f"{r['h2_bound_rci_pct'] - r['rci_improvement_pct']:.1f}", f"{r['power_mean_W']:.0f}",
             "{:.0f}..{:.0f}".format(*r["link_angle_range_deg"]),
             "BROKEN" if r["limits_violated"] else "ok") for r in got["rows"]]
    return table(("seed", "RCI (%)", "RHI (%)", "rms link rate (rad/s)", "H2 bound there (%)",
                  "below the bound (points)", "mean P (W)", "link deg", "limits"), rows)


def _beside_section(beside) -> list:
    """H2- and FUZZY-SAVGS beside the bound (issue 22)."""
    if not beside:
        return []
    j = beside["h2-savgs"]["design"]
    lines = ["", "## H2-SAVGS: the bound's controller, run", "",
             "`h2-savgs` is the H2 (LQG) controller of the bound's problem (`savgs_drake.synthesis."
             "h2_design`, `h2_quarter_car.yaml`: the link washout, a command roll-off from 4 to "
             "120 Hz, a noisier deflection sensor and a 10x deflection weight, for the loop's "
             f"robustness). On the synthesis plant: RCI {j['linear_rci_improvement_pct']:.1f} %, RHI "
             f"{j['linear_rhi_improvement_pct']:+.1f} % at {j['linear_link_rate_rms_rad_per_s']:.2f} "
             f"rad/s rms; H2 norm {j['h2_norm']:.4g}, order {j['order']}, "
             f"{'verified' if j['verified'] else 'NOT verified'}. On the nonlinear corner:", ""]
    lines += _beside_table(beside["h2-savgs"])
    lines += ["", "## FUZZY-SAVGS: skyhook and groundhook, blended by rules", "",
              "`fuzzy-savgs` (`systems/fuzzy_link_reference.py`, `fuzzy_quarter_car.yaml`): four "
              "zero-order Sugeno rules on the estimated body and wheel speeds blend a skyhook and a "
              "groundhook link-rate law; nothing is synthesised. On the nonlinear corner:", ""]
    lines += _beside_table(beside["fuzzy-savgs"])
    if "mpc-savgs" not in beside:
        return lines
    j = beside["mpc-savgs"]["design"]
    lines += ["", "## MPC-SAVGS: H2-SAVGS with the link limits in a QP", "",
              "`mpc-savgs` (`savgs_drake.synthesis.mpc_design`, `systems/mpc_link_reference.py`, "
              "`mpc_quarter_car.yaml`) is H2-SAVGS's controller and reference integrator with a QP "
              f"({j['solver']} through Drake's MathematicalProgram), solved at the steps where "
              "H2-SAVGS's plan would take the link-angle reference within "
              f"{j['horizon_s'] * 1e3:.0f} ms out of the inner loop's range less a margin, or a "
              "command past the speed limit, and changing that plan least: QP "
              f"{j['qp_variables']} variables x {j['qp_constraint_rows']} rows, "
              f"{'verified' if j['verified'] else 'NOT verified'}. On the random roads, where the "
              "limits hardly bind, it scores as H2-SAVGS:", ""]
    return lines + _beside_table(beside["mpc-savgs"])


def _limits_section(rows) -> list:
    """MPC-SAVGS beside H2-SAVGS where the links reach their stops (issue 22)."""
    if not rows:
        return []
    out = []
    for r in rows:
        for s in ("h2-savgs", "mpc-savgs"):
            m = r[s]
            out.append((f"{r['bump_height_m'] * 100:.0f}", s, f"{m['rci_improvement_pct']:+.1f}",
                        f"{m['rhi_improvement_pct']:+.1f}", f"{m['peak_acc_improvement_pct']:+.1f}",
                        "{:.0f}..{:.0f}".format(*m["link_angle_range_deg"]),
                        f"{m['max_abs_torque_Nm']:.0f}", f"{m['power_mean_W']:.0f}",
                        "BROKEN" if m["limits_violated"] else "ok"))
    return ["", "## Where the link limits bind: MPC-SAVGS beside H2-SAVGS on taller bumps", "",
            "The chapter's bump (2 m long, 20 km/h) at 5, 8 and 10 cm: H2-SAVGS's reference is "
            "clamped at the range's ends and its links reach their stops; MPC-SAVGS sees the "
            "range coming. Improvements over passive on the same bump:", ""] + table(
        ("bump (cm)", "scheme", "RCI (%)", "RHI (%)", "peak acc. (%)", "link deg", "peak torque (N m)",
         "mean P (W)", "limits"), out)


def _report_md(summary, checks, design, seeds, frontier, chosen, equivalents, beside=None,
               limits=None):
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
             ""]
    lines += table(("seed", "strut rate rms (m/s)", "equivalent (Ns/m)", "/ c"),
                   [(e["seed"], f"{e['strut_rate_rms_m_per_s']:.4f}", f"{e['equivalent_Ns_per_m']:.0f}",
                     f"{e['equivalent_Ns_per_m'] / c_cal:.2f}") for e in equivalents])
    lines += ["",
              f"## Random road (approach 1, 30.6 m/s), seeds {list(seeds)} (seed Tables 4.2, 4.3)", ""]
    lines += table(("metric", "seed", "passive", "QA-SAVGS", "improvement", "thesis passive",
                    "thesis SAVGS", "thesis improvement"),
                   [(key, r["seed"], f"{r['passive'][key]:.4f}", f"{r['qa-savgs'][key]:.4f}",
                     f"{r['improvement_pct'][key]:+.1f}%", tp, ta, f"{ti}%")
                    for r in summary["random"] for key, (tp, ta, ti) in THESIS["random"].items()])
    s = summary["sine"][0]
    lines += ["", "## 2 Hz sine, 0.01 m (seed 4.4.1: about 65% reduction)", ""]
    lines += table(("amplitude", "passive", "QA-SAVGS", "reduction", "thesis"),
                   [(key, f"{s['passive'][key]:.4g}", f"{s['qa-savgs'][key]:.4g}",
                     f"{improvement_pct(s['passive'][key], s['qa-savgs'][key]):+.1f}%",
                     "~65%" if key != "suspension_deflection_amplitude_m" else "smaller")
                    for key in ("acc_amplitude_m_per_s2", "tyre_deflection_amplitude_m",
                                "suspension_deflection_amplitude_m")])
    every = []
    for case, rows in summary.items():
        for r in rows:
            for scheme in ("passive", "qa-savgs"):
                m = r[scheme]
                every.append((case, r["seed"], scheme, f"{m['rci_m_per_s2']:.3f}",
                              f"{m['max_abs_acc_m_per_s2']:.3f}", f"{m['rhi_m'] * 1e3:.2f} mm",
                              f"{m['tyre_deflection_p2p_m'] * 1e3:.2f} mm", f"{m['wk_rms_m_per_s2']:.3f}",
                              f"{m['suspension_travel_range_m'] * 1e3:.1f} mm",
                              f"{m['link_angle_min_deg']:.1f}..{m['link_angle_max_deg']:.1f}",
                              f"{m['power_mean_W']:.1f}", f"{m['power_peak_W']:.1f}",
                              f"{m['max_abs_torque_Nm']:.1f}", "BROKEN" if m["limits_violated"] else "ok"))
    lines += ["", "## Every case", ""]
    lines += table(("case", "seed", "scheme", "RCI", "max abs acc", "RHI", "tyre p2p", "Wk rms",
                    "susp. range", "link deg", "mean P (W)", "peak P (W)", "max abs T (N m)", "limits"),
                   every)
    lines += ["", "## The frontier: what any linear controller can do here", "",
              "The H2 bound (`savgs_drake.synthesis.h2_bound`): the synthesis plant of this design (the same "
              "linearisation, 18 Hz inner-loop lag and 1.5 ms delay) on the approach-1 road as an "
              "exact shaping filter, measuring sprung acceleration and suspension deflection like "
              "QA-SAVGS, with the cost E[a^2] + rho E[link rate^2] + mu E[tyre^2]; rho is tuned so "
              "that the rms link rate meets each budget and mu is the smallest that keeps RHI not "
              "worse than passive. Every number is a Lyapunov solve of the closed loop. The QA-SAVGS "
              f"points are this design with W_act3 scaled by {list(FRONTIER_ACT3_SCALES)}, each "
              f"simulated on the nonlinear corner (seed {frontier['seed']}, "
              f"{frontier['duration_s']:.0f} s).", ""]
    lines += table(("rms link rate (rad/s)", "H2 RCI, RHI not worse (%)", "H2 RCI, RHI free (%)",
                    "H2 RHI when free (%)"),
                   [(f"{a['budget_rad_per_s']:.1f}", f"{a['rci_improvement_pct']:.1f}"
                     + ("" if a["budget_binding"] else " (budget not binding)"),
                     f"{b['rci_improvement_pct']:.1f}", f"{b['rhi_improvement_pct']:+.1f}")
                    for a, b in zip(frontier["h2"]["rhi_not_worse"], frontier["h2"]["no_rhi_floor"],
                                    strict=True)])
    sweep = []
    for p in frontier["sweep"]:
        if p["diverged"]:
            sweep.append((p["act3_scale"], f"{p['gamma']:.4f}", f"diverged: {p['diverged']}",
                          "-", "-", "-", "-"))
            continue
        lo, hi = p["link_angle_range_deg"]
        sweep.append((p["act3_scale"], f"{p['gamma']:.4f}", f"{p['link_rate_rms_rad_per_s']:.2f}",
                      f"{p['rci_improvement_pct']:+.1f}", f"{p['rhi_improvement_pct']:+.1f}",
                      f"{lo:.0f}..{hi:.0f}", "BROKEN" if p["limits_violated"] else "ok"))
    lines += [""] + table(("W_act3 scale", "gamma", "rms link rate (rad/s)", "RCI (%)", "RHI (%)",
                           "link deg", "limits"), sweep)
    tr = THESIS["random"]
    lines += ["", f"Chosen design (mean over seeds): RCI {chosen['rci_pct']:+.1f} %, RHI "
              f"{chosen['rhi_pct']:+.1f} % at {chosen['link_rate_rms_rad_per_s']:.2f} rad/s rms; the H2 "
              f"bound there is {chosen['h2_bound_rci_pct']:.1f} %. The thesis's claim, RCI "
              f"{tr['rci_m_per_s2'][2]} % together with RHI {tr['rhi_m'][2]} %, lies beyond this bound at "
              f"every rms link rate up to {FRONTIER_BUDGETS_RAD_PER_S[-1]:.0f} rad/s, so no linear "
              "controller with these measurements reaches it on this plant; the thesis's own QCL with "
              "its own weights gives 30-40 % with RHI about flat (README, \"Known defects of the "
              "thesis text\").", "",
              "![frontier](fig_frontier.png)"]
    lines += _beside_section(beside)
    lines += _limits_section(limits)
    lines += ["", "## Targets of the issue", ""] + checks_table(checks)
    lines += ["", "## Figures", ""] + [f"![{n}]({n})" for n in FIGURES]
    return "\n".join(lines) + "\n"
