"""``reproduce chapter7 --car vehicle``'s report: the chapter-7 manoeuvre table on the vehicle
beside the same table on today's car and the thesis's targets, the handling figures, the roads
and the targets met or missed (:func:`savgs_drake.studies.chapter7_vehicle.study_chapter7_vehicle`).
Angles in deg, as their names say; every figure is from this run."""

import numpy as np

from savgs_drake import thesis
from savgs_drake.reporting.html import report_dir, write_report
from savgs_drake.reporting.markdown import checks_list, table
from savgs_drake.studies.chapter7 import BODY, reduction_pct
from savgs_drake.studies.results import ChapterResult

T = thesis.CHAPTER7_TARGETS
ATTITUDE = (
    ("steady-cornering", "roll_angle_steady_deg", "steady roll",
     lambda ay: f">= {T['steady_cornering_roll_reduction_pct']['up_to_5' if ay <= 5 else 'at_10']:g} %"),
    ("step-steer", "roll_angle_peak_deg", "peak roll",
     lambda ay: f">= {T['step_steer_peak_roll_reduction_pct']['up_to_5' if ay <= 5 else 'up_to_10']:g} %"),
    ("accel-brake", "pitch_angle_peak_braking_deg", "braking pitch",
     lambda ay: f">= {T['braking_pitch_correction_pct']:g} %"),
    ("brake-in-turn", "pitch_angle_peak_braking_deg", "braking pitch", lambda ay: "-"),
)


def _fmt(x, spec="+.2f"):
    return "-" if x is None else format(x, spec)


def _attitude_rows(summary, kind, key, target):
    veh, full = summary["manoeuvres"].get(kind, {}), summary["full_car"].get(kind, {})
    rows = []
    for ay in veh.get("passive", {}):
        pv, pf = veh["passive"][ay], full.get("passive", {}).get(ay)
        for s, by_ay in veh.items():
            m, f = by_ay[ay], full.get(s, {}).get(ay)
            spun = " (spun)" if m.get("spun") else ""
            red_v = "-" if s == "passive" or m.get("spun") or pv.get("spun") else \
                f"{reduction_pct(pv[key], m[key]):.0f} %"
            red_f = "-" if s == "passive" or f is None or pf is None else \
                f"{reduction_pct(pf[key], f[key]):.0f} %"
            label = "7 (thesis)" if kind == "brake-in-turn" else (ay if float(ay) else "-")
            rows.append((label, s, _fmt(m[key]) + spun, red_v, _fmt(None if f is None else f[key]),
                         red_f, target(float(ay))))
    return rows


def _handling_rows(summary):
    rows = []
    for kind, by_s in summary["manoeuvres"].items():
        for s, by_ay in by_s.items():
            for ay, m in by_ay.items():
                rows.append((kind, ay, s, _fmt(m.get("lateral_acceleration_steady_m_per_s2"), ".2f"),
                             _fmt(m.get("yaw_rate_peak_rad_per_s"), ".3f"),
                             _fmt(m.get("sideslip_peak_deg"), "+.1f"),
                             _fmt(m.get("understeer_gradient_deg_per_g"), ".2f"),
                             _fmt(m.get("yaw_rate_response_time_s"), ".3f"),
                             _fmt(m.get("lane_excursion_m"), "+.3f"), "yes" if m.get("spun") else "no"))
    return rows


def _road_rows(summary, schemes):
    rows = []
    for road, by_seed in summary["roads"].items():
        for r in by_seed:
            for s in schemes:
                if s not in r:
                    continue
                imp = r[s].get("improvement_pct", {})
                rows.append((road, r["seed"], s, *(f"{r[s]['rms'][n]:.4g}" for n in BODY),
                             *(f"{imp[n]:+.1f} %" if n in imp else "-" for n in BODY),
                             f"{float(np.mean(r[s]['power_mean_W'])):.0f}"))
    return rows


def _report(result: ChapterResult) -> list:
    d, summary = result.data, result.summary
    lines = ["# Chapter 7 on the vehicle, beside today's car and the thesis", "",
             "The vehicle: 6-DOF body on the four calibrated corners, Magic Formula tyres "
             "(Pacejka 2012, 205/60R15), steering, rear drive, brakes, drag and lift, and its virtual "
             "driver. Today's car: the heave/pitch/roll body with D'Alembert manoeuvre moments from "
             "the single-track model. The designs are the FCL's on both. Roll and pitch in deg "
             "(Drake's axes: roll positive left side up, pitch nose down); a reduction is how much "
             "smaller a scheme's magnitude is than passive's on the same car; the thesis's column "
             "is its target (seed 7.2.3-7.2.6). A run marked (spun) lost the car (sideslip beyond "
             "the spin limit): its figures describe the spin and are not judged.", ""]
    header = ("a_y (m/s^2)", "scheme", "vehicle", "vehicle reduction", "today's car",
              "today's reduction", "thesis target")
    for kind, key, what, target in ATTITUDE:
        rows = _attitude_rows(summary, kind, key, target)
        if rows:
            lines += [f"## {kind}: {what} ({key})", "", *table(header, rows), ""]
    sizes = summary.get("step_steer_sizes", {})
    if sizes:
        lines += ["## The step steer sized on the vehicle", "",
                  "Secant iterations on the passive vehicle from the linear model's angle "
                  "(`size_step_steer`): every scheme then takes the same step.", "",
                  *table(("target a_y (m/s^2)", "road-wheel step (deg)", "steady a_y reached",
                          "runs (deg: a_y)"),
                         [(ay, "-" if v.get("error") else f"{np.degrees(v['road_wheel_rad']):.3f}",
                           v.get("error") or f"{v['lateral_acceleration_steady_m_per_s2']:.2f}",
                           ", ".join(f"{np.degrees(a):.3f}: {y:.2f}" for a, y in v.get("runs", [])))
                          for ay, v in sizes.items()]), ""]
    limits = summary.get("lane_change_limits", {})
    if limits:
        lines += ["## ISO 3888-2: the highest entry speed passed", "",
                  "Bisection over entry speed (`lane_change_limit_kmh`); the runs are "
                  "speed: worst lane excursion (spun when the car lost control).", "",
                  *table(("scheme", "passed (km/h)", "failed (km/h)", "runs"),
                         [(s, _fmt(v["passed_kmh"], ".1f"), _fmt(v["failed_kmh"], ".1f"),
                           ", ".join(f"{kmh:.1f}: {ex * 1e3:+.0f} mm" + (" spun" if spun else "")
                                     for kmh, ex, spun in v["runs"]))
                          for s, v in limits.items()]), ""]
    lines += ["## Handling figures on the vehicle", "",
              *table(("manoeuvre", "a_y", "scheme", "a_y steady (m/s^2)", "yaw rate peak (rad/s)",
                      "sideslip peak (deg)", "understeer (deg/g)", "yaw response (s)",
                      "lane excursion (m)", "spun"), _handling_rows(summary)), ""]
    lines += [f"## ISO roads on the vehicle ({d['length_m']:g} m at 100 km/h, seeds "
              f"{list(d['seeds'])})", "",
              *table(("road", "seed", "scheme", "rms heave (m/s^2)", "rms pitch (rad/s^2)",
                      "rms roll (rad/s^2)", "heave impr.", "pitch impr.", "roll impr.",
                      "mean power per actuator (W)"), _road_rows(summary, d["schemes"])), ""]
    return lines + ["## Targets", "", *checks_list(result.checks)]


def write_chapter7_vehicle(out_dir, result: ChapterResult) -> dict:
    """Write ``result``'s report.md, report.html and metrics.json into ``out_dir``; returns what
    metrics.json holds."""
    out = report_dir(out_dir)
    return write_report(out, "Chapter 7 on the vehicle", "\n".join(_report(result)),
                        {"summary": result.summary}, result.checks)
