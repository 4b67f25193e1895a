"""H-infinity output-feedback synthesis by LMIs, solved as an SDP in Drake's ``MathematicalProgram``:
the counterpart of the Riccati bisection :func:`savgs_drake.synthesis.hinf.solve_hinf` that also
takes closed-loop pole regions and a polytope of plants (one controller for all of them).

Problem (Scherer, Gahinet and Chilali, "Multiobjective output-feedback control via LMI
optimization", IEEE TAC 1997; Gahinet and Apkarian 1994 for the bounded real lemma): for the
generalised plant P = (A, [B1 B2], [C1; C2], [D11 D12; D21 0]) with the w -> z channel and the
``ncon`` controls u, ``nmeas`` measurements y last, find the full-order K minimising gamma with
||F_l(P, K)||_inf < gamma. The change of variables (X, Y, Ah, Bh, Ch, Dh) makes the bounded real
lemma of the closed loop, for the Lyapunov matrix Q with Q_11 = X and (inv Q)_11 = Y, linear:

    [He(Acal)  Bcal    Ccal']
    [Bcal'     -g I    Dcal']  < 0,   [[Y, I], [I, X]] > 0,
    [Ccal      Dcal    -g I ]

    Acal = [[A Y + B2 Ch, A + B2 Dh C2], [Ah, X A + Bh C2]],   Bcal = [B1 + B2 Dh D21; X B1 + Bh D21],
    Ccal = [C1 Y + D12 Ch, C1 + D12 Dh C2],                    Dcal = D11 + D12 Dh D21,

with gamma itself (not gamma^2) the variable and the cost. A Chilali-Gahinet pole region adds
L (x) Xcal + M (x) Acal + M' (x) Acal' < 0 on the same variables (:class:`PoleRegion`), the usual
multi-objective choice of one Lyapunov matrix for both (conservative: the region costs more gamma
than it would with its own). The controller is then rebuilt from the variables (N M' = I - X Y by
an SVD) and measured.

Numerical conditioning (measured on the rear quarter car's plant, 15 states, whose optimum is only
approached as X, Y grow: the 1e-3 measurement noise and the washout make the problem nearly
singular). The SDP is posed in the coordinates where the plant's controllability and observability
Gramians (of [B1 B2] and [C1; C2]) are equal and diagonal and on the time scale s = w0 s_new, w0 the
geometric mean of the fastest and slowest nonzero pole, so that He(Acal) and the gamma blocks are of
one size (:func:`balanced_coordinates`). In the plant's own coordinates with a diagonal balancing
of A's rows and columns, Clarabel stopped 6 % above the Riccati optimum and CSDP 4 %; in these,
CSDP is within 0.01 % and Clarabel 0.6 %. Two constraints keep the reconstruction well
conditioned: ``[[Y, r I], [r I, X]] >= 0`` with r^2 = 1 + ``XY_SEPARATION`` keeps the eigenvalues of
X Y (real, >= 1) at least 1 % away from 1, where I - X Y is singular; and tr X + tr Y <= 2 n
``XY_TRACE_BOUND`` (balanced coordinates) bounds them where the optimum drifts off. The bound is
chosen by measurement: at 1e3 gamma is unchanged (1e-4); at 1e2 it costs 0.5 %; at 1e5 and 1e6
the solution drifts to where the rebuilt controller misses the SDP's gamma by 0.4 % and 8 %.

Solvers (``SOLVERS``), each handed the form it solves natively. CSDP solves its dual standard form
(sum y_i A_i - C >= 0) efficiently, but the primal's free variables go through Drake's null-space
step (40 s on the quarter car, against 5 s), so it gets the Lagrange dual (the LMIs' multipliers as
PSD variables, one equality per decision variable) and the decision vector is CSDP's dual vector y.
Clarabel and SCS get the primal with one PSD slack per LMI. Measured on the quarter car (2 shared
cores): CSDP 5 s, gamma within 0.01 % of the Riccati optimum; Clarabel 3.5 s, 0.6 %; SCS stops
"solved inaccurate" after 170 s with a controller that does not stabilise. With the damping
sector (an LMI of 4 n = 60 rows, which Clarabel factors densely) CSDP takes 18 s and Clarabel
104 s. The 58-state FE-SAVGS plant (7700 decision variables, LMIs of 156 rows) is out of reach of
all three: one CSDP iteration takes over 5 minutes.

Polytope (``vertices``): one controller for every plant in the convex hull of P and ``vertices``,
with one Lyapunov matrix (quadratic stability). One set of controller variables gives one
controller only if the change of variables is the same at every vertex, which needs B2 and C2 and,
for the hull to inherit the vertices' LMIs (Dcal is bilinear in D12 and D21), D12 and D21 to be
vertex-independent (ValueError otherwise); A, B1, C1 and D11 may vary. With A varying the (2, 1)
block of Acal at vertex k is Ah + X (A_k - A_0) Y, bilinear: a first SDP with a free Ah_k per vertex
(a relaxation: a lower bound on gamma, no single controller) gives Y, and a second one with that Y
fixed and Ah_k = Ah + X (A_k - A_0) Y (linear in X) gives the controller, rebuilt on P (A_0), and
its certified gamma (more SDPs: ``alternations``). Every plant of the hull then has
||F_l(P_k, K)||_inf < gamma_lmi.

Verification (else :class:`InfeasibleSynthesis`, one line): the SDP solved; every vertex's closed
loop stable and its norm, measured by :func:`peak_gain`, at most gamma_lmi (1 + ``tol``); with a
pole region, every closed-loop pole of every vertex inside it (``POLE_TOL``).
"""

import dataclasses as dc
import math
import time

import control
import numpy as np
import scipy.linalg
import scipy.sparse as sp
from pydrake.solvers import ClarabelSolver, CsdpSolver, MathematicalProgram, ScsSolver, SolverOptions

from savgs_drake.synthesis.hinf import InfeasibleSynthesis, PeakGain, lft, peak_gain

SOLVERS = {"clarabel": ClarabelSolver, "scs": ScsSolver, "csdp": CsdpSolver}
STRICTNESS = 1e-6
"""Default ``eps``: the LMIs' strictness margin (the bounded real lemma's relative to gamma,
M <= -eps gamma I; the pole regions' absolute, in the balanced and time-scaled coordinates)."""
NORM_RTOL = 1e-3
"""Default ``tol``: the measured closed-loop norm may exceed the SDP's gamma by this fraction (the
solver's accuracy), no more."""
XY_SEPARATION = 1e-2
"""Every eigenvalue of X Y is at least 1 + this (I - X Y, factored for the controller, stays
invertible)."""
XY_TRACE_BOUND = 1e3
"""tr X + tr Y <= 2 n x this, in the balanced coordinates (unit Gramians' scale)."""
POLE_TOL = 1e-6
"""A closed-loop pole is inside a :class:`PoleRegion` within this (damping ratio; relative to the
pole's speed for the disk and the half plane)."""
VERTEX_RTOL = 1e-9
"""Relative difference within which a vertex's B2, C2, D12, D21 count as P's."""
CSDP_OPTIONS = {"objtol": 1e-6, "axtol": 1e-7, "atytol": 1e-7}
"""CSDP's tolerances on the relative gap and the primal and dual infeasibility (its defaults are
1e-8 for all three): 30 % less time on the quarter car's pole region, gamma unchanged to 1e-5."""
RELAXATION_OBJTOL = 1e-4
"""CSDP's gap for a polytope's relaxation, which only picks Y: 30 % faster on the quarter car's
payload polytope, the certified gamma after it 1 % lower (chance)."""


@dc.dataclass(frozen=True)
class PoleRegion:
    """Closed-loop pole region (Chilali and Gahinet, "H-infinity design with pole placement
    constraints: an LMI approach", IEEE TAC 1996), the intersection of a conic sector (damping
    ratio >= ``min_damping_ratio``), the disk |s| <= ``max_speed_rad_per_s`` and the half plane
    Re s <= -``min_decay_rad_per_s``. Infinite speed or zero decay leave that part out."""

    min_damping_ratio: float
    max_speed_rad_per_s: float = math.inf
    min_decay_rad_per_s: float = 0.0

    def __post_init__(self):
        if not 0.0 <= self.min_damping_ratio < 1.0:
            raise ValueError(f"min_damping_ratio = {self.min_damping_ratio!r} is outside [0, 1)")
        if not self.max_speed_rad_per_s > 0.0:
            raise ValueError(f"max_speed_rad_per_s = {self.max_speed_rad_per_s!r} must be > 0")
        if not 0.0 <= self.min_decay_rad_per_s < self.max_speed_rad_per_s:
            raise ValueError(f"min_decay_rad_per_s = {self.min_decay_rad_per_s!r} is outside "
                             f"[0, max_speed_rad_per_s = {self.max_speed_rad_per_s!r})")

    def contains(self, poles) -> bool:
        """Every pole of ``poles`` (rad/s) is inside, within ``POLE_TOL``."""
        lam = np.asarray(poles, dtype=complex)
        speed = np.abs(lam)
        zeta = -lam.real / np.maximum(speed, np.finfo(float).tiny)
        return bool(np.all(zeta >= self.min_damping_ratio - POLE_TOL)
                    and np.all(speed <= self.max_speed_rad_per_s * (1 + POLE_TOL))
                    and np.all(-lam.real >= self.min_decay_rad_per_s - POLE_TOL * speed))

    def lmis(self, Acal, Xcal, w0, eps):
        """The region's LMIs (each G >= 0) on Acal, Xcal of the time scale s = w0 s_new."""
        out, m, nvars = [], Acal.shape[0], Acal.nvars
        margin = eps * np.eye(2 * m)
        if self.min_damping_ratio > 0:
            c = self.min_damping_ratio
            s = math.sqrt(1 - c * c)
            He, Sk = Acal + Acal.T, Acal - Acal.T
            out.append(-_block([[s * He, c * Sk], [-c * Sk, s * He]], nvars) - margin)
        if math.isfinite(self.max_speed_rad_per_s):
            r = self.max_speed_rad_per_s / w0
            out.append(_block([[r * Xcal, -Acal], [-Acal.T, r * Xcal]], nvars) - margin)
        if self.min_decay_rad_per_s > 0:
            out.append(-(Acal + Acal.T + (2 * self.min_decay_rad_per_s / w0) * Xcal)
                       - margin[:m, :m])
        return out


@dc.dataclass(frozen=True)
class Partition:
    """The blocks of a generalised plant whose last ``nmeas`` outputs are y and last ``ncon``
    inputs u (D22 = 0, checked by :func:`lmi_hinf`)."""

    A: np.ndarray
    B1: np.ndarray
    B2: np.ndarray
    C1: np.ndarray
    C2: np.ndarray
    D11: np.ndarray
    D12: np.ndarray
    D21: np.ndarray

    @classmethod
    def of(cls, P, nmeas, ncon):
        A, B, C, D = (np.asarray(x, dtype=float) for x in (P.A, P.B, P.C, P.D))
        nz, nw = C.shape[0] - nmeas, B.shape[1] - ncon
        return cls(A, B[:, :nw], B[:, nw:], C[:nz], C[nz:], D[:nz, :nw], D[:nz, nw:], D[nz:, :nw])

    def transformed(self, T, w0):
        """The same plant in the states x = T x_new and the time scale s = w0 s_new (the
        H-infinity norm of every channel is unchanged)."""
        Ti, r = np.linalg.inv(T), math.sqrt(w0)
        return dc.replace(self, A=Ti @ self.A @ T / w0, B1=Ti @ self.B1 / r, B2=Ti @ self.B2 / r,
                          C1=self.C1 @ T / r, C2=self.C2 @ T / r)


def balanced_coordinates(parts) -> tuple[np.ndarray, float]:
    """(T, w0): w0 the geometric mean of the slowest and fastest nonzero pole of ``parts`` (rad/s)
    and T the states in which the Gramians of [B1 B2] and [C1; C2], summed over ``parts``, are
    equal and diagonal (square-root balancing). They are the Gramians of A - shift I, shift =
    max(0, the largest real part) + 1e-3 w0, so that they exist also for integrators (the FE
    plant's) or unstable poles."""
    lam = np.concatenate([np.linalg.eigvals(p.A) for p in parts])
    speed = np.abs(lam)
    speed = speed[speed > 1e-9 * speed.max()]
    w0 = float(math.sqrt(speed.max() * speed.min()))
    shift = max(0.0, float(lam.real.max())) + 1e-3 * w0
    n = parts[0].A.shape[0]
    Wc, Wo = np.zeros((n, n)), np.zeros((n, n))
    for p in parts:
        As = p.A - shift * np.eye(n)
        B, C = np.hstack([p.B1, p.B2]), np.vstack([p.C1, p.C2])
        Wc += scipy.linalg.solve_continuous_lyapunov(As, -B @ B.T)
        Wo += scipy.linalg.solve_continuous_lyapunov(As.T, -C.T @ C)
    Lc, Lo = _psd_root(Wc), _psd_root(Wo)
    _, sigma, Vt = np.linalg.svd(Lo.T @ Lc)
    return Lc @ Vt.T / np.sqrt(sigma), w0


def _psd_root(W):
    """L with L L' = W, eigenvalues floored at 1e-12 of the largest (a Gramian may be singular)."""
    lam, V = np.linalg.eigh(_sym(W))
    return V * np.sqrt(np.maximum(lam, 1e-12 * lam.max()))


def _sym(M):
    return 0.5 * (M + M.T)


class _Affine:
    """An affine matrix function of the SDP's decision vector x: ``const + coef @ x``, reshaped
    row-major to ``const``'s shape; numpy constants combine with it through @, +, - and *."""

    __array_ufunc__ = None  # numpy hands ``K @ E`` and ``K + E`` to the reflected methods

    def __init__(self, const, coef):
        self.const = np.asarray(const, dtype=float)
        self.coef = sp.csr_matrix(coef)

    @classmethod
    def variable(cls, index, nvars):
        """The matrix whose entry (i, j) is x[index[i, j]]."""
        k = index.size
        return cls(np.zeros(index.shape), sp.csr_matrix((np.ones(k), (np.arange(k), index.ravel())),
                                                        shape=(k, nvars)))

    @property
    def shape(self):
        return self.const.shape

    @property
    def nvars(self):
        return self.coef.shape[1]

    @property
    def T(self):
        r, c = self.shape
        return _Affine(self.const.T, self.coef[np.arange(r * c).reshape(r, c).T.ravel()])

    def __matmul__(self, K):
        K = np.asarray(K, dtype=float)
        return _Affine(self.const @ K, sp.kron(sp.eye(self.shape[0]), K.T) @ self.coef)

    def __rmatmul__(self, K):
        K = np.asarray(K, dtype=float)
        return _Affine(K @ self.const, sp.kron(K, sp.eye(self.shape[1])) @ self.coef)

    def __add__(self, other):
        if isinstance(other, _Affine):
            return _Affine(self.const + other.const, self.coef + other.coef)
        return _Affine(self.const + other, self.coef)

    __radd__ = __add__

    def __neg__(self):
        return _Affine(-self.const, -self.coef)

    def __sub__(self, other):
        return self + (-other)

    def __rsub__(self, other):
        return -self + other

    def __mul__(self, a: float):
        return _Affine(a * self.const, a * self.coef)

    __rmul__ = __mul__

    def times_eye(self, k):
        """A 1 x 1 function times the k x k identity."""
        return _Affine(self.const[0, 0] * np.eye(k), sp.csr_matrix(np.eye(k).reshape(-1, 1)) @ self.coef)

    def trace(self):
        """The 1 x 1 function tr(E) of a square E."""
        ones = sp.csr_matrix(np.eye(self.shape[0]).reshape(1, -1))
        return _Affine([[np.trace(self.const)]], ones @ self.coef)

    def value(self, x):
        return self.const + (self.coef @ x).reshape(self.shape)


def _block(rows, nvars):
    """``np.block`` of :class:`_Affine` and constant blocks (every block with its shape)."""
    heights = [row[0].shape[0] for row in rows]
    widths = [b.shape[1] for b in rows[0]]
    H, W = sum(heights), sum(widths)
    const, coef = np.zeros((H, W)), sp.csr_matrix((H * W, nvars))
    r0 = 0
    for row, h in zip(rows, heights, strict=True):
        c0 = 0
        for b, w in zip(row, widths, strict=True):
            if isinstance(b, _Affine):
                const[r0:r0 + h, c0:c0 + w] = b.const
                at = ((r0 + np.arange(h))[:, None] * W + c0 + np.arange(w)).ravel()
                coef = coef + sp.csr_matrix((np.ones(h * w), (at, np.arange(h * w))),
                                            shape=(H * W, h * w)) @ b.coef
            else:
                const[r0:r0 + h, c0:c0 + w] = b
            c0 += w
        r0 += h
    return _Affine(const, coef)


class _Layout:
    """Hands out the positions of the SDP's variables in its decision vector, in order."""

    def __init__(self):
        self.size = 0

    def full(self, r, c):
        index = self.size + np.arange(r * c).reshape(r, c)
        self.size += r * c
        return index

    def symmetric(self, n):
        index = np.zeros((n, n), dtype=int)
        index[np.tril_indices(n)] = self.size + np.arange(n * (n + 1) // 2)
        self.size += n * (n + 1) // 2
        return index + np.tril(index, -1).T


def _lmis(parts, region, w0, eps, fixed=None, vertex_ah=False):
    """(cost, LMIs G(x) >= 0, the variables as :class:`_Affine`) of the synthesis on ``parts``
    (balanced, time-scaled). ``vertex_ah``: one Ah per vertex (the polytope's first SDP);
    ``fixed = (name, value)``: X or Y the constant ``value`` and Ah_k = Ah + X (A_k - A_0) Y (the
    polytope's next SDPs)."""
    p0 = parts[0]
    n, nu, ny = p0.A.shape[0], p0.B2.shape[1], p0.C2.shape[0]
    lay = _Layout()
    index = {"g": lay.full(1, 1)}
    for name in ("X", "Y"):
        if fixed is None or fixed[0] != name:
            index[name] = lay.symmetric(n)
    index["Ah"] = [lay.full(n, n) for _ in (parts if vertex_ah else parts[:1])]
    index.update(Bh=lay.full(n, ny), Ch=lay.full(nu, n), Dh=lay.full(nu, ny))
    N = lay.size
    v = {k: _Affine.variable(i, N) for k, i in index.items() if k != "Ah"}
    v["Ah"] = [_Affine.variable(i, N) for i in index["Ah"]]
    if fixed is not None:
        v[fixed[0]] = _Affine(fixed[1], sp.csr_matrix((n * n, N)))
    g, X, Y, Bh, Ch, Dh = (v[k] for k in ("g", "X", "Y", "Bh", "Ch", "Dh"))
    I, r = np.eye(n), math.sqrt(1 + XY_SEPARATION)
    Xcal = _block([[Y, I], [I, X]], N)
    lmis = [_block([[Y, r * I], [r * I, X]], N)]
    lmis.append(2 * n * XY_TRACE_BOUND - (X + Y).trace())
    for k, p in enumerate(parts):
        if vertex_ah:
            Ah = v["Ah"][k]
        elif fixed is not None and fixed[0] == "Y":
            Ah = v["Ah"][0] + X @ ((p.A - p0.A) @ fixed[1])
        elif fixed is not None:
            Ah = v["Ah"][0] + (fixed[1] @ (p.A - p0.A)) @ Y
        else:
            Ah = v["Ah"][0]
        nw, nz = p.B1.shape[1], p.C1.shape[0]
        Acal = _block([[p.A @ Y + p.B2 @ Ch, p.A + p.B2 @ Dh @ p.C2], [Ah, X @ p.A + Bh @ p.C2]], N)
        Bcal = _block([[p.B1 + p.B2 @ Dh @ p.D21], [X @ p.B1 + Bh @ p.D21]], N)
        Ccal = _block([[p.C1 @ Y + p.D12 @ Ch, p.C1 + p.D12 @ Dh @ p.C2]], N)
        Dcal = p.D11 + p.D12 @ Dh @ p.D21
        M = _block([[Acal + Acal.T, Bcal, Ccal.T],
                    [Bcal.T, -g.times_eye(nw), Dcal.T],
                    [Ccal, Dcal, -g.times_eye(nz)]], N)
        lmis.append(-M - eps * g.times_eye(M.shape[0]))
        if region is not None:
            lmis += region.lmis(Acal, Xcal, w0, eps)
    cost = np.zeros(N)
    cost[index["g"][0, 0]] = 1.0
    return cost, lmis, v


def _fold(m):
    """The map from a row-major m x m matrix to its lower triangle (``np.tril_indices`` order)
    that adds each off-diagonal entry to its mirror: <G, Z> = (fold vec G) . Z[tril] for
    symmetric G and Z with Z's off-diagonal entries counted once."""
    tri = np.zeros((m, m), dtype=int)
    tri[np.tril_indices(m)] = np.arange(m * (m + 1) // 2)
    tri = tri + np.tril(tri, -1).T
    return sp.csr_matrix((np.ones(m * m), (tri.ravel(), np.arange(m * m))),
                         shape=(m * (m + 1) // 2, m * m))


def _solve(cost, lmis, solver, objtol=CSDP_OPTIONS["objtol"]):
    """min cost . x subject to every G(x) >= 0: (x or None, the solution result, seconds);
    ``objtol`` is CSDP's relative gap."""
    prog = MathematicalProgram()
    if solver == "csdp":
        # The Lagrange dual: max -sum <G_k(0), Z_k> s.t. sum_k <dG_k/dx_i, Z_k> = cost_i, Z_k >= 0,
        # CSDP's primal form; its dual vector y (sum y_i A_i - C >= 0) is x.
        rows, offsets, zs = [], [], []
        for G in lmis:
            m = G.shape[0]
            Z = prog.NewSymmetricContinuousVariables(m)
            prog.AddPositiveSemidefiniteConstraint(Z)
            fold = _fold(m)
            rows.append(fold @ G.coef)
            offsets.append(fold @ G.const.ravel())
            zs.append(Z[np.tril_indices(m)])
        z = np.concatenate(zs)
        prog.AddLinearEqualityConstraint(sp.vstack(rows).T.tocsc(), cost, z)
        prog.AddLinearCost(np.concatenate(offsets), 0.0, z)
    else:
        x = prog.NewContinuousVariables(cost.size, "x")
        for G in lmis:
            m = G.shape[0]
            S = prog.NewSymmetricContinuousVariables(m)
            prog.AddPositiveSemidefiniteConstraint(S)
            low = np.tril_indices(m)
            at = low[0] * m + low[1]  # the lower triangle in the row-major vec
            prog.AddLinearEqualityConstraint(sp.hstack([G.coef[at], -sp.eye(at.size)]).tocsc(),
                                             -G.const.ravel()[at], np.concatenate([x, S[low]]))
        prog.AddLinearCost(cost, 0.0, x)
    options = SolverOptions()
    if solver == "csdp":
        for name, value in (CSDP_OPTIONS | {"objtol": objtol}).items():
            options.SetOption(CsdpSolver.id(), name, value)
    t0 = time.perf_counter()
    result = SOLVERS[solver]().Solve(prog, None, options)
    seconds = time.perf_counter() - t0
    if not result.is_success():
        return None, result, seconds
    if solver == "csdp":  # a copy: y_val is a view into the result
        return np.array(result.get_solver_details().y_val), result, seconds
    return result.GetSolution(x), result, seconds


def _reconstruct(p, X, Y, Ah, Bh, Ch, Dh):
    """(AK, BK, CK, DK) of the controller whose closed loop with ``p`` has the variables (X, Y,
    Ah, Bh, Ch, Dh): N M' = I - X Y from its SVD, then the change of variables inverted."""
    U, S, Vt = np.linalg.svd(np.eye(p.A.shape[0]) - X @ Y)
    N, M = U * np.sqrt(S), Vt.T * np.sqrt(S)
    DK = Dh
    BK = np.linalg.solve(N, Bh - X @ p.B2 @ DK)
    CK = np.linalg.solve(M, (Ch - DK @ p.C2 @ Y).T).T
    rest = Ah - N @ BK @ p.C2 @ Y - X @ p.B2 @ CK @ M.T - X @ (p.A + p.B2 @ DK @ p.C2) @ Y
    AK = np.linalg.solve(N, np.linalg.solve(M, rest.T).T)
    return AK, BK, CK, DK


@dc.dataclass
class LmiHinfSolution:
    """A verified LMI synthesis (:func:`lmi_hinf`)."""

    K: control.StateSpace
    """The full-order controller, the K of F_l(P, K) (P's units, rad/s time base)."""
    gamma: float
    """The achieved H-infinity norm of F_l(P, K), measured (:func:`peak_gain`), not the SDP's."""
    gamma_lmi: float
    """The SDP's bound: every vertex's norm is below it (up to ``tol``)."""
    closed_loop: PeakGain
    """The measured norm of F_l(P, K)."""
    solver: str
    solve_time_s: float
    """Seconds in the solver, summed over the SDPs (1 + ``alternations`` for a polytope whose A
    varies)."""
    vertex_norms: tuple[float, ...] = ()
    """Measured norms of F_l on P and on each plant of ``vertices``, in that order (empty without
    vertices)."""
    min_damping_ratio: float = math.nan
    """Smallest damping ratio of the closed-loop poles over every vertex."""
    max_speed_rad_per_s: float = math.nan
    """Largest closed-loop pole magnitude over every vertex (rad/s)."""


def _vertex_check(parts):
    """ValueError unless every vertex has P's B2, C2, D12 and D21 (within ``VERTEX_RTOL``)."""
    p0 = parts[0]
    for k, p in enumerate(parts[1:]):
        for name in ("B2", "C2", "D12", "D21"):
            a, b = getattr(p0, name), getattr(p, name)
            if np.linalg.norm(a - b) > VERTEX_RTOL * max(np.linalg.norm(a), np.linalg.norm(b)):
                raise ValueError(
                    f"vertices[{k}].{name} differs from P's (relative "
                    f"{np.linalg.norm(a - b) / max(np.linalg.norm(a), 1e-300):.3g}): one controller "
                    "from common controller variables needs B2, C2, D12 and D21 vertex-independent")


def lmi_hinf(P: control.StateSpace, nmeas: int, ncon: int, *, solver: str = "csdp",
             pole_region: PoleRegion | None = None, vertices=None, alternations: int = 1,
             eps: float = STRICTNESS, tol: float = NORM_RTOL) -> LmiHinfSolution:
    """Full-order H-infinity controller of the generalised plant ``P`` (its last ``nmeas``
    outputs measured, last ``ncon`` inputs controlled) minimising the LMI bound gamma (see the
    module docstring), optionally with every closed-loop pole in ``pole_region`` and for every
    plant of the polytope spanned by ``P`` and ``vertices`` (generalised plants of P's
    dimensions, with its B2, C2, D12, D21). ``solver`` is a key of ``SOLVERS``; CSDP by default,
    the fastest and most accurate of the three here (module docstring). ``eps``: the LMIs'
    strictness (``STRICTNESS``); ``tol``: how far a measured norm may exceed gamma_lmi.

    ``alternations`` (a polytope whose A varies): the SDPs after the relaxation, the first with Y
    fixed, then X and Y fixed in turn, each at the previous one's value (so gamma_lmi can only
    fall; a later SDP that fails leaves the previous solution). Measured on the rear corner's QECL
    with 0 and 100 kg of payload (tests/synthesis/test_lmi_hinf.py): 1 gives gamma_lmi = 0.244 and
    a measured worst-vertex norm of 0.125, 4 give 0.162 and 0.123, where the nominal Riccati
    design reaches 0.125 on the loaded vertex (0.098 on its own); the first two SDPs take ~20 s,
    each further one ~5 s (2 unloaded cores). One Lyapunov matrix with X or Y frozen is
    conservative: the bound stays well above the measured norms.

    Returns the verified solution (module docstring, "Verification"); :class:`InfeasibleSynthesis`
    when the SDP has no solution or the controller fails a check; ValueError for bad arguments."""
    if solver not in SOLVERS:
        raise ValueError(f"solver = {solver!r} is not one of {sorted(SOLVERS)}")
    if not (isinstance(alternations, int) and alternations >= 1):
        raise ValueError(f"alternations = {alternations!r} must be an integer >= 1")
    if not (0.0 <= eps < 1.0 and tol >= 0.0):
        raise ValueError(f"eps = {eps!r} must be in [0, 1) and tol = {tol!r} >= 0")
    plants = [P, *(vertices or [])]
    for k, Pk in enumerate(plants[1:]):
        if (Pk.nstates, Pk.ninputs, Pk.noutputs) != (P.nstates, P.ninputs, P.noutputs):
            raise ValueError(f"vertices[{k}] has {Pk.nstates} states, {Pk.ninputs} inputs, "
                             f"{Pk.noutputs} outputs; P has {P.nstates}, {P.ninputs}, {P.noutputs}")
    if not (0 < nmeas < P.noutputs and 0 < ncon < P.ninputs):
        raise ValueError(f"nmeas = {nmeas!r}, ncon = {ncon!r} must leave P ({P.noutputs} outputs, "
                         f"{P.ninputs} inputs) at least one performance output and disturbance")
    for k, Pk in enumerate(plants):
        if np.any(np.asarray(Pk.D)[-nmeas:, -ncon:]):
            raise ValueError(f"{'P' if k == 0 else f'vertices[{k - 1}]'} has D22 != 0 (the LMIs "
                             "assume a strictly proper u -> y channel)")
    parts = [Partition.of(Pk, nmeas, ncon) for Pk in plants]
    _vertex_check(parts)
    T, w0 = balanced_coordinates(parts)
    scaled = [p.transformed(T, w0) for p in parts]
    what = f"{solver}, P with {P.nstates} states" + (f" and {len(vertices)} more vertices"
                                                       if vertices else "")
    varying_a = any(not np.array_equal(p.A, parts[0].A) for p in parts[1:])
    seconds = 0.0

    def solve(objtol=CSDP_OPTIONS["objtol"], **kw):
        nonlocal seconds
        cost, lmis, v = _lmis(scaled, pole_region, w0, eps, **kw)
        x, result, s = _solve(cost, lmis, solver, objtol)
        seconds += s
        if x is None:
            form = "the LMIs' Lagrange dual" if solver == "csdp" else "the LMIs"
            raise InfeasibleSynthesis(f"no solution of the LMIs ({what}): {solver} returns "
                                      f"{result.get_solution_result().name} on {form}")
        return {k: ([a.value(x) for a in e] if k == "Ah" else e.value(x)) for k, e in v.items()}

    sol = solve(vertex_ah=True, objtol=RELAXATION_OBJTOL) if varying_a else solve()
    if varying_a:
        sol = solve(fixed=("Y", sol["Y"]))
        for k in range(1, alternations):
            which = "YX"[k % 2]
            try:
                sol = solve(fixed=(which, sol[which]))
            except InfeasibleSynthesis:
                break  # the last solution stands (each one is feasible for the next SDP)
    AK, BK, CK, DK = _reconstruct(scaled[0], sol["X"], sol["Y"], sol["Ah"][0], sol["Bh"],
                                  sol["Ch"], sol["Dh"])
    K = control.ss(AK * w0, BK * math.sqrt(w0), CK * math.sqrt(w0), DK)
    gamma_lmi = float(sol["g"][0, 0])
    loops = [lft(Pk, K, nmeas, ncon) for Pk in plants]
    gains = [peak_gain(cl) for cl in loops]
    poles = np.concatenate([np.linalg.eigvals(cl.A) for cl in loops])
    for k, pg in enumerate(gains):
        label = "P" if k == 0 else f"vertices[{k - 1}]"
        if not pg.stable:
            raise InfeasibleSynthesis(f"the rebuilt controller does not stabilise {label} ({what})")
        if pg.norm > gamma_lmi * (1 + tol):
            raise InfeasibleSynthesis(f"the closed-loop norm on {label}, {pg.norm:.6g}, exceeds the "
                                      f"LMI bound {gamma_lmi:.6g} by more than tol = {tol:g} ({what})")
    if pole_region is not None and not pole_region.contains(poles):
        raise InfeasibleSynthesis(f"closed-loop poles outside {pole_region} ({what})")
    speed = np.abs(poles)
    return LmiHinfSolution(
        K=K, gamma=gains[0].norm, gamma_lmi=gamma_lmi, closed_loop=gains[0], solver=solver,
        solve_time_s=seconds, vertex_norms=tuple(pg.norm for pg in gains) if vertices else (),
        min_damping_ratio=float(np.min(-poles.real / np.maximum(speed, np.finfo(float).tiny))),
        max_speed_rad_per_s=float(speed.max()))
