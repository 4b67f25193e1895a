"""The worst case over payload: each robust-design scheme against the same varied passive car.

The designs stay the nominal car's (as :mod:`savgs_drake.studies.robustness`); the simulated car
carries each payload of :data:`PAYLOADS_KG` at its sprung centre of mass (springs set for the
nominal car) with every damper scale of :data:`DAMPERS`, on ISO road A. Per scheme: the heave,
pitch and roll rms improvement over the passive car with the same payload and dampers, at the
nominal car and at its worst point per axis, and where that point sits; beside it, the scheme's
mu analysis over the payload range 0 .. max(:data:`PAYLOADS_KG`)
(:func:`savgs_drake.studies.robust.robust_analysis`).
"""

from savgs_drake.studies.parallel import Runner
from savgs_drake.studies.robust import MU_FREQUENCIES, mu_case
from savgs_drake.studies.robustness import variation_rows

PAYLOADS_KG = (0.0, 75.0, 150.0, 225.0, 300.0)
DAMPERS = (0.8, 1.0, 1.2)
SCHEMES = ("fe-savgs", "fe-pid-savgs", "fe-mu-savgs", "fe-mu-pid-savgs")
AXES = ("heave", "pitch", "roll")


def worst_case_rows(schemes, designs, *, payloads=PAYLOADS_KG, dampers=DAMPERS, road="A", seed=0,
                    length_m=300.0, runner: Runner | None = None) -> list:
    """Every scheme and the passive car at every payload x damper point on ``road``: one row per
    scheme and point with ``improvement_pct`` (heave, pitch, roll) over the same passive car."""
    points = [(float(p), float(d)) for p in payloads for d in dampers]
    return variation_rows(schemes, designs, points, road=road, seed=seed, length_m=length_m,
                          runner=runner, poles=False, desc="worst case")


def worst_case_summary(rows) -> dict:
    """scheme -> {"nominal": improvement at payload 0, damper 1 (or the first point),
    "worst": per axis {improvement_pct, payload_kg, damper_scale}, "limits_violated": count}."""
    out = {}
    for s in dict.fromkeys(r["scheme"] for r in rows):
        mine = [r for r in rows if r["scheme"] == s]
        nominal = next((r for r in mine if r["payload_kg"] == 0.0 and r["damper_scale"] == 1.0),
                       mine[0])
        worst = {}
        for axis in AXES:
            w = min(mine, key=lambda r, a=axis: r["improvement_pct"][a])
            worst[axis] = {"improvement_pct": w["improvement_pct"][axis],
                           "payload_kg": w["payload_kg"], "damper_scale": w["damper_scale"]}
        out[s] = {"nominal": dict(nominal["improvement_pct"]), "worst": worst,
                  "limits_violated": sum(bool(r["limits_violated"]) for r in mine),
                  "points": len(mine)}
    return out


def study_robustness(*, seeds=(0,), length_m=300.0, runner: Runner | None = None,
                     schemes=SCHEMES, payloads=PAYLOADS_KG, dampers=DAMPERS,
                     mu_frequencies: int = MU_FREQUENCIES):
    """``reproduce robustness``: per scheme, the mu analysis at ``uncertainty.yaml``'s box and
    over the study's (payload min .. max(``payloads``) x dampers min .. max(``dampers``), each
    ``uncertainty.yaml``'s where the study has one value), and the worst case
    on road A (the first seed, ``length_m``) over ``payloads`` x ``dampers``
    (:func:`worst_case_rows`); the targets as :class:`Check` s. A
    :class:`~savgs_drake.studies.results.ChapterResult` named ``robustness``."""
    from savgs_drake.studies.designs import scheme_design
    from savgs_drake.studies.results import ChapterResult, explain

    runner = runner or Runner()
    runner.log(f"designs: {', '.join(schemes)}")
    designs = {s: scheme_design(s, "full").design for s in schemes}
    box = tuple((float(min(v)), float(max(v))) if min(v) < max(v) else None
                for v in (payloads, dampers))
    runner.log(f"mu: {len(schemes)} scheme(s), the default box and the study's")
    cases = [(s, "full", None, None, mu_frequencies) for s in schemes] + [
        (s, "full", *box, mu_frequencies) for s in schemes]
    mus = runner.map(mu_case, cases, desc="mu")
    mu = {"default": {m["scheme"]: m for m in mus[:len(schemes)]},
          "wide": {m["scheme"]: m for m in mus[len(schemes):]}}
    runner.log(f"worst case: {len(schemes)} scheme(s) and passive at {len(payloads) * len(dampers)} points")
    rows = worst_case_rows(schemes, designs, payloads=payloads, dampers=dampers, seed=seeds[0],
                           length_m=length_m, runner=runner)
    summary = worst_case_summary(rows)
    return ChapterResult("robustness", {}, summary, explain("robustness", robustness_checks(summary, mu)),
                         {"rows": rows, "mu": mu, "seed": seeds[0], "length_m": length_m,
                          "payloads_kg": tuple(payloads), "dampers": tuple(dampers),
                          "designs": {s: _design_json(d) for s, d in designs.items()}})


def _design_json(design) -> dict:
    fe = getattr(design, "fe", design)
    out = {"gamma": fe.hinf.gamma, "controller_order": fe.hinf.K.nstates,
           "closed_loop_norm": fe.hinf.closed_loop.norm}
    if getattr(fe, "mu", None) is not None:
        out["mu_synthesis"] = fe.mu.as_json()
    return out


MU_PAIRS = {"fe-mu-savgs": "fe-savgs", "fe-mu-pid-savgs": "fe-pid-savgs"}
"""Each mu design and the H-infinity design it starts from."""


def robustness_checks(summary, mu) -> list:
    """Per scheme: robustly stable over the wide box (mixed mu_RS < 1); better than the same
    passive car in heave at every point, within the limits; per mu design: its mixed mu_RP over
    the default box below its H-infinity design's."""
    from savgs_drake.studies.results import Check

    out = []
    for s, row in summary.items():
        j = mu["wide"][s]["json"]
        (p0, p1), (c0, c1) = j["payload_range_kg"], j["damper_range"]
        out.append(Check(f"{s}: robustly stable over payload {p0:g}..{p1:g} kg, dampers "
                         f"x{c0:g}..{c1:g}, tyres and actuators (mu_RS < 1)",
                         f"mu_RS peak {j['mu_rs_peak']:.3f} at {j['mu_rs_peak_frequency_hz']:.3g} Hz "
                         f"(lower bound {j['mu_rs_lower_peak']:.3f})", j["robustly_stable"]))
        w = row["worst"]["heave"]
        out.append(Check(f"{s}: beats the passive car with the same payload and dampers in rms heave "
                         "at every point, within the limits",
                         f"least heave improvement {w['improvement_pct']:+.1f} % (payload "
                         f"{w['payload_kg']:g} kg, damper x{w['damper_scale']:g}); limits broken at "
                         f"{row['limits_violated']} of {row['points']} points",
                         w["improvement_pct"] > 0.0 and not row["limits_violated"]))
    for m, h in MU_PAIRS.items():
        if m in mu["default"] and h in mu["default"]:
            a, b = mu["default"][m]["json"]["mu_rp_peak"], mu["default"][h]["json"]["mu_rp_peak"]
            out.append(Check(f"{m}: mixed mu_RP below {h}'s (the design it starts from)",
                             f"{a:.3f} against {b:.3f}", a < b))
    return out
