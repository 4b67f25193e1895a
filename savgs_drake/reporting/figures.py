"""Figures shared by the chapter studies (drawn on the caller's pyplot: the backend is theirs)."""

import numpy as np

from savgs_drake.analysis import metrics as mt
from savgs_drake.reporting.atomic import atomic_savefig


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
