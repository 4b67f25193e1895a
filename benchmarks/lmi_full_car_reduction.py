"""Can a reduced-order synthesis plant bring the FE-SAVGS LMI design within reach of the SDP
solvers? The measurement behind issue 24's open part (README, "Robust by design").

The full FE-SAVGS generalised plant (58 states) is too large for the LMIs (``lmi_hinf``: ~7700
decision variables, one CSDP iteration over 5 min). A reduced plant of r states would have
~r^2 + 8 r + ... variables. A reduced plant helps only if the Riccati synthesis on it (quick, and
the reference the LMI design is compared with) gives a controller that stabilises the *full*
plant with a norm near the full plant's optimum. This measures that for two reductions:

* ``open-loop``: python-control's balanced truncation of P (``balred``, stable part reduced, the
  plant's integrators kept), ``truncate`` and ``matchdc``;
* ``closed-loop``: balanced truncation in the Gramians of the plant's states inside the loop
  closed by the full-order Riccati controller, driven by w and by injections at u and y and
  observed at z, y and u (controller-relevant reduction; it reduces the integrators too).

For each order: the reduced plant's largest pole real part, the Riccati optimum on it, and its
controller (1.1 x optimum, verified on the reduced plant) on the full plant: stable or not, its
norm against the full plant's optimum. ``failed`` is the verified synthesis's own refusal.

Run: ``python benchmarks/lmi_full_car_reduction.py [--orders 16,20,24,28,32,40]``; prints JSON.
"""

import argparse
import json

import control
import numpy as np
import scipy.linalg

from savgs_drake.synthesis import hinf_fe_savgs as fe
from savgs_drake.synthesis.hinf import InfeasibleSynthesis, lft, peak_gain, solve_hinf
from savgs_drake.synthesis.recipes import fecl, fecl_parameters


def _root(W):
    lam, V = np.linalg.eigh(0.5 * (W + W.T))
    return V * np.sqrt(np.maximum(lam, 1e-14 * lam.max()))


def closed_loop_projections(P, K, nmeas, ncon):
    """(Tl, Tr, hsv): x ~ Tl x_r and x_r = Tr x, balancing the plant-state blocks of the closed
    loop's Gramians."""
    A, B, C, D = (np.asarray(m, dtype=float) for m in (P.A, P.B, P.C, P.D))
    Ak, Bk, Ck, Dk = (np.asarray(m, dtype=float) for m in (K.A, K.B, K.C, K.D))
    n, nk = A.shape[0], Ak.shape[0]
    nw, nz = B.shape[1] - ncon, C.shape[0] - nmeas
    B1, B2, C1, C2 = B[:, :nw], B[:, nw:], C[:nz], C[nz:]
    D12, D21 = D[:nz, nw:], D[nz:, :nw]
    Acl = np.block([[A + B2 @ Dk @ C2, B2 @ Ck], [Bk @ C2, Ak]])
    Bcl = np.hstack([np.vstack([B1 + B2 @ Dk @ D21, Bk @ D21]),
                     np.vstack([B2, np.zeros((nk, ncon))]), np.vstack([np.zeros((n, nmeas)), Bk])])
    Ccl = np.vstack([np.hstack([C1 + D12 @ Dk @ C2, D12 @ Ck]),
                     np.hstack([C2, np.zeros((nmeas, nk))]), np.hstack([Dk @ C2, Ck])])
    Lc = _root(scipy.linalg.solve_continuous_lyapunov(Acl, -Bcl @ Bcl.T)[:n, :n])
    Lo = _root(scipy.linalg.solve_continuous_lyapunov(Acl.T, -Ccl.T @ Ccl)[:n, :n])
    U, s, Vt = np.linalg.svd(Lo.T @ Lc)
    return Lc @ Vt.T / np.sqrt(s), (Lo @ U / np.sqrt(s)).T, s


def score(P, Pr, full_opt, gamma_max, nmeas, ncon):
    row = {"states": Pr.nstates, "max_pole_real_rad_per_s": float(np.linalg.eigvals(Pr.A).real.max())}
    try:
        sol = solve_hinf(Pr, nmeas=nmeas, ncon=ncon, gamma_max=gamma_max, label="the reduced plant")
    except InfeasibleSynthesis as e:
        return {**row, "failed": str(e)}
    pg = peak_gain(lft(P, sol.K, nmeas, ncon))
    return {**row, "reduced_gamma_opt": sol.gamma_opt,
            "reduced_gamma_opt_over_full": sol.gamma_opt / full_opt,
            "stabilises_full_plant": bool(pg.stable),
            "full_plant_norm_over_full_opt": pg.norm / full_opt if pg.stable else None}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--orders", default="16,20,24,28,32,40")
    orders = [int(r) for r in ap.parse_args().orders.split(",")]
    w = fe.load_fe_weights()
    P = fe.generalised_plant(fecl(fecl_parameters(90.0)), w)
    nm, nc = fe.N_MEASUREMENTS, fe.N_CORNERS
    full = solve_hinf(P, nmeas=nm, ncon=nc, gamma_max=w.gamma_max, label="the full car")
    out = {"full_states": P.nstates, "full_gamma_opt": full.gamma_opt, "open_loop": {},
           "open_loop_matchdc": {}, "closed_loop": {}}
    for method, key in (("truncate", "open_loop"), ("matchdc", "open_loop_matchdc")):
        for r in orders:
            try:  # balred keeps the n_int integrators (alpha: the stability boundary)
                Pr = control.balred(P, r, method=method, alpha=-1e-6)
            except Exception as e:  # noqa: BLE001  (SLICOT's refusal, reported)
                out[key][r] = {"failed": f"balred: {e}"}
                continue
            out[key][r] = score(P, Pr, full.gamma_opt, w.gamma_max, nm, nc)
    Tl, Tr, hsv = closed_loop_projections(P, full.K, nm, nc)
    out["closed_loop_hsv_relative"] = (hsv / hsv[0]).tolist()
    for r in orders:
        Pr = control.ss(Tr[:r] @ P.A @ Tl[:, :r], Tr[:r] @ P.B, P.C @ Tl[:, :r], P.D)
        out["closed_loop"][r] = score(P, Pr, full.gamma_opt, w.gamma_max, nm, nc)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
