"""``savgs-drake reproduce chapter5``: full car, passive beside Q1-SAVGS and F-SAVGS (seed 5.4),
and our H2 designs beside them: F-H2-SAVGS, F-H2-PREVIEW-SAVGS (wheelbase preview) and
F-H2-SENSOR-PREVIEW-SAVGS (a look-ahead road sensor; issue 22).

ISO 8608 roads A and C at 100 km/h (1 km by default, several seeds) and the left-side bump at
20 km/h (5 cm, 2 m); :func:`study_chapter5` returns the runs, their summary, the passive references,
the robustness rows and the targets met or missed. :mod:`savgs_drake.reporting.chapter5` writes
report.md with tables beside seed Tables 5.2-5.3, metrics.json, PSD figures as seed Figs 5.7-5.10,
time histories (5.11-5.13) and the four actuators' torque-speed envelope (5.14). Every number is
from this run.
"""

import numpy as np

from savgs_drake import thesis
from savgs_drake.analysis import metrics as mt
from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.diagrams import schemes
from savgs_drake.diagrams.full_car import FullCarRoadConfig
from savgs_drake.linear.seven_dof import body_response, seven_dof
from savgs_drake.params import load_corner
from savgs_drake.studies.damper_calibration import equivalent_coefficient
from savgs_drake.studies.designs import scheme_design
from savgs_drake.studies.full_car import road_case
from savgs_drake.studies.parallel import Runner
from savgs_drake.studies.results import FULL_BUMP_S, FULL_ROAD_M, ChapterResult, Check, explain, short_record
from savgs_drake.studies.robustness import robustness_section
from savgs_drake.systems.full_car_plant import CORNERS

THESIS_SCHEMES = ("passive", "q1-savgs", "f-savgs")
"""The thesis's schemes: the figures as seed Figs 5.7-5.14 and the robustness rows show these."""
BESIDE = ("f-h2-savgs", "f-h2-preview-savgs", "f-h2-sensor-preview-savgs")
"""Ours, run on the same roads and seeds, in the tables and on the frontier (issue 22)."""
SCHEMES = THESIS_SCHEMES + BESIDE
ACTIVE = SCHEMES[1:]
PREVIEWS = BESIDE[1:]
"""The preview designs, each scored against F-H2-SAVGS (the same design without preview)."""
THESIS_RCI = thesis.CHAPTER5_RCI
THESIS_TYRE_PEAK_CM_C = thesis.CHAPTER5_TYRE_PEAK_CM_C


def chapter5_designs() -> dict:
    """The designs every chapter-5 random-road case shares, computed once, by scheme: Q1-SAVGS's
    two axle designs, F-SAVGS's, F-H2-SAVGS's and the preview design (at the roads' 100 km/h)."""
    return {s: scheme_design(s, "full").design for s in SCHEMES}


def bump_designs(designs: dict, speed_kmh: float) -> dict:
    """``designs`` for the bump: a preview design's delays are set for one speed, so each
    speed-dependent scheme's is redone at the bump's ``speed_kmh``."""
    return {s: scheme_design(s, "full", speed_kmh=speed_kmh).design
            if s != "passive" and schemes.get(s).speed_dependent else d for s, d in designs.items()}


def run_chapter5(seeds=(0, 1, 2), length_m=FULL_ROAD_M, bump_duration_s=FULL_BUMP_S, *,
                 runner: Runner | None = None, designs=None):
    """Every chapter-5 case, run by ``runner`` (serial when None); the same runs, bit for bit,
    whatever the worker count (:mod:`savgs_drake.studies.parallel`). ``designs``: as
    :func:`chapter5_designs` (computed when None)."""
    runner = runner or Runner()
    designs = designs or chapter5_designs()
    bump = bump_designs(designs, FullCarRoadConfig(kind="bump-left").bump_speed_kmh)
    cases = [(road, seed, scheme, length_m, bump_duration_s, designs[scheme])
             for road in ("A", "C") for seed in seeds for scheme in SCHEMES]
    cases += [("bump-left", 0, scheme, length_m, bump_duration_s, bump[scheme])
              for scheme in SCHEMES]
    runner.log(f"{len(cases)} runs on {runner.where()}")
    results = runner.map(road_case, cases, desc="chapter 5")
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
            for scheme in ACTIVE:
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


def checks(summary, *, length_m=FULL_ROAD_M, bump_duration_s=FULL_BUMP_S) -> list:
    """The thesis's targets as :class:`Check`, seed by seed. ``length_m``, ``bump_duration_s``: the
    records of ``summary``; a miss on a record shorter than the full one (the figures of a random
    road or of the bump) is not judged, a broken limit is a miss on any record; a full-record miss
    takes its recorded reason (:func:`savgs_drake.studies.results.explain`)."""
    res = []
    road = short_record(length_m, FULL_ROAD_M, "m")
    thesis_a = thesis.CHAPTER5_F_SAVGS_RCI_IMPROVEMENT_A_PCT
    for row in summary["A"]:
        v = row["f-savgs_improvement_pct"]["rci"]
        res.append(Check(f"road A seed {row['seed']}: F-SAVGS RCI improvement >= thesis per corner "
                         f"({', '.join(f'{t:.1f}' for t in thesis_a)} %)", ", ".join(f"{x:.1f}%" for x in v),
                         all(x >= t for x, t in zip(v, thesis_a, strict=True)), road))
        q = row["q1-savgs_improvement_pct"]["rci"]
        res.append(Check(f"road A seed {row['seed']}: F-SAVGS better than Q1-SAVGS (mean RCI improvement)",
                         f"{np.mean(v):.1f}% vs {np.mean(q):.1f}%", np.mean(v) > np.mean(q), road))
    tc = thesis.CHAPTER5_F_SAVGS_RCI_IMPROVEMENT_C_PCT
    for row in summary["C"]:
        v = row["f-savgs_improvement_pct"]["rci"]
        res.append(Check(f"road C seed {row['seed']}: F-SAVGS RCI >= {tc['front']:.0f} % front, "
                         f">= {tc['rear']:.0f} % rear", ", ".join(f"{x:.1f}%" for x in v),
                         min(v[:2]) >= tc["front"] and min(v[2:]) >= tc["rear"], road))
    for name in ("A", "C"):
        for row in summary[name]:
            t = row["f-savgs_improvement_pct"]["tyre_peak"]
            res.append(Check(f"road {name} seed {row['seed']}: F-SAVGS tyre peak not worse than passive "
                             "by more than 2 %", ", ".join(f"{x:+.1f}%" for x in t), min(t) >= -2.0, road))
    b = summary["bump-left"][0]["f-savgs_improvement_pct"]
    tb = thesis.CHAPTER5_BUMP_REDUCTION_PCT
    res.append(Check(f"bump-left: F-SAVGS rms pitch and roll accelerations reduced (thesis "
                     f"{tb['rms_pitch']:.0f} %, {tb['rms_roll']:.0f} %)",
                     f"{b['rms_pitch']:.1f}%, {b['rms_roll']:.1f}%", b["rms_pitch"] > 0 and b["rms_roll"] > 0,
                     short_record(bump_duration_s, FULL_BUMP_S)))
    res += preview_checks(summary, road)
    broken = [f"{r}/{s}" for r, rows in summary.items() for row in rows
              for s in ACTIVE if row[s]["limits_violated"]]
    res.append(Check("no actuator limit broken", "none" if not broken else ", ".join(broken), not broken))
    return explain("chapter5", res)


def preview_checks(summary, road_record) -> list:
    """Issue 22's preview target on road A, seed by seed and preview design: the rear corners at
    >= the thesis's F-SAVGS rear RCI with every tyre peak within 2 % of passive."""
    rear = min(thesis.CHAPTER5_F_SAVGS_RCI_IMPROVEMENT_A_PCT[2:])
    res = []
    for scheme in PREVIEWS:
        for row in summary["A"]:
            imp = row[f"{scheme}_improvement_pct"]
            rci, tyre = imp["rci"][2:], imp["tyre_peak"]
            res.append(Check(f"road A seed {row['seed']}: {scheme.upper()} rear RCI >= {rear:.0f} % "
                             "with tyre peaks not worse than passive by more than 2 %",
                             f"rear {', '.join(f'{x:.1f}%' for x in rci)}; tyre peaks "
                             f"{', '.join(f'{x:+.1f}%' for x in tyre)}",
                             min(rci) >= rear and min(tyre) >= -2.0, road_record))
    return res


def preview_gain(summary) -> dict:
    """preview scheme -> road -> one row per seed: its improvement minus F-H2-SAVGS's (points;
    the same design without preview), per corner for RCI and tyre peak, and for rms pitch and
    roll (the bump)."""
    out = {}
    for scheme in PREVIEWS:
        out[scheme] = {}
        for road, rows in summary.items():
            out[scheme][road] = []
            for row in rows:
                p, b = row[f"{scheme}_improvement_pct"], row["f-h2-savgs_improvement_pct"]
                out[scheme][road].append({"seed": row["seed"], **{
                    k: [x - y for x, y in zip(p[k], b[k], strict=True)] for k in ("rci", "tyre_peak")},
                    **{k: p[k] - b[k] for k in ("rms_pitch", "rms_roll")}})
    return out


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


def study_chapter5(*, seeds=(0, 1, 2), length_m=FULL_ROAD_M, bump_duration_s=FULL_BUMP_S,
                   runner: Runner | None = None, robustness=True, designs=None) -> ChapterResult:
    """Chapter 5: every case, the passive references, the robustness rows (unless
    ``robustness`` is False) and the targets. ``designs``: as :func:`chapter5_designs` (computed
    when None). ``data``: ``designs``, ``passive_references``, ``robustness`` (the
    :func:`savgs_drake.studies.robustness.robustness_section` or None), ``seeds``, ``length_m``."""
    runner = runner or Runner()
    runner.log("designs: Q1-SAVGS (both axles) and F-SAVGS")
    designs = designs or chapter5_designs()
    runs = run_chapter5(seeds, length_m, bump_duration_s, runner=runner, designs=designs)
    summary = summarise(runs)
    res = checks(summary, length_m=length_m, bump_duration_s=bump_duration_s)
    rob = None
    if robustness:
        rob = robustness_section(THESIS_SCHEMES, designs, seeds=seeds, length_m=length_m, runner=runner)
        res += explain("chapter5", rob["checks"])
    data = {"designs": designs, "passive_references": passive_references(runs), "robustness": rob,
            "seeds": tuple(seeds), "length_m": length_m, "preview_gain": preview_gain(summary)}
    return ChapterResult("chapter5", runs, summary, res, data)
