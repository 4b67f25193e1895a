"""``savgs-drake reproduce chapter4``: the thesis's quarter-car study, passive beside QA-SAVGS.

Runs the 2 Hz sine (0.01 m), the random road (approach 1) on several seeds, the smoothed bump
(0.05 m, 2 m, 5.56 m/s), the one-cycle force and the random force, for both schemes; writes
``report.md`` (tables beside seed Tables 4.2, 4.3 and the 2 Hz amplitude reductions),
``metrics.json`` and the figures of seed Figs 4.6-4.16. Every number is from this run.
"""

import json
from pathlib import Path

import control
import numpy as np

from savgs_drake import metrics
from savgs_drake.atomic import atomic_savefig, atomic_write_text
from savgs_drake.diagrams.quarter_car import quarter_car_design
from savgs_drake.hinf import lft
from savgs_drake.metrics import improvement_pct
from savgs_drake.monitor import OperatingPoints, plot_envelope
from savgs_drake.params import load_actuator, load_inner_loop
from savgs_drake.quarter_car import run_case

THESIS = {
    # seed Table 4.2 / 4.3 and the 2 Hz sine text (4.4.1); SI.
    "random": {"rci_m_per_s2": (1.4330, 0.7213, 49.7), "max_abs_acc_m_per_s2": (4.2013, 2.0718, 50.7),
               "rhi_m": (0.0022, 0.0016, 27.3), "tyre_deflection_p2p_m": (0.0137, 0.0106, 22.6)},
    "sine": {"acc_amplitude_m_per_s2": 65.0, "tyre_deflection_amplitude_m": 65.0},
}
CASES = ("sine", "random", "bump", "force-sine", "force-random")


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def run_chapter4(seeds=(0, 1, 2), progress=print, durations=None):
    """Simulate every case for both schemes. Returns {case: {"passive": [runs], "qa-savgs": [runs]}}."""
    durations = durations or {}
    runs = {}
    for case in CASES:
        case_seeds = seeds if case == "random" else (seeds[0],)
        runs[case] = {"passive": [], "qa-savgs": []}
        for seed in case_seeds:
            for scheme in ("passive", "qa-savgs"):
                progress(f"[{case}] {scheme} seed {seed}")
                runs[case][scheme].append(run_case(scheme, case, seed=seed,
                                                   duration_s=durations.get(case)))
    return runs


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
    for key, target in (("rci_m_per_s2", 49.7), ("rhi_m", 27.3)):
        vals = [r["improvement_pct"][key] for r in rnd]
        checks.append((f"random road {key} improvement >= {target}% (every seed)",
                       ", ".join(f"{v:.1f}%" for v in vals), all(v >= target for v in vals)))
    sine = summary["sine"][0]
    for key in ("acc_amplitude_m_per_s2", "tyre_deflection_amplitude_m"):
        v = sine["improvement_pct"][key]
        checks.append((f"2 Hz sine {key} reduction >= 65%", f"{v:.1f}%", v >= 65.0))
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


def write_chapter4(out_dir, *, seeds=(0, 1, 2), progress=print, durations=None):
    """Run chapter 4 and write report.md, metrics.json and figures into ``out_dir``."""
    plt = _plt()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    runs = run_chapter4(seeds, progress, durations)
    summary = summarise(runs)
    design = quarter_car_design("rear")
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
    inner = load_inner_loop("chapter4")
    pts = [OperatingPoints(runs[c]["qa-savgs"][0].time_s, runs[c]["qa-savgs"][0].signals)
           for c in ("random", "force-random", "bump", "force-sine")]
    fig, ax = plt.subplots(figsize=(6.5, 5))
    plot_envelope(pts, inner.limits, load_actuator(), labels=["random road", "random force",
                                                              "bump", "force cycle"], ax=ax)
    fig.tight_layout()
    _save(fig, out / "fig4_16_envelope.png")
    checks = _checks(summary)
    report = _report_md(summary, checks, design, seeds)
    atomic_write_text(out / "report.md", report)
    data = {"design": design.as_json(), "summary": summary,
            "checks": [{"check": c, "measured": m, "pass": ok} for c, m, ok in checks]}
    atomic_write_text(out / "metrics.json", json.dumps(data, indent=2, default=float) + "\n")
    return data


def _report_md(summary, checks, design, seeds):
    lines = ["# Chapter 4 reproduced: quarter car, passive vs QA-SAVGS", "",
             f"H-infinity design on our linearisation: gamma = {design.gamma:.4f}, controller order "
             f"{design.order} (hinfsyn {design.K_inf.nstates}; thesis: 16 states). Weights: "
             "`systems/models/hinf_quarter_car.yaml` (retuned, see its header; the thesis's are in "
             "`hinf_quarter_car_thesis.yaml`).", "",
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
    lines += ["", "## Targets of the issue", "", "| target | measured | met |", "|---|---|---|"]
    lines += [f"| {c} | {m} | {'yes' if ok else 'NO'} |" for c, m, ok in checks]
    lines += ["", "## Figures", ""] + [f"![{n}]({n})" for n in (
        "fig4_6_singular_values.png", "fig4_7_controller_bode.png", "fig_plant_bode.png",
        "fig4_8_sine.png", "fig4_9_road_profile.png", "fig4_10_random.png", "fig4_11_random_psd.png",
        "fig4_12_bump.png", "fig4_13_force_sine.png", "fig_force_random.png",
        "fig4_15_force_random_psd.png", "fig4_16_envelope.png")]
    return "\n".join(lines) + "\n"
