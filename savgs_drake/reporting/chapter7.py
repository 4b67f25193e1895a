"""The chapter-7 report (:func:`savgs_drake.studies.chapter7.study_chapter7`'s result):
``report.md`` and ``report.html`` (Table 7.2's form, the manoeuvre tables, the targets met or
missed with the reason of each miss, the robustness table), ``metrics.json`` and the figures of
seed Figs 7.2-7.9."""


import numpy as np

from savgs_drake.atomic import atomic_savefig
from savgs_drake.params import load_actuator, load_inner_loop
from savgs_drake.reporting.figures import envelope_figure, psd_figure, time_figure
from savgs_drake.reporting.figures import pyplot as _plt
from savgs_drake.reporting.html import report_dir, write_report
from savgs_drake.reporting.markdown import checks_list, table
from savgs_drake.reporting.robustness import robustness_markdown
from savgs_drake.studies.chapter7 import ATTITUDE_SCHEMES, BODY, SCHEMES, reduction_pct
from savgs_drake.studies.results import ChapterResult


def _reduction_figure(plt, summary, kind, key, path, title):
    fig, ax = plt.subplots(figsize=(6.5, 4))
    by = summary["manoeuvres"][kind]
    ays = sorted(by["passive"], key=float)
    for s in ("pid-savgs", "fe-pid-savgs"):
        ax.plot([float(a) for a in ays],
                [reduction_pct(by["passive"][a][key], by[s][a][key]) for a in ays], "o-", label=s)
    ax.set_xlabel("lateral acceleration (m/s^2)")
    ax.set_ylabel("roll reduction against passive (%)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title(title)
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=100)


def write_chapter7(out_dir, result: ChapterResult) -> dict:
    """Write ``result``'s report.md, report.html, metrics.json and figures into ``out_dir``;
    returns what metrics.json holds."""
    plt, out = _plt(), report_dir(out_dir)
    runs, summary, d = result.runs, result.summary, result.data
    seeds = d["seeds"]
    for road in ("A", "C"):
        psd_figure(plt, f"road {road}", runs["roads"][road], SCHEMES, list(BODY.values()),
                   ["heave (m/s^2)^2/Hz", "pitch (rad/s^2)^2/Hz", "roll (rad/s^2)^2/Hz"],
                   out / f"fig7_2_body_psd_road_{road}.png")
    time_figure(plt, runs["roads"]["C"], SCHEMES,
                ["rear_left_road_height_m", "heave_acceleration_m_per_s2", "rear_left_tyre_deflection_m",
                 "rear_left_link_angle_rad"], ["RL road (m)", "heave (m/s^2)", "RL tyre defl. (m)",
                                               "RL link (deg)"],
                out / "fig7_3_road_C_time.png", f"road C seed {seeds[0]}, 5-25 s", window=(5.0, 25.0))
    _reduction_figure(plt, summary, "steady-cornering", "roll_angle_steady_deg",
                      out / "fig7_5_steady_cornering.png", "steady cornering, R = 100 m")
    _reduction_figure(plt, summary, "step-steer", "roll_angle_peak_deg", out / "fig7_6_step_steer.png",
                      "step steer, 100 km/h: peak roll")
    ab = {s: [runs["manoeuvres"]["accel-brake"][s][0.0]] for s in d["longitudinal_schemes"]}
    time_figure(plt, ab, list(ab), ["pitch_angle_rad", "pitch_acceleration_rad_per_s2",
                                   "rear_left_sprung_acceleration_m_per_s2", "rear_left_link_angle_rad"],
                ["pitch (rad)", "pitch acc. (rad/s^2)", "RL acc. (m/s^2)", "RL link (deg)"],
                out / "fig7_8_accel_brake.png", "acceleration and braking (seed Fig 7.7)")
    lim, act = load_inner_loop("full_car").limits, load_actuator()
    envelope_figure(plt, runs["roads"]["C"]["fe-pid-savgs"][0], lim, act,
                    out / "fig7_9a_envelope_road_C.png", "FE-PID-SAVGS, road C")
    last = list(ab)[-1]  # FE-PID-SAVGS unless a shorter list was asked for
    envelope_figure(plt, ab[last][0], lim, act, out / "fig7_9b_envelope_accel_brake.png",
                    f"{last}, acceleration and braking")
    rob = d["robustness"]
    report = _report(summary, result.checks, seeds, d["length_m"])
    return write_report(out, "Chapter 7 reproduced", report + "\n".join(["", *robustness_markdown(rob, out)]),
                        {"summary": summary, "robustness": None if rob is None else rob["rows"]},
                        result.checks)


def _report(summary, res, seeds, length_m):
    lines = ["# Chapter 7 reproduced: passive, PID-SAVGS, FE-SAVGS and FE-PID-SAVGS", "",
             f"ISO 8608 A and C, {length_m:g} m at 100 km/h, seeds {list(seeds)}; the left bump at "
             "20 km/h; manoeuvres on the flat road (single-track model for a_y). Gains: "
             "`attitude_pid.yaml`; FE-SAVGS: `hinf_fe_savgs.yaml`; FE-PID-SAVGS: `hinf_fe_pid_savgs.yaml` "
             "(W_trk x 150000 instead of x 30000, its header gives the measured trade between "
             "road comfort and attitude). Every number is from this run.",
             "", "## Body rms accelerations (Table 7.2's form; % = improvement against passive)", ""]
    body = []
    for road, rows in summary["roads"].items():
        for row in rows:
            for s in SCHEMES:
                r = row[s]
                imp = r.get("improvement_pct")
                cells = [f"{r['rms'][n]:.4f}" + (f" ({imp[n]:+.1f})" if imp else "")
                         for n in BODY]
                body.append((road, row["seed"], s, *cells, f"{np.mean(r['power_mean_W']):.0f}"))
    lines += table(("road", "seed", "scheme", "heave m/s^2", "pitch rad/s^2", "roll rad/s^2",
                    "mean power W"), body)
    for kind, key in (("steady-cornering", "roll_angle_steady_deg"),
                      ("step-steer", "roll_angle_peak_deg")):
        by = summary["manoeuvres"].get(kind)
        if not by:
            continue
        lines += ["", f"## {kind}: {key} (deg, Drake axes: left side up positive)", ""]
        lines += table(("a_y m/s^2", *ATTITUDE_SCHEMES),
                       [(ay, *(f"{by[s][ay][key]:+.3f}" for s in ATTITUDE_SCHEMES))
                        for ay in sorted(by["passive"], key=float)])
    for kind in ("accel-brake", "brake-in-turn"):
        by = summary["manoeuvres"].get(kind)
        if not by:
            continue
        keys = sorted(k for k in by["passive"]["0.0"] if k.endswith("_deg")
                      and k != "link_angle_range_deg")
        lines += ["", f"## {kind} (deg from the trim; pitch positive nose down)", ""]
        lines += table(("scheme", *keys, "mean power W"),
                       [(s, *(f"{by[s]['0.0'][k]:+.3f}" for k in keys),
                         f"{np.mean(by[s]['0.0']['power_mean_W']):.1f}") for s in by])
    lines += ["", "## Targets (thesis), met or missed", ""]
    lines += checks_list(res)
    lines += ["", "Figures: `fig7_2_body_psd_road_*.png`, `fig7_3_road_C_time.png`, "
              "`fig7_5_steady_cornering.png`, `fig7_6_step_steer.png`, `fig7_8_accel_brake.png`, "
              "`fig7_9a_envelope_road_C.png`, `fig7_9b_envelope_accel_brake.png`.", ""]
    return "\n".join(lines)
