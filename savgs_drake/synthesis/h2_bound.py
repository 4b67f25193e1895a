"""H2 (LQG) bound on random-road ride comfort at a link-rate budget (issue 8, "the frontier").

The question: what is the best body-acceleration rms that *any* linear controller can reach on the
quarter car over the approach-1 random road (seed 3.3.3), measuring what QA-SAVGS measures (sprung
acceleration and suspension deflection), for a given rms link rate? With a Gaussian road and a
quadratic cost this is an H2 (LQG) problem, solved exactly; its answer bounds every linear
controller on the same linear plant and actuation model, QA-SAVGS's H-infinity design included.

Generalised plant (SI, unit-intensity white inputs w_r, n_1, n_2):

    w_r -sqrt(q)-> OU road z -> low-pass f_c -> z_f;  road rate = 2 pi f_c (z - z_f)
                                    +-------------------------+
    road rate --------------------->| G: Drake linearisation  |--> tyre defl.  -> sqrt(mu)  -> z
    u -Pade 1.5 ms- 18 Hz lag -> l->| (LinearCorner, ideal    |--> sprung acc. ->  1        -> z
        (hinf.actuation_model)      |  link-rate drive)       |--> susp. defl. -> sqrt(eps) -> z
                                    +-------------------------+
    l -> sqrt(rho) -> z,  u -> sqrt(rho delta) -> z
    y = [sprung acc. + sqrt(V_a) n_1, susp. defl. + sqrt(V_d) n_2]

Cost: J = E[acc^2] + rho (E[l^2] + delta E[u^2]) + mu E[tyre^2] + eps E[defl^2], with l the actual
link rate (after the inner loop) and u the rate command (``H2Options.link_rate = "command"``:
rho E[u^2] instead). Defaults: delta = 0.1, eps = 100 s^-4.

* Plant: ``lin`` (a :class:`~savgs_drake.linear.corner.LinearCorner` or its SI StateSpace; the caller
  chooses which damper coefficient was linearised), external-force input dropped, with the
  synthesis actuation model of :mod:`savgs_drake.synthesis.hinf` on the link-rate input
  (``actuation_model``: the inner-loop lag, 18 Hz, and the sampling delay, 1.5 ms first-order
  Pade). No link washout: for a bound the washout belongs to the controller (a linear controller
  can implement it). With the lag, D12 = D22 = 0 from u; without it (``inner_loop_lag_hz = 0``,
  the ideal drive) the direct link-rate feedthrough to the acceleration is kept (cross term, D22).
* Road: the approach-1 Ornstein-Uhlenbeck road dz/dt = -a z + w, a = alpha V = 0.127 x 30.6 =
  3.886 rad/s, w white of intensity q = 2 sigma^2 a = 4.37e-4 m^2/s (sigma = 7.5 mm), so
  Var z = sigma^2. Its rate -a z + w has a white part: fed raw, the plant's small direct
  feedthrough from road rate to sprung acceleration (2.9e-3 (m/s^2)/(m/s): tyre damping and
  wishbone masses through the residualised fast modes) would be a D11 term, and E[acc^2] would be
  infinite (H2 needs D11 = 0). So the road *height* is low-passed at ``road_rolloff_hz`` (300 Hz:
  far above the body and wheel modes, 2 and 12 Hz, and above the linearisation's own 100 Hz
  validity) and the plant receives the exact derivative of that height. Moving f_c from 300 Hz to
  3 kHz moves the passive rms acceleration by +0.04 %, the passive tyre deflection by +0.8 % (the
  tyre sees the road's short wavelengths) and RCI/RHI by < 0.1 pp; at 100 Hz, -0.3 % / -2 % and
  +0.3 pp (tests/test_h2_bound.py checks 100 Hz and 3 kHz). The white part itself, through the
  feedthrough, would add only D^2 q 2 pi f_c / 2 = (1.8e-3 m/s^2)^2 at 300 Hz.
* The rigid-ring geometric filter of the simulated road (tyre radius 0.341 m) is ignored. On the
  0.25 ms-sampled OU profile it changes the road-height PSD by < 2 % up to 200 Hz (seed 3, 400 s);
  through this plant the passive rms tyre deflection drops by 0.4 %, the acceleration by < 0.1 %.
* Measurements: acceleration and deflection with white noise of intensity ``acc_noise``
  (1e-6 (m/s^2)^2 s: 1e-3 m/s^2 per sqrt(Hz), 14 mm/s^2 rms in 100 Hz) and ``deflection_noise``
  (1e-12 m^2 s: 1 um per sqrt(Hz), 14 um rms in 100 Hz); they make D21 full row rank. Scaling
  both by 1e-2 or 1e2 moves the RCI at 3-5 rad/s by +0.2 / -1.1 pp, the RHI by < 0.2 pp (tests:
  within 1.5 / 1 pp); acceleration noise alone x 1e4 (0.1 m/s^2 per sqrt(Hz)): -0.6 pp.
* The small deflection weight eps: the link angle (the integral of the link rate, drift mode
  -1e-3 rad/s) is a direction that neither acceleration nor tyre deflection sees at low frequency;
  with eps = 0 the optimum lets it wander (rms 400-600 deg, suspension deflection 12-19 cm rms,
  Lyapunov solves near-singular) for nothing. At eps = 100 the deflection stays about passive
  (5-6 mm rms, 0.2 % of J), the link angle 10-15 deg rms, and RCI moves < 0.1 pp between eps = 10
  and 1000 (but the RHI-floor cap of step 3 below moves by -0.7 / +0.6 pp: it leans on the
  deflection, 11 mm and 34 deg rms).

Solution: the two Riccati equations of the H2 problem (scipy ``solve_continuous_are``, with cross
terms) give the state feedback F and the filter gain L; the controller is the observer x_k' = (A +
B2 F + L C2 + L D22 F) x_k - L y, u = F x_k (order 9; 10 with the command roll-off). Every number
returned comes from a Lyapunov solve of the closed loop (plant + controller K, not the synthesis'
own cost; passive: u = 0 on the same plant and road); stability is judged on the separated spectrum
(A + B2 F, A + L C2), which is exact, because the eigenvalues of the stiff closed-loop matrix
itself can stray across the axis at the slow link mode. The tests compare it with python-control's
``h2syn`` (slycot sb10hd), with a frequency-domain integral and with a hand-built two-mass car.

Frontier (:func:`h2_frontier`), "RCI at a link-rate budget with RHI not worse than passive": for
each budget b (rms of the actual link rate l, rad/s, ``link_rate = "actual"``; or of u):

1. with mu = 0, find rho (Brent on log rho, ``RHO_MIN`` .. ``RHO_MAX``) such that rms l = b; the
   rms link rate falls monotonically with rho (rho acts as the budget's Lagrange multiplier;
   checked in the tests);
2. if the RHI improvement is below ``rhi_floor_pct`` (0 % = passive), find the smallest mu > 0
   with RHI = floor (Brent on log mu), re-solving rho at every mu so that rms l stays b: along a
   fixed budget RHI rises and RCI falls with mu (the achievable second moments form a convex set,
   Youla), so the smallest such mu gives the best RCI;
3. at large mu the cheap-control limit (rho -> 0) can stay below b: the budget does not bind
   (``budget_binding = False``) and the point uses less link rate than allowed, because under the
   RHI floor more would not help: the acceleration / tyre-deflection trade of an actuator between
   the masses caps RCI (c_eq, RHI >= 0: 39.2 % at 4.39 rad/s for any budget above; the cap moves
   38.0-39.9 % with the noise and eps, and its command is a cheap-control one, ~30 rad/s rms: a
   limit, not a design to implement); if no mu up to ``mu_max`` reaches the floor,
   ``rhi_floor_met = False``.

The RCI improvement is 1 - rms acc / rms acc passive, the RHI improvement 1 - rms tyre deflection /
rms tyre deflection passive, in % (as :func:`savgs_drake.analysis.metrics.improvement_pct`).
"""

import dataclasses as dc
import math

import control
import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq

from savgs_drake.analysis.metrics import improvement_pct
from savgs_drake.linear.corner import INPUT_NAMES, OUTPUT_NAMES, LinearCorner
from savgs_drake.synthesis.hinf import actuation_model
from savgs_drake.systems.road_sources import RandomRoadApproach1

ROAD_RATE, LINK_RATE = INPUT_NAMES[0], INPUT_NAMES[2]
TYRE, ACC, SUSP, LINK_ANGLE = OUTPUT_NAMES[:4]
RHO_MIN, RHO_MAX = 1e-6, 1e8
"""Range of the link-rate weight searched by :meth:`H2Problem.at_budget`, (m/s^2)^2 / (rad/s)^2;
at 1e-6 the cheap-control limit is reached (the rms link rate no longer changes, < 0.5 % from 1e-5)
and the command weight rho delta is 1e-7: stiffer would only cost accuracy."""


@dc.dataclass
class H2Options:
    """Actuation, road and noise model of the bound (defaults: the QA-SAVGS synthesis plant)."""

    inner_loop_lag_hz: float = 18.0
    """First-order lag of the inner position loop on the link-rate input (as the H-infinity
    synthesis plant, ``hinf_quarter_car.yaml``); 0 = ideal link-velocity drive."""
    loop_delay_s: float = 0.0015
    """Sampling delay of the implemented loop (first-order Pade); 0 = none."""
    road: RandomRoadApproach1 = dc.field(default_factory=RandomRoadApproach1)
    """Approach-1 road (seed 3.3.3, chapter 4 values: alpha 0.127, V 30.6 m/s, sigma 7.5 mm)."""
    road_rolloff_hz: float = 300.0
    """First-order low-pass on the road height (removes the white part of the road rate, see the
    module docstring)."""
    acc_noise: float = 1e-6
    """Intensity of the acceleration measurement noise, (m/s^2)^2 s."""
    deflection_noise: float = 1e-12
    """Intensity of the suspension-deflection measurement noise, m^2 s."""
    deflection_weight: float = 100.0
    """Weight eps on E[suspension deflection^2], s^-4: small, not zero, so that the link angle
    stays near the trim (module docstring). At 0 the covariance solves become near-singular."""
    link_rate: str = "actual"
    """The link rate that rho weights and the budget limits: ``"actual"`` (the link's speed l,
    after the inner-loop lag: what the motor turns and the simulations report), cost
    rho (E[l^2] + delta E[u^2]); or ``"command"`` (the inner loop's rate command u), cost
    rho E[u^2]."""
    command_weight_fraction: float = 0.1
    """delta of ``link_rate = "actual"``: some weight on the command keeps D12 full rank and the
    command within ~1.2 x the actual link rate (at 3-5 rad/s); RCI is then 0.13 pp below its
    delta -> 0 limit (1e-3: -0.01 pp, but commands 1.6 x and controller poles at ~700 Hz)."""
    command_rolloff_hz: tuple | None = None
    """(zero, pole) of a frequency weight W(s) = (s / w_z + 1) / (s / w_p + 1) on the command's
    rho term (one more plant state): 1 at low frequency, rising from the zero to w_p / w_z above
    the pole, so the controller rolls off there (H2-SAVGS, :mod:`savgs_drake.synthesis.h2_design`). None (the
    bound): a constant weight."""

    def validate(self):
        if self.link_rate not in ("actual", "command"):
            raise ValueError(f"link_rate = {self.link_rate!r} is not one of ['actual', 'command']")
        for key in ("acc_noise", "deflection_noise", "road_rolloff_hz", "command_weight_fraction"):
            if not getattr(self, key) > 0:
                raise ValueError(f"{key} = {getattr(self, key)!r} is outside the allowed range "
                                 "(0, inf)")
        for key in ("inner_loop_lag_hz", "loop_delay_s", "deflection_weight"):
            if not getattr(self, key) >= 0:
                raise ValueError(f"{key} = {getattr(self, key)!r} is outside the allowed range "
                                 "[0, inf)")
        r = self.command_rolloff_hz
        if r is not None and not (isinstance(r, tuple | list) and len(r) == 2
                                  and all(isinstance(f, int | float) and math.isfinite(f) for f in r)
                                  and 0 < r[0] < r[1]):
            raise ValueError(f"command_rolloff_hz = {r!r}: (zero, pole) with 0 < zero < pole")
        return self

    @property
    def road_rate_intensity(self):
        """q = 2 sigma^2 alpha V, m^2/s: intensity of the white noise driving the OU road."""
        r = self.road
        return 2.0 * r.sigma_m**2 * r.alpha_rad_s_per_m2 * r.speed_m_per_s


@dc.dataclass
class RmsValues:
    """Stationary rms values of one loop (SI)."""

    acc_m_per_s2: float
    tyre_deflection_m: float
    suspension_deflection_m: float
    link_rate_command_rad_per_s: float
    """rms of the controller output u (the inner loop's rate command)."""
    link_rate_rad_per_s: float
    """rms of the actual link rate (after the inner-loop lag)."""
    link_angle_rad: float
    """rms of the link angle deviation from the trim."""
    weighted_command_rad_per_s: float
    """rms of W u, the command through ``H2Options.command_rolloff_hz``'s weight (u without it)."""


@dc.dataclass
class H2Point:
    """One H2 design (weights rho, mu) and its closed loop beside passive, both from Lyapunov."""

    rho: float
    mu: float
    active: RmsValues
    passive: RmsValues
    cost: float
    """J of the closed loop (the module docstring's cost), from the Lyapunov rms values."""
    cost_riccati: float
    """The synthesis' own optimum tr(B1' X B1) + tr(R F Y F'), kept only to check ``cost``."""
    controller: control.StateSpace = dc.field(repr=False)
    """Inputs [sprung acceleration m/s^2, suspension deflection m] (deviations from the trim),
    output the link rate command u, rad/s; strictly proper."""

    @property
    def rci_improvement_pct(self):
        return float(improvement_pct(self.passive.acc_m_per_s2, self.active.acc_m_per_s2))

    @property
    def rhi_improvement_pct(self):
        return float(improvement_pct(self.passive.tyre_deflection_m, self.active.tyre_deflection_m))

    def as_json(self):
        return {"rho": self.rho, "mu": self.mu, "rci_improvement_pct": self.rci_improvement_pct,
                "rhi_improvement_pct": self.rhi_improvement_pct, "cost": self.cost,
                "controller_order": self.controller.nstates, "active": dc.asdict(self.active),
                "passive": dc.asdict(self.passive)}


@dc.dataclass
class FrontierPoint:
    """The bound at one link-rate budget."""

    budget_rad_per_s: float
    """rms link rate (``H2Options.link_rate``) the point was tuned to."""
    rhi_floor_pct: float | None
    rhi_floor_met: bool
    """False when no mu up to ``mu_max`` brings the RHI improvement up to the floor."""
    budget_binding: bool
    """False when the best design under the RHI floor uses less link rate than the budget (the
    cheap-control limit, rho -> 0, stays below it): more budget would not help."""
    point: H2Point

    @property
    def rci_improvement_pct(self):
        return self.point.rci_improvement_pct

    @property
    def rhi_improvement_pct(self):
        return self.point.rhi_improvement_pct

    def as_json(self):
        return {"budget_rad_per_s": self.budget_rad_per_s, "rhi_floor_pct": self.rhi_floor_pct,
                "rhi_floor_met": self.rhi_floor_met, "budget_binding": self.budget_binding,
                **self.point.as_json()}


def _index(names, name, default):
    return names.index(name) if name in names else default


class H2Problem:
    """The generalised plant of the module docstring, built once; :meth:`solve` per (rho, mu).

    State x = [plant + actuation, z (OU road), z_f (low-passed road)] (and, with
    ``command_rolloff_hz``, the roll-off weight's state); exogenous input w = [w_r, n_1, n_2] of
    unit intensity; physical outputs, rows of (``Cp``, ``Dpu``): [tyre deflection, sprung
    acceleration, suspension deflection, link angle, actual link rate, link rate command u,
    weighted command W u (u itself without the roll-off)].

    ``lin`` needs the road height rate and link rate inputs and the tyre deflection, sprung
    acceleration, suspension deflection and link angle outputs, found by the names of
    :mod:`savgs_drake.linear.corner` or, for an unnamed StateSpace, at their positions there."""

    def __init__(self, lin: LinearCorner | control.StateSpace, options: H2Options | None = None):
        o = self.options = (options or H2Options()).validate()
        G = lin.ss() if isinstance(lin, LinearCorner) else lin
        ins, outs = list(G.input_labels), list(G.output_labels)
        # Names when present (LinearCorner.ss()), else the order of linearise.INPUT/OUTPUT_NAMES.
        i_r, i_u = _index(ins, ROAD_RATE, 0), _index(ins, LINK_RATE, 2)
        rows = [_index(outs, name, k) for k, name in enumerate((TYRE, ACC, SUSP, LINK_ANGLE))]
        # Inputs [road rate, link rate], outputs [tyre, acc, susp, link angle, link rate]: the last
        # row passes the link-rate input through, so that after the lag it reads the lag state.
        C = np.vstack([G.C[rows], np.zeros((1, G.nstates))])
        D = np.vstack([G.D[np.ix_(rows, [i_r, i_u])], [[0.0, 1.0]]])
        Gu = actuation_model(control.ss(G.A, G.B[:, [i_r, i_u]], C, D), o.inner_loop_lag_hz,
                             o.loop_delay_s, k=1)
        ng = Gu.nstates
        a = o.road.alpha_rad_s_per_m2 * o.road.speed_m_per_s
        wc = 2 * math.pi * o.road_rolloff_hz
        nw = 0 if o.command_rolloff_hz is None else 1
        n = ng + 2 + nw
        rate = wc * np.array([1.0, -1.0])  # road rate = wc (z - z_f), a row on [z, z_f]
        A = np.zeros((n, n))
        A[:ng, :ng] = Gu.A
        A[:ng, ng:ng + 2] = np.outer(Gu.B[:, 0], rate)
        A[ng:ng + 2, ng:ng + 2] = [[-a, 0.0], [wc, -wc]]
        B1 = np.zeros((n, 3))
        B1[ng, 0] = math.sqrt(o.road_rate_intensity)
        B2 = np.zeros((n, 1))
        B2[:ng, 0] = Gu.B[:, 1]
        # Rows: [tyre, acc, susp, link angle, actual link rate, command u, weighted command W u].
        Cp = np.zeros((7, n))
        Cp[:5, :ng] = Gu.C
        Cp[:5, ng:ng + 2] = np.outer(Gu.D[:, 0], rate)
        Dpu = np.vstack([Gu.D[:, [1]], [[1.0]], [[1.0]]])
        if nw:  # W u = (w_p / w_z) (u + (w_z - w_p) x_w), x_w' = -w_p x_w + u
            wz, wp = (2 * math.pi * f for f in o.command_rolloff_hz)
            A[n - 1, n - 1], B2[n - 1, 0] = -wp, 1.0
            Cp[6, n - 1], Dpu[6, 0] = wp / wz * (wz - wp), wp / wz
        self.A, self.B1, self.B2, self.Cp, self.Dpu = A, B1, B2, Cp, Dpu
        # Measurements y = [acc, susp] + noise.
        self.C2, self.D22 = Cp[[1, 2]], Dpu[[1, 2]]
        self.D21 = np.array([[0.0, math.sqrt(o.acc_noise), 0.0],
                             [0.0, 0.0, math.sqrt(o.deflection_noise)]])
        self.passive = self.rms(A, B1, Cp)
        """rms values with u = 0 on the same plant and road."""

    def performance(self, rho, mu):
        """(C1, D12) of z = [acc, sqrt(mu) tyre, sqrt(eps) susp, sqrt(rho) l, sqrt(rho) W u]
        (``link_rate = "command"``: no l row weight; ``"actual"``: W u weighted by
        sqrt(rho delta); W = 1 without ``command_rolloff_hz``)."""
        o = self.options
        wl, wu = (0.0, 1.0) if o.link_rate == "command" else (1.0, o.command_weight_fraction)
        wts = np.sqrt([1.0, mu, o.deflection_weight, rho * wl, rho * wu])
        idx = [1, 0, 2, 4, 5 if o.command_rolloff_hz is None else 6]
        return wts[:, None] * self.Cp[idx], wts[:, None] * self.Dpu[idx]

    def rms(self, Acl, Bcl, Ccl, poles=None) -> RmsValues:
        """Stationary rms of the physical outputs of a stable loop, by a Lyapunov solve.

        ``poles``: the loop's spectrum when known exactly (the separation principle); the
        eigenvalues of a stiff observer loop computed from Acl itself can stray across the axis
        around the -1e-3 rad/s link-drift mode although the loop is stable."""
        poles = np.linalg.eigvals(Acl) if poles is None else poles
        if np.max(np.real(poles)) >= 0:
            raise ArithmeticError("the loop is not asymptotically stable")
        P = sla.solve_continuous_lyapunov(Acl, -Bcl @ Bcl.T)
        P = 0.5 * (P + P.T)
        if np.min(np.linalg.eigvalsh(P)) < -1e-9 * np.max(np.abs(P)):
            raise ArithmeticError("the stationary covariance is not positive semidefinite")
        s = np.sqrt(np.maximum(np.einsum("ij,jk,ik->i", Ccl, P, Ccl), 0.0))
        return RmsValues(acc_m_per_s2=float(s[1]), tyre_deflection_m=float(s[0]),
                         suspension_deflection_m=float(s[2]),
                         link_rate_command_rad_per_s=float(s[5]), link_rate_rad_per_s=float(s[4]),
                         link_angle_rad=float(s[3]), weighted_command_rad_per_s=float(s[6]))

    def generalised_plant(self, rho, mu) -> control.StateSpace:
        """P with inputs [w_r, n_1, n_2, u] and outputs [z (5), y (2)], e.g. for ``h2syn``."""
        C1, D12 = self.performance(rho, mu)
        D = np.block([[np.zeros((len(C1), 3)), D12], [self.D21, self.D22]])
        return control.ss(self.A, np.hstack([self.B1, self.B2]), np.vstack([C1, self.C2]), D)

    def closed_loop(self, K: control.StateSpace):
        """(Acl, Bcl, Ccl) of the plant with a strictly proper controller K (y -> u)."""
        if np.abs(K.D).max(initial=0.0) > 0:
            raise ValueError("closed_loop needs a strictly proper controller")
        Ak, Bk, Ck = K.A, K.B, K.C
        Acl = np.block([[self.A, self.B2 @ Ck], [Bk @ self.C2, Ak + Bk @ self.D22 @ Ck]])
        Bcl = np.vstack([self.B1, Bk @ self.D21])
        Ccl = np.hstack([self.Cp, self.Dpu @ Ck])
        return Acl, Bcl, Ccl

    def cost(self, rms: RmsValues, rho, mu):
        """J of the module docstring from rms values."""
        o = self.options
        u = rms.weighted_command_rad_per_s
        rate = (u**2 if o.link_rate == "command" else
                rms.link_rate_rad_per_s**2 + o.command_weight_fraction * u**2)
        return float(rms.acc_m_per_s2**2 + rho * rate + mu * rms.tyre_deflection_m**2
                     + o.deflection_weight * rms.suspension_deflection_m**2)

    def solve(self, rho: float, mu: float = 0.0) -> H2Point:
        """The H2-optimal controller for weights (rho, mu) and its closed-loop rms values."""
        if not rho > 0:
            raise ValueError(f"rho = {rho!r} is outside the allowed range (0, inf)")
        if not mu >= 0:
            raise ValueError(f"mu = {mu!r} is outside the allowed range [0, inf)")
        A, B1, B2, C2, D21, D22 = self.A, self.B1, self.B2, self.C2, self.D21, self.D22
        C1, D12 = self.performance(rho, mu)
        R, S = D12.T @ D12, C1.T @ D12
        X = sla.solve_continuous_are(A, B2, C1.T @ C1, R, s=S)
        F = -np.linalg.solve(R, B2.T @ X + S.T)
        Rn, Sn = D21 @ D21.T, B1 @ D21.T
        Y = sla.solve_continuous_are(A.T, C2.T, B1 @ B1.T, Rn, s=Sn)
        L = -np.linalg.solve(Rn, C2 @ Y + Sn.T).T
        # Observer-based controller: x_k' = A x_k + B2 u + L (C2 x_k + D22 u - y), u = F x_k.
        K = control.ss(A + B2 @ F + L @ C2 + L @ D22 @ F, -L, F, np.zeros((1, 2)))
        poles = np.concatenate([np.linalg.eigvals(A + B2 @ F), np.linalg.eigvals(A + L @ C2)])
        active = self.rms(*self.closed_loop(K), poles=poles)
        return H2Point(rho=float(rho), mu=float(mu), active=active, passive=self.passive,
                       cost=self.cost(active, rho, mu),
                       cost_riccati=float(np.trace(B1.T @ X @ B1) + np.trace(R @ F @ Y @ F.T)),
                       controller=K)

    def budget_rms(self, point: H2Point) -> float:
        """The rms link rate the budget applies to (``H2Options.link_rate``)."""
        a = point.active
        return a.link_rate_rad_per_s if self.options.link_rate == "actual" else \
            a.link_rate_command_rad_per_s

    def at_budget(self, budget_rad_per_s: float, mu: float = 0.0, *, rho_guess: float = 0.03,
                  rtol: float = 1e-5) -> H2Point:
        """The design whose rms link rate equals the budget (rho by Brent on log rho, bracket
        grown from ``rho_guess``).

        At a large mu the cheap-control limit (rho -> ``RHO_MIN``) may stay below the budget: the
        budget does not bind, and that limit is returned (its rms link rate below the budget)."""
        if not budget_rad_per_s > 0:
            raise ValueError(f"budget_rad_per_s = {budget_rad_per_s!r} is outside the allowed "
                             "range (0, inf)")

        def excess(log_rho):
            return math.log(self.budget_rms(self.solve(math.exp(log_rho), mu)) / budget_rad_per_s)

        guess = math.log(min(max(rho_guess, RHO_MIN), RHO_MAX))
        lo, hi = max(guess - 1.0, math.log(RHO_MIN)), guess + 1.0
        while excess(hi) >= 0:
            if hi > math.log(RHO_MAX):
                raise ArithmeticError(f"the rms link rate stays above {budget_rad_per_s:g} rad/s "
                                      f"up to rho = {RHO_MAX:g}")
            hi += 3.0
        good = None  # the smallest log rho solved whose link rate is still within the budget
        while True:
            try:
                e = excess(lo)
            except ArithmeticError:  # ill-conditioned cheap-control corner: stop at the last good
                if good is None:
                    raise
                return self.solve(math.exp(good), mu)
            if e > 0:
                break
            good = lo
            if lo <= math.log(RHO_MIN) + 1e-9:
                return self.solve(RHO_MIN, mu)  # the budget does not bind
            lo = max(lo - 3.0, math.log(RHO_MIN))
        return self.solve(math.exp(brentq(excess, lo, hi, xtol=1e-8, rtol=rtol)), mu)

    def frontier_point(self, budget_rad_per_s: float, rhi_floor_pct: float | None = 0.0, *,
                       mu_max: float = 1e9) -> FrontierPoint:
        """The bound at one budget with RHI improvement >= the floor (module docstring)."""
        b = float(budget_rad_per_s)

        last = [0.03]  # warm start: rho of the previous solve
        memo = {}

        def at(mu):
            if mu not in memo:
                memo[mu] = self.at_budget(b, mu, rho_guess=last[0])
                last[0] = memo[mu].rho
            return memo[mu]

        def point(mu, met=True):
            p = at(mu)
            binding = self.budget_rms(p) >= b * (1 - 1e-3)
            return FrontierPoint(b, rhi_floor_pct, met, binding, p)

        p0 = point(0.0)
        if rhi_floor_pct is None or p0.rhi_improvement_pct >= rhi_floor_pct:
            return p0

        def shortfall(log_mu):
            return at(math.exp(log_mu)).rhi_improvement_pct - rhi_floor_pct

        # mu is measured against E[acc^2] / E[tyre^2] ~ 1e5-1e6 (1 m/s^2 beside mm).
        lo, hi = math.log(1e3), math.log(1e6)
        while shortfall(lo) > 0 and lo > math.log(1e-6):
            lo -= 3.0
        while shortfall(hi) < 0:
            if hi >= math.log(mu_max):
                return point(math.exp(hi), met=False)
            hi += 3.0
        log_mu = brentq(shortfall, lo, hi, xtol=1e-3)
        for _ in range(4):  # Brent may stop on either side of the root: step onto the floor
            if shortfall(log_mu) >= 0:
                break
            log_mu = min(log_mu + 1e-3, hi)
        return point(math.exp(log_mu))


def h2_point(lin: LinearCorner | control.StateSpace, rho: float, mu: float = 0.0,
             options: H2Options | None = None) -> H2Point:
    """The H2 design for the cost of the module docstring with weights (rho, mu) on ``lin``.

    Examples
    --------
    >>> from savgs_drake.linear.corner import linearise
    >>> p = h2_point(linearise("rear"), rho=1e8)
    >>> round(p.rci_improvement_pct, 3)  # link rate priced out: passive
    0.0
    """
    return H2Problem(lin, options).solve(rho, mu)


def h2_frontier(lin: LinearCorner | control.StateSpace,
                link_rate_rms_budgets_rad_per_s=(3.0, 4.0, 5.0), rhi_floor_pct: float | None = 0.0,
                options: H2Options | None = None) -> list[FrontierPoint]:
    """The bound at each link-rate budget (rad/s rms, ``options.link_rate``), with RHI
    improvement >= ``rhi_floor_pct`` (%) when some mu reaches it (``None``: mu = 0 and RHI
    whatever it is). Procedure in the module docstring."""
    problem = H2Problem(lin, options)
    return [problem.frontier_point(b, rhi_floor_pct) for b in link_rate_rms_budgets_rad_per_s]
