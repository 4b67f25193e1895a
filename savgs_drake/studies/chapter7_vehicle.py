"""``savgs-drake reproduce chapter7 --car vehicle``: chapter 7 on the vehicle, beside today's car.

The vehicle (:mod:`savgs_drake.systems.vehicle_plant`: 6-DOF body, Magic Formula tyres, virtual
driver) runs every chapter-7 case for passive, F-, FE-, PID- and FE-PID-SAVGS: ISO roads A and C
straight at 100 km/h (seeds), steady cornering and step steer at ``STEADY_AY`` / ``STEP_AY``,
acceleration and braking, brake-in-turn (the thesis's, from 7 m/s^2) and ISO 3888-2's lane
change, at 50 km/h and at each scheme's highest speed passed. The full car runs the same
manoeuvres beside it (its roads are chapter 7's own report). The thesis's targets are judged on
the vehicle with :func:`savgs_drake.studies.chapter7.checks`; a run in which the vehicle spun
(:data:`savgs_drake.studies.vehicle.SPUN_SIDESLIP_DEG`) is taken out of them and reported as a
miss of its own, with its sideslip. The designs are the FCL's, as on the full car.
"""

from savgs_drake.studies import chapter7
from savgs_drake.studies.designs import scheme_design
from savgs_drake.studies.full_car import manoeuvre_case
from savgs_drake.studies.parallel import Runner
from savgs_drake.studies.results import FULL_ROAD_M, ChapterResult, Check, explain
from savgs_drake.studies.vehicle import (
    lane_change_limit_kmh,
    size_step_steer,
    vehicle_manoeuvre_case,
    vehicle_road_case,
)

SCHEMES = ("passive", "f-savgs", "fe-savgs", "pid-savgs", "fe-pid-savgs")
STEADY_AY = (2.0, 5.0, 7.0)
STEP_AY = (2.0, 5.0, 7.0)
HANDLING = ("lateral_acceleration_steady_m_per_s2", "yaw_rate_peak_rad_per_s",
            "understeer_gradient_deg_per_g", "yaw_rate_response_time_s",
            "lateral_acceleration_peak_m_per_s2", "radius_driven_m", "lane_excursion_m",
            "gates_passed", "spun")
"""The vehicle's handling figures the summary keeps, beside the angles, power and limits."""


def step_steer_size_case(lateral_acceleration_m_per_s2) -> dict:
    """:func:`size_step_steer` for one target (for dask workers): its result, or ``error``, the
    reason it could not be found (the linear model's angle is used then)."""
    try:
        return size_step_steer(lateral_acceleration_m_per_s2)
    except ValueError as e:
        return {"road_wheel_rad": None, "error": str(e)}


def _moves(steady_ay, step_ay):
    moves = [("steady-cornering", ay) for ay in steady_ay] + [("step-steer", ay) for ay in step_ay]
    return moves + [("accel-brake", 0.0), ("brake-in-turn", 0.0), ("lane-change", 0.0)]


def run_chapter7_vehicle(seeds=(0, 1), length_m=FULL_ROAD_M, *, steady_ay=STEADY_AY,
                         step_ay=STEP_AY, schemes=SCHEMES, runner: Runner | None = None,
                         designs=None, beside=True, lane_change_limits=True):
    """The vehicle's runs (``runs["roads"]``, ``runs["manoeuvres"]``: kind -> scheme -> a_y, 0.0
    for the manoeuvres that set none; the step steers at the road-wheel angle that gives the
    passive vehicle each target, ``runs["step_steer_sizes"]``) and, ``beside``, the full car's
    manoeuvres (``runs["full_car"]``, the same layout, no lane change; its step steer is the
    linear model's, its a_y being an input); ``lane_change_limits``: each scheme's highest lane
    change speed passed (``runs["lane_change_limits"]``, :func:`lane_change_limit_kmh`)."""
    runner = runner or Runner()
    designs = designs or {s: scheme_design(s, "full").design for s in schemes}
    roads = [(road, seed, s) for road in ("A", "C") for seed in seeds for s in schemes]
    moves = [(m, ay, s) for m, ay in _moves(steady_ay, step_ay) for s in schemes]
    full = [(m, ay, s) for m, ay, s in moves if m != "lane-change"] if beside else []
    runner.log(f"step steer sized on the passive vehicle at {list(step_ay)} m/s^2; then "
               f"{len(roads) + len(moves)} vehicle runs and {len(full)} full-car runs on "
               f"{runner.where()}")
    sizes = dict(zip(step_ay, runner.map(step_steer_size_case, [(ay,) for ay in step_ay],
                                         desc="step steer sizing"), strict=True))
    road_runs = runner.map(vehicle_road_case, [(r, seed, s, length_m, designs[s])
                                               for r, seed, s in roads], desc="vehicle roads")
    move_runs = runner.map(vehicle_manoeuvre_case, [
        (m, ay, s, designs[s], sizes[ay]["road_wheel_rad"] if m == "step-steer" else None)
        for m, ay, s in moves], desc="vehicle manoeuvres")
    full_runs = runner.map(manoeuvre_case, [(m, ay, s, designs[s]) for m, ay, s in full],
                           desc="full-car manoeuvres") if full else []
    limits = runner.map(lane_change_limit_kmh, [(s, designs[s]) for s in schemes],
                        desc="lane change limits") if lane_change_limits else []
    runs = {"roads": {r: {s: [] for s in schemes} for r in ("A", "C")}, "manoeuvres": {},
            "full_car": {}, "step_steer_sizes": {str(ay): v for ay, v in sizes.items()},
            "lane_change_limits": {r["scheme"]: r for r in limits}}
    for (road, _, s), run in zip(roads, road_runs, strict=True):
        runs["roads"][road][s].append(run)
    for key, cases, results in (("manoeuvres", moves, move_runs), ("full_car", full, full_runs)):
        for (m, ay, s), run in zip(cases, results, strict=True):
            runs[key].setdefault(m, {}).setdefault(s, {})[ay] = run
    return runs


def _figures(by_kind):
    """kind -> scheme -> str(a_y) -> the figures the report reads."""
    return {kind: {s: {str(ay): {k: v for k, v in r.metrics.items()
                                 if k.endswith("_deg") or k in HANDLING
                                 or k in ("power_mean_W", "limits_violated")}
                       for ay, r in by_ay.items()} for s, by_ay in by_s.items()}
            for kind, by_s in by_kind.items()}


def summarise(runs) -> dict:
    """Chapter 7's summary of the vehicle's runs (:func:`savgs_drake.studies.chapter7.summarise`'s
    layout, the handling figures added) and the full car's manoeuvres beside it."""
    summary = chapter7.summarise({"roads": runs["roads"], "manoeuvres": {}},
                                 schemes=tuple(next(iter(runs["roads"].values()))))
    summary["manoeuvres"] = _figures(runs["manoeuvres"])
    summary["full_car"] = _figures(runs["full_car"])
    summary["step_steer_sizes"] = runs["step_steer_sizes"]
    summary["lane_change_limits"] = runs["lane_change_limits"]
    return summary


def checks(summary, *, length_m=FULL_ROAD_M) -> list:
    """The thesis's chapter-7 targets on the vehicle's runs in which it did not spin; each spin a
    miss with its sideslip; the lane change's lanes per scheme."""
    res, kept = [], {}
    for kind, by_s in summary["manoeuvres"].items():
        for s, by_ay in by_s.items():
            if kind != "lane-change":
                kept.setdefault(kind, {}).setdefault(s, {})
            for ay, m in by_ay.items():
                if m.get("spun"):
                    res.append(Check(f"vehicle {kind} a_y {ay} m/s^2, {s}: the car holds its "
                                     "manoeuvre (|sideslip| <= the spin limit)",
                                     f"spun: sideslip peak {m['sideslip_peak_deg']:+.0f} deg", False))
                elif kind != "lane-change":
                    kept.setdefault(kind, {}).setdefault(s, {})[ay] = m
    # A reduction compares schemes at one a_y: the targets read the a_y every scheme held.
    for kind, by_s in list(kept.items()):
        held = set.intersection(*(set(d) for d in by_s.values()))
        kept[kind] = {s: {ay: m for ay, m in d.items() if ay in held} for s, d in by_s.items()}
        if not held:
            del kept[kind]
    judged = dict(summary, manoeuvres=kept)
    # The full car's recorded reasons are the full car's: the vehicle's misses take their own.
    res += [Check("vehicle: " + c.name, c.measured, c.met,
                  c.reason if c.reason and c.reason.startswith("short record") else None)
            for c in chapter7.checks(judged, length_m=length_m)]
    for ay, size in summary.get("step_steer_sizes", {}).items():
        if size.get("error"):
            res.append(Check(f"vehicle step steer a_y {ay} m/s^2: the step found that gives it",
                             size["error"], False))
    for s, by_ay in summary["manoeuvres"].get("lane-change", {}).items():
        m = by_ay["0.0"]
        res.append(Check(f"vehicle lane change (ISO 3888-2), {s}: every lane passed",
                         f"worst excursion {m['lane_excursion_m'] * 1000:+.0f} mm", bool(m["gates_passed"])))
    return explain("chapter7-vehicle", res)


def study_chapter7_vehicle(*, seeds=(0, 1), length_m=FULL_ROAD_M, steady_ay=STEADY_AY,
                           step_ay=STEP_AY, schemes=SCHEMES, runner: Runner | None = None,
                           robustness=False, designs=None, beside=True,
                           lane_change_limits=True) -> ChapterResult:
    """Chapter 7 on the vehicle (:func:`run_chapter7_vehicle`), its summary and the targets.
    ``robustness`` must be False: the payload and damper rows are the full car's."""
    if robustness:
        raise ValueError("robustness = True does not apply to the vehicle's chapter 7: its payload "
                         "and damper rows are the full car's (reproduce chapter7)")
    runner = runner or Runner()
    runner.log("designs: the FCL's, as on the full car")
    designs = designs or {s: scheme_design(s, "full").design for s in schemes}
    runs = run_chapter7_vehicle(seeds, length_m, steady_ay=steady_ay, step_ay=step_ay,
                                schemes=schemes, runner=runner, designs=designs, beside=beside,
                                lane_change_limits=lane_change_limits)
    summary = summarise(runs)
    data = {"designs": designs, "seeds": tuple(seeds), "length_m": length_m,
            "schemes": tuple(schemes), "robustness": None}
    return ChapterResult("chapter7-vehicle", runs, summary, checks(summary, length_m=length_m), data)
