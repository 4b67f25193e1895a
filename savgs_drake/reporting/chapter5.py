"""The chapter-5 report (:func:`savgs_drake.studies.chapter5.study_chapter5`'s result):
``report.md`` and ``report.html`` (tables beside seed Tables 5.2-5.3 and 7.2, the targets met or
missed with the reason of each miss, the robustness table), ``metrics.json`` and the figures of
seed Figs 5.7-5.14."""


from savgs_drake import thesis
from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.atomic import atomic_savefig
from savgs_drake.params import load_actuator, load_inner_loop
from savgs_drake.reporting.figures import envelope_figure, psd_figure, time_figure
from savgs_drake.reporting.figures import pyplot as _plt
from savgs_drake.reporting.html import report_dir, write_report
from savgs_drake.reporting.markdown import checks_table, table
from savgs_drake.reporting.robustness import robustness_markdown
from savgs_drake.studies.chapter5 import (
    ACTIVE,
    BESIDE,
    BODY,
    PREVIEWS,
    SCHEMES,
    THESIS_RCI,
    THESIS_SCHEMES,
    THESIS_TYRE_PEAK_CM_C,
)
from savgs_drake.studies.results import ChapterResult
from savgs_drake.systems.full_car_plant import CORNERS

FIGURES = ("fig5_7_acc_psd_road_C.png", "fig5_8_acc_psd_road_A.png", "fig5_9_pitch_roll_psd_road_C.png",
           "fig5_10_pitch_roll_psd_road_A.png", "fig5_11_road_A_time.png", "fig5_12_13_bump_left.png",
           "fig5_14_envelope_road_C.png", "fig5_frontier.png")


def frontier_points(summary) -> dict:
    """road -> scheme -> one point per seed: mean RCI improvement over the corners (%), mean rms
    tyre-deflection improvement (RHI, %) and mean electrical power per actuator (W): comfort
    against road holding against power (issue 22's full-car frontier)."""
    out = {}
    for road in ("A", "C"):
        out[road] = {}
        for scheme in ACTIVE:
            out[road][scheme] = [{
                "seed": row["seed"],
                "rci_pct": float(sum(row[f"{scheme}_improvement_pct"]["rci"]) / len(CORNERS)),
                "rhi_pct": float(sum(improvement_pct(p, a) for p, a in zip(
                    row["passive"]["rhi_m"], row[scheme]["rhi_m"], strict=True)) / len(CORNERS)),
                "power_W": float(sum(row[scheme]["power_mean_W"]) / len(CORNERS))}
                for row in summary[road]]
    return out


def _frontier_figure(plt, points, path):
    """RCI against RHI per road, each point's mean power written beside it; the thesis's F-SAVGS
    mean RCI (Table 5.2; its rms tyre deflection is not printed) as a line."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, road in zip(axes, ("A", "C"), strict=True):
        for k, (scheme, pts) in enumerate(points[road].items()):
            ax.plot([p["rhi_pct"] for p in pts], [p["rci_pct"] for p in pts], "osD^v"[k % 5],
                    color=f"C{k}", label=f"{scheme} (each seed)")
            for p in pts:
                ax.annotate(f"{p['power_W']:.0f} W", (p["rhi_pct"], p["rci_pct"]), fontsize=7,
                            xytext=(4, 2), textcoords="offset points")
        t = THESIS_RCI[road]
        rci = [improvement_pct(p, a) for p, a in zip(t["passive"], t["f-savgs"], strict=True)
               if p is not None and a is not None]
        ax.axhline(sum(rci) / len(rci), color="k", ls=":",
                   label="thesis F-SAVGS, mean RCI (Table 5.2)")
        ax.axvline(0.0, color="0.6", lw=0.8)
        ax.set_title(f"road {road}")
        ax.set_xlabel("RHI improvement, rms tyre deflection (%)")
        ax.set_ylabel("RCI improvement, mean of the corners (%)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("full-car frontier: comfort, road holding and mean power per actuator")
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=100)


def write_chapter5(out_dir, result: ChapterResult) -> dict:
    """Write ``result``'s report.md, report.html, metrics.json and figures into ``out_dir``;
    returns what metrics.json holds."""
    plt, out = _plt(), report_dir(out_dir)
    runs, summary, d = result.runs, result.summary, result.data
    acc_keys = [f"{c}_sprung_acceleration_m_per_s2" for c in CORNERS]
    for road, fig_no in (("C", "5_7"), ("A", "5_8")):
        psd_figure(plt, f"road {road}", runs[road], THESIS_SCHEMES, acc_keys, [f"{c} acc." for c in CORNERS],
                   out / f"fig{fig_no}_acc_psd_road_{road}.png")
    rot = ["pitch_acceleration_rad_per_s2", "roll_acceleration_rad_per_s2"]
    for road, fig_no in (("C", "5_9"), ("A", "5_10")):
        psd_figure(plt, f"road {road}", runs[road], THESIS_SCHEMES, rot, ["pitch acc.", "roll acc."],
                   out / f"fig{fig_no}_pitch_roll_psd_road_{road}.png")
    time_figure(plt, runs["A"], THESIS_SCHEMES,
                ["rear_right_link_angle_rad", "rear_right_sprung_acceleration_m_per_s2", *rot],
                ["RR link (deg)", "RR acc. (m/s^2)", "pitch acc.", "roll acc."],
                out / "fig5_11_road_A_time.png", "road A, 5-10 s", window=(5.0, 10.0))
    time_figure(plt, runs["bump-left"], THESIS_SCHEMES,
                ["rear_left_sprung_acceleration_m_per_s2", "rear_left_tyre_deflection_m", *rot],
                ["RL acc. (m/s^2)", "RL tyre defl. (m)", "pitch acc.", "roll acc."],
                out / "fig5_12_13_bump_left.png", "left-side bump, 20 km/h")
    envelope_figure(plt, runs["C"]["f-savgs"][0], load_inner_loop("full_car").limits, load_actuator(),
                    out / "fig5_14_envelope_road_C.png")
    frontier = frontier_points(summary)
    _frontier_figure(plt, frontier, out / "fig5_frontier.png")
    rob = d["robustness"]
    design = d["designs"]["f-savgs"]
    refs = d["passive_references"]
    report = _report(summary, result.checks, design, d["seeds"], d["length_m"], refs,
                     d["designs"], d["preview_gain"])
    return write_report(out, "Chapter 5 reproduced", report + "\n".join(["", *robustness_markdown(rob, out)]),
                        {"design": design.as_json(), "summary": summary, "passive_references": refs,
                         "frontier": frontier, "preview_gain": d["preview_gain"],
                         "beside_designs": {s: d["designs"][s].as_json() for s in BESIDE},
                         "robustness": None if rob is None else rob["rows"]}, result.checks)


def _beside_markdown(summary, designs, gain) -> list:
    """Our H2 designs beside the thesis's schemes (issue 22): per corner improvements, and each
    preview's gain over the same design without preview."""
    h2, pv, la = (designs[s] for s in BESIDE)
    lines = ["## Ours beside: F-H2-SAVGS and the preview designs", "",
             f"All are H2 designs on F-SAVGS's synthesis plant (`h2_full_car.yaml`): F-H2-SAVGS "
             f"(H2 norm {h2.h2_norm:.2f}, order {h2.K.nstates}) with four independent roads; "
             f"F-H2-PREVIEW-SAVGS (H2 norm {pv.h2_norm:.2f}, order {pv.K.nstates}) with each rear "
             f"road the front one {pv.preview_delay_s * 1e3:.1f} ms later (wheelbase / 100 km/h, a "
             "Pade delay chain in the road model: `h2_preview_full_car.yaml`); "
             f"F-H2-SENSOR-PREVIEW-SAVGS (H2 norm {la.h2_norm:.2f}, order {la.K.nstates}) with a "
             "look-ahead road sensor as two more measurements (`road_sensor.yaml`). On the bump "
             "the preview designs are redone at the bump's 20 km/h. Improvements over passive, "
             "per corner (FL, FR, RL, RR):", ""]
    rows = []
    for road in ("A", "C", "bump-left"):
        for row in summary[road]:
            for s in BESIDE:
                imp = row[f"{s}_improvement_pct"]
                rows.append((road, row["seed"], s, ", ".join(f"{x:+.1f}" for x in imp["rci"]),
                             ", ".join(f"{x:+.1f}" for x in imp["tyre_peak"]),
                             f"{imp['rms_pitch']:+.1f} / {imp['rms_roll']:+.1f}",
                             ", ".join(f"{x:.0f}" for x in row[s]["power_mean_W"])))
    lines += table(("road", "seed", "scheme", "RCI % per corner", "tyre peak % per corner",
                    "rms pitch / roll %", "mean power (W)"), rows)
    lines += ["", "The previews' gain: each one's improvement minus F-H2-SAVGS's (points; "
              "positive is better):", ""]
    lines += table(("scheme", "road", "seed", "RCI per corner", "tyre peak per corner",
                    "rms pitch / roll"),
                   [(s, road, r["seed"], ", ".join(f"{x:+.1f}" for x in r["rci"]),
                     ", ".join(f"{x:+.1f}" for x in r["tyre_peak"]),
                     f"{r['rms_pitch']:+.1f} / {r['rms_roll']:+.1f}")
                    for s in PREVIEWS for road, rows_ in gain[s].items() for r in rows_])
    return lines + [""]


def _report(summary, res, design, seeds, length_m, refs, designs, gain):
    lines = ["# Chapter 5 reproduced: full car, passive vs Q1-SAVGS vs F-SAVGS", "",
             f"F-SAVGS design on our FCL: gamma {design.gamma:.3f} (optimum {design.gamma_opt:.3f}), "
             f"controller order {design.K.nstates}. Roads: ISO 8608 (harmonic sum from 0.011 cycles/m, "
             f"ISO's lower end, not the text's 0.1), {length_m:g} m at 100 km/h, seeds "
             f"{list(seeds)}, starting at zero height; bump under the left wheels at 20 km/h. The FCL's "
             "dampers are the digressive curve's slope at rest, c0 = c / 0.41 (issue 22: designed "
             "with c, the loop went unstable at 75 Hz when the damper stiffened at rest); on road A "
             "the damper works at 2.2 c, on road C at c (table below), and one controller serves "
             "both roads as in the thesis.", "",
             "## The passive car beside Table 7.2 and the linear 7-DOF model", "",
             "rms body accelerations (heave m/s^2, pitch and roll rad/s^2) of the nonlinear passive "
             "car, of the linear 7-DOF model (k_eq, c_eq from our kinematics) driven by the same four "
             "road profiles, and Table 7.2 (road A only); damper equivalent -E[F v]/E[v^2] per corner "
             "over the calibrated c.", ""]
    t72 = thesis.TABLE_7_2_PASSIVE_A
    ref_rows = []
    for road in ("A", "C"):
        for r in refs[road]:
            p = " / ".join(f"{r['passive_rms'][k]:.4f}" for k in BODY)
            q = " / ".join(f"{r['seven_dof_rms'][k]:.4f}" for k in BODY)
            qe = " / ".join(f"{r['seven_dof_equivalent_rms'][k]:.4f}" for k in BODY)
            t = " / ".join(f"{t72[k]:.4f}" for k in BODY) if road == "A" else "-"
            e = ", ".join(f"{x:.2f}" for x in r["damper_equivalent_ratio"])
            ref_rows.append((road, r["seed"], p, q, qe, t, e))
    lines += table(("road", "seed", "passive heave / pitch / roll", "7-DOF (c_eq)",
                    "7-DOF (road equivalent)", "Table 7.2", "damper equivalent / c (FL, FR, RL, RR)"),
                   ref_rows)
    lines += ["", "Reading the gaps: on road C the damper is c by calibration and the 7-DOF with c_eq "
              "is the reference; on road A the digressive damper acts as the (stiffer) equivalent in "
              "the last column, and the 7-DOF with that damper is the like-for-like reference (the "
              "pitch acceleration in particular follows the damping). Roll: our roll mode sits ~9 % "
              "below the 7-DOF's (the body drags the linkage sideways: camber and contact shift under "
              "vertical-only tyres, tests/test_full_car.py). Table 7.2 is the thesis's AutoSim car "
              "(hardpoints unpublished) on its own road realisation (its text starts the "
              "harmonic sum at 0.1 cycles/m).", ""]
    for road in ("A", "C"):
        lines += [f"## Road {road}: RCI per corner (m/s^2), beside seed Table 5.2", ""]
        th = THESIS_RCI[road]
        rci_rows = []
        for row in summary[road]:
            for i, c in enumerate(CORNERS):
                tp, tq, tf = th["passive"][i], th["q1-savgs"][i], th["f-savgs"][i]
                tq_pct = "-" if tp is None else f"{improvement_pct(tp, tq):.1f}%"
                tf_pct = "-" if tp is None else f"{improvement_pct(tp, tf):.1f}%"
                rci = {s: row[s]["rci_m_per_s2"][i] for s in SCHEMES}
                imp = {s: row[f"{s}_improvement_pct"]["rci"][i] for s in ("q1-savgs", "f-savgs")}
                rci_rows.append((row["seed"], c, f"{rci['passive']:.4f}", f"{rci['q1-savgs']:.4f}",
                                 f"{imp['q1-savgs']:+.1f}%", f"{rci['f-savgs']:.4f}",
                                 f"{imp['f-savgs']:+.1f}%", tp if tp is not None else "-", tq_pct, tf_pct))
        lines += table(("seed", "corner", "passive", "Q1", "Q1 %", "F", "F %", "thesis passive",
                        "thesis Q1 %", "thesis F %"), rci_rows)
        lines += ["", f"## Road {road}: tyre-deflection peaks (cm), MCI, power", ""]
        peak_rows = []
        for row in summary[road]:
            for s in SCHEMES:
                m = row[s]
                peaks = ", ".join(f"{x * 100:.2f}" for x in m["tyre_deflection_peak_m"])
                body = " / ".join(f"{m[f'rms_{k}']:.3f}" for k in (
                    "heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
                    "roll_acceleration_rad_per_s2"))
                power = ", ".join(f"{x:.0f}" for x in m["power_mean_W"])
                peak_rows.append((row["seed"], s, peaks, f"{m['mci_rad_per_s2']:.3f}", body, power,
                                  "BROKEN" if m["limits_violated"] else "ok"))
        lines += table(("seed", "scheme", "tyre peak FL, FR, RL, RR (cm)", "MCI (rad/s^2)",
                        "rms heave / pitch / roll", "mean power per actuator (W)", "limits"), peak_rows)
        if road == "C":
            lines += ["", "Thesis road C tyre peaks (cm), Table 5.3: " + "; ".join(
                f"{s} {', '.join(str(x) for x in v)}" for s, v in THESIS_TYRE_PEAK_CM_C.items())]
        lines.append("")
    lines += _beside_markdown(summary, designs, gain)
    b = summary["bump-left"][0]
    lines += ["## Left-side bump", ""]
    bump_rows = []
    for s in SCHEMES:
        m = b[s]
        imp = b.get(f"{s}_improvement_pct", {"rms_pitch": 0.0, "rms_roll": 0.0})
        bump_rows.append((s, f"{m['rms_pitch_acceleration_rad_per_s2']:.3f}",
                          f"{m['rms_roll_acceleration_rad_per_s2']:.3f}", f"{imp['rms_pitch']:+.1f}%",
                          f"{imp['rms_roll']:+.1f}%"))
    lines += table(("scheme", "rms pitch", "rms roll", "pitch %", "roll %"), bump_rows)
    lines += ["", "Thesis (F-SAVGS): pitch -44 %, roll -67 %.", "",
              "The thesis's pair on road A (corner RCI 27-41 % with tyre peaks within 2 % of passive) "
              "is not reached here: with the printed weights W_t is inert (gamma sits on the wheel-hop "
              "invariant point of the corner accelerations) and the RCI bought costs tyre deflection; "
              "the road-holding weights (`hinf_full_car_road_holding.yaml`) trade the other way. The "
              "measured trade-off is in the README (chapter 5).", "", "## Targets", ""]
    lines += checks_table(res)
    lines += ["", "## Figures", ""] + [f"![{n}]({n})" for n in FIGURES]
    return "\n".join(lines) + "\n"
