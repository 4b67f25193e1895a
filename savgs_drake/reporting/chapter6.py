"""The chapter-6 report (:func:`savgs_drake.studies.chapter6.study_chapter6`'s result):
``report.md`` and ``report.html`` (body rms and their improvements, the targets met or missed with
the reason of each miss, the robustness table), ``metrics.json`` and the figures of seed Figs
6.10-6.14."""


import numpy as np

from savgs_drake.params import load_actuator, load_inner_loop
from savgs_drake.reporting.figures import envelope_figure, psd_figure, time_figure
from savgs_drake.reporting.figures import pyplot as _plt
from savgs_drake.reporting.html import report_dir, write_report
from savgs_drake.reporting.markdown import checks_list, table
from savgs_drake.reporting.robustness import robustness_markdown
from savgs_drake.studies.chapter6 import BODY, SCHEMES
from savgs_drake.studies.results import ChapterResult
from savgs_drake.systems.full_car_plant import CORNERS


def write_chapter6(out_dir, result: ChapterResult) -> dict:
    """Write ``result``'s report.md, report.html, metrics.json and figures into ``out_dir``;
    returns what metrics.json holds."""
    plt, out = _plt(), report_dir(out_dir)
    runs, summary, d = result.runs, result.summary, result.data
    seeds, designs = d["seeds"], d["designs"]
    for road in ("A", "C"):
        psd_figure(plt, f"road {road}", runs[road], SCHEMES, list(BODY.values()),
                   ["heave (m/s^2)^2/Hz", "pitch (rad/s^2)^2/Hz", "roll (rad/s^2)^2/Hz"],
                   out / f"fig6_10_body_psd_road_{road}.png")
        psd_figure(plt, f"road {road}", runs[road], SCHEMES, [f"{c}_tyre_deflection_m" for c in CORNERS],
                   [f"{c} tyre (m^2/Hz)" for c in CORNERS], out / f"fig6_11_tyre_psd_road_{road}.png")
    body = list(BODY.values())
    units = ["heave (m/s^2)", "pitch (rad/s^2)", "roll (rad/s^2)"]
    time_figure(plt, runs["C"], SCHEMES, ["rear_left_road_height_m", *body, "rear_left_tyre_deflection_m"],
                ["RL road (m)", *units, "RL tyre defl. (m)"], out / "fig6_12_road_C_time.png",
                f"road C seed {seeds[0]}, 5-10 s", window=(5.0, 10.0))
    time_figure(plt, runs["bump-left"], SCHEMES,
                ["front_left_road_height_m", "rear_left_road_height_m", *body,
                 "rear_left_tyre_deflection_m", "rear_left_link_angle_rad"],
                ["FL road (m)", "RL road (m)", *units, "RL tyre defl. (m)", "RL link (deg)"],
                out / "fig6_13_bump_left.png", "left-side bump, 20 km/h")
    envelope_figure(plt, runs["C"]["fe-savgs"][0], load_inner_loop("full_car").limits, load_actuator(),
                    out / "fig6_14_envelope_road_C.png", f"FE-SAVGS, road C seed {seeds[0]}")
    rob = d["robustness"]
    report = _report(summary, result.checks, designs, seeds, d["length_m"])
    return write_report(out, "Chapter 6 reproduced", report + "\n".join(["", *robustness_markdown(rob, out)]),
                        {"designs": {"f-savgs": designs["f-savgs"].as_json(),
                                     "fe-savgs": designs["fe-savgs"].hinf.as_json()},
                         "summary": summary, "robustness": None if rob is None else rob["rows"]},
                        result.checks)


def _report(summary, res, designs, seeds, length_m):
    fe = designs["fe-savgs"].hinf
    lines = ["# Chapter 6 reproduced: full car, passive vs F-SAVGS vs FE-SAVGS", "",
             f"ISO 8608 A and C, {length_m:g} m at 100 km/h, seeds {list(seeds)}; the left bump at "
             "20 km/h. FE-SAVGS: H-infinity on our FECL (seed 6.2; weights "
             f"`hinf_fe_savgs.yaml`), gamma {fe.gamma:.3f} (verified, optimum {fe.gamma_opt:.3f}), "
             f"controller order {fe.K.nstates}. Every number below is from this run.", "",
             "## Body rms accelerations and their improvement against passive", ""]
    body = []
    for road, rows in summary.items():
        for row in rows:
            p = row["passive"]
            held = row["passive_link_angle_range_deg"]
            body.append((road, row["seed"], "passive", f"{p['heave']:.4f}", f"{p['pitch']:.4f}",
                         f"{p['roll']:.4f}", "-",
                         f"{min(a for a, _ in held):.2f}-{max(b for _, b in held):.2f}", "0"))
            for s in SCHEMES[1:]:
                r = row[s]
                imp = r["improvement_pct"]
                psd = r.get("heave_psd_2hz_reduction_db")
                links = f"{min(a for a, _ in r['link_angle_range_deg']):.0f}-" \
                        f"{max(b for _, b in r['link_angle_range_deg']):.0f}"
                body.append((road, row["seed"], s, f"{r['rms']['heave']:.4f} ({imp['heave']:+.1f})",
                             f"{r['rms']['pitch']:.4f} ({imp['pitch']:+.1f})",
                             f"{r['rms']['roll']:.4f} ({imp['roll']:+.1f})",
                             "-" if psd is None else f"{psd:.1f}", links,
                             f"{np.mean(r['power_mean_W']):.0f}"))
    lines += table(("road", "seed", "scheme", "heave m/s^2 (%)", "pitch rad/s^2 (%)", "roll rad/s^2 (%)",
                    "heave PSD ~2 Hz (dB)", "links (deg)", "mean power W"), body)
    lines += ["", "## Targets (thesis), met or missed", ""]
    lines += checks_list(res)
    lines += ["", "Weights: the published set with the loop delay, W_trk x 30000, W_act x 6, W_cmv "
              "x 2.2 and W_cmp, W_cmr x 3, each reasoned in `hinf_fe_savgs.yaml` (README, chapter 6). "
              "On road C the design asks more of the equivalent actuators than a link gives: its "
              "linear closed loop on the FECL needs more z_lin than the link's range over 0-160 deg "
              "(front -0.023..+0.026 m, rear -0.017..+0.019 m; test), so the links reach their "
              "limits (the links column) and FE-SAVGS falls behind F-SAVGS there.", "",
              "Figures: `fig6_10_body_psd_road_*.png`, `fig6_11_tyre_psd_road_*.png`, "
              "`fig6_12_road_C_time.png`, `fig6_13_bump_left.png`, `fig6_14_envelope_road_C.png`.", ""]
    return "\n".join(lines)
