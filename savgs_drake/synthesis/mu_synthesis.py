"""mu-synthesis by D-K iteration on a design's uncertain generalised plant.

The plant is a :class:`~savgs_drake.analysis.robust.RobustCase`'s (inputs [w_par, w_act, d, u],
outputs [z_par, z_act, e, y]: the uncertain model with the actuators' cover and the design's
weights), its errors e scaled by 1 / gamma_0 (the H-infinity design's gamma), so that
mu_RP < 1 is the H-infinity design's own performance level held over the uncertainty.

Each iteration (Doyle's D-K with complex D-scales; the *analysis* of every controller stays
mixed). The K steps see the actuators' complex blocks and the performance block; the real
parameters are left out of them (the nominal model) by default: scaled as complex blocks (the
usual simplification, ``real_blocks=True``) they made the K steps lower an all-complex bound that
is 20-30 % above the mixed one and raise the mixed mu_RP the acceptance measures (QA-SAVGS
1.164 -> 1.170, FE-SAVGS 1.106 -> 1.280 at the first step):

1. **D step**: on the frequency grid, AB13MD's scalings of N = F_l(P, K) for the structure of
   one complex scalar per uncertainty channel and a full performance block, normalised to the
   performance block's; each channel's d(w) fitted in log magnitude by a stable, minimum-phase
   D(s) of the lowest order (up to 4) that fits within 7 % where mu is high;
2. **K step**: the verified H-infinity synthesis (:func:`~savgs_drake.synthesis.hinf.solve_hinf`)
   on diag(D, I) P diag(D^-1, I);
3. **acceptance**: each new controller is measured, not trusted: its loop must be stable (else
   the iteration stops) and it is accepted if its *mixed* mu_RP peak on the grid is lower than
   the best so far by 1 %; the next D step starts from it either way, and after the last step the
   best accepted controller is returned. The first candidate is the H-infinity design itself,
   so mu-synthesis never returns a controller worse than it by this measure.
"""

import dataclasses as dc
import math

import control
import numpy as np
import scipy.optimize

from savgs_drake.analysis.mu import COMPLEX, Structure, mu_upper_bound
from savgs_drake.analysis.robust import RobustCase, _response, _rp_matrix, rp_bound, rs_bound
from savgs_drake.synthesis.hinf import peak_gain, solve_hinf

DK_FREQUENCIES_HZ = np.geomspace(1e-3, 150.0, 32)
"""From below the slowest closed-loop modes (the leaked integrators, ~1 mHz: a D-scale fitted
only above 0.1 Hz left the scaled loop its peak at DC) to beyond the loop's crossover."""
DK_ITERATIONS = 2
"""Measured on FE-SAVGS (4 steps): the first step lowered the mixed mu_RP 1.106 -> 1.082, the
next three did not (1.131, 1.200, 1.150: the D fits' misfit grows as the controller's order
does); on QA-SAVGS the first two steps 1.164 -> 1.135 -> 1.124 (accepted: the first)."""
DK_RELAXATION = 1.05
"""Each K step's gamma, x its optimum (a little away from the optimum, as the designs)."""
IMPROVEMENT = 0.01
MAX_D_ORDER = 4
FIT_WEIGHT_POWER = 4
"""The D fits weigh each frequency by (mu / its peak) to this power: the fit matters where mu is
near its peak, and hardly where it is low."""
D_FIT_TOL = 0.03
"""The D-scale fits' weighted worst misfit accepted, log10 (7 %)."""


@dc.dataclass
class MuStep:
    iteration: int
    hinf_gamma: float
    """The K step's verified gamma on the D-scaled plant (0 for the starting design)."""
    mu_rp_peak: float
    """Mixed mu_RP peak of the step's controller on the grid."""
    accepted: bool
    controller_order: int


@dc.dataclass
class MuSynthesis:
    K: control.StateSpace
    """The accepted controller (the K of F_l(P, K), the H-infinity design's inputs and outputs)."""
    steps: list
    mu_rp_peak: float
    """The accepted controller's mixed peaks on the D-K grid."""
    mu_rs_peak: float
    nominal_norm: float
    """||F_l(P, K)||_inf at the nominal car (the design's weighted norm, actuators nominal)."""
    gamma0: float

    def as_json(self) -> dict:
        return {"mu_rp_peak": self.mu_rp_peak, "mu_rs_peak": self.mu_rs_peak,
                "nominal_weighted_norm": self.nominal_norm, "gamma0": self.gamma0,
                "controller_order": self.K.nstates,
                "steps": [dc.asdict(s) for s in self.steps]}


def _complex_rp_structure(case: RobustCase, r: int) -> Structure:
    size = max(case.n_performance_out, case.n_performance_in)
    return Structure(tuple([(1, COMPLEX)] * r + [(size, COMPLEX)]))


def _mixed_rp_peak(case: RobustCase, frequencies_hz) -> float:
    """The mixed upper bound of mu_RP: its peak on the grid."""
    return max(rp_bound(case, M) for M in _response(case.N, 2 * np.pi * np.asarray(frequencies_hz)))


def _mixed_rs_peak(case: RobustCase, frequencies_hz) -> float:
    return max(rs_bound(case, M) for M in _response(case.N, 2 * np.pi * np.asarray(frequencies_hz)))


def d_scales(case: RobustCase, frequencies_hz, channels) -> tuple:
    """([frequency, channel], [frequency]): the D-scale of each of the uncertainty ``channels``
    (indices into w and z) relative to the performance block's, and the bound (AB13MD, every
    block complex, the other channels left out)."""
    r_all = case.n_real + case.n_actuators
    keep = list(channels) + list(range(r_all, case.N.ninputs))
    keep_out = list(channels) + list(range(r_all, case.N.noutputs))
    structure = _complex_rp_structure(case, len(channels))
    Nw = _response(case.N, 2 * np.pi * np.asarray(frequencies_hz))
    out, mu = np.zeros((len(Nw), len(channels))), np.zeros(len(Nw))
    for k, M in enumerate(Nw):
        square = _rp_matrix(M[np.ix_(keep_out, keep)], case, len(channels))
        mu[k], d, _ = mu_upper_bound(square, structure)
        out[k] = d[:len(channels)] / d[-1]
    return out, mu


def fit_d_scale(w_rad: np.ndarray, d: np.ndarray, weight: np.ndarray, *,
                max_order: int = MAX_D_ORDER) -> control.StateSpace:
    """A stable, minimum-phase k prod (s + z_i) / (s + p_i) fitting ``d`` at ``w_rad`` in log
    magnitude, least squares weighted by ``weight`` (the mu curve: a misfit matters where mu is
    high); the lowest order up to ``max_order`` whose weighted worst misfit is below
    :data:`D_FIT_TOL` (log10), else the best of ``max_order``. Every z_i and p_i within the
    grid's band (a pole or zero near s = 0 would break the scaled plant's imaginary-axis rank
    conditions). L-BFGS-B from zeros and poles spread over the band (deterministic)."""
    logd = np.log10(np.maximum(d, 1e-300))
    s = 1j * w_rad
    band = (math.log(w_rad[0]), math.log(w_rad[-1]))
    wts = np.asarray(weight, float) / max(float(np.max(weight)), 1e-300)

    def mag(x, n):
        z, p = np.exp(x[1:1 + n]), np.exp(x[1 + n:])
        out = np.full(s.shape, 10.0 ** x[0], complex)
        for zi, pi in zip(z, p, strict=True):
            out *= (s + zi) / (s + pi)
        return np.log10(np.abs(out))

    best = None
    for n in range(max_order + 1):
        def cost(x, n=n):
            return float(np.sum(wts * (mag(x, n) - logd) ** 2))

        starts = []
        grid = np.linspace(band[0] + 0.5, band[1] - 0.5, n) if n else np.zeros(0)
        starts.append(np.concatenate([[np.mean(logd)], grid, grid[::-1]]))
        starts.append(np.concatenate([[np.mean(logd)], grid, grid + 0.3]))
        starts.append(np.concatenate([[np.mean(logd)], grid + 0.3, grid]))
        bounds = [(float(logd.min()) - 6.0, float(logd.max()) + 6.0)] + [band] * (2 * n)
        fit = min((scipy.optimize.minimize(cost, x0, method="L-BFGS-B", bounds=bounds)
                   for x0 in starts), key=lambda r: r.fun)
        misfit = float(np.max(np.sqrt(wts) * np.abs(mag(fit.x, n) - logd)))
        best = (fit.x, n, misfit)
        if misfit < D_FIT_TOL:
            break
    x, n, _ = best
    num, den = np.array([10.0 ** x[0]]), np.array([1.0])
    for zi, pi in zip(np.exp(x[1:1 + n]), np.exp(x[1 + n:]), strict=True):
        num, den = np.polymul(num, [1.0, zi]), np.polymul(den, [1.0, pi])
    return control.ss(control.tf(num, den))


def _scaled_plant(case: RobustCase, D: list, channels) -> control.StateSpace:
    """diag(D, I / gamma_0 on e, I) P diag(D^-1, I, I) on the uncertainty ``channels`` (the
    others left out of P)."""
    P = case.P
    r_all = case.n_real + case.n_actuators
    ins = list(channels) + list(range(r_all, P.ninputs))
    outs = list(channels) + list(range(r_all, P.noutputs))
    P = control.ss(P.A, P.B[:, ins], P.C[outs], P.D[np.ix_(outs, ins)])

    def gains(values):
        return [control.ss([], [], [], [[v]]) for v in values]

    left = control.append(*D, *gains([1.0 / case.gamma] * case.n_performance_out),
                          *gains([1.0] * case.n_measurements))
    right = control.append(*[control.ss(control.tf(*_inverse(Di))) for Di in D],
                           *gains([1.0] * (case.n_performance_in + case.n_controls)))
    out = control.series(right, P, left)
    return control.ss(out.A, out.B, out.C, out.D)


def _inverse(Di: control.StateSpace):
    tf = control.tf(Di)
    return tf.den[0][0], tf.num[0][0]


def dk_iteration(case: RobustCase, K0: control.StateSpace, *, gamma_max: float,
                 frequencies_hz=DK_FREQUENCIES_HZ, iterations: int = DK_ITERATIONS,
                 max_d_order: int = MAX_D_ORDER, real_blocks: bool = False,
                 label: str = "mu-synthesis") -> MuSynthesis:
    """D-K iteration from the H-infinity design ``K0`` on ``case``'s uncertain plant (module
    docstring); ``gamma_max`` bounds each K step's search; ``max_d_order``: the D-scales' largest
    order; ``real_blocks``: the K steps scale the real parameters' channels too (as complex
    blocks; by default they see only the actuators' complex blocks, the acceptance measuring the
    mixed mu_RP over every block either way)."""
    f = np.asarray(frequencies_hz, dtype=float)
    channels = list(range(0 if real_blocks else case.n_real, case.n_real + case.n_actuators))
    gamma0 = case.gamma
    current = case.with_controller(K0)
    best_K, best_mu = K0, _mixed_rp_peak(current, f)
    steps = [MuStep(0, 0.0, best_mu, True, K0.nstates)]
    for it in range(1, iterations + 1):
        d, mu_c = d_scales(current, f, channels)
        D = [fit_d_scale(2 * np.pi * f, d[:, i], (mu_c / mu_c.max()) ** FIT_WEIGHT_POWER,
                         max_order=max_d_order)
             for i in range(d.shape[1])]
        sol = solve_hinf(_scaled_plant(current, D, channels), nmeas=case.n_measurements,
                         ncon=case.n_controls, gamma_max=gamma_max, relax=DK_RELAXATION,
                         label=f"{label}, D-K step {it}")
        candidate = case.with_controller(sol.K)
        stable = bool(np.all(np.linalg.eigvals(candidate.N.A).real < 0))
        mu = _mixed_rp_peak(candidate, f) if stable else math.inf
        accepted = stable and mu < best_mu * (1 - IMPROVEMENT)
        steps.append(MuStep(it, float(sol.gamma), float(mu), accepted, sol.K.nstates))
        if not stable:
            break
        if accepted:
            best_K, best_mu = sol.K, mu
        current = candidate
    final = case.with_controller(best_K)
    norm = peak_gain(final.plant_for(final.model.deltas())).norm
    return MuSynthesis(best_K, steps, float(best_mu), float(_mixed_rs_peak(final, f)), float(norm),
                       float(gamma0))
