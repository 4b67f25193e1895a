"""Small helpers on LTI models shared by the toolbox."""

import control
import numpy as np
import scipy.linalg


def modes(A, *, drop_zero=False):
    """Modes of ``A`` as ``{"frequency_hz", "damping_ratio"}``, one per complex pair or real pole,
    sorted by frequency. ``drop_zero`` leaves out exact integrators (|lambda| < 1e-9)."""
    return modes_of(np.linalg.eigvals(np.asarray(A, dtype=float)), drop_zero=drop_zero)


def discrete_modes(Ad, time_step_s: float):
    """Modes of the discrete ``Ad`` (period ``time_step_s``) through s = ln(z) / h, as
    :func:`modes`; poles at z = 0 (pure delays) are left out."""
    z = np.linalg.eigvals(np.asarray(Ad, dtype=float))
    z = z[np.abs(z) > 1e-12]
    return modes_of(np.log(z.astype(complex)) / time_step_s)


def modes_of(eigenvalues, *, drop_zero=False):
    """:func:`modes` of continuous-time ``eigenvalues``."""
    out = []
    for lam in eigenvalues:
        if lam.imag < -1e-9 or (drop_zero and abs(lam) < 1e-9):
            continue
        wn = float(abs(lam))
        zeta = float(-lam.real / wn) if wn > 0 else 1.0
        out.append({"frequency_hz": wn / (2 * np.pi), "damping_ratio": zeta})
    return sorted(out, key=lambda m: m["frequency_hz"])


def frequency_response(sys: control.StateSpace, f_hz) -> np.ndarray:
    """Complex G[output, input, frequency] of ``sys`` at ``f_hz`` (python-control's
    ``frequency_response``, in Hz and never squeezed)."""
    w = 2 * np.pi * np.asarray(f_hz, dtype=float)
    return control.frequency_response(sys, w, squeeze=False).frdata


def sampled_response(sys: control.StateSpace, time_s, inputs) -> np.ndarray:
    """Outputs of the continuous ``sys`` driven by ``inputs`` [input, sample] on the uniform grid
    ``time_s``, discretised with a first-order hold (exact for inputs linear between samples)."""
    t = np.asarray(time_s)
    discrete = control.sample_system(sys, float(t[1] - t[0]), "foh")
    return control.forced_response(discrete, T=t, U=inputs).outputs


def stable_part(sys: control.StateSpace) -> tuple:
    """The additive decomposition sys = stable + unstable (continuous time): returns
    ``(stable, n_dropped)``, the part whose poles have negative real parts (with all of the direct
    feedthrough D) and the number of poles left out (real part >= 0). A real Schur form ordered
    left-half-plane first, then the Sylvester equation that decouples the two blocks; ``sys``
    itself when every pole is stable."""
    if not sys.isctime():
        raise ValueError(f"stable_part needs a continuous-time system; got dt = {sys.dt!r}")
    A, B, C, D = (np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))
    T, Z, n1 = scipy.linalg.schur(A, output="real", sort="lhp")
    if n1 == A.shape[0]:
        return sys, 0
    A11, A12, A22 = T[:n1, :n1], T[:n1, n1:], T[n1:, n1:]
    # [I X; 0 I] block-diagonalises T when A11 X - X A22 + A12 = 0.
    X = scipy.linalg.solve_sylvester(A11, -A22, -A12)
    Bt, Ct = Z.T @ B, C @ Z
    stable = control.ss(A11, Bt[:n1] - X @ Bt[n1:], Ct[:, :n1], D)
    return stable, A.shape[0] - n1
