"""``savgs-drake reproduce chapter6``: passive, F-SAVGS and FE-SAVGS on the full car (seed 6.4).

ISO 8608 roads A and C (independent left and right tracks, 100 km/h, several seeds) and the left
bump at 20 km/h; :func:`study_chapter6` returns the runs, their summary (body rms and their
improvements against passive seed by seed, the heave-acceleration PSD near 2 Hz, links and
limits), the robustness rows and each thesis target met or missed.
:mod:`savgs_drake.reporting.chapter6` writes ``report.md``, ``metrics.json`` and the figures of seed
Figs 6.10 (body acceleration PSDs), 6.11 (tyre deflection PSDs), 6.12 (road C time histories), 6.13
(the bump: road inputs, body accelerations, rear-left tyre deflection and link angle) and 6.14 (the
FE-SAVGS actuators' torque-speed points on road C inside the limit boundary). Every number is from
this run; the designs are computed once and shipped to the workers.
"""

import numpy as np

from savgs_drake import thesis
from savgs_drake.analysis import metrics as mt
from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.studies.designs import scheme_design
from savgs_drake.studies.full_car import road_case
from savgs_drake.studies.parallel import Runner
from savgs_drake.studies.results import FULL_BUMP_S, FULL_ROAD_M, ChapterResult, Check, explain, short_record
from savgs_drake.studies.robustness import robustness_section

SCHEMES = ("passive", "f-savgs", "fe-savgs")
BODY = {"heave": "heave_acceleration_m_per_s2", "pitch": "pitch_acceleration_rad_per_s2",
        "roll": "roll_acceleration_rad_per_s2"}
PSD_BAND_HZ = (1.5, 2.5)
"""The band of the "~2 Hz" PSD comparison (seed 6.4.1)."""


def chapter6_designs() -> dict:
    return {s: scheme_design(s, "full").design for s in SCHEMES}


def run_chapter6(seeds=(0, 1), length_m=FULL_ROAD_M, bump_duration_s=FULL_BUMP_S, *,
                 runner: Runner | None = None, designs=None):
    """Every chapter-6 case, run by ``runner`` (serial when None). ``designs``: as
    :func:`chapter6_designs` (computed when None)."""
    runner = runner or Runner()
    designs = designs or chapter6_designs()
    cases = [(road, seed, scheme, length_m, bump_duration_s, designs[scheme])
             for road in ("A", "C") for seed in seeds for scheme in SCHEMES]
    cases += [("bump-left", 0, scheme, length_m, bump_duration_s, designs[scheme])
              for scheme in SCHEMES]
    runner.log(f"{len(cases)} runs on {runner.where()}")
    results = runner.map(road_case, cases, desc="chapter 6")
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


def checks(summary, *, length_m=FULL_ROAD_M) -> list:
    """:class:`Check` per thesis target, seed by seed. ``length_m``: the ISO roads of ``summary``;
    a miss on a road shorter than the full one is not judged (the links' range and the limits are
    judged on any road); a full-record miss takes its recorded reason."""
    res = []
    short = short_record(length_m, FULL_ROAD_M, "m")
    tgt = thesis.CHAPTER6_FE_SAVGS_ROAD_A_IMPROVEMENT_PCT
    for row in summary["A"]:
        v = row["fe-savgs"]["improvement_pct"]
        for n in ("heave", "pitch", "roll"):
            res.append(Check(f"road A seed {row['seed']}: FE-SAVGS {n} rms improvement >= {tgt[n]} %",
                             f"{v[n]:.1f}%", v[n] >= tgt[n], short))
    psd = thesis.CHAPTER6_HEAVE_PSD_2HZ_REDUCTION_DB
    for road in ("A", "C"):
        for row in summary[road]:
            fe, f = (row[s]["heave_psd_2hz_reduction_db"] for s in ("fe-savgs", "f-savgs"))
            res.append(Check(f"road {road} seed {row['seed']}: FE-SAVGS heave PSD at ~2 Hz reduced by >= "
                             f"{psd['fe-savgs'][road]} dB and more than F-SAVGS (thesis F: "
                             f"{psd['f-savgs'][road]} dB)", f"FE {fe:.1f} dB, F {f:.1f} dB",
                             fe >= psd["fe-savgs"][road] and fe > f, short))
            hf, hfe = (row[s]["improvement_pct"]["heave"] for s in ("f-savgs", "fe-savgs"))
            res.append(Check(f"road {road} seed {row['seed']}: FE-SAVGS better than F-SAVGS on heave rms",
                             f"FE {hfe:.1f}%, F {hf:.1f}%", hfe > hf, short))
    broken = [f"{road}/{s}" for road, rows in summary.items() for r in rows for s in SCHEMES[1:]
              if r[s]["limits_violated"]]
    res.append(Check("no actuator limit broken", "none" if not broken else ", ".join(broken), not broken))
    out_of_range = [f"{road}/{s}" for road, rows in summary.items() for r in rows
                    for s in SCHEMES[1:] for lo, hi in r[s]["link_angle_range_deg"]
                    if lo < 0.0 or hi > 160.0]
    res.append(Check("links within 0-160 deg", "all" if not out_of_range else
                     ", ".join(sorted(set(out_of_range))), not out_of_range))
    return explain("chapter6", res)


def study_chapter6(*, seeds=(0, 1), length_m=FULL_ROAD_M, bump_duration_s=FULL_BUMP_S,
                   runner: Runner | None = None, robustness=True, designs=None) -> ChapterResult:
    """Chapter 6: every case, the robustness rows of Q2- and FE-SAVGS (unless ``robustness`` is
    False) and the targets. ``designs``: as :func:`chapter6_designs` (computed when None).
    ``data``: ``designs``, ``robustness`` (the
    :func:`savgs_drake.studies.robustness.robustness_section` or None), ``seeds``, ``length_m``."""
    runner = runner or Runner()
    runner.log("designs: F-SAVGS (FCL) and FE-SAVGS (FECL)")
    designs = designs or chapter6_designs()
    runs = run_chapter6(seeds, length_m, bump_duration_s, runner=runner, designs=designs)
    summary = summarise(runs)
    res = checks(summary, length_m=length_m)
    rob = None
    if robustness:
        q2 = scheme_design("q2-savgs", "full").design
        rob = robustness_section(("q2-savgs", "fe-savgs"), {**designs, "q2-savgs": q2}, seeds=seeds,
                                 length_m=length_m, runner=runner)
        res += explain("chapter6", rob["checks"])
    data = {"designs": designs, "robustness": rob, "seeds": tuple(seeds), "length_m": length_m}
    return ChapterResult("chapter6", runs, summary, res, data)
