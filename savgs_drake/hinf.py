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
to link rate. Measurement noise eps n (ours, 1e-3) makes D21 full row rank as slycot requires;
W_act3 gives D12 full column rank.

The gamma search is bounded: slycot's ``sb10ad`` bisects from ``gamma_max`` (1e3) down, instead of
python-control's 1e100 start. No controller below ``gamma_max`` is reported as
:class:`InfeasibleSynthesis`, never as numbers.
"""

import dataclasses as dc
from pathlib import Path

import control
import numpy as np

from savgs_drake.linearise import LinearCorner
from savgs_drake.params import ParameterError, _check, _positive, load_typed_yaml, models_dir

DESIGN_RELAXATION = 1.1
"""The controller is the central one at 1.1 x the optimal gamma (see :func:`solve_hinf`)."""
GAMMA_TOL = 1e-4
"""Relative tolerance of the gamma bisection. At 0 (slycot default) the last controller sits so
close to the optimum that its closed loop is ill-conditioned (ab13dd then misjudges its norm)."""


class InfeasibleSynthesis(RuntimeError):
    """No stabilising controller reaches gamma below the search bound."""


@dc.dataclass
class Zpk:
    """A SISO weight in zero-pole-gain form: gain * prod(s - z) / prod(s - p)."""

    gain: float = 1.0
    zeros: list[float] = dc.field(default_factory=list)
    poles: list[float] = dc.field(default_factory=list)

    def ss(self):
        return control.ss(control.zpk(self.zeros, self.poles, self.gain))

    def validate(self, key):
        if any(p >= 0 for p in self.poles):
            raise ParameterError(f"{key}.poles = {self.poles!r} must all be < 0 (stable weight)")
        if len(self.zeros) > len(self.poles):
            raise ParameterError(f"{key}.zeros = {self.zeros!r}: more zeros than poles (improper)")


@dc.dataclass
class DesignUnits:
    deflection_m: float = 0.01
    """The thesis's deflection unit in m (cm, Table 4.1)."""
    road_rate_m_per_s: float = 0.01
    """The thesis's road height rate unit in m/s (cm/s, Table 4.1)."""


@dc.dataclass
class QuarterCarWeights:
    """Weights of seed 4.3.3 (defaults), in the thesis's design units."""

    w_perf1: Zpk = dc.field(default_factory=lambda: Zpk(0.245, [-1000.0], [-314.0]))
    w_perf2: Zpk = dc.field(default_factory=lambda: Zpk(0.35186, [-1000.0], [-628.0]))
    w_perf3: Zpk = dc.field(default_factory=lambda: Zpk(0.35186, [-1000.0], [-314.0]))
    w_act1: Zpk = dc.field(default_factory=lambda: Zpk(3e5, [0.0], [-1200.0, -1200.0, -180.0]))
    w_act2: Zpk = dc.field(default_factory=lambda: Zpk(2e5, [0.0], [-1200.0, -1200.0, -180.0]))
    w_act3: Zpk = dc.field(default_factory=lambda: Zpk(0.01, [], []))
    w_dist1: float = 0.7
    w_dist2: float = 0.3
    measurement_noise: float = 1e-3
    inner_loop_lag_hz: float = 0.0
    """First-order lag of the inner position loop included in the synthesis plant (0 = ideal link
    velocity, as seed 4.3; the FE design of seed 6.2.2 uses W_lp = 17.8 Hz)."""
    loop_delay_s: float = 0.0
    """Sampling delay of the implemented loop (first-order Pade) included in the synthesis plant."""
    link_washout_hz: float = 0.0
    """Corner of the washout that pulls the integrated link reference back to the trim angle
    (theta_ref' = u - 2 pi f (theta_ref - theta_trim); ours, 0 = the thesis's pure integrator). In
    the synthesis plant it replaces the slow drift mode of the velocity-held link (about -1e-3
    rad/s), whose closeness to the imaginary axis otherwise ruins the conditioning of sb10ad."""
    gamma_max: float = 1000.0
    units: DesignUnits = dc.field(default_factory=DesignUnits)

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
    return load_typed_yaml(QuarterCarWeights, path or models_dir() / "hinf_quarter_car.yaml")


@dc.dataclass
class HinfDesign:
    """Result of a synthesis: the controller in SI and everything needed to check it."""

    gamma: float
    """Design gamma (1.1 x optimum); the closed loop's H-infinity norm is at most this."""
    gamma_opt: float
    """Optimal gamma estimated by sb10ad's bisection."""
    K_inf: control.StateSpace
    """hinfsyn's controller: thesis units, input the shaped measurements."""
    K: control.StateSpace
    """Implemented controller (W_act absorbed), SI: inputs [sprung acceleration m/s^2, suspension
    deflection m] (deviations from trim), output link rate rad/s."""
    P: control.StateSpace
    """Generalised plant, inputs [w1, w2, n1, n2, u], outputs [z1, z2, z3, z4, y1, y2]."""
    plant_si: control.StateSpace
    """The SI plant used: inputs [road rate, force, link rate], outputs [tyre, acc, susp]."""
    weights: QuarterCarWeights

    @property
    def order(self):
        return self.K.nstates

    def as_json(self):
        return {"gamma": float(self.gamma), "gamma_opt": float(self.gamma_opt),
                "controller_order": self.order,
                "hinfsyn_order": self.K_inf.nstates, "plant_order": self.plant_si.nstates}


def solve_hinf(P: control.StateSpace, nmeas: int, ncon: int, gamma_max: float,
               relax: float = DESIGN_RELAXATION):
    """Bounded H-infinity synthesis with slycot's sb10ad.

    1. bisection (job 1) from ``gamma_max`` down gives the optimum estimate gamma_opt;
    2. the controller actually returned is the central suboptimal one at relax * gamma_opt (job 4):
       near the optimum the Riccati solutions are ill-conditioned and the bisection's last
       controller depends on rounding, so a 10 % relaxation makes the design reproducible;
    3. its closed-loop norm is checked by a frequency sweep; if it misses gamma (the bisection
       stopped below the true optimum), gamma is relaxed by further 10 % steps.

    ``relax=None`` returns the bisection's last controller instead (no relaxation, no check).
    Returns ``(K, gamma_opt, gamma_design)``; raises :class:`InfeasibleSynthesis` when nothing
    below ``gamma_max`` is found or the check fails."""
    from slycot import sb10ad
    from slycot.exceptions import SlycotArithmeticError, SlycotParameterError

    n, m, p = P.nstates, P.ninputs, P.noutputs
    errors = (SlycotArithmeticError, SlycotParameterError, ValueError)
    try:
        out = sb10ad(n, m, p, ncon, nmeas, gamma_max, P.A, P.B, P.C, P.D, job=1, gtol=GAMMA_TOL)
    except errors as err:
        raise InfeasibleSynthesis(f"no H-infinity controller with gamma < {gamma_max:g}: {err}") \
            from err
    gamma_opt = float(out[0])
    if not np.isfinite(gamma_opt) or gamma_opt >= gamma_max:
        raise InfeasibleSynthesis(f"no H-infinity controller with gamma < {gamma_max:g}")
    if relax is None:  # the bisection's own last controller (as MATLAB/Octave hinfsyn return)
        return control.ss(*out[1:5]), gamma_opt, gamma_opt
    # The bisection can stop a little below the true optimum (ill-conditioning); relax further until
    # the central controller really reaches its gamma.
    for factor in relax * 1.1 ** np.arange(8):
        gamma = float(min(factor * gamma_opt, gamma_max))
        try:
            out = sb10ad(n, m, p, ncon, nmeas, gamma, P.A, P.B, P.C, P.D, job=4)
        except errors:
            continue
        K = control.ss(*out[1:5])
        if sweep_hinf_norm(lft(P, K, nmeas, ncon)) <= gamma * (1 + 1e-3):
            break
    else:
        raise InfeasibleSynthesis(f"no controller reaches its gamma up to {gamma:.4g} "
                                  f"(bisection estimate {gamma_opt:.4g})")
    return K, gamma_opt, gamma


def sweep_hinf_norm(sys: control.StateSpace, f_hz=None) -> float:
    """Peak largest singular value over a dense log grid (1e-3..1e4 Hz), refined around the peak;
    also used to check slycot's ab13dd, which misjudges ill-conditioned loops."""
    if np.max(np.linalg.eigvals(sys.A).real) >= 0:
        return float("inf")
    f = np.logspace(-3, 4, 1400) if f_hz is None else np.asarray(f_hz)
    sv = [np.linalg.svd(sys(2j * np.pi * x), compute_uv=False)[0] for x in f]
    k = int(np.argmax(sv))
    fine = np.linspace(f[max(k - 1, 0)], f[min(k + 1, len(f) - 1)], 200)
    return float(max(max(sv), *(np.linalg.svd(sys(2j * np.pi * x), compute_uv=False)[0]
                                for x in fine)))


def generalised_plant(lin: LinearCorner, w: QuarterCarWeights):
    """The weighted generalised plant of Fig 4.5 on the SI linearisation (see module docstring).

    Returns ``(P, G)``: P with inputs [w1, w2, n1, n2, u] and outputs [z1, z2, z3, z4, y1, y2];
    G the SI plant (with the inner-loop lag when ``inner_loop_lag_hz`` > 0)."""
    cm, cm_s = w.units.deflection_m, w.units.road_rate_m_per_s
    G = control.ss(lin.A, lin.B[:, :3], lin.C[:3], lin.D[:3, :3])
    if w.link_washout_hz > 0:
        G = with_link_washout(G, w.link_washout_hz)
    G = actuation_model(G, w.inner_loop_lag_hz, w.loop_delay_s)
    # Thesis units: inputs [road rate cm/s, force N, link rate rad/s], outputs [cm, m/s^2, cm].
    Su = np.diag([cm_s * w.w_dist1, w.w_dist2, 1.0])
    Sy = np.diag([1 / cm, 1.0, 1 / cm])
    Gth = control.ss(G.A, G.B @ Su, Sy @ G.C, Sy @ G.D @ Su,
                     inputs=["w1", "w2", "u"], outputs=["tyre", "acc", "susp"])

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
    P = control.interconnect(blocks + [noise], inplist=["w1", "w2", "e1", "e2", "u"],
                             outlist=["z1", "z2", "z3", "z4", "y1", "y2"], check_unused=False)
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
    """Lower LFT F_l(P, K) for D22 = 0 (checked)."""
    nw = P.ninputs - ncon
    nz = P.noutputs - nmeas
    A, B1, B2 = P.A, P.B[:, :nw], P.B[:, nw:]
    C1, C2 = P.C[:nz], P.C[nz:]
    D11, D12, D21, D22 = P.D[:nz, :nw], P.D[:nz, nw:], P.D[nz:, :nw], P.D[nz:, nw:]
    if np.abs(D22).max() > 1e-12:
        raise ValueError("lft here assumes D22 = 0")
    Ak, Bk, Ck, Dk = K.A, K.B, K.C, K.D
    Acl = np.block([[A + B2 @ Dk @ C2, B2 @ Ck], [Bk @ C2, Ak]])
    Bcl = np.vstack([B1 + B2 @ Dk @ D21, Bk @ D21])
    Ccl = np.hstack([C1 + D12 @ Dk @ C2, D12 @ Ck])
    Dcl = D11 + D12 @ Dk @ D21
    return control.ss(Acl, Bcl, Ccl, Dcl)


def design_quarter_car(lin: LinearCorner, weights: QuarterCarWeights | None = None) -> HinfDesign:
    """Synthesise the QA-SAVGS controller on ``lin`` (our rear-corner linearisation)."""
    w = (weights or load_weights()).validate()
    P, G = generalised_plant(lin, w)
    K_inf, gamma_opt, gamma = solve_hinf(P, nmeas=2, ncon=1, gamma_max=w.gamma_max)
    # Absorb W_act1, W_act2 and return to SI inputs (deflection in m -> thesis cm).
    shaping = control.append(w.w_act1.ss(), w.w_act2.ss())
    K_th = control.series(shaping, K_inf)
    cm = w.units.deflection_m
    K = control.ss(K_th.A, K_th.B @ np.diag([1.0, 1 / cm]), K_th.C, K_th.D @ np.diag([1.0, 1 / cm]))
    return HinfDesign(gamma=gamma, gamma_opt=gamma_opt, K_inf=K_inf, K=K, P=P, plant_si=G,
                      weights=w)


def closed_loop_hinf_norm(design: HinfDesign) -> float:
    """H-infinity norm of F_l(P, K_inf) by slycot's ab13dd, independently of sb10ad."""
    CL = lft(design.P, design.K_inf, nmeas=2, ncon=1)
    if np.max(np.linalg.eigvals(CL.A).real) >= 0:
        raise InfeasibleSynthesis("the closed loop of the synthesised controller is unstable")
    return float(control.norm(CL, p="inf"))
