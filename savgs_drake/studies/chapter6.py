"""``savgs-drake reproduce chapter6``: passive, F-SAVGS and FE-SAVGS on the full car (seed 6.4).

ISO 8608 roads A and C (independent left and right tracks, 100 km/h, several seeds) and the left
bump at 20 km/h. Writes ``report.md`` (body rms and their improvements against passive seed by
seed, the heave-acceleration PSD near 2 Hz, links and limits, each thesis target met or missed),
``metrics.json`` and the figures of seed Figs 6.10 (body acceleration PSDs), 6.11 (tyre
deflection PSDs), 6.12 (road C time histories), 6.13 (the bump: road inputs, body accelerations,
rear-left tyre deflection and link angle) and 6.14 (the FE-SAVGS actuators' torque-speed points on
road C inside the limit boundary). Every number is from this run; the designs are computed once
and shipped to the workers.
"""

import json
from pathlib import Path

import numpy as np

from savgs_drake import thesis
from savgs_drake.analysis import metrics as mt
from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.params import load_actuator, load_inner_loop
from savgs_drake.reporting.atomic import atomic_write_text
from savgs_drake.reporting.figures import envelope_figure, psd_figure, time_figure
from savgs_drake.reporting.html import write_report_html
from savgs_drake.studies.designs import fe_savgs_design, full_car_design, q2_savgs_design
from savgs_drake.studies.full_car import road_case
from savgs_drake.studies.parallel import map_cases
from savgs_drake.studies.robustness import robustness_section
from savgs_drake.systems.full_car_plant import CORNERS

SCHEMES = ("passive", "f-savgs", "fe-savgs")
BODY = {"heave": "heave_acceleration_m_per_s2", "pitch": "pitch_acceleration_rad_per_s2",
        "roll": "roll_acceleration_rad_per_s2"}
PSD_BAND_HZ = (1.5, 2.5)
"""The band of the "~2 Hz" PSD comparison (seed 6.4.1)."""


def chapter6_designs() -> dict:
    return {"passive": None, "f-savgs": full_car_design(), "fe-savgs": fe_savgs_design()}


def run_chapter6(seeds=(0, 1), length_m=1000.0, progress=print, bump_duration_s=4.0, *,
                 workers=1, scheduler=None, progress_bar=False, designs=None):
    designs = designs or chapter6_designs()
    cases = [(road, seed, scheme, length_m, bump_duration_s, designs[scheme])
             for road in ("A", "C") for seed in seeds for scheme in SCHEMES]
    cases += [("bump-left", 0, scheme, length_m, bump_duration_s, designs[scheme])
              for scheme in SCHEMES]
    progress(f"{len(cases)} runs on {workers if scheduler is None else scheduler} worker(s)")
    results = map_cases(road_case, cases, workers=workers, scheduler=scheduler, progress=progress_bar,
                        desc="chapter 6")
    runs = {road: {s: [] for s in SCHEMES} for road in ("A", "C", "bump-left")}
    for (road, _, scheme, *_), run in zip(cases, results, strict=True):
        runs[road][scheme].append(run)
    return runs


def _band_psd(run, key):
    f, pxx = mt.psd(run.signals[key], run.time_s[1] - run.time_s[0], 4.0)
    band = (f >= PSD_BAND_HZ[0]) & (f <= PSD_BAND_HZ[1])
    return float(np.mean(pxx[band]))


def summarise(runs):
    out = {}
    for road, by_scheme in runs.items():
        rows = []
        for k, p in enumerate(by_scheme["passive"]):
            row = {"seed": p.config.road.seed,
                   "passive": {n: p.metrics[f"rms_{key}"] for n, key in BODY.items()},
                   "passive_link_angle_range_deg": p.metrics["link_angle_range_deg"]}
            for scheme in SCHEMES[1:]:
                a = by_scheme[scheme][k]
                m = a.metrics
                row[scheme] = {
                    "rms": {n: m[f"rms_{key}"] for n, key in BODY.items()},
                    "improvement_pct": {n: improvement_pct(p.metrics[f"rms_{key}"], m[f"rms_{key}"])
                                        for n, key in BODY.items()},
                    "rhi_change_pct": [improvement_pct(x, y) for x, y in zip(
                        p.metrics["rhi_m"], m["rhi_m"], strict=True)],
                    "limits_violated": m["limits_violated"], "violations": m["violations"],
                    "link_angle_range_deg": m["link_angle_range_deg"],
                    "power_mean_W": m["power_mean_W"]}
                if road != "bump-left":
                    row[scheme]["heave_psd_2hz_reduction_db"] = 10 * np.log10(
                        _band_psd(p, BODY["heave"]) / _band_psd(a, BODY["heave"]))
            rows.append(row)
        out[road] = rows
    return out


def checks(summary):
    """(check, measured, met) per thesis target, seed by seed."""
    res = []
    tgt = thesis.CHAPTER6_FE_SAVGS_ROAD_A_IMPROVEMENT_PCT
    for row in summary["A"]:
        v = row["fe-savgs"]["improvement_pct"]
        for n in ("heave", "pitch", "roll"):
            res.append((f"road A seed {row['seed']}: FE-SAVGS {n} rms improvement >= {tgt[n]} %",
                        f"{v[n]:.1f}%", v[n] >= tgt[n]))
    psd = thesis.CHAPTER6_HEAVE_PSD_2HZ_REDUCTION_DB
    for road in ("A", "C"):
        for row in summary[road]:
            fe, f = (row[s]["heave_psd_2hz_reduction_db"] for s in ("fe-savgs", "f-savgs"))
            res.append((f"road {road} seed {row['seed']}: FE-SAVGS heave PSD at ~2 Hz reduced by >= "
                        f"{psd['fe-savgs'][road]} dB and more than F-SAVGS (thesis F: "
                        f"{psd['f-savgs'][road]} dB)", f"FE {fe:.1f} dB, F {f:.1f} dB",
                        fe >= psd["fe-savgs"][road] and fe > f))
            hf, hfe = (row[s]["improvement_pct"]["heave"] for s in ("f-savgs", "fe-savgs"))
            res.append((f"road {road} seed {row['seed']}: FE-SAVGS better than F-SAVGS on heave rms",
                        f"FE {hfe:.1f}%, F {hf:.1f}%", hfe > hf))
    broken = [f"{road}/{s}" for road, rows in summary.items() for r in rows for s in SCHEMES[1:]
              if r[s]["limits_violated"]]
    res.append(("no actuator limit broken", "none" if not broken else ", ".join(broken), not broken))
    out_of_range = [f"{road}/{s}" for road, rows in summary.items() for r in rows
                    for s in SCHEMES[1:] for lo, hi in r[s]["link_angle_range_deg"]
                    if lo < 0.0 or hi > 160.0]
    res.append(("links within 0-160 deg", "all" if not out_of_range else
                ", ".join(sorted(set(out_of_range))), not out_of_range))
    return res


def _plt():
    import matplotlib.pyplot as plt  # the backend is the caller's (the CLI selects Agg)

    return plt


def write_chapter6(out_dir, *, seeds=(0, 1), length_m=1000.0, progress=print, bump_duration_s=4.0,
                   workers=1, scheduler=None, progress_bar=False, robustness=True, designs=None):
    plt = _plt()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    progress("designs: F-SAVGS (FCL) and FE-SAVGS (FECL)")
    designs = designs or chapter6_designs()
    runs = run_chapter6(seeds, length_m, progress, bump_duration_s, workers=workers,
                        scheduler=scheduler, progress_bar=progress_bar, designs=designs)
    summary = summarise(runs)
    progress("figures")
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
    res = checks(summary)
    rob, rob_lines = None, []
    if robustness:
        rob, rob_checks, rob_lines = robustness_section(
            ("q2-savgs", "fe-savgs"), {**designs, "q2-savgs": q2_savgs_design()}, seeds=seeds,
            length_m=length_m, workers=workers, scheduler=scheduler, progress=progress,
            progress_bar=progress_bar)
        res += rob_checks
    data = {"designs": {"f-savgs": designs["f-savgs"].as_json(),
                        "fe-savgs": designs["fe-savgs"].hinf.as_json()},
            "summary": summary, "robustness": rob,
            "checks": [{"check": c, "measured": m, "pass": bool(ok)} for c, m, ok in res]}
    atomic_write_text(out / "report.md", _report(summary, res, designs, seeds, length_m)
                      + "\n".join(["", *rob_lines]))
    write_report_html(out, "Chapter 6 reproduced")
    atomic_write_text(out / "metrics.json", json.dumps(data, indent=2, default=float) + "\n")
    return data


def _report(summary, res, designs, seeds, length_m):
    fe = designs["fe-savgs"].hinf
    lines = ["# Chapter 6 reproduced: full car, passive vs F-SAVGS vs FE-SAVGS", "",
             f"ISO 8608 A and C, {length_m:g} m at 100 km/h, seeds {list(seeds)}; the left bump at "
             "20 km/h. FE-SAVGS: H-infinity on our FECL (seed 6.2; weights "
             f"`hinf_fe_savgs.yaml`), gamma {fe.gamma:.3f} (verified, optimum {fe.gamma_opt:.3f}), "
             f"controller order {fe.K.nstates}. Every number below is from this run.", "",
             "## Body rms accelerations and their improvement against passive", "",
             "| road | seed | scheme | heave m/s^2 (%) | pitch rad/s^2 (%) | roll rad/s^2 (%) | "
             "heave PSD ~2 Hz (dB) | links (deg) | mean power W |", "|" + "---|" * 9]
    for road, rows in summary.items():
        for row in rows:
            p = row["passive"]
            held = row["passive_link_angle_range_deg"]
            lines.append(f"| {road} | {row['seed']} | passive | {p['heave']:.4f} | {p['pitch']:.4f} | "
                         f"{p['roll']:.4f} | - | {min(a for a, _ in held):.2f}-"
                         f"{max(b for _, b in held):.2f} | 0 |")
            for s in SCHEMES[1:]:
                r = row[s]
                imp = r["improvement_pct"]
                psd = r.get("heave_psd_2hz_reduction_db")
                links = f"{min(a for a, _ in r['link_angle_range_deg']):.0f}-" \
                        f"{max(b for _, b in r['link_angle_range_deg']):.0f}"
                lines.append(
                    f"| {road} | {row['seed']} | {s} | {r['rms']['heave']:.4f} ({imp['heave']:+.1f}) | "
                    f"{r['rms']['pitch']:.4f} ({imp['pitch']:+.1f}) | {r['rms']['roll']:.4f} "
                    f"({imp['roll']:+.1f}) | {'-' if psd is None else f'{psd:.1f}'} | {links} | "
                    f"{np.mean(r['power_mean_W']):.0f} |")
    lines += ["", "## Targets (thesis), met or missed", ""]
    lines += [f"- [{'x' if ok else ' '}] {c}: {m}" for c, m, ok in res]
    lines += ["", "Weights: the published set with the loop delay, W_trk x 30000, W_act x 6, W_cmv "
              "x 2.2 and W_cmp, W_cmr x 3, each reasoned in `hinf_fe_savgs.yaml` (README, chapter 6). "
              "On road C the design asks more of the equivalent actuators than a link gives: its "
              "linear closed loop on the FECL needs more z_lin than the link's range over 0-160 deg "
              "(front -0.023..+0.026 m, rear -0.017..+0.019 m; test), so the links reach their "
              "limits (the links column) and FE-SAVGS falls behind F-SAVGS there.", "",
              "Figures: `fig6_10_body_psd_road_*.png`, `fig6_11_tyre_psd_road_*.png`, "
              "`fig6_12_road_C_time.png`, `fig6_13_bump_left.png`, `fig6_14_envelope_road_C.png`.", ""]
    return "\n".join(lines)
