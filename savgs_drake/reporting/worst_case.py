"""The ``reproduce robustness`` report (:func:`savgs_drake.studies.worst_case.study_robustness`'s
result): ``report.md`` and ``report.html`` (the mu analysis per scheme at the default and the wide
box, the worst case over payload on road A, the targets), ``metrics.json`` and the figures (mu
against frequency; the improvement against payload)."""

from savgs_drake.atomic import atomic_savefig
from savgs_drake.reporting.figures import mu_figure
from savgs_drake.reporting.figures import pyplot as _plt
from savgs_drake.reporting.html import report_dir, write_report
from savgs_drake.reporting.markdown import checks_list, table
from savgs_drake.reporting.robustness import mu_table
from savgs_drake.studies.results import ChapterResult
from savgs_drake.studies.worst_case import AXES


def _improvement_figure(plt, rows, path, title):
    schemes = list(dict.fromkeys(r["scheme"] for r in rows))
    fig, axes = plt.subplots(len(AXES), 1, figsize=(7, 2.4 * len(AXES)), sharex=True)
    for ax, axis in zip(axes, AXES, strict=True):
        for s in schemes:
            mine = [r for r in rows if r["scheme"] == s]
            for scale, style in ((1.0, "-o"), (0.8, ":"), (1.2, "--")):
                pts = sorted((r["payload_kg"], r["improvement_pct"][axis]) for r in mine
                             if r["damper_scale"] == scale)
                if pts:
                    ax.plot(*zip(*pts, strict=True), style, ms=3, lw=1.0,
                            label=f"{s} x{scale:g}" if axis == AXES[0] else None)
        ax.set_ylabel(f"{axis} improvement (%)", fontsize=8)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    axes[-1].set_xlabel("payload (kg)")
    fig.suptitle(title)
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=100)


def write_robustness(out_dir, result: ChapterResult) -> dict:
    """Write ``result``'s report.md, report.html, metrics.json and figures into ``out_dir``;
    returns what metrics.json holds."""
    plt, out = _plt(), report_dir(out_dir)
    d, summary = result.data, result.summary
    wide = next(iter(d["mu"]["wide"].values()))["json"]
    (p0, p1), (c0, c1) = wide["payload_range_kg"], wide["damper_range"]
    mu_figure(plt, {s: m["curves"] for s, m in d["mu"]["default"].items()}, out / "mu_default_box.png",
              "mu against frequency: payload 0..+20 % of the sprung mass, dampers x0.8..1.2")
    mu_figure(plt, {s: m["curves"] for s, m in d["mu"]["wide"].items()}, out / "mu_wide_box.png",
              f"mu against frequency: payload {p0:g}..{p1:g} kg, dampers x{c0:g}..{c1:g}")
    _improvement_figure(plt, d["rows"], out / "improvement_against_payload.png",
                        f"improvement over the same passive car, road A seed {d['seed']}, "
                        f"{d['length_m']:g} m")
    worst = []
    for s, row in summary.items():
        cells = [s] + [f"{row['nominal'][a]:+.1f} %" for a in AXES]
        for a in AXES:
            w = row["worst"][a]
            cells.append(f"{w['improvement_pct']:+.1f} % ({w['payload_kg']:g} kg, x{w['damper_scale']:g})")
        cells.append(f"{row['limits_violated']}/{row['points']}")
        worst.append(cells)
    lines = ["# Robust by design: mu analysis and the worst case over payload", "",
             "The designs are the nominal car's. mu: the structured singular value of each design's "
             "closed loop on its synthesis model (the FECL) with payload (mass, pitch and roll "
             "inertia), each corner's damper and each axle's tyre stiffness as real blocks and each "
             "actuator's lag and delay as a complex one (`uncertainty.yaml`); RS: robust "
             "stability, RP: robust performance at the design's own weights and gamma. Every "
             "number below is from this run.", "",
             "## mu at the default box (payload 0..+20 %, dampers x0.8..1.2)", "",
             *mu_table(d["mu"]["default"]), "", "![mu](mu_default_box.png)", "",
             f"## mu over payload {p0:g}..{p1:g} kg, dampers x{c0:g}..{c1:g}", "",
             *mu_table(d["mu"]["wide"]), "", "![mu](mu_wide_box.png)", "",
             f"## The worst case on road A (seed {d['seed']}, {d['length_m']:g} m, 100 km/h)", "",
             f"Payloads {list(d['payloads_kg'])} kg x dampers {list(d['dampers'])}; improvement "
             "of rms heave, pitch and roll acceleration over the passive car with the same payload "
             "and dampers.", "",
             *table(("scheme", "nominal heave", "pitch", "roll", "worst heave (where)", "worst pitch",
                     "worst roll", "limits broken"), worst), "",
             "![improvement](improvement_against_payload.png)", "",
             "## Targets", "", *checks_list(result.checks), ""]
    data = {"mu": {box: {s: m["json"] for s, m in by.items()} for box, by in d["mu"].items()},
            "worst_case": summary, "rows": d["rows"], "designs": d["designs"]}
    return write_report(out, "Robust by design", "\n".join(lines), data, result.checks)
