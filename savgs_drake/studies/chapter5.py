"""``savgs-drake reproduce chapter5``: full car, passive beside Q1-SAVGS and F-SAVGS (seed 5.4).

ISO 8608 roads A and C at 100 km/h (1 km by default, several seeds) and the left-side bump at
20 km/h (5 cm, 2 m); report.md with tables beside seed Tables 5.2-5.3, metrics.json, PSD figures as
seed Figs 5.7-5.10, time histories (5.11-5.13) and the four actuators' torque-speed envelope (5.14).
Every number is from this run.
"""

import json
from pathlib import Path

import numpy as np

from savgs_drake import thesis
from savgs_drake.analysis import metrics as mt
from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.linear.seven_dof import body_response, seven_dof
from savgs_drake.params import load_actuator, load_corner, load_inner_loop
from savgs_drake.reporting.atomic import atomic_write_text
from savgs_drake.reporting.figures import envelope_figure, psd_figure, time_figure
from savgs_drake.reporting.html import write_report_html
from savgs_drake.studies.damper_calibration import equivalent_coefficient
from savgs_drake.studies.designs import full_car_design, quarter_car_design
from savgs_drake.studies.full_car import road_case
from savgs_drake.studies.parallel import map_cases
from savgs_drake.studies.robustness import robustness_section
from savgs_drake.systems.full_car_plant import CORNERS

SCHEMES = ("passive", "q1-savgs", "f-savgs")
THESIS_RCI = thesis.CHAPTER5_RCI
THESIS_TYRE_PEAK_CM_C = thesis.CHAPTER5_TYRE_PEAK_CM_C


def chapter5_designs() -> dict:
    """The designs every chapter-5 case shares, computed once: Q1-SAVGS's two axle designs and
    F-SAVGS's full-car design, by scheme."""
    return {"passive": None,
            "q1-savgs": {axle: quarter_car_design(axle) for axle in ("front", "rear")},
            "f-savgs": full_car_design()}


def run_chapter5(seeds=(0, 1, 2), length_m=1000.0, progress=print, bump_duration_s=4.0, *,
                 workers=1, scheduler=None, progress_bar=False, designs=None):
    """Every chapter-5 case, on ``workers`` processes (or a dask ``scheduler``); the same runs, bit
    for bit, whatever the worker count (:mod:`savgs_drake.studies.parallel`). ``designs``: as
    :func:`chapter5_designs` (computed when None)."""
    designs = designs or chapter5_designs()
    cases = [(road, seed, scheme, length_m, bump_duration_s, designs[scheme])
             for road in ("A", "C") for seed in seeds for scheme in SCHEMES]
    cases += [("bump-left", 0, scheme, length_m, bump_duration_s, designs[scheme])
              for scheme in SCHEMES]
    progress(f"{len(cases)} runs on {workers if scheduler is None else scheduler} worker(s)")
    results = map_cases(road_case, cases, workers=workers, scheduler=scheduler, progress=progress_bar,
                        desc="chapter 5")
    runs = {road: {s: [] for s in SCHEMES} for road in ("A", "C", "bump-left")}
    for (road, _, scheme, *_), run in zip(cases, results, strict=True):
        runs[road][scheme].append(run)
    return runs


def summarise(runs):
    out = {}
    for road, by_scheme in runs.items():
        rows = []
        for k, p in enumerate(by_scheme["passive"]):
            row = {"seed": p.config.road.seed, "passive": p.metrics}
            for scheme in ("q1-savgs", "f-savgs"):
                a = by_scheme[scheme][k].metrics
                row[scheme] = a
                row[f"{scheme}_improvement_pct"] = {
                    "rci": [improvement_pct(x, y) for x, y in zip(p.metrics["rci_m_per_s2"],
                                                                   a["rci_m_per_s2"], strict=True)],
                    "tyre_peak": [improvement_pct(x, y) for x, y in zip(
                        p.metrics["tyre_deflection_peak_m"], a["tyre_deflection_peak_m"], strict=True)],
                    "psd_2hz_db": [10 * np.log10(y / x) for x, y in zip(
                        p.metrics["acc_psd_2hz_m2_per_s4_per_hz"],
                        a["acc_psd_2hz_m2_per_s4_per_hz"], strict=True)],
                    "mci": improvement_pct(p.metrics["mci_rad_per_s2"], a["mci_rad_per_s2"]),
                    "rms_pitch": improvement_pct(p.metrics["rms_pitch_acceleration_rad_per_s2"],
                                                 a["rms_pitch_acceleration_rad_per_s2"]),
                    "rms_roll": improvement_pct(p.metrics["rms_roll_acceleration_rad_per_s2"],
                                                a["rms_roll_acceleration_rad_per_s2"]),
                }
            rows.append(row)
        out[road] = rows
    return out


def checks(summary):
    res = []
    thesis_a = thesis.CHAPTER5_F_SAVGS_RCI_IMPROVEMENT_A_PCT
    for row in summary["A"]:
        v = row["f-savgs_improvement_pct"]["rci"]
        res.append((f"road A seed {row['seed']}: F-SAVGS RCI improvement >= thesis per corner "
                    f"({', '.join(f'{t:.1f}' for t in thesis_a)} %)", ", ".join(f"{x:.1f}%" for x in v),
                    all(x >= t for x, t in zip(v, thesis_a, strict=True))))
        q = row["q1-savgs_improvement_pct"]["rci"]
        res.append((f"road A seed {row['seed']}: F-SAVGS better than Q1-SAVGS (mean RCI improvement)",
                    f"{np.mean(v):.1f}% vs {np.mean(q):.1f}%", np.mean(v) > np.mean(q)))
    tc = thesis.CHAPTER5_F_SAVGS_RCI_IMPROVEMENT_C_PCT
    for row in summary["C"]:
        v = row["f-savgs_improvement_pct"]["rci"]
        res.append((f"road C seed {row['seed']}: F-SAVGS RCI >= {tc['front']:.0f} % front, "
                    f">= {tc['rear']:.0f} % rear", ", ".join(f"{x:.1f}%" for x in v),
                    min(v[:2]) >= tc["front"] and min(v[2:]) >= tc["rear"]))
    for road in ("A", "C"):
        for row in summary[road]:
            t = row["f-savgs_improvement_pct"]["tyre_peak"]
            res.append((f"road {road} seed {row['seed']}: F-SAVGS tyre peak not worse than passive "
                        "by more than 2 %", ", ".join(f"{x:+.1f}%" for x in t), min(t) >= -2.0))
    b = summary["bump-left"][0]["f-savgs_improvement_pct"]
    tb = thesis.CHAPTER5_BUMP_REDUCTION_PCT
    res.append((f"bump-left: F-SAVGS rms pitch and roll accelerations reduced (thesis "
                f"{tb['rms_pitch']:.0f} %, {tb['rms_roll']:.0f} %)",
                f"{b['rms_pitch']:.1f}%, {b['rms_roll']:.1f}%", b["rms_pitch"] > 0 and b["rms_roll"] > 0))
    broken = [f"{road}/{s}" for road, rows in summary.items() for r in rows
              for s in ("q1-savgs", "f-savgs") if r[s]["limits_violated"]]
    res.append(("no actuator limit broken", "none" if not broken else ", ".join(broken), not broken))
    return res


BODY = ("heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2", "roll_acceleration_rad_per_s2")


def passive_references(runs):
    """Per road and seed: the passive car's body rms beside the linear 7-DOF model (k_eq, c_eq)
    driven by the same four road profiles, and each corner's damper equivalent coefficient."""
    model = seven_dof()
    c = {axle: load_corner(axle).damper.linear_Ns_per_m for axle in ("front", "rear")}
    out = {}
    for road in ("A", "C"):
        rows = []
        for run in runs[road]["passive"]:
            sig, t = run.signals, run.time_s
            heights = {c: sig[f"{c}_road_height_m"] for c in CORNERS}
            rates = {c: np.gradient(h, t) for c, h in heights.items()}
            lin = body_response(model, t, heights, rates)
            ratio = [equivalent_coefficient(sig[f"{k}_strut_rate_m_per_s"], sig[f"{k}_damper_force_N"])
                     / c[k.split("_")[0]] for k in CORNERS]
            # The same 7-DOF with each axle's damper at its measured equivalent on this road.
            per_axle = {"front": np.mean(ratio[:2]) * c["front"], "rear": np.mean(ratio[2:]) * c["rear"]}
            lin_eq = body_response(seven_dof(per_axle), t, heights, rates)
            rows.append({
                "seed": run.config.road.seed,
                "passive_rms": {k: mt.rms(sig[k]) for k in BODY},
                "seven_dof_rms": {k: mt.rms(lin[k]) for k in BODY},
                "seven_dof_equivalent_rms": {k: mt.rms(lin_eq[k]) for k in BODY},
                "damper_equivalent_ratio": ratio})
        out[road] = rows
    return out


def _plt():
    import matplotlib.pyplot as plt  # the backend is the caller's (the CLI selects Agg)

    return plt


def write_chapter5(out_dir, *, seeds=(0, 1, 2), length_m=1000.0, progress=print, bump_duration_s=4.0,
                   workers=1, scheduler=None, progress_bar=False, robustness=True, designs=None):
    plt = _plt()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    progress("designs: Q1-SAVGS (both axles) and F-SAVGS")
    designs = designs or chapter5_designs()
    runs = run_chapter5(seeds, length_m, progress, bump_duration_s, workers=workers,
                        scheduler=scheduler, progress_bar=progress_bar, designs=designs)
    summary = summarise(runs)
    progress("figures")
    acc_keys = [f"{c}_sprung_acceleration_m_per_s2" for c in CORNERS]
    for road, fig_no in (("C", "5_7"), ("A", "5_8")):
        psd_figure(plt, f"road {road}", runs[road], SCHEMES, acc_keys, [f"{c} acc." for c in CORNERS],
                    out / f"fig{fig_no}_acc_psd_road_{road}.png")
    rot = ["pitch_acceleration_rad_per_s2", "roll_acceleration_rad_per_s2"]
    for road, fig_no in (("C", "5_9"), ("A", "5_10")):
        psd_figure(plt, f"road {road}", runs[road], SCHEMES, rot, ["pitch acc.", "roll acc."],
                    out / f"fig{fig_no}_pitch_roll_psd_road_{road}.png")
    time_figure(plt, runs["A"], SCHEMES,
                ["rear_right_link_angle_rad", "rear_right_sprung_acceleration_m_per_s2", *rot],
                ["RR link (deg)", "RR acc. (m/s^2)", "pitch acc.", "roll acc."],
                out / "fig5_11_road_A_time.png", "road A, 5-10 s", window=(5.0, 10.0))
    time_figure(plt, runs["bump-left"], SCHEMES,
                ["rear_left_sprung_acceleration_m_per_s2", "rear_left_tyre_deflection_m", *rot],
                ["RL acc. (m/s^2)", "RL tyre defl. (m)", "pitch acc.", "roll acc."],
                out / "fig5_12_13_bump_left.png", "left-side bump, 20 km/h")
    envelope_figure(plt, runs["C"]["f-savgs"][0], load_inner_loop("full_car").limits, load_actuator(),
                    out / "fig5_14_envelope_road_C.png")
    res = checks(summary)
    rob, rob_lines = None, []
    if robustness:
        rob, rob_checks, rob_lines = robustness_section(
            SCHEMES, designs, seeds=seeds, length_m=length_m, workers=workers, scheduler=scheduler,
            progress=progress, progress_bar=progress_bar)
        res += rob_checks
    refs = passive_references(runs)
    design = designs["f-savgs"]
    atomic_write_text(out / "report.md", _report(summary, res, design, seeds, length_m, refs)
                      + "\n".join(["", *rob_lines]))
    write_report_html(out, "Chapter 5 reproduced")
    data = {"design": design.as_json(), "summary": summary, "passive_references": refs,
            "robustness": rob,
            "checks": [{"check": c, "measured": m, "pass": bool(ok)} for c, m, ok in res]}
    atomic_write_text(out / "metrics.json", json.dumps(data, indent=2, default=float) + "\n")
    return data


def _report(summary, res, design, seeds, length_m, refs):
    lines = ["# Chapter 5 reproduced: full car, passive vs Q1-SAVGS vs F-SAVGS", "",
             f"F-SAVGS design on our FCL: gamma {design.gamma:.3f} (optimum {design.gamma_opt:.3f}), "
             f"controller order {design.K.nstates}. Roads: ISO 8608 (harmonic sum from 0.011 cycles/m, "
             f"ISO's lower end, not the text's 0.1), {length_m:g} m at 100 km/h, seeds "
             f"{list(seeds)}, starting at zero height; bump under the left wheels at 20 km/h. The FCL's "
             "damper is the calibrated c, which is the nonlinear damper's equivalent on road C (the "
             "calibration road); on road A the damper is stiffer than c (table below), and one "
             "controller serves both roads as in the thesis.", "",
             "## The passive car beside Table 7.2 and the linear 7-DOF model", "",
             "rms body accelerations (heave m/s^2, pitch and roll rad/s^2) of the nonlinear passive "
             "car, of the linear 7-DOF model (k_eq, c_eq from our kinematics) driven by the same four "
             "road profiles, and Table 7.2 (road A only); damper equivalent -E[F v]/E[v^2] per corner "
             "over the calibrated c.", "",
             "| road | seed | passive heave / pitch / roll | 7-DOF (c_eq) | 7-DOF (road equivalent) | "
             "Table 7.2 | damper equivalent / c (FL, FR, RL, RR) |", "|---|---|---|---|---|---|---|"]
    t72 = thesis.TABLE_7_2_PASSIVE_A
    for road in ("A", "C"):
        for r in refs[road]:
            p = " / ".join(f"{r['passive_rms'][k]:.4f}" for k in BODY)
            q = " / ".join(f"{r['seven_dof_rms'][k]:.4f}" for k in BODY)
            qe = " / ".join(f"{r['seven_dof_equivalent_rms'][k]:.4f}" for k in BODY)
            t = " / ".join(f"{t72[k]:.4f}" for k in BODY) if road == "A" else "-"
            e = ", ".join(f"{x:.2f}" for x in r["damper_equivalent_ratio"])
            lines.append(f"| {road} | {r['seed']} | {p} | {q} | {qe} | {t} | {e} |")
    lines += ["", "Reading the gaps: on road C the damper is c by calibration and the 7-DOF with c_eq "
              "is the reference; on road A the digressive damper acts as the (stiffer) equivalent in "
              "the last column, and the 7-DOF with that damper is the like-for-like reference (the "
              "pitch acceleration in particular follows the damping). Roll: our roll mode sits ~9 % "
              "below the 7-DOF's (the body drags the linkage sideways: camber and contact shift under "
              "vertical-only tyres, tests/test_full_car.py). Table 7.2 is the thesis's AutoSim car "
              "(hardpoints unpublished) on its own road realisation (its text starts the "
              "harmonic sum at 0.1 cycles/m).", ""]
    for road in ("A", "C"):
        lines += [f"## Road {road}: RCI per corner (m/s^2), beside seed Table 5.2", "",
                  "| seed | corner | passive | Q1 | Q1 % | F | F % | thesis passive | thesis Q1 % "
                  "| thesis F % |", "|---|---|---|---|---|---|---|---|---|---|"]
        th = THESIS_RCI[road]
        for row in summary[road]:
            for i, c in enumerate(CORNERS):
                tp, tq, tf = th["passive"][i], th["q1-savgs"][i], th["f-savgs"][i]
                tq_pct = "-" if tp is None else f"{improvement_pct(tp, tq):.1f}%"
                tf_pct = "-" if tp is None else f"{improvement_pct(tp, tf):.1f}%"
                rci = {s: row[s]["rci_m_per_s2"][i] for s in SCHEMES}
                imp = {s: row[f"{s}_improvement_pct"]["rci"][i] for s in ("q1-savgs", "f-savgs")}
                lines.append(
                    f"| {row['seed']} | {c} | {rci['passive']:.4f} | {rci['q1-savgs']:.4f} | "
                    f"{imp['q1-savgs']:+.1f}% | {rci['f-savgs']:.4f} | {imp['f-savgs']:+.1f}% | "
                    f"{tp if tp is not None else '-'} | {tq_pct} | {tf_pct} |")
        lines += ["", f"## Road {road}: tyre-deflection peaks (cm), MCI, power", "",
                  "| seed | scheme | tyre peak FL, FR, RL, RR (cm) | MCI (rad/s^2) "
                  "| rms heave / pitch / roll | mean power per actuator (W) | limits |",
                  "|---|---|---|---|---|---|---|"]
        for row in summary[road]:
            for s in SCHEMES:
                m = row[s]
                peaks = ", ".join(f"{x * 100:.2f}" for x in m["tyre_deflection_peak_m"])
                body = " / ".join(f"{m[f'rms_{k}']:.3f}" for k in (
                    "heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
                    "roll_acceleration_rad_per_s2"))
                power = ", ".join(f"{x:.0f}" for x in m["power_mean_W"])
                lines.append(f"| {row['seed']} | {s} | {peaks} | {m['mci_rad_per_s2']:.3f} | {body} | "
                             f"{power} | {'BROKEN' if m['limits_violated'] else 'ok'} |")
        if road == "C":
            lines += ["", "Thesis road C tyre peaks (cm), Table 5.3: " + "; ".join(
                f"{s} {', '.join(str(x) for x in v)}" for s, v in THESIS_TYRE_PEAK_CM_C.items())]
        lines.append("")
    b = summary["bump-left"][0]
    lines += ["## Left-side bump", "", "| scheme | rms pitch | rms roll | pitch % | roll % |",
              "|---|---|---|---|---|"]
    for s in SCHEMES:
        m = b[s]
        imp = b.get(f"{s}_improvement_pct", {"rms_pitch": 0.0, "rms_roll": 0.0})
        lines.append(f"| {s} | {m['rms_pitch_acceleration_rad_per_s2']:.3f} | "
                     f"{m['rms_roll_acceleration_rad_per_s2']:.3f} | {imp['rms_pitch']:+.1f}% | "
                     f"{imp['rms_roll']:+.1f}% |")
    lines += ["", "Thesis (F-SAVGS): pitch -44 %, roll -67 %.", "",
              "The thesis's pair on road A (corner RCI 27-41 % with tyre peaks within 2 % of passive) "
              "is not reached here: with the printed weights W_t is inert (gamma sits on the wheel-hop "
              "invariant point of the corner accelerations) and the RCI bought costs tyre deflection; "
              "the road-holding weights (`hinf_full_car_road_holding.yaml`) trade the other way. The "
              "measured trade-off is in the README (chapter 5).", "", "## Targets", "",
              "| target | measured | met |", "|---|---|---|"]
    lines += [f"| {c} | {m} | {'yes' if ok else 'NO'} |" for c, m, ok in res]
    lines += ["", "## Figures", ""] + [f"![{n}]({n})" for n in (
        "fig5_7_acc_psd_road_C.png", "fig5_8_acc_psd_road_A.png", "fig5_9_pitch_roll_psd_road_C.png",
        "fig5_10_pitch_roll_psd_road_A.png", "fig5_11_road_A_time.png", "fig5_12_13_bump_left.png",
        "fig5_14_envelope_road_C.png")]
    return "\n".join(lines) + "\n"
