"""The robustness section of the chapter 5-7 reports
(:func:`savgs_drake.studies.robustness.robustness_section`'s rows, formatted)."""

import math

from savgs_drake.reporting.markdown import table
from savgs_drake.studies.robustness import OSCILLATORY_HZ


def _tau(t):
    if not math.isfinite(t):
        return "inf"
    return f"{t:.3g}" if t > 0 else f"grows {-t:.3g}"


def robustness_markdown(section, out_dir=None) -> list:
    """The report section of a :func:`savgs_drake.studies.robustness.robustness_section` (its
    ``rows``, ``road``, ``seed``, ``length_m``, ``mu``): the table, the reading of the poles and
    the mu analysis (its figure ``fig_mu.png`` drawn into ``out_dir``); no lines for None (the
    table skipped)."""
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
    return lines + ["", *mu_lines(section.get("mu") or {}, out_dir)]


def mu_lines(mu: dict, out_dir, *, payload="payload 0..+20 % (mass, pitch and roll inertia)",
             model="its synthesis model (the FECL)") -> list:
    """The mu section of a report: the table of ``mu`` (scheme -> :func:`savgs_drake.studies.
    robust.mu_case`'s result) and, with ``out_dir``, its figure ``fig_mu.png``."""
    if not mu:
        return []
    from savgs_drake.reporting.figures import mu_figure, pyplot

    lines = ["## Structured singular value", "",
             f"The closed loop of each design on {model} with {payload}, the dampers x0.8..1.2 and "
             "the tyres x0.9..1.1 as real blocks and each actuator's lag and delay as a complex one "
             "(`uncertainty.yaml`; `savgs-drake robust`). mu_RS < 1: stable over all of it; "
             "mu_RP < 1: the design's own weighted norm below its gamma over all of it.", "",
             *mu_table(mu)]
    if out_dir is not None:
        mu_figure(pyplot(), {s: m["curves"] for s, m in mu.items()}, out_dir / "fig_mu.png",
                  "mu against frequency")
        lines += ["", "![mu against frequency](fig_mu.png)"]
    return lines + [""]


def mu_table(mu: dict) -> list:
    """A table of the mu analyses (``scheme -> {"json": RobustResult.as_json()}``)."""
    rows = []
    for s, m in mu.items():
        j = m["json"]
        rows.append((s, f"{j['mu_rs_peak']:.3f} @ {j['mu_rs_peak_frequency_hz']:.3g} Hz",
                     f"{j['mu_rs_lower_peak']:.3f}", f"{j['mu_rs_complex_peak']:.3f}",
                     f"{j['mu_rp_peak']:.3f} @ {j['mu_rp_peak_frequency_hz']:.3g} Hz",
                     f"{j['nominal_performance']:.3f}",
                     f"{j['worst_case_payload_kg']:.0f} kg"
                     + ("" if j["worst_case_payload_stable"] else " (unstable)"),
                     "yes" if j["robustly_stable"] else "NO"))
    return table(("scheme", "mu_RS (mixed)", "lower", "all complex", "mu_RP (mixed)",
                  "nominal ||.||/gamma", "worst payload", "robustly stable"), rows)

