"""The robustness section of the chapter 5-7 reports
(:func:`savgs_drake.studies.robustness.robustness_section`'s rows, formatted)."""

import math

from savgs_drake.reporting.markdown import table
from savgs_drake.studies.robustness import OSCILLATORY_HZ


def _tau(t):
    if not math.isfinite(t):
        return "inf"
    return f"{t:.3g}" if t > 0 else f"grows {-t:.3g}"


def robustness_markdown(section) -> list:
    """The report section of a :func:`savgs_drake.studies.robustness.robustness_section` (its
    ``rows``, ``road``, ``seed``, ``length_m``): the table and the reading of the poles; no lines
    for None (the table skipped)."""
    if section is None:
        return []
    rows, road, seed, length_m = (section[k] for k in ("rows", "road", "seed", "length_m"))
    lines = ["## Robustness: payload and damper spread", "",
             f"Designs on the nominal car; the simulated car carries the payload at its sprung centre "
             f"of mass (springs set for the nominal car) and scaled dampers. Road {road}, seed {seed}, "
             f"{length_m:g} m at 100 km/h; improvement on the passive car with the same variation. "
             "Poles: the closed loop linearised at the varied car's trim with the road-equivalent "
             "damper (the calibrated c, road C's equivalent, scaled); slowest time constant "
             "tau = -h / ln|z| (s; 'grows' = an unstable mode's growth time), least damping ratio "
             "of the modes above "
             f"{OSCILLATORY_HZ:g} Hz; last column: stable with the digressive damper linearised at "
             "rest (its steepest slope, 2.4 x c).", ""]
    table_rows = []
    for r in rows:
        imp = " / ".join(f"{r['improvement_pct'][k]:+.1f}%" for k in ("heave", "pitch", "roll"))
        p = r["poles"]
        zeta = "-" if p["least_damping_ratio"] is None else f"{p['least_damping_ratio']:.3f}"
        table_rows.append((r["scheme"], f"{r['payload_kg']:.0f}", f"{r['damper_scale']:g}", imp,
                           "BROKEN" if r["limits_violated"] else "ok", "yes" if p["stable"] else "NO",
                           f"{p['max_abs_eigenvalue']:.7f}", _tau(p["slowest_time_constant_s"]), zeta,
                           "yes" if r["poles_at_rest"]["stable"] else "NO"))
    lines += table(("scheme", "payload (kg)", "damper x", "heave / pitch / roll improvement", "limits",
                    "stable", "max abs z", "slowest tau (s)", "least zeta", "stable at rest"), table_rows)
    lines += ["", "Reading the poles (how far they move from the nominal car over the box):", ""]
    for s in dict.fromkeys(r["scheme"] for r in rows):
        mine = [r["poles"] for r in rows if r["scheme"] == s]
        nom = mine[0]  # BOX starts with the nominal car
        zetas = [p["least_damping_ratio"] for p in mine if p["least_damping_ratio"] is not None]
        state = "stable" if nom["stable"] else "unstable (a slow drift; the reference limits bound it)"
        lines.append(f"- {s}: nominal {state}, slowest tau {_tau(nom['slowest_time_constant_s'])} s; "
                     f"over the box max |z| {min(p['max_abs_eigenvalue'] for p in mine):.7f} .. "
                     f"{max(p['max_abs_eigenvalue'] for p in mine):.7f}, least zeta "
                     + (f"{min(zetas):.3f} .. {max(zetas):.3f}" if zetas else "-")
                     + f"; stable at {sum(p['stable'] for p in mine)} of {len(mine)} points "
                     f"({sum(r['poles_at_rest']['stable'] for r in rows if r['scheme'] == s)} "
                     "with the damper at rest).")
    return lines + [""]
