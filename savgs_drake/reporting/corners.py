"""The corner report: equivalent properties, trim and linearisation of both corners beside the thesis.

Every number comes from a fresh run of the Drake model; thesis values are shown only beside them.
Plots are drawn with the caller's matplotlib backend (the CLI selects Agg); frequencies are
reported in Hz and magnitudes in dB (reporting edge), everything else SI.
"""

import json
import math
from pathlib import Path

import control
import numpy as np

from savgs_drake import thesis
from savgs_drake.analysis.kinematics import CornerKinematics, equivalent_properties
from savgs_drake.analysis.trim import trim
from savgs_drake.atomic import atomic_savefig, atomic_write_text
from savgs_drake.linear import lti, qecl
from savgs_drake.linear.corner import linearise
from savgs_drake.params import load_corner
from savgs_drake.reporting.figures import pyplot as _plt
from savgs_drake.systems.corner_plant import make_corner_plant

CORNERS = ("front", "rear")


def corner_summary(corner: str, angle_deg: float = 90.0) -> dict:
    """All numbers of one corner at ``angle_deg``: equivalent properties, trim, modes."""
    params = load_corner(corner)
    _, handles = make_corner_plant(params)
    eq = equivalent_properties(handles, angle_deg)
    tr = trim(params, angle_deg)
    lin = linearise(params, angle_deg)
    A, *_ = qecl.qecl(params.sprung_mass_kg, params.unsprung_mass_kg, eq.k_eq_N_per_m,
                      eq.c_eq_Ns_per_m, params.tyre.stiffness_N_per_m, params.tyre.damping_Ns_per_m)
    ref = thesis.EQUIVALENT_PROPERTIES[corner]
    return {
        "corner": corner,
        "angle_deg": angle_deg,
        "equivalent": eq.as_json(),
        "thesis_equivalent": ref,
        "spring_free_length_m": handles.spring_free_length_m,
        "damper_effective_Ns_per_m": params.damper.linear_Ns_per_m,
        "damper_thesis_Ns_per_m": thesis.TABLE_3_5_DAMPER_NS_PER_M[corner],
        "c_eq_with_thesis_damper_Ns_per_m":
            thesis.TABLE_3_5_DAMPER_NS_PER_M[corner] * eq.installation_ratio**2,
        "trim": tr.as_json(),
        "linearisation": lin.as_json(),
        "two_mass_modes": lti.modes(A, drop_zero=True),
        "thesis_qcl_modes": thesis.QCL_MODES if corner == "rear" else None,
        "_lin": lin,
        "_eq": eq,
        "_handles": handles,
    }


def _pct(ours, ref):
    return 100.0 * (ours / ref - 1.0)


def summary_table(summaries) -> str:
    """Markdown tables of the summaries (what the CLI prints and report.md holds)."""
    lines = ["| corner | quantity | ours | thesis | diff % |", "|---|---|---|---|---|"]
    for s in summaries:
        eq, ref = s["equivalent"], s["thesis_equivalent"]
        rows = [
            ("alpha at 90 deg (mm/rad)", eq["alpha_m_per_rad"] * 1e3, ref["alpha_m_per_rad"] * 1e3),
            ("k_eq (N/m)", eq["k_eq_N_per_m"], ref["k_eq_N_per_m"]),
            ("c_eq (Ns/m)", eq["c_eq_Ns_per_m"], ref["c_eq_Ns_per_m"]),
            ("c_eq with Table 3.5 damper (Ns/m)", s["c_eq_with_thesis_damper_Ns_per_m"],
             ref["c_eq_Ns_per_m"]),
        ]
        for name, ours, th in rows:
            lines.append(f"| {s['corner']} | {name} | {ours:.1f} | {th:.1f} | {_pct(ours, th):+.1f} |")
        lines.append(f"| {s['corner']} | installation ratio R_SD | "
                     f"{eq['installation_ratio']:.4f} | - | - |")
        tr = s["trim"]
        torque, tyre = tr["link_torque_Nm"][s["corner"]], tr["tyre_force_N"][s["corner"]]
        lines.append(f"| {s['corner']} | link holding torque (N m) | {torque:.2f} | - | - |")
        lines.append(f"| {s['corner']} | tyre force / supported weight (N) | {tyre:.1f} / "
                     f"{tr['supported_weight_N']:.1f} | - | - |")
    lines += ["", "| corner | mode | Drake linearisation | 2-mass QECL (our k_eq, c_eq) | thesis QCL |",
              "|---|---|---|---|---|"]
    for s in summaries:
        ours = [m for m in s["linearisation"]["modes"] if m["frequency_hz"] > 0.1]
        two = s["two_mass_modes"]
        th = s["thesis_qcl_modes"] or [None] * len(ours)
        for k, m in enumerate(ours):
            t2 = two[k] if k < len(two) else None
            t3 = th[k] if k < len(th) else None

            def fmt(x):
                return "-" if x is None else f"{x['frequency_hz']:.2f} Hz / {x['damping_ratio']:.3f}"
            lines.append(f"| {s['corner']} | {k + 1} | {fmt(m)} | {fmt(t2)} | {fmt(t3)} |")
        slow = [m for m in s["linearisation"]["modes"] if m["frequency_hz"] <= 0.1]
        for m in slow:
            lines.append(f"| {s['corner']} | link drift | {m['frequency_hz'] * 1e3:.3f} mHz (real) | - | - |")
    return "\n".join(lines)


# --- plots -------------------------------------------------------------------------------------

def plot_geometry(handles, angles_deg=(0.0, 90.0, 160.0), ax=None):
    """The corner in the y-z plane at several link angles (design wishbone pose)."""
    plt = _plt()
    kin = CornerKinematics(handles)
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 5))
    for a in angles_deg:
        P = kin.points(kin.configuration(0.0, math.radians(a)))
        ax.plot(*np.array([P["G"], P["F"]]).T, lw=3, label=f"single link {a:.0f} deg")
        ax.plot(*np.array([P["E"], P["F"]]).T, "--", lw=1.5)
    P = kin.points(kin.configuration(0.0))
    for seg in (("A", "B"), ("C", "D"), ("B", "D"), ("B", "H"), ("D", "H"), ("H", "I")):
        ax.plot(*np.array([P[seg[0]], P[seg[1]]]).T, "k-", lw=2)
    for name, p in P.items():
        ax.plot(*p, "ko", ms=3)
        ax.annotate(name, p, textcoords="offset points", xytext=(4, 4))
    ax.set_aspect("equal")
    ax.set_xlabel("y (m, outward)")
    ax.set_ylabel("z (m, up)")
    ax.set_title(f"{handles.params.name} corner (strut dashed)")
    ax.legend(fontsize=8)
    return ax


def plot_alpha_beta(eqs, axes=None):
    """alpha(Delta theta) and beta(Delta theta) curves (seed Figs 6.3 and 6.9), mm and mm/rad."""
    plt = _plt()
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(10, 3.5))
    for eq in eqs:
        a = eq.alpha_table
        b = eq.beta_table
        axes[0].plot(a["angle_deg"], np.array(a["alpha_m_per_rad"]) * 1e3, label=eq.corner)
        axes[1].plot(b["angle_deg"], np.array(b["beta_m"]) * 1e3, label=eq.corner)
    axes[0].set_ylabel("alpha (mm/rad)")
    axes[1].set_ylabel("beta (mm)")
    for ax in axes:
        ax.set_xlabel("single-link angle Delta theta_SL (deg)")
        ax.grid(True)
        ax.legend()
    return axes


def plot_bode_vs_thesis(lin, f_hz=None, fig=None):
    """Magnitudes of our reduced linearisation beside the thesis QCL (SI units) and the discrete
    linearisation: 3 outputs x 3 inputs."""
    plt = _plt()
    f_hz = np.logspace(-1, 2, 300) if f_hz is None else f_hz
    G = lin.frequency_response(f_hz)
    Gd = lin.discrete_frequency_response(f_hz)
    Gq = lti.frequency_response(control.ss(*thesis.qcl("si")), f_hz)
    fig = fig or plt.figure(figsize=(12, 9))
    axes = fig.subplots(3, 3, sharex=True)
    for i in range(3):
        for j in range(3):
            ax = axes[i, j]
            ax.semilogx(f_hz, 20 * np.log10(np.abs(G[i, j]) + 1e-300), label="ours (reduced)")
            ax.semilogx(f_hz, 20 * np.log10(np.abs(Gd[i, j]) + 1e-300), ":", label="ours (discrete)")
            if lin.corner == "rear":
                ax.semilogx(f_hz, 20 * np.log10(np.abs(Gq[i, j]) + 1e-300), "--",
                            label="thesis QCL (printed values, SI)")
            if i == 0:
                ax.set_title(lin.inputs[j], fontsize=9)
            if j == 0:
                ax.set_ylabel(f"{lin.outputs[i]} (dB)", fontsize=8)
            if i == 2:
                ax.set_xlabel("frequency (Hz)")
            ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{lin.corner} corner at {lin.angle_deg:.0f} deg: linearisation beside seed 4.3.1")
    fig.tight_layout()
    return fig


def reduction_error_db(lin, f_max_hz=30.0, floor_db=-40.0):
    """Largest |dB| difference between reduced and discrete responses over 0.1..f_max Hz, counting
    only points within ``floor_db`` of each response's peak."""
    f = np.logspace(-1, np.log10(f_max_hz), 300)
    G = np.abs(lin.frequency_response(f))
    Gd = np.abs(lin.discrete_frequency_response(f))
    keep = Gd > Gd.max(axis=-1, keepdims=True) * 10 ** (floor_db / 20)
    err = np.abs(20 * np.log10(G / Gd))
    return float(np.max(np.where(keep, err, 0.0)))


def write_report(out_dir: Path, angle_deg: float = 90.0, progress=print) -> dict:
    """Run both corners and write report.md, metrics.json and the figures into ``out_dir``."""
    plt = _plt()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    summaries = []
    for c in CORNERS:
        progress(f"[{c}] equivalent properties, trim, linearisation")
        s = corner_summary(c, angle_deg)
        s["reduction_error_db_to_30hz"] = reduction_error_db(s["_lin"])
        summaries.append(s)
    progress("figures")
    figs = {}
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    for s, ax in zip(summaries, axes, strict=True):
        plot_geometry(s["_handles"], ax=ax)
    figs["geometry.png"] = fig
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.5))
    plot_alpha_beta([s["_eq"] for s in summaries], axes)
    fig.tight_layout()
    figs["alpha_beta.png"] = fig
    for s in summaries:
        figs[f"bode_{s['corner']}.png"] = plot_bode_vs_thesis(s["_lin"])
    for name, fig in figs.items():
        atomic_savefig(fig, out_dir / name)
    table = summary_table(summaries)
    public = [{k: v for k, v in s.items() if not k.startswith("_")} for s in summaries]
    md = ["# SAVGS corners: trim and linearisation", "",
          f"Link angle {angle_deg:.0f} deg. All numbers from this run; thesis values for comparison.",
          "", table, "",
          "Reduced continuous model vs Drake's discrete linearisation, largest magnitude error "
          "0.1-30 Hz (points within 40 dB of each response's peak): " +
          ", ".join(f"{s['corner']} {s['reduction_error_db_to_30hz']:.2f} dB" for s in summaries),
          "", "The thesis QCL modes do not follow from its own k_eq, c_eq and masses (the 2-mass "
          "column); our multibody linearisation agrees with the 2-mass model, not with the QCL.", "",
          *[f"![{n}]({n})" for n in figs]]
    atomic_write_text(out_dir / "report.md", "\n".join(md) + "\n")
    atomic_write_text(out_dir / "metrics.json", json.dumps(public, indent=2) + "\n")
    return {"summaries": public, "table": table, "figures": sorted(figs)}
