"""Small helpers on LTI models shared by the toolbox."""

import control
import numpy as np


def modes(A, *, drop_zero=False):
    """Modes of ``A`` as ``{"frequency_hz", "damping_ratio"}``, one per complex pair or real pole,
    sorted by frequency. ``drop_zero`` leaves out exact integrators (|lambda| < 1e-9)."""
    out = []
    for lam in np.linalg.eigvals(np.asarray(A, dtype=float)):
        if lam.imag < -1e-9 or (drop_zero and abs(lam) < 1e-9):
            continue
        wn = float(abs(lam))
        zeta = float(-lam.real / wn) if wn > 0 else 1.0
        out.append({"frequency_hz": wn / (2 * np.pi), "damping_ratio": zeta})
    return sorted(out, key=lambda m: m["frequency_hz"])


def frequency_response(A, B, C, D, f_hz):
    """Complex G[output, input, frequency] of a continuous model at ``f_hz``."""
    n = A.shape[0]
    return np.stack([C @ np.linalg.solve(2j * np.pi * f * np.eye(n) - A, B) + D
                     for f in np.asarray(f_hz, dtype=float)], axis=-1)


def sampled_response(sys: control.StateSpace, time_s, inputs) -> np.ndarray:
    """Outputs of the continuous ``sys`` driven by ``inputs`` [input, sample] on the uniform grid
    ``time_s``, discretised with a first-order hold (exact for inputs linear between samples)."""
    t = np.asarray(time_s)
    discrete = control.sample_system(sys, float(t[1] - t[0]), "foh")
    return control.forced_response(discrete, T=t, U=inputs).outputs
