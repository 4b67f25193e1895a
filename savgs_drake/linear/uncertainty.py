"""Uncertain linear models: each physical parameter a named block pulled out into an LFT.

The procedure (:func:`parametric_lft`), for a model (A, B, C, D) = S(p) built from named
parameters p (the hand-derived QECL and FECL: :mod:`savgs_drake.linear.qecl`,
:mod:`savgs_drake.linear.fecl`, whose parameters come from the Drake kinematics):

1. every uncertain parameter has a range [low, high] and a *form* in which S is affine: the
   parameter itself (a damper's coefficient, a tyre's stiffness) or its reciprocal (a mass or an
   inertia: the equations of motion divide by it); delta in [-1, 1] spans the range in that form,
   t(delta) = t_mid + t_half delta;
2. S_mid = S(every t at its middle) and, per parameter, S_k = (S(t_k high) - S(t_k low)) / 2, the
   others at their middle. S is checked to be affine: at delta_k = 1/2 the model must equal
   S_mid + S_k / 2 within 1e-9 (relative), else ValueError names the parameter;
3. S_k = L_k R_k by its SVD (rank r_k: the rows the parameter enters);
4. a force's coefficient divided by an inertia (c / m_s) is a product of two deltas:
   S_jk = delta_j delta_k L_j X_jk R_k, the inertia's channel reading the force's
   (z_j = R_j [x; u] + X_jk w_k, a feedthrough from w to z that is nilpotent). Any other product
   (two forces, two inertias, three parameters) is refused;
5. so S(delta) = S_mid + sum_k delta_k L_k R_k + sum_jk delta_j delta_k L_j X_jk R_k, exactly:
   the LFT with inputs [w, u], outputs [z, y], w = Delta z, Delta = diag(delta_k I_{r_k}),
   checked against the builder at three points inside the box.

A parameter entering r_k > 1 rows (a payload's mass in the heave equation and the heave
acceleration output) gives a repeated real scalar; the mu bound (SLICOT AB13MD) takes real blocks
as single scalars, so a repeated one is analysed as r_k independent scalars: a superset of the
physical set (conservative), stated in the analysis's output.

The nominal car is a point of the box (payload 0 is delta = -1, a damper scale of 1 delta = 0):
:meth:`UncertainModel.at` evaluates the LFT at physical values and returns today's model exactly
at the nominal ones (tests/test_uncertainty.py).

Unmodelled actuator dynamics (the inner loop's bandwidth and the loop's delay) are one complex
scalar per actuator: an input multiplicative uncertainty G_act (1 + W Delta), W the second-order
cover of the relative error (:func:`actuator_weight`).
"""


import dataclasses as dc
import math
from pathlib import Path

import control
import numpy as np
import scipy.optimize

from savgs_drake.params import ParameterError, _check, load_model_yaml

AFFINE_RTOL = 1e-9
RANK_RTOL = 1e-10
"""Singular values of S_k below this x the largest are zero (its rank)."""


@dc.dataclass
class RadiusOfGyration:
    roll: float
    pitch: float


@dc.dataclass
class UncertaintyRanges:
    """The ranges of ``uncertainty.yaml`` (see its comments): each [low, high]."""

    payload_share: list[float]
    payload_radius_of_gyration_m: RadiusOfGyration
    damper_scale: list[float]
    tyre_stiffness_scale: list[float]
    inner_loop_lag_hz: list[float]
    loop_delay_s: list[float]

    def validate(self):
        limits = {"payload_share": (0.0, 1.0), "damper_scale": (0.5, 3.0),
                  "tyre_stiffness_scale": (0.5, 2.0), "inner_loop_lag_hz": (1.0, 200.0),
                  "loop_delay_s": (0.0, 0.02)}
        for key, (lo, hi) in limits.items():
            r = getattr(self, key)
            if not (isinstance(r, list | tuple) and len(r) == 2):
                raise ParameterError(f"{key} = {r!r} must be a range [low, high]")
            _check(f"{key}[0]", float(r[0]), lo, hi)
            _check(f"{key}[1]", float(r[1]), float(r[0]), hi)
        _check("payload_radius_of_gyration_m.roll", self.payload_radius_of_gyration_m.roll, 0.0, 3.0)
        _check("payload_radius_of_gyration_m.pitch", self.payload_radius_of_gyration_m.pitch, 0.0, 3.0)
        return self


def load_uncertainty(path: str | Path | None = None) -> UncertaintyRanges:
    """``systems/models/uncertainty.yaml`` unless ``path``."""
    return load_model_yaml(UncertaintyRanges, path or None, "uncertainty").validate()


@dc.dataclass(frozen=True)
class Parameter:
    """One uncertain parameter: its name (a key of the model builder's parameters), range,
    nominal value and form (``"value"`` or ``"reciprocal"``, the one the model is affine in)."""

    name: str
    low: float
    high: float
    nominal: float
    form: str = "value"
    unit: str = ""

    def __post_init__(self):
        if self.form not in ("value", "reciprocal"):
            raise ValueError(f"{self.name}: form = {self.form!r} is not 'value' or 'reciprocal'")
        if not (self.low < self.high and self.low <= self.nominal <= self.high):
            raise ValueError(f"{self.name}: nominal {self.nominal!r} must lie in the range "
                             f"[{self.low!r}, {self.high!r}] (low < high)")
        if self.form == "reciprocal" and self.low <= 0:
            raise ValueError(f"{self.name}: a reciprocal form needs low > 0, got {self.low!r}")

    def _t(self, value):
        return 1.0 / value if self.form == "reciprocal" else value

    @property
    def t_mid(self):
        return (self._t(self.low) + self._t(self.high)) / 2

    @property
    def t_half(self):
        return (self._t(self.high) - self._t(self.low)) / 2

    def delta(self, value: float) -> float:
        """The normalised delta of a physical ``value`` (-1 at ``low``, 1 at ``high``, in either
        form)."""
        return (self._t(value) - self.t_mid) / self.t_half

    def value(self, delta: float) -> float:
        t = self.t_mid + self.t_half * delta
        return 1.0 / t if self.form == "reciprocal" else t


@dc.dataclass
class Block:
    """A parameter's channels in the LFT: ``start`` .. ``start + size`` of w and z."""

    parameter: Parameter
    start: int
    size: int


@dc.dataclass
class UncertainModel:
    """The LFT of :func:`parametric_lft`: state-space matrices with inputs [w (n_channels), model
    inputs] and outputs [z (n_channels), model outputs]; Delta = diag(delta_k I_{r_k})."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    blocks: list
    n_channels: int

    def names(self) -> list:
        """One name per channel: the parameter's, numbered when it has several."""
        out = []
        for b in self.blocks:
            out += [b.parameter.name] if b.size == 1 else [f"{b.parameter.name}[{i}]"
                                                          for i in range(b.size)]
        return out

    def deltas(self, values: dict | None = None) -> np.ndarray:
        """The channels' deltas for physical ``values`` (name -> value; the nominal otherwise)."""
        values = values or {}
        out = np.zeros(self.n_channels)
        for b in self.blocks:
            p = b.parameter
            out[b.start:b.start + b.size] = p.delta(values.get(p.name, p.nominal))
        return out

    def with_deltas(self, deltas) -> tuple:
        """(A, B, C, D) of the model with Delta = diag(``deltas``) closed (w = Delta z)."""
        # D11 (a force read by an inertia's channel) is nilpotent: I - Delta D11 is invertible.
        return close_channels(self.A, self.B, self.C, self.D, deltas)

    def at(self, values: dict | None = None) -> tuple:
        """(A, B, C, D) at physical ``values`` (name -> value; the nominal for the others)."""
        return self.with_deltas(self.deltas(values))


def close_channels(A, B, C, D, deltas) -> tuple:
    """(A, B, C, D) with its first len(``deltas``) inputs w and outputs z closed by the static
    w = diag(``deltas``) z: w = (I - Delta D11)^-1 Delta (C1 x + D12 u)."""
    r = len(deltas)
    d = np.diag(np.asarray(deltas, dtype=float))
    X = np.linalg.solve(np.eye(r) - d @ D[:r, :r], d)
    return (A + B[:, :r] @ X @ C[:r], B[:, r:] + B[:, :r] @ X @ D[:r, r:],
            C[r:] + D[r:, :r] @ X @ C[:r], D[r:, r:] + D[r:, :r] @ X @ D[:r, r:])


def parametric_lft(build, parameters: list, fixed: dict | None = None) -> UncertainModel:
    """The LFT of ``build(values) -> (A, B, C, D)`` in ``parameters`` (a list of
    :class:`Parameter`), the rest of ``build``'s keywords in ``fixed``; see the module docstring."""
    fixed = dict(fixed or {})

    def stack(deltas):
        values = {p.name: p.value(d) for p, d in zip(parameters, deltas, strict=True)}
        A, B, C, D = build(**fixed, **values)
        return np.block([[A, B], [C, D]]), A.shape[0], B.shape[1]

    n_par = len(parameters)

    def at(**set_deltas):
        d = np.zeros(n_par)
        for k, v in set_deltas.items():
            d[int(k[1:])] = v
        return stack(d)[0]

    S0, n, m = stack(np.zeros(n_par))
    scale = max(np.abs(S0).max(), 1e-300)
    singles, Ls, Rs = [], [], []
    for k, p in enumerate(parameters):
        Sk = (at(**{f"k{k}": 1.0}) - at(**{f"k{k}": -1.0})) / 2
        if np.abs(at(**{f"k{k}": 0.5}) - (S0 + Sk / 2)).max() > AFFINE_RTOL * scale:
            raise ValueError(f"the model is not affine in {p.name} ({p.form} form): it cannot be "
                             "pulled out exactly as one real block")
        U, sv, Vh = np.linalg.svd(Sk)
        r = int(np.sum(sv > RANK_RTOL * max(sv[0], 1e-300))) if sv.size else 0
        if r == 0:
            raise ValueError(f"the model does not depend on {p.name}")
        singles.append(Sk)
        Ls.append(U[:, :r] * np.sqrt(sv[:r]))
        Rs.append(np.sqrt(sv[:r])[:, None] * Vh[:r])
    # Products of an inertia's reciprocal and a force's coefficient (c / m): the inertia's block
    # reads the force's channel (a feedthrough from w_force to z_inertia).
    coupling = {}
    for j in range(n_par):
        for k in range(j + 1, n_par):
            Sjk = (at(**{f"k{j}": 1.0, f"k{k}": 1.0}) - at(**{f"k{j}": 1.0, f"k{k}": -1.0})
                   - at(**{f"k{j}": -1.0, f"k{k}": 1.0}) + at(**{f"k{j}": -1.0, f"k{k}": -1.0})) / 4
            if np.abs(Sjk).max() <= AFFINE_RTOL * scale:
                continue
            forms = (parameters[j].form, parameters[k].form)
            if sorted(forms) != ["reciprocal", "value"]:
                raise ValueError(f"the model couples {parameters[j].name} and {parameters[k].name} "
                                 "(both in the same form): no LFT of independent blocks")
            outer, inner = (j, k) if forms[0] == "reciprocal" else (k, j)
            X = np.linalg.pinv(Ls[outer]) @ Sjk @ np.linalg.pinv(Rs[inner])
            if np.abs(Ls[outer] @ X @ Rs[inner] - Sjk).max() > AFFINE_RTOL * scale:
                raise ValueError(f"the coupling of {parameters[outer].name} and "
                                 f"{parameters[inner].name} does not pass through their channels")
            coupling[outer, inner] = X
    blocks, start = [], 0
    for p, R in zip(parameters, Rs, strict=True):
        blocks.append(Block(p, start, R.shape[0]))
        start += R.shape[0]
    L, R = np.hstack(Ls), np.vstack(Rs)
    D11 = np.zeros((start, start))
    for (outer, inner), X in coupling.items():
        bo, bi = blocks[outer], blocks[inner]
        D11[bo.start:bo.start + bo.size, bi.start:bi.start + bi.size] = X
    A0, B0, C0, D0 = S0[:n, :n], S0[:n, n:], S0[n:, :n], S0[n:, n:]
    model = UncertainModel(A0, np.hstack([L[:n], B0]), np.vstack([R[:, :n], C0]),
                           np.block([[D11, R[:, n:]], [L[n:], D0]]), blocks, start)
    # The whole box, not just each parameter alone: a few fixed points against the builder.
    for d in np.random.default_rng(0).uniform(-1.0, 1.0, (3, n_par)):
        A, B, C, D = model.with_deltas(np.repeat(d, [b.size for b in blocks]))
        if np.abs(np.block([[A, B], [C, D]]) - stack(d)[0]).max() > 1e3 * AFFINE_RTOL * scale:
            raise ValueError("the model is not multi-affine in its parameters (a product of more "
                             "than an inertia and a force): no exact LFT")
    return model


def fecl_parameters_lft(p, ranges: UncertaintyRanges, payload_kg: tuple | None = None,
                        damper_scale: tuple | None = None) -> UncertainModel:
    """The FECL (:func:`savgs_drake.linear.fecl.fecl`, parameters ``p``) with payload (mass at the
    sprung centre of mass; pitch and roll inertia by ``ranges``' radii of gyration, each its own
    block), each corner's damper and each axle's tyre stiffness pulled out. ``payload_kg`` and
    ``damper_scale``: (low, high) instead of ``ranges``'."""
    from savgs_drake.linear.fecl import FeclParameters, fecl

    pay = tuple(payload_kg) if payload_kg is not None else tuple(
        s * p.ms for s in ranges.payload_share)
    dmp = tuple(damper_scale) if damper_scale is not None else tuple(ranges.damper_scale)
    tyr = tuple(ranges.tyre_stiffness_scale)
    rg = ranges.payload_radius_of_gyration_m
    params = [Parameter("sprung_mass_kg", p.ms + pay[0], p.ms + pay[1], p.ms, "reciprocal", "kg")]
    if rg.pitch > 0 and pay[1] > 0:
        params.append(Parameter("Iyy_kg_m2", p.Iyy + pay[0] * rg.pitch**2, p.Iyy + pay[1] * rg.pitch**2,
                                p.Iyy, "reciprocal", "kg m^2"))
    if rg.roll > 0 and pay[1] > 0:
        params.append(Parameter("Ixx_kg_m2", p.Ixx + pay[0] * rg.roll**2, p.Ixx + pay[1] * rg.roll**2,
                                p.Ixx, "reciprocal", "kg m^2"))
    corners = ("front_left", "front_right", "rear_left", "rear_right")
    for c in corners:
        base = p.c_f if c.startswith("front") else p.c_r
        params.append(Parameter(f"{c}_damper_Ns_per_m", dmp[0] * base, dmp[1] * base, base,
                                unit="N s/m"))
    for axle, base in (("front", p.kt_f), ("rear", p.kt_r)):
        params.append(Parameter(f"{axle}_tyre_stiffness_N_per_m", tyr[0] * base, tyr[1] * base,
                                base, unit="N/m"))

    def build(sprung_mass_kg, front_left_damper_Ns_per_m, front_right_damper_Ns_per_m,
              rear_left_damper_Ns_per_m, rear_right_damper_Ns_per_m, front_tyre_stiffness_N_per_m,
              rear_tyre_stiffness_N_per_m, Iyy_kg_m2=p.Iyy, Ixx_kg_m2=p.Ixx):
        dampers = {"front_left": front_left_damper_Ns_per_m,
                   "front_right": front_right_damper_Ns_per_m,
                   "rear_left": rear_left_damper_Ns_per_m, "rear_right": rear_right_damper_Ns_per_m}
        q = dc.replace(p, ms=sprung_mass_kg, Iyy=Iyy_kg_m2, Ixx=Ixx_kg_m2,
                       kt_f=front_tyre_stiffness_N_per_m, kt_r=rear_tyre_stiffness_N_per_m)
        model = fecl(q, dampers=dampers)
        return model.A, model.B, model.C, model.D

    assert isinstance(p, FeclParameters)
    return parametric_lft(build, params)


def qecl_lft(p: dict, ranges: UncertaintyRanges, payload_kg: tuple | None = None,
             damper_scale: tuple | None = None) -> UncertainModel:
    """The QECL (:func:`savgs_drake.linear.qecl.qecl`, parameters ``p`` as
    :func:`~savgs_drake.linear.qecl.corner_qecl` names them) with the corner's payload (a share of
    its sprung mass), damper and tyre stiffness pulled out; ``payload_kg`` and ``damper_scale``:
    (low, high) instead of ``ranges``'."""
    from savgs_drake.linear.qecl import qecl

    pay = tuple(payload_kg) if payload_kg is not None else tuple(s * p["ms"] for s in ranges.payload_share)
    dmp = tuple(damper_scale) if damper_scale is not None else tuple(ranges.damper_scale)
    tyr = tuple(ranges.tyre_stiffness_scale)
    params = [Parameter("m_s", p["ms"] + pay[0], p["ms"] + pay[1], p["ms"], "reciprocal", "kg"),
              Parameter("c_eq", dmp[0] * p["c_eq"], dmp[1] * p["c_eq"], p["c_eq"], unit="N s/m"),
              Parameter("k_t", tyr[0] * p["kt"], tyr[1] * p["kt"], p["kt"], unit="N/m")]
    return parametric_lft(qecl, params, fixed={"m_u": p["mu"], "k_eq": p["k_eq"], "c_t": p["ct"]})


@dc.dataclass
class ActuatorWeight:
    """The cover W(s) = gain prod(1 + s / z_i) / prod(1 + s / p_i) (real, stable, minimum phase)
    of the actuator's relative error |G(j w) / G_nom(j w) - 1| over the lag and delay ranges."""

    gain: float
    zeros_rad_per_s: tuple
    poles_rad_per_s: tuple
    worst_error: float
    """The largest relative error on the grid."""
    overbound: float
    """max |W| / error where the error exceeds 5 % of its largest: the cover's conservatism."""

    def ss(self) -> control.StateSpace:
        num, den = np.array([self.gain]), np.array([1.0])
        for z in self.zeros_rad_per_s:
            num = np.polymul(num, [1.0 / z, 1.0])
        for p in self.poles_rad_per_s:
            den = np.polymul(den, [1.0 / p, 1.0])
        return control.ss(control.tf(num, den))

    def as_json(self) -> dict:
        return {"gain": self.gain,
                "zeros_hz": [z / (2 * math.pi) for z in self.zeros_rad_per_s],
                "poles_hz": [p / (2 * math.pi) for p in self.poles_rad_per_s],
                "worst_relative_error": self.worst_error, "overbound": self.overbound}


def _first_order_lag(f_hz, s):
    return 1.0 / (s / (2 * np.pi * f_hz) + 1.0) if f_hz > 0 else np.ones_like(s)


def actuator_relative_error(nominal_lag_hz: float, nominal_delay_s: float,
                            ranges: UncertaintyRanges, w_rad: np.ndarray) -> np.ndarray:
    """The largest |G / G_nom - 1| at ``w_rad`` over a 9 x 9 grid of the box: G a first-order lag
    in ``ranges.inner_loop_lag_hz`` with a pure delay in ``ranges.loop_delay_s``; G_nom the lag at
    ``nominal_lag_hz`` with a first-order Pade of ``nominal_delay_s`` (as the synthesis plants
    carry it)."""
    s = 1j * np.asarray(w_rad, dtype=float)
    num, den = control.pade(nominal_delay_s, 1) if nominal_delay_s > 0 else ([1.0], [1.0])
    nominal = _first_order_lag(nominal_lag_hz, s) * np.polyval(num, s) / np.polyval(den, s)
    err = np.zeros(s.shape)
    for f in np.linspace(*ranges.inner_loop_lag_hz, 9):
        for tau in np.linspace(*ranges.loop_delay_s, 9):
            err = np.maximum(err, np.abs(_first_order_lag(f, s) * np.exp(-s * tau) / nominal - 1.0))
    return err


def actuator_weight(nominal_lag_hz: float, nominal_delay_s: float, ranges: UncertaintyRanges,
                    *, points: int = 400, margin: float = 1.02) -> ActuatorWeight:
    """A second-order cover of :func:`actuator_relative_error` from 0.01 to 10^4 Hz: the zeros
    and poles that minimise the largest overbound |W| / error where the error exceeds 5 % of its
    largest (plus a tenth of its mean log elsewhere), the gain the least that covers every grid
    point, times ``margin``. Nelder-Mead from a start set by the nominal lag (deterministic).

    A first-order cover is up to 2x over the error at 20-80 Hz, where the loop through the
    damper has its gain; this one stays within ~1.3x there."""
    w = np.geomspace(2 * np.pi * 1e-2, 2 * np.pi * 1e4, points)
    s = 1j * w
    err = actuator_relative_error(nominal_lag_hz, nominal_delay_s, ranges, w)
    if err.max() <= 0:
        raise ValueError("the actuator ranges hold only the nominal actuator: no uncertainty")
    keep, band = err > 1e-3 * err.max(), err > 0.05 * err.max()

    def shape(x):
        z, p = np.exp(x[:2]), np.exp(x[2:])
        return np.abs((1 + s / z[0]) * (1 + s / z[1]) / ((1 + s / p[0]) * (1 + s / p[1])))

    def cover(x):
        m = shape(x)
        return np.max(err[keep] / m[keep]) * m

    def cost(x):
        q = cover(x)[keep] / err[keep]
        return math.log(np.max(q[band[keep]])) + 0.1 * float(np.mean(np.log(q)))

    f0 = 2 * np.pi * nominal_lag_hz
    x0 = np.log([f0 / 60, 3.4 * f0, f0 / 1.8, 10.0 * f0])
    res = scipy.optimize.minimize(cost, x0, method="Nelder-Mead",
                                  options={"maxiter": 40000, "xatol": 1e-7, "fatol": 1e-10})
    x = res.x
    gain = margin * float(np.max(err[keep] / shape(x)[keep]))
    W = ActuatorWeight(gain, tuple(float(v) for v in np.exp(x[:2])),
                       tuple(float(v) for v in np.exp(x[2:])), float(err.max()), 0.0)
    Wm = np.abs(W.ss()(s)).ravel()
    if np.any(Wm < err):
        raise ArithmeticError("the fitted weight does not cover the actuator's relative error")
    return dc.replace(W, overbound=float(np.max(Wm[band] / err[band])))


def with_input_uncertainty(P: control.StateSpace, W: control.StateSpace, ncon: int) -> control.StateSpace:
    """``P`` (last ``ncon`` inputs the controls) with a multiplicative uncertainty (1 + W Delta_i)
    on each control: inputs [w_a (ncon), P's inputs], outputs [z_a (ncon), P's outputs], where
    z_a,i = W u_i and w_a,i adds to u_i (the uncertainty taken at the actuator model's input,
    the same set as at its output for a scalar actuator)."""
    m = P.ninputs
    Wd = control.append(*([W] * ncon)) if ncon > 1 else W
    # Outputs of the weights read the controls; their states are appended to P's.
    n, nw = P.nstates, Wd.nstates
    A = np.block([[P.A, np.zeros((n, nw))], [np.zeros((nw, n)), Wd.A]])
    Bw = np.vstack([P.B[:, m - ncon:], np.zeros((nw, ncon))])
    Bp = np.vstack([P.B, np.hstack([np.zeros((nw, m - ncon)), Wd.B])])
    B = np.hstack([Bw, Bp])
    Cz = np.hstack([np.zeros((ncon, n)), Wd.C])
    Cp = np.hstack([P.C, np.zeros((P.noutputs, nw))])
    C = np.vstack([Cz, Cp])
    Dz = np.hstack([np.zeros((ncon, ncon)), np.zeros((ncon, m - ncon)), Wd.D])
    Dp = np.hstack([P.D[:, m - ncon:], P.D])
    return control.ss(A, B, C, np.vstack([Dz, Dp]))
