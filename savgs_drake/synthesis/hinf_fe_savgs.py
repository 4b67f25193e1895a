"""FE-SAVGS: the full-car H-infinity synthesis on the FECL (seed 6.2, Fig 6.6).

    d = [z_lin^(e) refs x4 (W_ref), road rates x4 (W_rd), T_p (W_tqp), T_r (W_tqr)]     (10)
    z = [u x4 (W_act), tracking errors x4 (W_trk), tyre deflections x4 (W_td),
         z_CM'' (W_cmv), theta'' (W_cmp), phi'' (W_cmr)]                                  (15)
    y = [tracking errors x4 through M = 8/s, dl_s' x4, z_CM'', theta'', phi''] + noise     (11)
    u = z_lin rate commands x4, reaching the FECL's z_lin rates through W_lp (17.8 Hz)

The tracking-error integrators M are absorbed into the implemented controller (:class:`FeDesign`
``K``: from the raw measurements to the z_lin rate commands). Signals in SI and in the FECL's
(Drake's) axes. Ours, because the published problem has no solution as posed:

* the FECL driven by road *rates* has a pure integrator no actuator reaches: the road warp (the
  one combination of the four tyre and suspension deflections the body cannot follow; rank
  [A, B2] = 18 of 19), so (A, B2) is not stabilisable. It leaks at ``road_warp_leak_hz``;
* M = 8/s puts a pole at s = 0 that no performance output sees, so [A - j0 I, B2; C1, D12] loses
  rank: M leaks at ``tracking_integrator_leak_hz``;
* the z_lin integrators are reached by no disturbance ([A - j0 I, B1; C2, D21] loses rank): a
  small actuator disturbance (``actuator_noise``, what the inner loops do not track) enters with
  the commands;
* measurement noise makes D21 full row rank.
"""

import dataclasses as dc
from pathlib import Path

import control
import numpy as np

from savgs_drake.linear.fecl import Fecl
from savgs_drake.params import _check, _positive, load_model_yaml
from savgs_drake.synthesis.hinf import PeakGain, Zpk, lft, peak_gain, solve_hinf, verification_json

N_CORNERS = 4
N_MEASUREMENTS = 11


@dc.dataclass
class FeWeights:
    """FE-SAVGS weights; values in ``hinf_fe_savgs_thesis.yaml`` (seed 6.2.2 as published)."""

    w_ref: Zpk
    w_rd: Zpk
    w_tqp: float
    w_tqr: float
    w_act: Zpk
    w_trk: Zpk
    w_td: Zpk
    w_cmv: Zpk
    w_cmp: Zpk
    w_cmr: Zpk
    tracking_integrator_gain: float
    tracking_integrator_leak_hz: float
    road_warp_leak_hz: float
    actuator_lag_hz: float
    loop_delay_s: float
    """Ours (the ``hinf_fe_savgs.yaml`` set): the sampled loop's delay, a first-order Pade after
    W_lp, as the F-SAVGS and QA-SAVGS plants carry it. Zero in the thesis set."""
    actuator_noise: float
    measurement_noise: float
    gamma_max: float

    def validate(self):
        for key in ("w_ref", "w_rd", "w_act", "w_trk", "w_td", "w_cmv", "w_cmp", "w_cmr"):
            getattr(self, key).validate(key)
        _positive("w_tqp", self.w_tqp, 1e6)
        _positive("w_tqr", self.w_tqr, 1e6)
        _positive("tracking_integrator_gain", self.tracking_integrator_gain, 1e3)
        _positive("tracking_integrator_leak_hz", self.tracking_integrator_leak_hz, 1.0)
        _positive("road_warp_leak_hz", self.road_warp_leak_hz, 1.0)
        _check("actuator_lag_hz", self.actuator_lag_hz, 0.0, 1e3)
        _check("loop_delay_s", self.loop_delay_s, 0.0, 0.05)
        _positive("measurement_noise", self.measurement_noise, 1.0)
        _positive("actuator_noise", self.actuator_noise, 1.0)
        _check("gamma_max", self.gamma_max, 1.0, 1e8)
        return self


def load_fe_weights(path: str | Path | None = None) -> FeWeights:
    """``hinf_fe_savgs.yaml`` (the set used) unless ``path``; ``hinf_fe_savgs_thesis.yaml`` is the
    published one."""
    return load_model_yaml(FeWeights, path or None, "hinf_fe_savgs")


@dc.dataclass
class FeDesign:
    gamma: float
    gamma_opt: float
    K_inf: control.StateSpace
    """hinfsyn's controller, on the measurements with the tracking errors already integrated (M)."""
    K: control.StateSpace
    """Implemented controller: inputs [4 tracking errors z_lin^(e) - z_lin (m), 4 suspension
    extension rates (m/s), heave (m/s^2), pitch and roll (rad/s^2) accelerations] (deviations from
    the trim), outputs the 4 z_lin rate commands (m/s)."""
    P: control.StateSpace
    weights: FeWeights
    closed_loop: PeakGain
    iterations: int
    unstable_poles_dropped: int = 0
    """Right-half-plane poles of the central controller left out (:func:`hinf.solve_hinf`)."""
    n_measurements = N_MEASUREMENTS
    n_controls = N_CORNERS

    def as_json(self):
        return {"gamma": self.gamma, "gamma_opt": self.gamma_opt,
                "controller_order": self.K.nstates, "hinfsyn_order": self.K_inf.nstates,
                "generalised_plant_order": self.P.nstates, **verification_json(self)}


def _named(zpk: Zpk, inp, out):
    s = zpk.ss()
    return control.ss(s.A, s.B, s.C, s.D, inputs=[inp], outputs=[out])


def _gain(k, inp, out):
    return control.ss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[k]], inputs=[inp],
                      outputs=[out])


def leak_unreachable_integrators(A, B2, leak_rad_per_s: float):
    """A with its poles at s = 0 that the inputs B2 cannot reach moved to -``leak_rad_per_s``,
    the rest of the spectrum untouched: for each left null vector w of A with w B2 = 0 and the
    right null vector v paired with it (w v = 1, orthogonal to the other left null vectors),
    A - leak v w^T."""
    _, sv, vh = np.linalg.svd(A)
    k = int(np.sum(sv < 1e-9 * max(sv[0], 1.0)))
    if k == 0:
        return A.copy()
    right = vh[-k:].T                                # null(A)
    _, sl, lh = np.linalg.svd(A.T)
    left = lh[-k:].T                                 # null(A^T)
    # Left null directions the inputs do not reach: c with (left c)^T B2 = 0.
    _, sb, cb = np.linalg.svd(left.T @ B2 @ B2.T @ left)
    unreachable = cb[sb < 1e-12 * max(sb[0], 1e-300)]
    out = A.copy()
    for c in unreachable:
        w = left @ c
        others = np.linalg.svd(np.eye(k) - np.outer(c, c))[0][:, :k - 1]
        basis = np.column_stack([c, others])          # w first, then the rest of null(A^T)
        x = np.linalg.solve(basis.T @ left.T @ right, np.eye(k)[0])
        v = right @ x
        out -= leak_rad_per_s * np.outer(v, w)
    return out


FECL_SIGNALS_IN = ([f"rd{i}" for i in range(N_CORNERS)] + ["tp", "tr"]
                   + [f"zl{i}" for i in range(N_CORNERS)])
FECL_SIGNALS_OUT = ([f"zlin{i}" for i in range(N_CORNERS)] + [f"dlt{i}" for i in range(N_CORNERS)]
                    + [f"dls{i}" for i in range(N_CORNERS)] + ["az", "ath", "aph"])
"""The FECL's inputs and outputs (``linear/fecl.py`` order) as the interconnections here name them."""


def _actuator_lag(w: FeWeights) -> control.StateSpace:
    """W_lp, followed by the loop delay's first-order Pade when the set has one."""
    lag = control.tf([1.0], [1.0 / (2 * np.pi * w.actuator_lag_hz), 1.0])
    if w.loop_delay_s > 0:
        lag = lag * control.tf(*control.pade(w.loop_delay_s, 1))
    return control.ss(lag)


def fecl_closed_loop(model: Fecl, design: "FeDesign") -> control.StateSpace:
    """The design's controller on the FECL it was designed for (no leaks, no noise; the actuator
    through W_lp and the delay), zero z_lin references. Inputs: the four road height rates (m/s),
    T_p, T_r (N m); outputs: [z_CM'', theta'', phi'', z_lin x4, z_lin rate commands x4, theta',
    phi'] (SI). What the design promises before the multibody car, its links' range and the inner
    loops have their say."""
    n = N_CORNERS
    rates = np.eye(len(model.states))[[1, 2]]  # theta', phi'
    G = control.ss(model.A, model.B, np.vstack([model.C, rates]),
                   np.vstack([model.D, np.zeros((2, model.B.shape[1]))]),
                   inputs=FECL_SIGNALS_IN, outputs=FECL_SIGNALS_OUT + ["thd", "phd"])
    lag = _actuator_lag(design.weights)
    blocks = [G]
    for i in range(n):
        blocks += [control.ss(lag.A, lag.B, lag.C, lag.D, inputs=[f"u{i}"], outputs=[f"zl{i}"]),
                   _gain(-1.0, f"zlin{i}", f"err{i}")]
    K = design.K
    blocks.append(control.ss(K.A, K.B, K.C, K.D, inputs=[f"err{i}" for i in range(n)]
                             + [f"dls{i}" for i in range(n)] + ["az", "ath", "aph"],
                             outputs=[f"u{i}" for i in range(n)]))
    cl = control.interconnect(blocks, inplist=[f"rd{i}" for i in range(n)] + ["tp", "tr"],
                              outlist=["az", "ath", "aph"] + [f"zlin{i}" for i in range(n)]
                              + [f"u{i}" for i in range(n)] + ["thd", "phd"], check_unused=False)
    return control.ss(cl.A, cl.B, cl.C, cl.D)


def generalised_plant(model: Fecl, w: FeWeights, *, channels: int = 0) -> control.StateSpace:
    """P with inputs [d1..d10, e1..e11 (measurement noise), a1..a4 (actuator disturbance),
    u1..u4] and outputs [z1..z15, y1..y11]. ``channels`` > 0: ``model``'s first ``channels``
    inputs and outputs are an uncertainty's (an :class:`~savgs_drake.linear.uncertainty.
    UncertainModel`'s w and z), passed through as P's first inputs and outputs."""
    n, r = N_CORNERS, channels
    A = leak_unreachable_integrators(model.A, model.B[:, r + n + 2:], 2 * np.pi * w.road_warp_leak_hz)
    wd, zd = [f"wD{k}" for k in range(r)], [f"zD{k}" for k in range(r)]
    G = control.ss(A, model.B, model.C, model.D, inputs=wd + FECL_SIGNALS_IN,
                   outputs=zd + FECL_SIGNALS_OUT)
    blocks = [G]
    lag = _actuator_lag(w)
    for i in range(n):
        blocks += [_named(w.w_ref, f"d{i}", f"ref{i}"), _named(w.w_rd, f"d{n + i}", f"rd{i}"),
                   control.summing_junction([f"u{i}", f"an{i}"], f"uc{i}"),
                   _gain(w.actuator_noise, f"a{i}", f"an{i}"),
                   control.ss(lag.A, lag.B, lag.C, lag.D, inputs=[f"uc{i}"], outputs=[f"zl{i}"]),
                   control.summing_junction([f"ref{i}", f"-zlin{i}"], f"err{i}"),
                   _named(w.w_act, f"u{i}", f"zact{i}"), _named(w.w_trk, f"err{i}", f"ztrk{i}"),
                   _named(w.w_td, f"dlt{i}", f"ztd{i}"),
                   # M = k / s (its pole at 0 is not a valid weight, so built directly)
                   control.ss([[-2 * np.pi * w.tracking_integrator_leak_hz]], [[1.0]],
                              [[w.tracking_integrator_gain]], [[0.0]],
                              inputs=[f"err{i}"], outputs=[f"ym{i}"])]
    blocks += [_gain(w.w_tqp, f"d{2 * n}", "tp"), _gain(w.w_tqr, f"d{2 * n + 1}", "tr"),
               _named(w.w_cmv, "az", "zaz"), _named(w.w_cmp, "ath", "zth"),
               _named(w.w_cmr, "aph", "zph")]
    raw = [f"ym{i}" for i in range(n)] + [f"dls{i}" for i in range(n)] + ["az", "ath", "aph"]
    noise = control.ss(np.zeros((0, 0)), np.zeros((0, N_MEASUREMENTS)),
                       np.zeros((N_MEASUREMENTS, 0)), w.measurement_noise * np.eye(N_MEASUREMENTS),
                       inputs=[f"e{i}" for i in range(N_MEASUREMENTS)],
                       outputs=[f"n{i}" for i in range(N_MEASUREMENTS)])
    sums = [control.summing_junction([raw[i], f"n{i}"], f"y{i}") for i in range(N_MEASUREMENTS)]
    z = ([f"zact{i}" for i in range(n)] + [f"ztrk{i}" for i in range(n)]
         + [f"ztd{i}" for i in range(n)] + ["zaz", "zth", "zph"])
    P = control.interconnect(blocks + [noise] + sums,
                             inplist=wd + [f"d{i}" for i in range(2 * n + 2)]
                             + [f"e{i}" for i in range(N_MEASUREMENTS)] + [f"a{i}" for i in range(n)]
                             + [f"u{i}" for i in range(n)],
                             outlist=zd + z + [f"y{i}" for i in range(N_MEASUREMENTS)],
                             check_unused=False)
    return control.ss(P.A, P.B, P.C, P.D)


def design_fe_savgs(model: Fecl, weights: FeWeights | None = None) -> FeDesign:
    """Verified synthesis (:func:`savgs_drake.synthesis.hinf.solve_hinf`) on ``model``."""
    w = (weights or load_fe_weights()).validate()
    P = generalised_plant(model, w)
    sol = solve_hinf(P, nmeas=N_MEASUREMENTS, ncon=N_CORNERS, gamma_max=w.gamma_max,
                     label="the full car (FECL, FE-SAVGS)")
    return FeDesign(float(sol.gamma), float(sol.gamma_opt), sol.K, implemented_controller(sol.K, w),
                    P, w, sol.closed_loop, sol.iterations,
                    sol.unstable_poles_dropped)


def implemented_controller(K_inf: control.StateSpace, w: FeWeights) -> control.StateSpace:
    """:attr:`FeDesign.K` of a controller ``K_inf`` of the generalised plant: the tracking
    errors' leaky integrators (the measurements M of P) put in front."""
    integ = control.ss([[-2 * np.pi * w.tracking_integrator_leak_hz]], [[1.0]],
                       [[w.tracking_integrator_gain]], [[0.0]])
    one = control.ss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[1.0]])
    pre = control.append(*([integ] * N_CORNERS + [one] * (N_MEASUREMENTS - N_CORNERS)))
    K = control.series(pre, K_inf)
    return control.ss(K.A, K.B, K.C, K.D)


def with_controller(design: FeDesign, K_inf: control.StateSpace, iterations: int) -> FeDesign:
    """``design`` with another controller ``K_inf`` of its generalised plant (a mu design): its
    implemented K and its nominal closed loop measured again; gamma stays the design's (the
    performance level the other controller is scored against)."""
    cl = peak_gain(lft(design.P, K_inf, N_MEASUREMENTS, N_CORNERS))
    return dc.replace(design, K_inf=K_inf, K=implemented_controller(K_inf, design.weights),
                      closed_loop=cl, iterations=iterations, unstable_poles_dropped=0)
