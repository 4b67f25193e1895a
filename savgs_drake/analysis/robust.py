"""Robust stability and robust performance of a design by the structured singular value.

A :class:`RobustCase` is a design's closed loop N(s) = F_l(P_Delta, K) with its uncertainty
pulled out: P_Delta is the design's own generalised plant built on the uncertain model
(:mod:`savgs_drake.linear.uncertainty`; the QECL for the quarter car, the FECL for the full car:
the models whose parameters are named) with one multiplicative complex block per actuator
(:func:`~savgs_drake.linear.uncertainty.with_input_uncertainty`), K the design's controller.
Inputs [w_par (real channels), w_act (one per actuator), d (the design's disturbances and
noises)], outputs [z_par, z_act, e (the design's weighted errors)].

* **Robust stability**: mu of N_11 (the uncertainty channels) over frequency, for the mixed
  structure (real parameters, complex actuators) by AB13MD's upper bound, next to the same
  bound with every block complex (the real-versus-complex difference) and a lower bound (power
  iteration, :func:`savgs_drake.analysis.mu.mu_lower_bound`). mu_rs_peak < 1: stable for every
  parameter in its range and every actuator in its set, proven by the D-G scalings at the
  grid's frequencies.
* **Robust performance**: mu of the whole N with a full complex block from e to d, e scaled by
  1 / gamma (the design's gamma): mu_rp_peak < 1 means the design's own weighted norm stays
  below its gamma over the uncertainty.
* **Worst-case payload**: the payload in its range whose closed loop (other parameters
  nominal, actuators nominal) has the largest weighted norm (a grid, then a bounded search).
"""

import dataclasses as dc
import math

import control
import numpy as np
import scipy.optimize

from savgs_drake.analysis.mu import COMPLEX, REAL, Structure, mu_lower_bound, mu_upper_bound
from savgs_drake.linear.uncertainty import (
    UncertainModel,
    UncertaintyRanges,
    actuator_weight,
    close_channels,
    fecl_parameters_lft,
    qecl_lft,
    with_input_uncertainty,
)
from savgs_drake.progress import steps
from savgs_drake.synthesis.hinf import lft, peak_gain

FREQUENCIES_HZ = np.geomspace(0.05, 200.0, 80)
"""The mu grid: below the body modes to beyond the loop's crossover (the link's loop through the
damper reaches 50-100 Hz); each peak is then refined between its grid neighbours."""
WORST_CASE_GRID = 11


@dc.dataclass
class RobustCase:
    """One design's closed loop with its uncertainty pulled out (module docstring)."""

    label: str
    N: control.StateSpace
    model: UncertainModel
    n_actuators: int
    n_performance_out: int
    n_performance_in: int
    gamma: float
    plant_for: object
    """delta (the real channels' values) -> the closed loop with the parameters closed and the
    actuators nominal: inputs d, outputs e (for the worst case)."""
    payload_parameter: str
    payload_offset_kg: float
    """Payload = the parameter's value minus this (the sprung mass without payload)."""
    request: "UncertaintyRequest"
    weight: object
    """The actuators' :class:`~savgs_drake.linear.uncertainty.ActuatorWeight`."""
    P: control.StateSpace = None
    """The uncertain generalised plant N = F_l(P, K) closes: inputs [w_par, w_act, d, u],
    outputs [z_par, z_act, e, y]."""
    n_measurements: int = 0

    @property
    def n_controls(self) -> int:
        """One actuator block per control."""
        return self.n_actuators

    def with_controller(self, K: control.StateSpace, label: str | None = None) -> "RobustCase":
        """The same uncertain plant closed by another controller ``K``."""
        return closed_loop_case(label or self.label, self.P, K, self.model, self.request,
                                ncon=self.n_controls, nmeas=self.n_measurements,
                                n_perf_out=self.n_performance_out, n_perf_in=self.n_performance_in,
                                gamma=self.gamma, weight=self.weight,
                                payload_parameter=self.payload_parameter,
                                payload_offset_kg=self.payload_offset_kg, augmented=True)

    @property
    def n_real(self):
        return self.model.n_channels

    def rs_structure(self, complex_only: bool = False) -> Structure:
        kind = COMPLEX if complex_only else REAL
        return Structure(tuple([(1, kind)] * self.n_real + [(1, COMPLEX)] * self.n_actuators))

    def rp_structure(self) -> Structure:
        size = max(self.n_performance_out, self.n_performance_in)
        return Structure(self.rs_structure().blocks + ((size, COMPLEX),))


def _response(N: control.StateSpace, w_rad: np.ndarray) -> np.ndarray:
    """N(j w) stacked [frequency, out, in]."""
    resp = N(1j * w_rad)
    return np.moveaxis(np.atleast_3d(resp), -1, 0)


def _rp_matrix(Nw: np.ndarray, case: RobustCase, r: int | None = None) -> np.ndarray:
    """N(j w) (its first ``r`` rows and columns uncertainty channels, all of the case's when
    None) with e scaled by 1 / gamma and padded square for the performance block."""
    r = case.n_real + case.n_actuators if r is None else r
    M = Nw.copy()
    M[r:] /= case.gamma
    size = max(case.n_performance_out, case.n_performance_in)
    out = np.zeros((r + size, r + size), complex)
    out[:M.shape[0], :M.shape[1]] = M
    return out


def rs_bound(case: RobustCase, M: np.ndarray) -> float:
    """The mixed upper bound of mu_RS at one frequency (``M`` = N(j w))."""
    r = case.n_real + case.n_actuators
    return mu_upper_bound(M[:r, :r], case.rs_structure())[0]


def rp_bound(case: RobustCase, M: np.ndarray) -> float:
    """The mixed upper bound of mu_RP at one frequency (``M`` = N(j w))."""
    return mu_upper_bound(_rp_matrix(M, case), case.rp_structure())[0]


def frequency_grid(points: int) -> np.ndarray:
    """A log grid of ``points`` over :data:`FREQUENCIES_HZ`' span (Hz)."""
    return np.geomspace(FREQUENCIES_HZ[0], FREQUENCIES_HZ[-1], int(points))


@dc.dataclass
class RobustResult:
    label: str
    frequencies_hz: np.ndarray
    mu_rs: np.ndarray
    """Mixed upper bound of robust stability at each frequency."""
    mu_rs_complex: np.ndarray
    """The same bound with the real blocks taken complex."""
    mu_rs_lower: np.ndarray
    mu_rp: np.ndarray
    nominal_performance: float
    """||F_l(P, K)||_inf / gamma at the nominal car (the RP's floor)."""
    worst_case_payload_kg: float
    worst_case_norm: float
    """The weighted norm / gamma at the worst-case payload."""
    payload_range_kg: tuple
    damper_range: tuple
    blocks: list
    actuator_weight: dict
    nominally_stable: bool
    rs_peak: tuple
    """(mu, frequency Hz): the robust-stability peak, refined between its grid neighbours."""
    rp_peak: tuple

    def _peak(self, values):
        k = int(np.argmax(values))
        return float(values[k]), float(self.frequencies_hz[k])

    def as_json(self) -> dict:
        rs, f_rs = self.rs_peak
        rp, f_rp = self.rp_peak
        lower, f_lo = self._peak(self.mu_rs_lower)
        cplx, _ = self._peak(self.mu_rs_complex)
        return {"scheme": self.label, "mu_rs_peak": rs, "mu_rs_peak_frequency_hz": f_rs,
                "mu_rs_lower_peak": lower, "mu_rs_lower_peak_frequency_hz": f_lo,
                "mu_rs_complex_peak": cplx, "mu_rp_peak": rp, "mu_rp_peak_frequency_hz": f_rp,
                "nominal_performance": self.nominal_performance,
                "worst_case_payload_kg": self.worst_case_payload_kg,
                "worst_case_performance": (self.worst_case_norm if math.isfinite(self.worst_case_norm)
                                           else None),
                "worst_case_payload_stable": math.isfinite(self.worst_case_norm),
                "robustly_stable": bool(self.nominally_stable and rs < 1.0),
                "robust_performance": bool(self.nominally_stable and rp < 1.0),
                "nominally_stable": self.nominally_stable,
                "payload_range_kg": list(self.payload_range_kg),
                "damper_range": list(self.damper_range), "blocks": self.blocks,
                "actuator_weight": self.actuator_weight,
                "frequency_grid_hz": [float(self.frequencies_hz[0]), float(self.frequencies_hz[-1]),
                                      len(self.frequencies_hz)]}

    def curves(self) -> dict:
        """The mu curves against frequency (``--save``)."""
        return {"frequency_hz": self.frequencies_hz, "mu_rs_upper": self.mu_rs,
                "mu_rs_complex_upper": self.mu_rs_complex, "mu_rs_lower": self.mu_rs_lower,
                "mu_rp_upper": self.mu_rp}


def analyse(case: RobustCase, frequencies_hz=FREQUENCIES_HZ) -> RobustResult:
    """mu_RS (mixed, complex-only, lower) and mu_RP of ``case`` over ``frequencies_hz``; the
    worst-case payload; see the module docstring."""
    f = np.asarray(frequencies_hz, dtype=float)
    stable = bool(np.all(np.linalg.eigvals(case.N.A).real < 0))
    r = case.n_real + case.n_actuators
    rs_s, rs_c = case.rs_structure(), case.rs_structure(True)
    Nw = _response(case.N, 2 * np.pi * f)
    mu_rs, mu_c, mu_lo, mu_rp = (np.zeros(len(f)) for _ in range(4))
    for k, M in enumerate(steps(Nw, len(f), f"mu of {case.label}", "frequency")):
        mu_rs[k], mu_rp[k] = rs_bound(case, M), rp_bound(case, M)
        mu_c[k] = mu_upper_bound(M[:r, :r], rs_c)[0]
        mu_lo[k] = mu_lower_bound(M[:r, :r], rs_s, starts=4)[0]
    rs_peak, rp_peak = (_refined_peak(case.N, f, values, lambda M, b=bound: b(case, M))
                        for values, bound in ((mu_rs, rs_bound), (mu_rp, rp_bound)))
    nominal = case.plant_for(case.model.deltas())
    nominal_perf = peak_gain(nominal).norm / case.gamma
    wc_kg, wc_norm = worst_case_payload(case)
    blocks = [{"name": b.parameter.name, "kind": REAL, "channels": b.size, "low": b.parameter.low,
               "high": b.parameter.high, "nominal": b.parameter.nominal, "unit": b.parameter.unit}
              for b in case.model.blocks]
    ranges = case.request.ranges
    blocks.append({"name": "actuator", "kind": COMPLEX, "channels": case.n_actuators,
                   "inner_loop_lag_hz": list(ranges.inner_loop_lag_hz),
                   "loop_delay_s": list(ranges.loop_delay_s)})
    return RobustResult(case.label, f, mu_rs, mu_c, mu_lo, mu_rp, float(nominal_perf), wc_kg,
                        wc_norm, case.request.payload_range_kg, case.request.damper_range, blocks,
                        case.weight.as_json(), stable, rs_peak, rp_peak)


def _refined_peak(N, f, values, bound) -> tuple:
    """(peak, frequency Hz) of ``bound(N(j 2 pi f))``: the grid's largest, refined by a bounded
    search in log frequency between its neighbours."""
    k = int(np.argmax(values))
    best = (float(values[k]), float(f[k]))
    lo, hi = np.log(f[max(k - 1, 0)]), np.log(f[min(k + 1, len(f) - 1)])
    if hi <= lo:
        return best

    def minus(logf):
        return -bound(_response(N, np.array([2 * np.pi * math.exp(logf)]))[0])

    res = scipy.optimize.minimize_scalar(minus, bounds=(lo, hi), method="bounded",
                                         options={"xatol": 1e-3, "maxiter": 20})
    return (float(-res.fun), float(math.exp(res.x))) if -res.fun > best[0] else best


def allpass_realisation(value: complex, w_rad: float) -> control.StateSpace:
    """A stable real-rational scalar of constant gain |``value``| equal to ``value`` at
    s = j ``w_rad``: +-|value| (a - s) / (a + s), its H-infinity norm |value| (a real value: a
    constant)."""
    mag, phase = abs(value), float(np.angle(value))
    if mag == 0.0 or abs(math.sin(phase)) < 1e-12:
        return control.ss([], [], [], [[float(np.real(value))]])
    sign = 1.0
    if phase > 0:  # -(a - s)/(a + s) has phase pi - 2 atan(w / a)
        sign, phase = -1.0, phase - math.pi
    a = w_rad / math.tan(-phase / 2.0)
    return control.ss(control.tf([-sign * mag, sign * mag * a], [1.0, a]))


def destabilising_perturbation(case: RobustCase, frequency_hz: float) -> tuple:
    """(mu lower bound, Delta(s)): the power iteration's perturbation at ``frequency_hz`` realised
    as a real-rational Delta(s) of the case's structure (each complex scalar an all-pass of its
    gain, :func:`allpass_realisation`; each real one a constant) with ||Delta||_inf = 1 / bound:
    closing it around N's uncertainty channels puts a pole at j 2 pi ``frequency_hz``."""
    r = case.n_real + case.n_actuators
    w = 2 * np.pi * float(frequency_hz)
    M = _response(case.N, np.array([w]))[0][:r, :r]
    bound, delta = mu_lower_bound(M, case.rs_structure(), starts=8)
    if delta is None:
        raise ArithmeticError(f"no destabilising perturbation found at {frequency_hz:g} Hz")
    blocks = [allpass_realisation(complex(delta[k, k]), w) for k in range(r)]
    return bound, control.append(*blocks)


def close_uncertainty(case: RobustCase, Delta: control.StateSpace) -> control.StateSpace:
    """N with ``Delta`` closed around its uncertainty channels (upper LFT): inputs d, outputs e."""
    return _upper_lft(case.N, Delta, case.n_real + case.n_actuators)


def _upper_lft(N: control.StateSpace, Delta: control.StateSpace, r: int) -> control.StateSpace:
    # F_u(N, Delta) = F_l of N with its channel order swapped.
    m, p = N.ninputs, N.noutputs
    ins = list(range(r, m)) + list(range(r))
    outs = list(range(r, p)) + list(range(r))
    Ns = control.ss(N.A, N.B[:, ins], N.C[outs], N.D[np.ix_(outs, ins)])
    return Ns.lft(Delta, nu=r, ny=r)


def worst_case_payload(case: RobustCase) -> tuple:
    """(payload kg, weighted norm / gamma): the payload of the case's range (the other parameters
    nominal) with the largest weighted closed-loop norm; inf when a payload destabilises."""
    block = next(b for b in case.model.blocks if b.parameter.name == case.payload_parameter)
    p = block.parameter

    def norm(value):
        d = case.model.deltas({p.name: value, **_payload_inertias(case, value)})
        return peak_gain(case.plant_for(d)).norm / case.gamma

    grid = np.linspace(p.low, p.high, WORST_CASE_GRID)
    values = [norm(v) for v in grid]
    k = int(np.argmax(values))
    best_v, best = float(grid[k]), float(values[k])
    if math.isfinite(best) and 0 < k < len(grid) - 1:
        res = scipy.optimize.minimize_scalar(lambda v: -norm(v), bounds=(grid[k - 1], grid[k + 1]),
                                             method="bounded", options={"xatol": 1e-3 * (p.high - p.low)})
        if -res.fun > best:
            best_v, best = float(res.x), float(-res.fun)
    return best_v - case.payload_offset_kg, best


def _payload_inertias(case: RobustCase, mass_value: float) -> dict:
    """The inertia parameters that go with a payload of the mass parameter's ``mass_value``
    (their ranges scale with the payload, so the same share of each range)."""
    mass = next(b.parameter for b in case.model.blocks if b.parameter.name == case.payload_parameter)
    share = (mass_value - mass.low) / (mass.high - mass.low)
    out = {}
    for b in case.model.blocks:
        q = b.parameter
        if q.name in ("Iyy_kg_m2", "Ixx_kg_m2"):
            out[q.name] = q.low + share * (q.high - q.low)
    return out


def closed_loop_case(label, P_delta, K, model: UncertainModel, request: "UncertaintyRequest", *,
                     ncon, nmeas, n_perf_out, n_perf_in, gamma, weight, payload_parameter,
                     payload_offset_kg, augmented: bool = False) -> RobustCase:
    """The :class:`RobustCase` of a generalised plant ``P_delta`` (first inputs and outputs the
    model's real channels) and the design's controller ``K`` (the K of F_l(P, K)); the actuator
    blocks added with ``weight`` (:func:`actuator_weight`). ``augmented``: ``P_delta`` already
    has them (a case's own :attr:`RobustCase.P`)."""
    r = model.n_channels
    if augmented:
        Pa = P_delta
    else:
        Pa = with_input_uncertainty(P_delta, weight.ss(), ncon)
        # Order the channels [w_par, w_act, d] / [z_par, z_act, e]: with_input_uncertainty put
        # the actuators first.
        m, p = Pa.ninputs, Pa.noutputs
        in_order = list(range(ncon, ncon + r)) + list(range(ncon)) + list(range(ncon + r, m))
        out_order = list(range(ncon, ncon + r)) + list(range(ncon)) + list(range(ncon + r, p))
        Pa = control.ss(Pa.A, Pa.B[:, in_order], Pa.C[out_order], Pa.D[np.ix_(out_order, in_order)])
    N = lft(Pa, K, nmeas, ncon)
    N = control.ss(N.A, N.B, N.C, N.D)
    keep_in = list(range(r)) + list(range(r + ncon, N.ninputs))
    keep_out = list(range(r)) + list(range(r + ncon, N.noutputs))
    # N without the actuator channels (actuators nominal): its real channels then closed.
    N_par = (N.A, N.B[:, keep_in], N.C[keep_out], N.D[np.ix_(keep_out, keep_in)])

    def plant_for(deltas):
        """Close the real channels at ``deltas`` (actuators nominal): d -> e."""
        return control.ss(*close_channels(*N_par, deltas))

    return RobustCase(label, N, model, ncon, n_perf_out, n_perf_in, gamma, plant_for,
                      payload_parameter, payload_offset_kg, request, weight, Pa, nmeas)


@dc.dataclass(frozen=True)
class UncertaintyRequest:
    """What a scheme's robust case is built for: the ranges (``uncertainty.yaml``), and the
    payload (kg, added) and damper-scale ranges, None for ``ranges``' shares of the car's own
    sprung mass."""

    ranges: UncertaintyRanges
    payload_range_kg: tuple | None = None
    damper_range: tuple | None = None

    def resolved(self, sprung_mass_kg: float) -> "UncertaintyRequest":
        pay = self.payload_range_kg or tuple(s * sprung_mass_kg for s in self.ranges.payload_share)
        dmp = self.damper_range or tuple(self.ranges.damper_scale)
        return UncertaintyRequest(self.ranges, tuple(float(v) for v in pay),
                                  tuple(float(v) for v in dmp))


def quarter_car_case(label: str, design, qecl_parameters: dict, request: UncertaintyRequest
                     ) -> RobustCase:
    """The quarter car's case: ``design`` (a :class:`~savgs_drake.synthesis.hinf.HinfDesign`)'s
    controller on the corner's QECL (``qecl_parameters`` as
    :func:`~savgs_drake.linear.qecl.corner_qecl` names them, with ``alpha``) with its sprung
    mass, damper and tyre stiffness pulled out (:func:`qecl_lft`), the link-rate input scaled by
    -alpha as the Q2-SAVGS design takes it, and the design's weights."""
    from savgs_drake.linear.corner import LinearCorner
    from savgs_drake.synthesis import hinf

    p = qecl_parameters
    request = request.resolved(p["ms"])
    U = qecl_lft(p, request.ranges, payload_kg=request.payload_range_kg,
                 damper_scale=request.damper_range)
    r = U.n_channels
    scale = np.diag([1.0] * (r + 2) + [-p["alpha"]])  # z_lin rate = -alpha v
    lin = LinearCorner(corner="QECL", angle_deg=float(p.get("angle_deg", 90.0)), A=U.A,
                       B=U.B @ scale, C=U.C, D=U.D @ scale, inputs=[], outputs=[], discrete=None)
    P, _ = hinf.generalised_plant(lin, design.weights, channels=r)
    w = design.weights
    W = actuator_weight(w.inner_loop_lag_hz, w.loop_delay_s, request.ranges)
    return closed_loop_case(label, P, design.K_inf, U, request, ncon=1, nmeas=2, n_perf_out=4,
                            n_perf_in=4, gamma=design.gamma, weight=W, payload_parameter="m_s",
                            payload_offset_kg=p["ms"])


def full_car_case(label: str, design, model, request: UncertaintyRequest) -> RobustCase:
    """The full car's case: ``design`` (a :class:`~savgs_drake.synthesis.hinf_fe_savgs.FeDesign`)'s
    controller on the FECL ``model`` with the payload (mass, pitch and roll inertia), each
    corner's damper and each axle's tyre stiffness pulled out (:func:`fecl_parameters_lft`)."""
    from savgs_drake.linear.fecl import Fecl
    from savgs_drake.synthesis import hinf_fe_savgs as fe

    q = model.parameters
    request = request.resolved(q.ms)
    U = fecl_parameters_lft(q, request.ranges, payload_kg=request.payload_range_kg,
                            damper_scale=request.damper_range)
    P = fe.generalised_plant(Fecl(q, U.A, U.B, U.C, U.D), design.weights, channels=U.n_channels)
    w = design.weights
    W = actuator_weight(w.actuator_lag_hz, w.loop_delay_s, request.ranges)
    n_perf_in = P.ninputs - U.n_channels - fe.N_CORNERS
    n_perf_out = P.noutputs - U.n_channels - fe.N_MEASUREMENTS
    return closed_loop_case(label, P, design.K_inf, U, request, ncon=fe.N_CORNERS,
                            nmeas=fe.N_MEASUREMENTS, n_perf_out=n_perf_out, n_perf_in=n_perf_in,
                            gamma=design.gamma, weight=W, payload_parameter="sprung_mass_kg",
                            payload_offset_kg=q.ms)


__all__ = ["RobustCase", "RobustResult", "UncertaintyRequest", "allpass_realisation", "analyse",
           "close_uncertainty", "closed_loop_case", "destabilising_perturbation",
           "full_car_case", "quarter_car_case", "worst_case_payload"]
