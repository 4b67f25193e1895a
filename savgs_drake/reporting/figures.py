"""Figures shared by the chapter studies (drawn on the caller's pyplot: the backend is theirs)."""

import numpy as np

from savgs_drake.analysis import metrics as mt
from savgs_drake.analysis.monitor import OperatingPoints, plot_envelope
from savgs_drake.atomic import atomic_savefig
from savgs_drake.systems.full_car_plant import CORNERS


def pyplot():
    """``matplotlib.pyplot``, imported when a figure is drawn; the backend is the caller's (the CLI
    and the tests select Agg, notebooks show figures inline)."""
    import matplotlib.pyplot as plt

    return plt


def psd_figure(plt, title, by_scheme, schemes, keys, titles, path):
    """One panel per signal ``keys`` (labelled ``titles``): each scheme's PSD in dB, averaged over
    its runs (``by_scheme[scheme]``: a list of runs with ``signals`` and ``time_s``), 0.3-30 Hz."""
    fig, axes = plt.subplots(len(keys), 1, figsize=(7, 2.4 * len(keys)), sharex=True)
    for scheme in schemes:
        for ax, key in zip(axes, keys, strict=True):
            spectra = []
            for run in by_scheme[scheme]:
                f, pxx = mt.psd(run.signals[key], run.time_s[1] - run.time_s[0], 8.0)
                spectra.append(pxx)
            ax.semilogx(f, 10 * np.log10(np.mean(spectra, axis=0) + 1e-300), label=scheme, lw=0.9)
    for ax, t in zip(axes, titles, strict=True):
        ax.set_ylabel(t, fontsize=8)
        ax.set_xlim(0.3, 30)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("frequency (Hz)")
    fig.suptitle(f"{title}: PSDs (dB), mean over seeds")
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=100)


def time_figure(plt, by_scheme, schemes, keys, titles, path, title, window=None):
    """One panel per signal ``keys`` (link angles drawn in deg): each scheme's first run, over
    ``window`` = (start, end) s (the whole run when None)."""
    fig, axes = plt.subplots(len(keys), 1, figsize=(8, 2.2 * len(keys)), sharex=True)
    for scheme in schemes:
        run = by_scheme[scheme][0]
        t = run.time_s
        keep = np.ones_like(t, bool) if window is None else (t >= window[0]) & (t <= window[1])
        for ax, key in zip(axes, keys, strict=True):
            y = run.signals[key]
            if key.endswith("link_angle_rad"):
                y = np.degrees(y)
            ax.plot(t[keep], y[keep], lw=0.8, label=scheme)
    for ax, lab in zip(axes, titles, strict=True):
        ax.set_ylabel(lab, fontsize=8)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title)
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=100)


def envelope_figure(plt, run, limits, actuator, path, title=None):
    """The four actuators' torque-speed operating points of a full-car ``run`` inside the limit
    boundary (seed Figs 5.14, 6.14)."""
    pts = [OperatingPoints(run.time_s, {k.removeprefix(f"{c}_"): v for k, v in run.signals.items()
                                        if k.startswith(f"{c}_")}) for c in CORNERS]
    fig, ax = plt.subplots(figsize=(6.5, 5))
    plot_envelope(pts, limits, actuator, labels=list(CORNERS), ax=ax)
    if title:
        ax.set_title(title)
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=100)


def mu_figure(plt, curves_by_scheme: dict, path, title: str):
    """One panel per scheme: mu against frequency, robust stability's mixed upper bound, the same
    with every block complex, its lower bound, and robust performance's mixed upper bound
    (``curves_by_scheme[scheme]``: :meth:`savgs_drake.analysis.robust.RobustResult.curves`)."""
    n = len(curves_by_scheme)
    fig, axes = plt.subplots(n, 1, figsize=(7, 2.6 * n), sharex=True, squeeze=False)
    for ax, (scheme, c) in zip(axes[:, 0], curves_by_scheme.items(), strict=True):
        f = c["frequency_hz"]
        ax.semilogx(f, c["mu_rs_upper"], label="RS, mixed upper", lw=1.2)
        ax.semilogx(f, c["mu_rs_complex_upper"], "--", label="RS, all complex", lw=0.9)
        ax.semilogx(f, c["mu_rs_lower"], ":", label="RS, lower", lw=0.9)
        ax.semilogx(f, c["mu_rp_upper"], label="RP, mixed upper", lw=1.2)
        ax.axhline(1.0, color="k", lw=0.6)
        ax.set_ylabel(f"{scheme}\nmu", fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=7, ncol=2)
    axes[-1, 0].set_xlabel("frequency (Hz)")
    fig.suptitle(title)
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=100)
