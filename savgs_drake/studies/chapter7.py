"""``savgs-drake reproduce chapter7``: passive, PID-SAVGS, FE-SAVGS and FE-PID-SAVGS (seed 7.2).

ISO 8608 roads A and C (100 km/h, several seeds) and the left bump; steady cornering over a_y
(Fig 7.5) and step steer (Fig 7.6) for passive, PID-SAVGS and FE-PID-SAVGS; the acceleration and
braking manoeuvre (Figs 7.7-7.8) and brake-in-turn for all four. Writes ``report.md`` (Table 7.2's
form, the manoeuvre tables, mean power per actuator, each thesis target met or missed, seed by
seed or a_y by a_y), ``metrics.json`` and the figures. Every number is from this run; the designs
are computed once and shipped to the workers.
"""

import json
from pathlib import Path

import numpy as np

from savgs_drake import thesis
from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.params import load_actuator, load_attitude_pid, load_inner_loop
from savgs_drake.reporting.atomic import atomic_savefig, atomic_write_text
from savgs_drake.reporting.figures import envelope_figure, psd_figure, time_figure
from savgs_drake.reporting.html import write_report_html
from savgs_drake.studies.designs import fe_pid_savgs_design, fe_savgs_design
from savgs_drake.studies.full_car import manoeuvre_case, road_case
from savgs_drake.studies.parallel import map_cases
from savgs_drake.studies.robustness import robustness_section

SCHEMES = ("passive", "pid-savgs", "fe-savgs", "fe-pid-savgs")
ATTITUDE_SCHEMES = ("passive", "pid-savgs", "fe-pid-savgs")
BODY = {"heave": "heave_acceleration_m_per_s2", "pitch": "pitch_acceleration_rad_per_s2",
        "roll": "roll_acceleration_rad_per_s2"}
STEADY_AY = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0)
STEP_AY = (1.0, 3.0, 5.0, 7.0, 10.0)


def chapter7_designs() -> dict:
    """Passive, the PID gains, the chapter-6 FE-SAVGS design and FE-PID-SAVGS's own FE design
    (``hinf_fe_pid_savgs.yaml``: the heavier tracking weight, so the FE loop does not yield to
    the manoeuvre's moments that the PID corrects)."""
    return {"passive": None, "pid-savgs": load_attitude_pid(), "fe-savgs": fe_savgs_design(),
            "fe-pid-savgs": fe_pid_savgs_design()}


def run_chapter7(seeds=(0, 1), length_m=1000.0, progress=print, *, steady_ay=STEADY_AY,
                 step_ay=STEP_AY, longitudinal_schemes=SCHEMES, bump_duration_s=4.0, workers=1,
                 scheduler=None, progress_bar=False, designs=None):
    designs = designs or chapter7_designs()
    roads = [("road", road, seed, s) for road in ("A", "C") for seed in seeds for s in SCHEMES]
    roads += [("road", "bump-left", 0, s) for s in SCHEMES]
    moves = [("steady-cornering", ay, s) for ay in steady_ay for s in ATTITUDE_SCHEMES]
    moves += [("step-steer", ay, s) for ay in step_ay for s in ATTITUDE_SCHEMES]
    moves += [(m, 0.0, s) for m in ("accel-brake", "brake-in-turn") for s in longitudinal_schemes]
    cases = [(road, seed, s, length_m, bump_duration_s, designs[s]) for _, road, seed, s in roads]
    cases += [(m, ay, s, designs[s]) for m, ay, s in moves]
    progress(f"{len(cases)} runs on {workers if scheduler is None else scheduler} worker(s)")
    road_runs = map_cases(road_case, cases[:len(roads)], workers=workers, scheduler=scheduler,
                          progress=progress_bar, desc="chapter 7 roads")
    move_runs = map_cases(manoeuvre_case, cases[len(roads):], workers=workers, scheduler=scheduler,
                          progress=progress_bar, desc="chapter 7 manoeuvres")
    runs = {"roads": {r: {s: [] for s in SCHEMES} for r in ("A", "C", "bump-left")},
            "manoeuvres": {}}
    for (_, road, _, s), run in zip(roads, road_runs, strict=True):
        runs["roads"][road][s].append(run)
    for (m, ay, s), run in zip(moves, move_runs, strict=True):
        runs["manoeuvres"].setdefault(m, {}).setdefault(s, {})[ay] = run
    return runs


def summarise(runs):
    roads = {}
    for road, by_scheme in runs["roads"].items():
        rows = []
        for k, p in enumerate(by_scheme["passive"]):
            row = {"seed": p.config.road.seed}
            for s in SCHEMES:
                m = by_scheme[s][k].metrics
                row[s] = {"rms": {n: m[f"rms_{key}"] for n, key in BODY.items()},
                          "power_mean_W": m["power_mean_W"], "limits_violated": m["limits_violated"],
                          "link_angle_range_deg": m["link_angle_range_deg"]}
                if s != "passive":
                    row[s]["improvement_pct"] = {n: improvement_pct(p.metrics[f"rms_{key}"],
                                                                    m[f"rms_{key}"])
                                                 for n, key in BODY.items()}
            rows.append(row)
        roads[road] = rows
    moves = {}
    for kind, by_scheme in runs["manoeuvres"].items():
        moves[kind] = {s: {str(ay): {k: v for k, v in r.metrics.items()
                                     if k.endswith("_deg") or k in ("power_mean_W", "limits_violated")}
                           for ay, r in by_ay.items()} for s, by_ay in by_scheme.items()}
    return {"roads": roads, "manoeuvres": moves}


def _reduction(passive, active):
    return improvement_pct(abs(passive), abs(active))


def _at_limits(metrics, reference_range_deg, margin_deg=0.5):
    """Whether a link came within ``margin_deg`` of the inner loop's reference range (the reach
    bound: the links can lift or lower the body no further)."""
    lo, hi = reference_range_deg
    return any(a <= lo + margin_deg or b >= hi - margin_deg for a, b in metrics["link_angle_range_deg"])


def checks(summary):
    """(check, measured, met) per thesis target."""
    res = []
    T = thesis.CHAPTER7_TARGETS
    tgt = thesis.CHAPTER7_FE_PID_ROAD_A_IMPROVEMENT_PCT
    reach = load_inner_loop("full_car").reference_range_deg()
    for row in summary["roads"]["A"]:
        v = row["fe-pid-savgs"]["improvement_pct"]["heave"]
        fe = row["fe-savgs"]["improvement_pct"]["heave"]
        res.append((f"road A seed {row['seed']}: FE-PID-SAVGS heave rms improvement >= {tgt} % "
                    "and within 10 points of FE-SAVGS", f"FE-PID {v:.1f}%, FE {fe:.1f}%",
                    v >= tgt and abs(v - fe) <= 10.0))
    for kind, key, target, above, what in (
            ("steady-cornering", "roll_angle_steady_deg", "steady_cornering_roll_reduction_pct",
             "at_10", "roll"),
            ("step-steer", "roll_angle_peak_deg", "step_steer_peak_roll_reduction_pct", "up_to_10",
             "peak roll")):
        by = summary["manoeuvres"].get(kind, {})
        for ay, p in by.get("passive", {}).items():
            r = {s: _reduction(p[key], by[s][ay][key]) for s in ("pid-savgs", "fe-pid-savgs")}
            need = T[target]["up_to_5" if float(ay) <= 5.0 else above]
            sat = [s for s in ("pid-savgs", "fe-pid-savgs") if _at_limits(by[s][ay], reach)]
            why = f" (links at their limits: {', '.join(sat)})" if sat else ""
            res.append((f"{kind.replace('-', ' ')} a_y {ay} m/s^2: {what} reduced >= {need:g} % "
                        "(FE-PID)", f"FE-PID {r['fe-pid-savgs']:.0f}%, PID {r['pid-savgs']:.0f}%"
                        + why, r["fe-pid-savgs"] >= need))
    ab = summary["manoeuvres"].get("accel-brake", {})
    if ab:
        p = ab["passive"]["0.0"]
        for s in [s for s in ("pid-savgs", "fe-pid-savgs") if s in ab]:
            a = ab[s]["0.0"]
            red = _reduction(p["pitch_angle_peak_braking_deg"], a["pitch_angle_peak_braking_deg"])
            res.append((f"accel-brake: {s} braking pitch corrected by >= "
                        f"{T['braking_pitch_correction_pct']:g} %",
                        f"{red:.0f}% ({a['pitch_angle_peak_braking_deg']:+.2f} vs passive "
                        f"{p['pitch_angle_peak_braking_deg']:+.2f} deg)",
                        red >= T["braking_pitch_correction_pct"]))
            flat = abs(a["pitch_angle_peak_deg"]) <= 0.5 * abs(p["pitch_angle_peak_deg"])
            res.append((f"accel-brake: {s} pitch kept flat while accelerating (<= half of passive)",
                        f"{a['pitch_angle_peak_deg']:+.2f} vs passive {p['pitch_angle_peak_deg']:+.2f} deg",
                        flat))
    for row in summary["roads"]["C"]:
        w = float(np.mean(row["fe-pid-savgs"]["power_mean_W"]))
        cap = T["road_c_mean_power_per_actuator_W"]
        res.append((f"road C seed {row['seed']}: FE-PID-SAVGS mean power per actuator <= {cap:g} W",
                    f"{w:.0f} W", w <= cap))
    broken = [f"{road}/{s}" for road, rows in summary["roads"].items() for r in rows
              for s in SCHEMES[1:] if r[s]["limits_violated"]]
    broken += [f"{kind}/{s}/{ay}" for kind, by_s in summary["manoeuvres"].items()
               for s, by_ay in by_s.items() for ay, m in by_ay.items() if m["limits_violated"]]
    res.append(("no actuator limit broken", "none" if not broken else ", ".join(broken), not broken))
    return res


def _plt():
    import matplotlib.pyplot as plt  # the backend is the caller's (the CLI selects Agg)

    return plt


def _reduction_figure(plt, summary, kind, key, path, title):
    fig, ax = plt.subplots(figsize=(6.5, 4))
    by = summary["manoeuvres"][kind]
    ays = sorted(by["passive"], key=float)
    for s in ("pid-savgs", "fe-pid-savgs"):
        ax.plot([float(a) for a in ays],
                [_reduction(by["passive"][a][key], by[s][a][key]) for a in ays], "o-", label=s)
    ax.set_xlabel("lateral acceleration (m/s^2)")
    ax.set_ylabel("roll reduction against passive (%)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title(title)
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=100)


def write_chapter7(out_dir, *, seeds=(0, 1), length_m=1000.0, progress=print, steady_ay=STEADY_AY,
                   step_ay=STEP_AY, longitudinal_schemes=SCHEMES, bump_duration_s=4.0, workers=1,
                   scheduler=None, progress_bar=False, robustness=True, designs=None):
    plt = _plt()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    progress("designs: FE-SAVGS (FECL) and the attitude PID")
    designs = designs or chapter7_designs()
    runs = run_chapter7(seeds, length_m, progress, steady_ay=steady_ay, step_ay=step_ay,
                        longitudinal_schemes=longitudinal_schemes,
                        bump_duration_s=bump_duration_s, workers=workers, scheduler=scheduler,
                        progress_bar=progress_bar, designs=designs)
    summary = summarise(runs)
    progress("figures")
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
    ab = {s: [runs["manoeuvres"]["accel-brake"][s][0.0]] for s in longitudinal_schemes}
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
    res = checks(summary)
    rob, rob_lines = None, []
    if robustness:
        rob, rob_checks, rob_lines = robustness_section(
            ("pid-savgs", "fe-pid-savgs"), designs, seeds=seeds, length_m=length_m, workers=workers,
            scheduler=scheduler, progress=progress, progress_bar=progress_bar)
        res += rob_checks
    data = {"summary": summary, "robustness": rob,
            "checks": [{"check": c, "measured": m, "pass": bool(ok)} for c, m, ok in res]}
    atomic_write_text(out / "report.md", _report(summary, res, seeds, length_m)
                      + "\n".join(["", *rob_lines]))
    write_report_html(out, "Chapter 7 reproduced")
    atomic_write_text(out / "metrics.json", json.dumps(data, indent=2, default=float) + "\n")
    return data


def _report(summary, res, seeds, length_m):
    lines = ["# Chapter 7 reproduced: passive, PID-SAVGS, FE-SAVGS and FE-PID-SAVGS", "",
             f"ISO 8608 A and C, {length_m:g} m at 100 km/h, seeds {list(seeds)}; the left bump at "
             "20 km/h; manoeuvres on the flat road (single-track model for a_y). Gains: "
             "`attitude_pid.yaml`; FE-SAVGS: `hinf_fe_savgs.yaml`; FE-PID-SAVGS: `hinf_fe_pid_savgs.yaml` "
             "(W_trk x 150000 instead of x 30000, its header gives the measured trade between "
             "road comfort and attitude). Every number is from this run.",
             "", "## Body rms accelerations (Table 7.2's form; % = improvement against passive)", "",
             "| road | seed | scheme | heave m/s^2 | pitch rad/s^2 | roll rad/s^2 | mean power W |",
             "|---|---|---|---|---|---|---|"]
    for road, rows in summary["roads"].items():
        for row in rows:
            for s in SCHEMES:
                r = row[s]
                imp = r.get("improvement_pct")
                cells = [f"{r['rms'][n]:.4f}" + (f" ({imp[n]:+.1f})" if imp else "")
                         for n in BODY]
                lines.append(f"| {road} | {row['seed']} | {s} | {' | '.join(cells)} | "
                             f"{np.mean(r['power_mean_W']):.0f} |")
    for kind, key in (("steady-cornering", "roll_angle_steady_deg"),
                      ("step-steer", "roll_angle_peak_deg")):
        by = summary["manoeuvres"].get(kind)
        if not by:
            continue
        lines += ["", f"## {kind}: {key} (deg, Drake axes: left side up positive)", "",
                  "| a_y m/s^2 | " + " | ".join(ATTITUDE_SCHEMES) + " |",
                  "|---|" + "---|" * len(ATTITUDE_SCHEMES)]
        for ay in sorted(by["passive"], key=float):
            lines.append(f"| {ay} | " + " | ".join(f"{by[s][ay][key]:+.3f}" for s in ATTITUDE_SCHEMES)
                         + " |")
    for kind in ("accel-brake", "brake-in-turn"):
        by = summary["manoeuvres"].get(kind)
        if not by:
            continue
        keys = sorted(k for k in by["passive"]["0.0"] if k.endswith("_deg")
                      and k != "link_angle_range_deg")
        lines += ["", f"## {kind} (deg from the trim; pitch positive nose down)", "",
                  "| scheme | " + " | ".join(keys) + " | mean power W |", "|---|" + "---|" * (len(keys) + 1)]
        for s in by:
            m = by[s]["0.0"]
            lines.append(f"| {s} | " + " | ".join(f"{m[k]:+.3f}" for k in keys)
                         + f" | {np.mean(m['power_mean_W']):.1f} |")
    lines += ["", "## Targets (thesis), met or missed", ""]
    lines += [f"- [{'x' if ok else ' '}] {c}: {m}" for c, m, ok in res]
    lines += ["", "Figures: `fig7_2_body_psd_road_*.png`, `fig7_3_road_C_time.png`, "
              "`fig7_5_steady_cornering.png`, `fig7_6_step_steer.png`, `fig7_8_accel_brake.png`, "
              "`fig7_9a_envelope_road_C.png`, `fig7_9b_envelope_accel_brake.png`.", ""]
    return "\n".join(lines)
