"""H-infinity synthesis for the quarter car (QA-SAVGS, seed 4.3.3, Fig 4.5) on our linearisation.

Generalised plant (thesis units, see ``units`` in the weights file):

    w1 --W_dist1--> road height rate  \\
    w2 --W_dist2--> external force     }-> G (our reduced Drake linearisation, scaled to cm)
    u  -----------> link rate         /        | tyre defl.   -> W_perf1 -> z1
                                               | sprung acc.  -> W_perf2 -> z2, W_act1 -> + eps n1 -> y1
                                               | susp. defl.  -> W_perf3 -> z3, W_act2 -> + eps n2 -> y2
    u -> W_act3 -> z4

The band-pass W_act1, W_act2 shape the measurements, so they are "absorbed into the controller":
the controller implemented is K_final = K_inf diag(W_act1, W_act2), from [acceleration, deflection]
to link rate. Measurement noise eps n (ours, ``measurement_noise``) makes D21 full row rank as
slycot requires; W_act3 gives D12 full column rank.

The gamma search is bounded and verified (:func:`solve_hinf`): our own bisection between a lower
bound and ``gamma_max`` (from the weights file, instead of python-control's 1e100 start) accepts a
gamma only when sb10ad's central controller at it stabilises the loop and the closed-loop norm,
measured by :func:`peak_gain`, is below it. The quarter car and the full car (``hinf_full_car``)
share it. No verified controller below ``gamma_max`` is reported as :class:`InfeasibleSynthesis`,
never as numbers.
"""

import dataclasses as dc
import math
from pathlib import Path

import control
import numpy as np
import scipy.linalg
import scipy.linalg.lapack
import scipy.optimize

from savgs_drake.linear.corner import LinearCorner
from savgs_drake.linear.lti import stable_part
from savgs_drake.params import ParameterError, _check, _positive, load_model_yaml

DESIGN_RELAXATION = 1.1
"""The controller is the central one at 1.1 x the optimal gamma (see :func:`solve_hinf`)."""
GAMMA_TOL = 1e-3
"""Relative tolerance of the gamma bisection: gamma_opt (smallest verified gamma) is within 0.1 % of
the largest rejected one."""
GAMMA_FLOOR = 1e-8
"""Lowest gamma the bisection tries, relative to gamma_max (when the feedthrough bound is lower)."""
NORM_GRID_POINTS = 2000
"""Log-spaced frequencies of the norm measurement (:func:`peak_gain`), besides the poles'."""
NORM_REFINED_PEAKS = 4
"""Local maxima of the sampled response refined by a scalar search."""
NORM_RTOL = 1e-3
"""Relative difference within which ab13dd is said to agree with the measured norm."""


class InfeasibleSynthesis(RuntimeError):
    """No stabilising controller reaches gamma below the search bound."""


@dc.dataclass
class Zpk:
    """A SISO weight in zero-pole-gain form: gain * prod(s - z) / prod(s - p)."""

    gain: float
    zeros: list[float]
    poles: list[float]

    def ss(self):
        return control.ss(control.zpk(self.zeros, self.poles, self.gain))

    def validate(self, key):
        """Finite numbers (a NaN hangs slycot's realisation), a gain that is not zero, stable
        poles and no more zeros than poles; ParameterError naming ``key`` otherwise."""
        if not (math.isfinite(self.gain) and self.gain != 0.0):
            raise ParameterError(f"{key}.gain = {self.gain!r} must be a finite number other than 0")
        for name in ("zeros", "poles"):
            values = getattr(self, name)
            if not all(math.isfinite(v) for v in values):
                raise ParameterError(f"{key}.{name} = {values!r} must all be finite numbers")
        if any(p >= 0 for p in self.poles):
            raise ParameterError(f"{key}.poles = {self.poles!r} must all be < 0 (stable weight)")
        if len(self.zeros) > len(self.poles):
            raise ParameterError(f"{key}.zeros = {self.zeros!r}: more zeros than poles (improper)")


@dc.dataclass
class DesignUnits:
    deflection_m: float
    """The thesis's deflection unit in m (cm, Table 4.1)."""
    road_rate_m_per_s: float
    """The thesis's road height rate unit in m/s (cm/s, Table 4.1)."""


@dc.dataclass
class QuarterCarWeights:
    """Weights of the QA-SAVGS synthesis (seed 4.3.3's structure), in the thesis's design units. The
    values live in ``hinf_quarter_car.yaml`` (ours, retuned; :func:`load_weights`'s default) and
    ``hinf_quarter_car_thesis.yaml`` (seed 4.3.3 as published)."""

    w_perf1: Zpk
    """On tyre deflection."""
    w_perf2: Zpk
    """On sprung acceleration."""
    w_perf3: Zpk
    """On suspension deflection."""
    w_act1: Zpk
    """Shaping of the acceleration measurement (absorbed into the controller)."""
    w_act2: Zpk
    """Shaping of the deflection measurement (absorbed into the controller)."""
    w_act3: Zpk
    """On the link rate (control effort)."""
    w_dist1: float
    """Road height rate scaling."""
    w_dist2: float
    """External force scaling."""
    measurement_noise: float
    inner_loop_lag_hz: float
    """First-order lag of the inner position loop included in the synthesis plant (0 = ideal link
    velocity, as seed 4.3; the FE design of seed 6.2.2 uses W_lp = 17.8 Hz)."""
    loop_delay_s: float
    """Sampling delay of the implemented loop (first-order Pade) included in the synthesis plant."""
    link_washout_hz: float
    """Corner of the washout that pulls the integrated link reference back to the trim angle
    (theta_ref' = u - 2 pi f (theta_ref - theta_trim); ours, 0 = the thesis's pure integrator). In
    the synthesis plant it replaces the slow drift mode of the velocity-held link (about -1e-3
    rad/s), whose closeness to the imaginary axis otherwise ruins the conditioning of sb10ad."""
    gamma_max: float
    units: DesignUnits

    def validate(self):
        for key in ("w_perf1", "w_perf2", "w_perf3", "w_act1", "w_act2", "w_act3"):
            getattr(self, key).validate(key)
        if len(self.w_act3.zeros) != len(self.w_act3.poles) or self.w_act3.gain <= 0:
            raise ParameterError(f"w_act3 = {self.w_act3!r} must be biproper with a positive gain "
                                 "(D12 full column rank)")
        _positive("w_dist1", self.w_dist1, 1e6)
        _positive("w_dist2", self.w_dist2, 1e6)
        _positive("measurement_noise", self.measurement_noise, 1.0)
        _check("inner_loop_lag_hz", self.inner_loop_lag_hz, 0.0, 1e3)
        _check("loop_delay_s", self.loop_delay_s, 0.0, 0.05)
        _check("link_washout_hz", self.link_washout_hz, 0.0, 5.0)
        _check("gamma_max", self.gamma_max, 1.0, 1e8)
        _positive("units.deflection_m", self.units.deflection_m, 1.0)
        _positive("units.road_rate_m_per_s", self.units.road_rate_m_per_s, 1.0)
        return self


def load_weights(path: str | Path | None = None) -> QuarterCarWeights:
    return load_model_yaml(QuarterCarWeights, path or None, "hinf_quarter_car")


@dc.dataclass(frozen=True)
class PeakGain:
    """The H-infinity norm of a system as measured by :func:`peak_gain`."""

    norm: float
    """Largest singular value found over the evaluated frequencies (inf when unstable); with
    ``stop_above`` a lower bound that already reached it."""
    frequency_rad_per_s: float
    """Where ``norm`` is reached (inf: the feedthrough D)."""
    stable: bool
    """All poles in the open left half plane."""
    ab13dd: float = float("nan")
    """slycot's ab13dd value, the cross-check (nan when it fails or the system is unstable)."""

    @property
    def ab13dd_agrees(self) -> bool:
        return bool(abs(self.ab13dd - self.norm) <= NORM_RTOL * self.norm)

    def verifies(self, gamma: float) -> bool:
        """The system is stable and its norm is below ``gamma``."""
        return self.stable and self.norm < gamma


def peak_gain(sys: control.StateSpace, stop_above: float = math.inf) -> PeakGain:
    """H-infinity norm of a continuous ``sys``: the largest singular value of G(j omega), each one
    computed exactly (complex Schur form, a triangular solve per frequency), maximised over

    1. omega = infinity (D), 0, and the peak frequency reported by slycot's ab13dd;
    2. every pole's natural frequency and, for complex poles, omega_d +- |Re|/2 and +- |Re|
       (the width of a resonance peak, so no lightly damped peak falls between grid points);
    3. a log grid of ``NORM_GRID_POINTS`` from a hundredth of the slowest to a hundred times the
       fastest pole;

    then refined by a bounded scalar search around the ``NORM_REFINED_PEAKS`` highest local maxima.

    Why this and not ab13dd's number: ab13dd (a Hamiltonian bisection) is exact only as long as its
    Hamiltonian eigenvalues are well separated from the imaginary axis, and nothing in its output
    says when they are not; every number kept here is a singular value actually evaluated, so the
    measurement never reports a gain the response does not reach, and can only err low, by a peak
    narrower than all of the above. ab13dd still runs, for its peak frequency (stage 1) and as the
    cross-check kept in :attr:`PeakGain.ab13dd`: on every closed loop the three design bisections
    produce (thesis QCL, our rear corner, full car) the two agree within 2e-6. The stages stop as
    soon as a value reaches ``stop_above`` (a rejection needs no more)."""
    A, B, C, D = (np.asarray(x, dtype=float) for x in (sys.A, sys.B, sys.C, sys.D))
    n = A.shape[0]
    T, Z = scipy.linalg.schur(A, output="complex") if n else (np.zeros((0, 0)), np.zeros((0, 0)))
    poles = np.diag(T)
    if n and poles.real.max() >= 0:
        return PeakGain(math.inf, math.nan, False)
    CZ, ZB, diag = C @ Z, Z.conj().T @ B, np.diag_indices(n)
    M = np.asfortranarray(-T)

    def sigma(ws):
        """Largest singular value of G(j w) for each w of ``ws`` (w = inf: D)."""
        G = np.repeat(D[np.newaxis].astype(complex), len(ws), axis=0)
        for k, w in enumerate(ws):
            if np.isfinite(w):
                M[diag] = 1j * w - poles  # j w I - T, upper triangular
                X, _ = scipy.linalg.lapack.ztrtrs(M, ZB)
                G[k] += CZ @ X
        return np.linalg.svd(G, compute_uv=False)[:, 0] if G.size else np.zeros(len(ws))

    from slycot import ab13dd
    from slycot.exceptions import SlycotError

    try:
        ab, f_ab = ab13dd("C", "I", "S", "D", n, B.shape[1], C.shape[0], A, np.eye(n), B, C, D)
    except (SlycotError, ValueError):
        ab, f_ab = math.nan, math.nan
    found = {}  # omega -> sigma

    def evaluate(ws):
        new = sorted({float(w) for w in ws if not np.isnan(w)} - set(found))
        found.update(zip(new, sigma(new), strict=True))
        w = max(found, key=found.get)
        return found[w] >= stop_above, w

    lam = poles[np.abs(poles) > 0]
    wd, re = np.abs(lam.imag), np.abs(lam.real)
    lo = np.abs(lam).min() / 100 if lam.size else 1e-3
    hi = np.abs(lam).max() * 100 if lam.size else 1e3
    stages = [[math.inf, 0.0, f_ab],
              np.concatenate([np.abs(lam)] + [np.abs(wd + k * re)[wd > 0] for k in (-1, -.5, .5, 1)]),
              np.geomspace(lo, hi, NORM_GRID_POINTS)]
    for ws in stages:
        done, w_peak = evaluate(ws)
        if done:
            return PeakGain(found[w_peak], w_peak, True, float(ab))
    w = np.array(sorted(x for x in found if 0 < x < math.inf))
    s = np.array([found[x] for x in w])
    local = [k for k in range(1, len(w) - 1) if s[k] >= s[k - 1] and s[k] >= s[k + 1]]
    for k in sorted(local, key=lambda k: -s[k])[:NORM_REFINED_PEAKS]:
        res = scipy.optimize.minimize_scalar(lambda x: -sigma([10.0 ** x])[0], method="bounded",
                                             bounds=(np.log10(w[k - 1]), np.log10(w[k + 1])),
                                             options={"xatol": 1e-9})
        found[float(10.0 ** res.x)] = -float(res.fun)
    w_peak = max(found, key=found.get)
    return PeakGain(found[w_peak], w_peak, True, float(ab))


def hinf_norm(sys: control.StateSpace) -> float:
    """The H-infinity norm of ``sys`` by :func:`peak_gain` (inf when unstable)."""
    return peak_gain(sys).norm


def feedthrough_bound(P: control.StateSpace, nmeas: int, ncon: int) -> float:
    """Lower bound on gamma: at infinite frequency no controller moves the part of D11 outside the
    range of D12 or inside the kernel of D21 (Parrott), max(||U2' D11||, ||D11 V2||)."""
    nz, nw = P.noutputs - nmeas, P.ninputs - ncon
    D11, D12, D21 = P.D[:nz, :nw], P.D[:nz, nw:], P.D[nz:, :nw]
    U2, V2 = scipy.linalg.null_space(D12.T), scipy.linalg.null_space(D21)
    return max([0.0] + [float(np.linalg.norm(M, 2)) for M in (U2.T @ D11, D11 @ V2) if M.size])


@dc.dataclass
class HinfSolution:
    """A verified synthesis (:func:`solve_hinf`)."""

    K: control.StateSpace
    """sb10ad's central controller at ``gamma``, the K of F_l(P, K)."""
    gamma: float
    gamma_opt: float
    """Smallest gamma the bisection verified."""
    closed_loop: PeakGain
    """The measured norm of F_l(P, K): stable and below ``gamma``."""
    iterations: int
    """Number of gammas tried (sb10ad runs)."""
    unstable_poles_dropped: int = 0
    """Poles of the central controller in the right half plane that ``K`` leaves out (its stable
    part, :func:`solve_hinf`'s ``stable_controller``)."""


def solve_hinf(P: control.StateSpace, nmeas: int, ncon: int, gamma_max: float,
               relax: float | None = DESIGN_RELAXATION, tol: float = GAMMA_TOL,
               label: str = "the generalised plant", stable_controller: bool = True
               ) -> HinfSolution:
    """Verified H-infinity synthesis: our own bisection on gamma, each gamma checked.

    A gamma is accepted only if sb10ad (job 4, that gamma) returns its central controller K, K
    stabilises F_l(P, K) and the norm of F_l(P, K) measured by :func:`peak_gain` is below gamma.
    sb10ad's own bisection (job 1) is not used: it trusts Riccati solutions that are numerically
    singular and so accepts gammas far below the optimum (on the thesis QCL with the seed weights
    it reports 1.25 while the true optimum is 2.54; the controller it returns there reaches 3.0).

    1. gamma_max must be accepted, else :class:`InfeasibleSynthesis` names ``label`` and the bound;
    2. geometric bisection between :func:`feedthrough_bound` (at least ``GAMMA_FLOOR`` gamma_max)
       and gamma_max, until the smallest accepted gamma, gamma_opt, is within ``tol`` (relative)
       of the largest rejected one;
    3. the design gamma is ``relax`` x gamma_opt: the central controller a little away from the
       optimum, where the Riccati solutions are well conditioned and the design reproducible. With
       ``stable_controller`` (the default) the design's K is that central controller's stable part
       (:func:`savgs_drake.linear.lti.stable_part`) whenever it has poles in the right half
       plane. It is checked the same way; if it is rejected, gamma grows by further 2 % steps
       up to gamma_max (rejected there too: :class:`InfeasibleSynthesis`).

    Why the stable part: the quarter-car central controllers have two slow unstable poles (+0.07
    and +1.15 rad/s at the QA-SAVGS design) that only the loop's low-frequency gain holds; a 14 %
    loss of that gain (1.35 dB) frees them, and on the full car, where a corner's link moves its
    deflection less (the body is held by the other three corners), Q1- and Q2-SAVGS drifted at
    +0.1 to +0.9 /s. The stable part differs from the central controller only below ~0.3 Hz
    (measured) and its norm is ~2 % higher, so the design gamma is one or two steps up.

    ``relax=None`` returns the central controller at gamma_opt. Acceptance need not be monotone in
    gamma (a rejection above the optimum would only make gamma_opt pessimistic, never
    unverified)."""
    from slycot import sb10ad
    from slycot.exceptions import SlycotError

    if relax is not None and not (isinstance(relax, int | float) and math.isfinite(relax)
                                  and relax >= 1.0):
        raise ValueError(f"relax = {relax!r} is outside the allowed range [1, inf) (or None)")
    n, m, p = P.nstates, P.ninputs, P.noutputs
    what = f"{label} (P: {n} states, {m} inputs, {p} outputs, {nmeas} measurements, {ncon} controls)"
    iterations = 0

    def attempt(gamma, stable=False):
        """(K, closed-loop PeakGain, poles dropped) or (None, reason of the rejection, 0); with
        ``stable``, K is the central controller's stable part."""
        nonlocal iterations
        iterations += 1
        try:
            out = sb10ad(n, m, p, ncon, nmeas, gamma, P.A, P.B, P.C, P.D, job=4)
        except (SlycotError, ValueError) as err:
            return None, f"sb10ad returns no controller ({' '.join(str(err).split())[:120]})", 0
        K, dropped = control.ss(*out[1:5]), 0
        if stable:
            K, dropped = stable_part(K)
        cl = peak_gain(lft(P, K, nmeas, ncon), stop_above=gamma)
        if cl.verifies(gamma):
            return K, cl, dropped
        return None, ("the closed loop is unstable" if not cl.stable else
                      f"the closed-loop norm is {cl.norm:.6g} >= gamma"), 0

    top = attempt(gamma_max)
    if top[0] is None:
        raise InfeasibleSynthesis(f"no verified H-infinity controller for {what} with gamma <= "
                                  f"gamma_max = {gamma_max:g}: at gamma_max {top[1]}")
    lo, hi, best = max(feedthrough_bound(P, nmeas, ncon), GAMMA_FLOOR * gamma_max), gamma_max, top
    while hi > lo * (1 + tol):
        mid = math.sqrt(lo * hi)
        found = attempt(mid)
        if found[0] is None:
            lo = mid
        else:
            hi, best = mid, found
    gamma_opt = hi
    if relax is None:
        return HinfSolution(best[0], gamma_opt, gamma_opt, best[1], iterations, best[2])
    gamma = min(relax * gamma_opt, gamma_max)
    while True:
        K, cl, dropped = attempt(gamma, stable_controller)
        if K is not None or gamma >= gamma_max:
            break
        gamma = min(gamma * 1.02, gamma_max)
    if K is None:
        raise InfeasibleSynthesis(f"no verified H-infinity controller for {what}: from "
                                  f"{relax:g} x gamma_opt = {relax * gamma_opt:.6g} up to gamma_max "
                                  f"= {gamma_max:g}; at gamma_max {cl}")
    return HinfSolution(K, gamma, gamma_opt, cl, iterations, dropped)


def generalised_plant(lin: LinearCorner, w: QuarterCarWeights, *, channels: int = 0):
    """The weighted generalised plant of Fig 4.5 on the SI linearisation (see module docstring).

    Returns ``(P, G)``: P with inputs [w1, w2, n1, n2, u] and outputs [z1, z2, z3, z4, y1, y2];
    G the SI plant (with the inner-loop lag when ``inner_loop_lag_hz`` > 0). ``channels`` > 0:
    ``lin``'s first ``channels`` inputs and outputs are an uncertainty's (an
    :class:`~savgs_drake.linear.uncertainty.UncertainModel`'s w and z, SI), passed through as P's
    first inputs and outputs (and G's)."""
    cm, cm_s, r = w.units.deflection_m, w.units.road_rate_m_per_s, channels
    G = control.ss(lin.A, lin.B[:, :r + 3], lin.C[:r + 3], lin.D[:r + 3, :r + 3])
    if w.link_washout_hz > 0:
        G = with_link_washout(G, w.link_washout_hz)
    G = actuation_model(G, w.inner_loop_lag_hz, w.loop_delay_s, k=r + 2)
    # Thesis units: inputs [road rate cm/s, force N, link rate rad/s], outputs [cm, m/s^2, cm].
    Su = np.diag([1.0] * r + [cm_s * w.w_dist1, w.w_dist2, 1.0])
    Sy = np.diag([1.0] * r + [1 / cm, 1.0, 1 / cm])
    wd, zd = [f"wD{k}" for k in range(r)], [f"zD{k}" for k in range(r)]
    Gth = control.ss(G.A, G.B @ Su, Sy @ G.C, Sy @ G.D @ Su,
                     inputs=wd + ["w1", "w2", "u"], outputs=zd + ["tyre", "acc", "susp"])

    def named(zpk: Zpk, inp, out):
        sys = zpk.ss()
        return control.ss(sys.A, sys.B, sys.C, sys.D, inputs=[inp], outputs=[out])

    blocks = [Gth, named(w.w_perf1, "tyre", "z1"), named(w.w_perf2, "acc", "z2"),
              named(w.w_perf3, "susp", "z3"), named(w.w_act3, "u", "z4"),
              named(w.w_act1, "acc", "ya"), named(w.w_act2, "susp", "ys"),
              control.summing_junction(["ya", "n1"], "y1"), control.summing_junction(["ys", "n2"], "y2")]
    eps = w.measurement_noise
    noise = control.ss(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((2, 0)), eps * np.eye(2),
                       inputs=["e1", "e2"], outputs=["n1", "n2"])
    P = control.interconnect(blocks + [noise], inplist=wd + ["w1", "w2", "e1", "e2", "u"],
                             outlist=zd + ["z1", "z2", "z3", "z4", "y1", "y2"], check_unused=False)
    return control.ss(P.A, P.B, P.C, P.D), G


def with_input_lag(G: control.StateSpace, k: int, lag_hz: float) -> control.StateSpace:
    """``G`` with a first-order lag of corner ``lag_hz`` on input ``k`` (the inner loop)."""
    wl = 2 * np.pi * lag_hz
    n, m = G.nstates, G.ninputs
    A = np.block([[G.A, G.B[:, [k]]], [np.zeros((1, n)), -wl * np.ones((1, 1))]])
    B = np.vstack([G.B, np.zeros((1, m))])
    B[:n, k] = 0.0
    B[n, k] = wl
    C = np.hstack([G.C, G.D[:, [k]]])
    D = G.D.copy()
    D[:, k] = 0.0
    return control.ss(A, B, C, D)


def with_link_washout(G: control.StateSpace, washout_hz: float, count: int = 1) -> control.StateSpace:
    """Move the ``count`` slow real drift modes of the links (|lambda| < a tenth of the washout) to
    -2 pi washout_hz, in modal coordinates (the washout of the implemented references)."""
    w = 2 * np.pi * washout_hz
    lam, V = np.linalg.eig(G.A)
    slow = [k for k, x in enumerate(lam) if abs(x.imag) < 1e-9 and abs(x.real) < 0.1 * w]
    if len(slow) != count:
        raise ValueError(f"expected {count} slow link-drift mode(s), found {len(slow)}")
    lam = lam.copy()
    lam[slow] = -w
    A = (V @ np.diag(lam) @ np.linalg.inv(V)).real
    return control.ss(A, G.B, G.C, G.D)


def actuation_model(G: control.StateSpace, lag_hz: float, delay_s: float, k: int = 2
                    ) -> control.StateSpace:
    """``G`` with the inner-loop lag and a first-order Pade delay on its link-rate input ``k``."""
    if lag_hz > 0:
        G = with_input_lag(G, k, lag_hz)
    if delay_s > 0:
        num, den = control.pade(delay_s, 1)
        d = control.ss(control.tf(num, den))
        one = control.ss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[1.0]])
        G = control.series(control.append(*[d if i == k else one for i in range(G.ninputs)]), G)
    return G


def lft(P: control.StateSpace, K: control.StateSpace, nmeas: int, ncon: int):
    """Lower LFT F_l(P, K): python-control's, with the measurement and control counts named."""
    return P.lft(K, nu=ncon, ny=nmeas)


@dc.dataclass
class HinfDesign:
    """Result of a synthesis: the controller in SI and everything needed to check it."""

    gamma: float
    """Design gamma (1.1 x optimum); the closed loop's H-infinity norm is verified below it."""
    gamma_opt: float
    """Smallest gamma verified by the bisection of :func:`solve_hinf`."""
    K_inf: control.StateSpace
    """hinfsyn's controller: thesis units, input the shaped measurements (the K of F_l(P, K))."""
    K: control.StateSpace
    """Implemented controller (W_act absorbed), SI: inputs [sprung acceleration m/s^2, suspension
    deflection m] (deviations from trim), output link rate rad/s."""
    P: control.StateSpace
    """Generalised plant, inputs [w1, w2, n1, n2, u], outputs [z1, z2, z3, z4, y1, y2]."""
    plant_si: control.StateSpace
    """The SI plant used: inputs [road rate, force, link rate], outputs [tyre, acc, susp]."""
    weights: QuarterCarWeights
    closed_loop: PeakGain
    """The measured norm of F_l(P, K_inf) that verified ``gamma``."""
    iterations: int
    """Gammas tried by the synthesis."""
    unstable_poles_dropped: int = 0
    """Right-half-plane poles of the central controller left out of ``K_inf`` (its stable part)."""
    n_measurements = 2
    n_controls = 1

    @property
    def order(self):
        return self.K.nstates

    def as_json(self):
        return {"gamma": float(self.gamma), "gamma_opt": float(self.gamma_opt),
                "controller_order": self.order,
                "hinfsyn_order": self.K_inf.nstates, "plant_order": self.plant_si.nstates,
                **verification_json(self)}


def verification_json(design) -> dict:
    """How a design's gamma was verified (shared by the quarter- and full-car designs)."""
    cl = design.closed_loop
    return {"closed_loop_norm": cl.norm, "verified": cl.verifies(design.gamma),
            "ab13dd_norm": cl.ab13dd, "ab13dd_agrees": cl.ab13dd_agrees,
            "peak_frequency_hz": cl.frequency_rad_per_s / (2 * math.pi),
            "bisection_iterations": design.iterations,
            "unstable_poles_dropped": design.unstable_poles_dropped}


def design_quarter_car(lin: LinearCorner, weights: QuarterCarWeights | None = None, *,
                       relax: float = DESIGN_RELAXATION) -> HinfDesign:
    """Synthesise the QA-SAVGS controller on ``lin`` (our rear-corner linearisation), at ``relax``
    x the optimal gamma (:func:`solve_hinf`)."""
    w = (weights or load_weights()).validate()
    P, G = generalised_plant(lin, w)
    sol = solve_hinf(P, nmeas=2, ncon=1, gamma_max=w.gamma_max, relax=relax,
                     label=f"the quarter car ({lin.corner} corner)")
    # Absorb W_act1, W_act2 and return to SI inputs (deflection in m -> thesis cm).
    shaping = control.append(w.w_act1.ss(), w.w_act2.ss())
    K_th = control.series(shaping, sol.K)
    cm = w.units.deflection_m
    K = control.ss(K_th.A, K_th.B @ np.diag([1.0, 1 / cm]), K_th.C, K_th.D @ np.diag([1.0, 1 / cm]))
    return HinfDesign(gamma=sol.gamma, gamma_opt=sol.gamma_opt, K_inf=sol.K, K=K, P=P, plant_si=G,
                      weights=w, closed_loop=sol.closed_loop, iterations=sol.iterations,
                      unstable_poles_dropped=sol.unstable_poles_dropped)


def closed_loop_hinf_norm(design) -> float:
    """H-infinity norm of F_l(P, K_inf) of a quarter- or full-car design, re-measured by
    :func:`peak_gain` (inf when the loop is unstable)."""
    return hinf_norm(lft(design.P, design.K_inf, design.n_measurements, design.n_controls))
