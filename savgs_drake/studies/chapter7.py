"""``savgs-drake reproduce chapter7``: passive, PID-SAVGS, FE-SAVGS and FE-PID-SAVGS (seed 7.2).

ISO 8608 roads A and C (100 km/h, several seeds) and the left bump; steady cornering over a_y
(Fig 7.5) and step steer (Fig 7.6) for passive, PID-SAVGS and FE-PID-SAVGS; the acceleration and
braking manoeuvre (Figs 7.7-7.8) and brake-in-turn for all four. :func:`study_chapter7` returns
the runs, their summary (Table 7.2's form, the manoeuvres, mean power per actuator), the
robustness rows and each thesis target met or missed, seed by seed or a_y by a_y;
:mod:`savgs_drake.reporting.chapter7` writes ``report.md``, ``metrics.json`` and the figures. Every
number is from this run; the designs are computed once and shipped to the workers.
"""

import numpy as np

from savgs_drake import thesis
from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.params import load_inner_loop
from savgs_drake.studies.designs import scheme_design
from savgs_drake.studies.full_car import manoeuvre_case, road_case
from savgs_drake.studies.parallel import Runner
from savgs_drake.studies.results import FULL_BUMP_S, FULL_ROAD_M, ChapterResult, Check, explain, short_record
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
    return {s: scheme_design(s, "full").design for s in SCHEMES}


def run_chapter7(seeds=(0, 1), length_m=FULL_ROAD_M, *, steady_ay=STEADY_AY, step_ay=STEP_AY,
                 longitudinal_schemes=SCHEMES, bump_duration_s=FULL_BUMP_S,
                 runner: Runner | None = None, designs=None):
    """Every chapter-7 road and manoeuvre case, run by ``runner`` (serial when None): steady
    cornering and step steer at ``steady_ay`` / ``step_ay`` for the attitude schemes, acceleration
    and braking and brake-in-turn for ``longitudinal_schemes``. ``designs``: as
    :func:`chapter7_designs` (computed when None)."""
    runner = runner or Runner()
    designs = designs or chapter7_designs()
    roads = [("road", road, seed, s) for road in ("A", "C") for seed in seeds for s in SCHEMES]
    roads += [("road", "bump-left", 0, s) for s in SCHEMES]
    moves = [("steady-cornering", ay, s) for ay in steady_ay for s in ATTITUDE_SCHEMES]
    moves += [("step-steer", ay, s) for ay in step_ay for s in ATTITUDE_SCHEMES]
    moves += [(m, 0.0, s) for m in ("accel-brake", "brake-in-turn") for s in longitudinal_schemes]
    cases = [(road, seed, s, length_m, bump_duration_s, designs[s]) for _, road, seed, s in roads]
    cases += [(m, ay, s, designs[s]) for m, ay, s in moves]
    runner.log(f"{len(cases)} runs on {runner.where()}")
    road_runs = runner.map(road_case, cases[:len(roads)], desc="chapter 7 roads")
    move_runs = runner.map(manoeuvre_case, cases[len(roads):], desc="chapter 7 manoeuvres")
    runs = {"roads": {r: {s: [] for s in SCHEMES} for r in ("A", "C", "bump-left")},
            "manoeuvres": {}}
    for (_, road, _, s), run in zip(roads, road_runs, strict=True):
        runs["roads"][road][s].append(run)
    for (m, ay, s), run in zip(moves, move_runs, strict=True):
        runs["manoeuvres"].setdefault(m, {}).setdefault(s, {})[ay] = run
    return runs


def summarise(runs, schemes=SCHEMES):
    """The runs' figures: per road and seed each of ``schemes``' rms, power, limits and
    improvement over passive; per manoeuvre, scheme and a_y the angles, power and limits."""
    roads = {}
    for road, by_scheme in runs["roads"].items():
        rows = []
        for k, p in enumerate(by_scheme["passive"]):
            row = {"seed": p.config.road.seed}
            for s in schemes:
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


def reduction_pct(passive, active):
    """How much smaller (%) ``active``'s magnitude is than ``passive``'s."""
    return improvement_pct(abs(passive), abs(active))


def _at_limits(metrics, reference_range_deg, margin_deg=0.5):
    """Whether a link came within ``margin_deg`` of the inner loop's reference range (the reach
    bound: the links can lift or lower the body no further)."""
    lo, hi = reference_range_deg
    return any(a <= lo + margin_deg or b >= hi - margin_deg for a, b in metrics["link_angle_range_deg"])


def checks(summary, *, length_m=FULL_ROAD_M) -> list:
    """:class:`Check` per thesis target. ``length_m``: the ISO roads of ``summary``; a miss of a
    road figure on a road shorter than the full one is not judged (the manoeuvres have their own
    fixed records; the limits are judged on any record); a full-record miss takes its recorded
    reason."""
    res = []
    short = short_record(length_m, FULL_ROAD_M, "m")
    T = thesis.CHAPTER7_TARGETS
    tgt = thesis.CHAPTER7_FE_PID_ROAD_A_IMPROVEMENT_PCT
    reach = load_inner_loop("full_car").reference_range_deg()
    for row in summary["roads"]["A"]:
        v = row["fe-pid-savgs"]["improvement_pct"]["heave"]
        fe = row["fe-savgs"]["improvement_pct"]["heave"]
        res.append(Check(f"road A seed {row['seed']}: FE-PID-SAVGS heave rms improvement >= {tgt} % "
                         "and within 10 points of FE-SAVGS", f"FE-PID {v:.1f}%, FE {fe:.1f}%",
                         v >= tgt and abs(v - fe) <= 10.0, short))
    for kind, key, target, above, what in (
            ("steady-cornering", "roll_angle_steady_deg", "steady_cornering_roll_reduction_pct",
             "at_10", "roll"),
            ("step-steer", "roll_angle_peak_deg", "step_steer_peak_roll_reduction_pct", "up_to_10",
             "peak roll")):
        by = summary["manoeuvres"].get(kind, {})
        for ay, p in by.get("passive", {}).items():
            r = {s: reduction_pct(p[key], by[s][ay][key]) for s in ("pid-savgs", "fe-pid-savgs")}
            need = T[target]["up_to_5" if float(ay) <= 5.0 else above]
            sat = [s for s in ("pid-savgs", "fe-pid-savgs") if _at_limits(by[s][ay], reach)]
            why = f" (links at their limits: {', '.join(sat)})" if sat else ""
            res.append(Check(f"{kind.replace('-', ' ')} a_y {ay} m/s^2: {what} reduced >= {need:g} % "
                             "(FE-PID)", f"FE-PID {r['fe-pid-savgs']:.0f}%, PID {r['pid-savgs']:.0f}%"
                             + why, r["fe-pid-savgs"] >= need))
    ab = summary["manoeuvres"].get("accel-brake", {})
    if ab:
        p = ab["passive"]["0.0"]
        for s in [s for s in ("pid-savgs", "fe-pid-savgs") if s in ab]:
            a = ab[s]["0.0"]
            red = reduction_pct(p["pitch_angle_peak_braking_deg"], a["pitch_angle_peak_braking_deg"])
            res.append(Check(f"accel-brake: {s} braking pitch corrected by >= "
                             f"{T['braking_pitch_correction_pct']:g} %",
                             f"{red:.0f}% ({a['pitch_angle_peak_braking_deg']:+.2f} vs passive "
                             f"{p['pitch_angle_peak_braking_deg']:+.2f} deg)",
                             red >= T["braking_pitch_correction_pct"]))
            flat = abs(a["pitch_angle_peak_deg"]) <= 0.5 * abs(p["pitch_angle_peak_deg"])
            res.append(Check(f"accel-brake: {s} pitch kept flat while accelerating (<= half of passive)",
                             f"{a['pitch_angle_peak_deg']:+.2f} vs passive "
                             f"{p['pitch_angle_peak_deg']:+.2f} deg", flat))
    for row in summary["roads"]["C"]:
        w = float(np.mean(row["fe-pid-savgs"]["power_mean_W"]))
        cap = T["road_c_mean_power_per_actuator_W"]
        res.append(Check(f"road C seed {row['seed']}: FE-PID-SAVGS mean power per actuator <= {cap:g} W",
                         f"{w:.0f} W", w <= cap, short))
    broken = [f"{road}/{s}" for road, rows in summary["roads"].items() for r in rows
              for s in SCHEMES[1:] if r[s]["limits_violated"]]
    broken += [f"{kind}/{s}/{ay}" for kind, by_s in summary["manoeuvres"].items()
               for s, by_ay in by_s.items() for ay, m in by_ay.items() if m["limits_violated"]]
    res.append(Check("no actuator limit broken", "none" if not broken else ", ".join(broken), not broken))
    return explain("chapter7", res)


def study_chapter7(*, seeds=(0, 1), length_m=FULL_ROAD_M, steady_ay=STEADY_AY, step_ay=STEP_AY,
                   longitudinal_schemes=SCHEMES, bump_duration_s=FULL_BUMP_S,
                   runner: Runner | None = None, robustness=True, designs=None) -> ChapterResult:
    """Chapter 7: every road and manoeuvre case (:func:`run_chapter7`), the robustness rows of
    PID- and FE-PID-SAVGS (unless ``robustness`` is False) and the targets. ``designs``: as
    :func:`chapter7_designs` (computed when None). ``data``: ``designs``, ``robustness`` (the
    :func:`savgs_drake.studies.robustness.robustness_section` or None), ``seeds``, ``length_m``,
    ``longitudinal_schemes``."""
    runner = runner or Runner()
    runner.log("designs: FE-SAVGS (FECL) and the attitude PID")
    designs = designs or chapter7_designs()
    runs = run_chapter7(seeds, length_m, steady_ay=steady_ay, step_ay=step_ay,
                        longitudinal_schemes=longitudinal_schemes, bump_duration_s=bump_duration_s,
                        runner=runner, designs=designs)
    summary = summarise(runs)
    res = checks(summary, length_m=length_m)
    rob = None
    if robustness:
        rob = robustness_section(("pid-savgs", "fe-pid-savgs"), designs, seeds=seeds, length_m=length_m,
                                 runner=runner)
        res += explain("chapter7", rob["checks"])
    data = {"designs": designs, "robustness": rob, "seeds": tuple(seeds), "length_m": length_m,
            "longitudinal_schemes": tuple(longitudinal_schemes)}
    return ChapterResult("chapter7", runs, summary, res, data)
