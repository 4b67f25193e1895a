"""MPC-SAVGS (issue 22, ours): constrained linear MPC on H2-SAVGS's synthesis model.

The model, the cost and the estimator are H2-SAVGS's (:func:`savgs_drake.synthesis.h2_design.h2_problem`
at its frontier point (rho, mu), ``h2_quarter_car.yaml``): the rear corner at 90 deg with its road
equivalent damper, the inner-loop lag, the sampling delay, the washed-out link angle, the
approach-1 road (an Ornstein-Uhlenbeck state: the road's forecast is its decay), the command
roll-off weight. The QP is in the closed-loop paradigm: u = F x + c, F H2-SAVGS's state feedback
and c the moves it optimises, so that with no constraint active c = 0 and the MPC *is* H2-SAVGS
(the same estimator and law), and what it adds is the constraints:

* the link-angle reference over the horizon (every ``angle_stride``-th move) stays in the inner
  loop's reference range less ``angle_margin_deg``: a soft constraint, one slack with an exact
  penalty (``slack_weight``), so the QP is always feasible. The reference is a state the
  controller knows (its own integrator), not an estimate: constrained on the estimated link
  angle, the real one still reached 169 deg;
* every command within the inner loop's speed limit (``inner_loop_chapter4.yaml``: 13 rad/s),
  hard.

Torque and electrical power are not in the QP: the linear model has no link torque state (the
quasi-static torque, alpha x strut force, is the load, not the PMSM's) and power is bilinear; the
inner loop enforces both, as for every other scheme.

Horizon: ``horizon_blocks`` moves of ``block_s`` each (the plant step: one move per step), then
c = 0. At every step :class:`savgs_drake.systems.mpc_link_reference.MpcLinkReference` checks
H2-SAVGS's own plan (c = 0) against the constraints and solves the QP only when it breaks one.
The cost is the H2 cost of the moves'
response alone, 0.5 C' H C (stage h (|C1 x|^2 + 2 x' C1' D12 u + |D12 u|^2), the integral by the
rectangle rule, the tail under u = F x from a Lyapunov solve): the least-cost change of the H2
plan that keeps the constraints. Its cross term with the state (zero if F were the optimum of the
sampled cost; :attr:`MpcDesign.cross_gain` measures it) is left out on purpose: with it, the
unconstrained optimum is the discrete LQR, not H2-SAVGS; measured at 1 ms, that LQR law is ~7 %
softer and scored 25.1 % RCI on the chapter-4 road (seed 0) where H2-SAVGS scores 27.5 %.

The solver (``solver``): Clarabel (interior point, cold start) by default. OSQP, warm-started from
the last plan shifted by one move, was measured slower with the stiff exact slack penalty this
needs (``benchmarks/bench_mpc.py``, 10 cm bump: 8.5 ms mean, 171 ms worst, one iteration-limit
failure in 692 solves, against Clarabel's 3.7 ms mean, 5.5 ms worst, none).

Condensed QP in C = [c_0 .. c_{N-1}]: 0.5 C' H C, with the predicted references (every
``angle_stride``-th move's end) and the commands u_k as rows (``*_free`` z0 + ``*_rows`` C); the
System adds the angle slack and the bounds.
"""

import dataclasses as dc
from pathlib import Path

import numpy as np
import scipy.linalg as sla

from savgs_drake.params import ParameterError, _check, load_model_yaml, load_packaged_or_path
from savgs_drake.synthesis.h2_design import H2Design, H2Weights, design_h2, h2_problem
from savgs_drake.systems.hinf_controller import zoh

SOLVERS = ("osqp", "clarabel")


@dc.dataclass
class MpcParams:
    """``mpc_quarter_car.yaml``: the MPC's own choices; the model and cost are H2-SAVGS's."""

    h2_weights: str
    """H2-SAVGS's weights: a packaged file's name (``h2_quarter_car.yaml``) or a YAML path."""
    block_s: float
    """Length of one move of the horizon (the input is held over it)."""
    horizon_blocks: int
    angle_margin_deg: float
    """The predicted link-angle reference is kept this far inside the reference range."""
    angle_stride: int
    """The reference is constrained at every ``angle_stride``-th move of the horizon (it moves
    slowly: fewer rows, a faster QP)."""
    slack_weight: float
    """Weight of the angle slack, squared (per rad^2) and linear (per rad), in units of one
    move's cost (the QP is scaled so that H's mean diagonal is 1)."""
    solver: str
    """``osqp`` (first order, warm-started from the last plan) or ``clarabel`` (interior point,
    cold; measured faster here and bounded in the worst case: module docstring; both ship with
    Drake)."""
    solver_tolerance: float
    """The solver's absolute and relative tolerances."""

    def validate(self):
        _check("block_s", self.block_s, 1e-3, 0.1)
        _check("horizon_blocks", self.horizon_blocks, 1, 200)
        _check("angle_margin_deg", self.angle_margin_deg, 0.0, 45.0)
        _check("angle_stride", self.angle_stride, 1, self.horizon_blocks)
        _check("slack_weight", self.slack_weight, 1.0, 1e8)
        if self.solver not in SOLVERS:
            raise ParameterError(f"solver = {self.solver!r} is not one of {list(SOLVERS)}")
        _check("solver_tolerance", self.solver_tolerance, 1e-9, 1e-2)
        return self

    def weights(self) -> H2Weights:
        w = load_packaged_or_path(H2Weights, self.h2_weights, "h2_weights")
        if not w.link_washout_hz > 0:
            raise ParameterError(f"h2_weights = {self.h2_weights!r}: link_washout_hz = "
                                 f"{w.link_washout_hz!r}; the MPC needs a washout > 0 (without "
                                 "one its reference's cost-to-go does not decay)")
        return w


def load_mpc_params(path: str | Path | None = None) -> MpcParams:
    """``mpc_quarter_car.yaml`` unless ``path``."""
    return load_model_yaml(MpcParams, path or None, "mpc_quarter_car")


@dc.dataclass
class MpcDesign:
    """The MPC's model, estimator and condensed QP (module docstring); SI, deviations from the
    trim, all sampled at ``params.block_s`` (the plant step)."""

    params: MpcParams
    h2: H2Design
    """H2-SAVGS's design on the same problem: its rho, mu, its state feedback and estimator."""
    Az: np.ndarray
    Bc: np.ndarray
    By: np.ndarray
    """The controller's state z = [estimate x, link-angle reference r]:
    z_{k+1} = Az z_k + Bc c_k + By y_k, y = [sprung acc., suspension defl.]; with c = 0 it is
    H2-SAVGS's discrete controller and integrator, matrix for matrix."""
    F: np.ndarray
    """u_k = F x_k + c_k: H2-SAVGS's state feedback and the QP's move."""
    H: np.ndarray
    """The cost of the moves alone, 0.5 C' H C (the H2 cost of their response)."""
    angle_rows: np.ndarray
    angle_free: np.ndarray
    command_rows: np.ndarray
    command_free: np.ndarray
    """Predicted references = angle_free z0 + angle_rows C (every ``angle_stride``-th move), the
    commands u_k = command_free z0 + command_rows C (every move)."""
    cross_gain: float
    """|H^-1 G| / |F|: the size of the cost's cross term the QP leaves out, relative to the law
    (0 if F were the optimum of the sampled cost)."""
    verified: bool
    """The sampled loop (plant, estimator and integrator at ``block_s``, c = 0) is stable."""
    n_measurements = 2
    n_controls = 1

    @property
    def n_states(self) -> int:
        return self.Az.shape[0]

    def as_json(self):
        p = self.params
        return {"verified": self.verified, "order": self.n_states,
                "h2_norm_unconstrained": self.h2.h2_norm, "rho": self.h2.frontier.point.rho,
                "mu": self.h2.frontier.point.mu, "horizon_s": p.block_s * p.horizon_blocks,
                "horizon_blocks": p.horizon_blocks, "solver": p.solver,
                "qp_variables": self.H.shape[0] + 1,
                "qp_constraint_rows": 2 * self.angle_rows.shape[0] + self.command_rows.shape[0],
                "cross_term_relative": self.cross_gain}


def _predictions(Acl, Bd, Fz, N):
    """z_k = Phi_k z0 + Gamma_k C (k = 0..N) and u_k = Fz z_k + c_k = Ufree_k z0 + Urows_k C
    (k < N) under u = F x + c."""
    n, m = Bd.shape
    Phi, Gam = [np.eye(n)], [np.zeros((n, N * m))]
    for k in range(N):
        g = Acl @ Gam[-1]
        g[:, k * m:(k + 1) * m] += Bd
        Phi.append(Acl @ Phi[-1])
        Gam.append(g)
    Ufree, Urows = [], []
    for k in range(N):
        E = np.zeros((m, N * m))
        E[:, k * m:(k + 1) * m] = np.eye(m)
        Ufree.append(Fz @ Phi[k])
        Urows.append(Fz @ Gam[k] + E)
    return Phi, Gam, Ufree, Urows


def design_mpc(lin, params: MpcParams | None = None, h2: H2Design | None = None) -> MpcDesign:
    """The MPC on ``lin`` (H2-SAVGS's synthesis plant) with ``params`` (default
    ``mpc_quarter_car.yaml``); ``h2``: H2-SAVGS's design on it (computed when None)."""
    p = (params or load_mpc_params()).validate()
    w = p.weights().validate()
    h2 = design_h2(lin, w) if h2 is None else h2
    problem = h2_problem(lin, w)
    C1, D12 = problem.performance(h2.frontier.point.rho, h2.frontier.point.mu)
    A, B = problem.A, problem.B2
    K = h2.K  # (A + B2 F + L C2 + L D22 F, -L, F, 0)
    F, L = np.asarray(K.C), -np.asarray(K.B)
    n, h, N = A.shape[0], p.block_s, p.horizon_blocks
    leak = -2 * np.pi * w.link_washout_hz
    # The controller: H2-SAVGS's observer with u = F x + c and the reference integrator, as
    # make_hinf_link_reference builds it (zero-order hold on c and y).
    Ac = np.block([[np.asarray(K.A), np.zeros((n, 1))], [F, np.array([[leak]])]])
    Az, Bz = zoh(Ac, np.block([[B + L @ problem.D22, -L], [np.ones((1, 1)), np.zeros((1, 2))]]), h)
    # The prediction: the model in closed loop with u = F x + c (the estimate follows it), and r.
    Ap = np.block([[A + B @ F, np.zeros((n, 1))], [F, np.array([[leak]])]])
    Acl, Bd = zoh(Ap, np.vstack([B, [[1.0]]]), h)
    if np.max(np.abs(np.linalg.eigvals(Acl[:n, :n]))) >= 1.0:
        raise ValueError(f"block_s = {h!r}: H2-SAVGS's state feedback is not stable sampled at it")
    Fz = np.hstack([F, [[0.0]]])
    Q = np.zeros((n + 1, n + 1))
    Q[:n, :n] = h * C1.T @ C1
    S = np.vstack([h * C1.T @ D12, [[0.0]]])
    R = h * D12.T @ D12
    # The cost-to-go beyond the horizon under u = F x (r carries no cost; its leak is stable).
    P = sla.solve_discrete_lyapunov(Acl.T, Q + S @ Fz + Fz.T @ S.T + Fz.T @ R @ Fz)
    Phi, Gam, Ufree, Urows = _predictions(Acl, Bd, Fz, N)
    H = Gam[N].T @ P @ Gam[N]
    G = Gam[N].T @ P @ Phi[N]
    for k in range(N):
        H += Gam[k].T @ Q @ Gam[k] + Gam[k].T @ S @ Urows[k] + Urows[k].T @ S.T @ Gam[k] \
            + Urows[k].T @ R @ Urows[k]
        G += Gam[k].T @ Q @ Phi[k] + Gam[k].T @ S @ Ufree[k] + Urows[k].T @ S.T @ Phi[k] \
            + Urows[k].T @ R @ Ufree[k]
    H = 0.5 * (H + H.T)
    cross = float(np.linalg.norm(np.linalg.solve(H, G)[0, :n]) / np.linalg.norm(F))
    steps = range(p.angle_stride, N + 1, p.angle_stride)
    er = np.zeros(n + 1)
    er[n] = 1.0
    # The sampled loop with c = 0: the plant (zero-order hold) and the controller.
    Ag, Bg = zoh(A, B, h)
    C2, D22 = problem.C2, problem.D22
    loop = np.block([[Ag, Bg @ Fz], [Bz[:, 1:] @ C2, Az + Bz[:, 1:] @ D22 @ Fz]])
    stable = bool(np.max(np.abs(np.linalg.eigvals(loop))) < 1.0)
    return MpcDesign(p, h2, Az, Bz[:, :1], Bz[:, 1:], F, 2.0 * H,
                     np.array([er @ Gam[k] for k in steps]), np.array([er @ Phi[k] for k in steps]),
                     np.vstack(Urows), np.vstack(Ufree), cross, stable)
