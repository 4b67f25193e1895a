"""MPC-SAVGS's controller: H2-SAVGS's estimator and a constrained QP at every step (issue 22).

.. pydrake_system::

    name: MpcLinkRate
    input_ports:
    - sprung_acceleration_m_per_s2
    - suspension_deflection_m
    output_ports:
    - link_rate_command_rad_per_s
    - constraint_slack

Inputs as the quarter car's ports (the deflection's trim value is subtracted here). State: the
estimate x (the design's model, deviations from the trim) and the command u it applies, both
updated at the step h: from x_k the QP of :class:`savgs_drake.synthesis.mpc_design.MpcDesign`
gives the move c_0 and u_k = F x_k + c_0 (OSQP through Drake's ``MathematicalProgram``,
warm-started from the last plan shifted by one step), then x_{k+1} = Ao x_k + Bu u_k + By y_k
(the estimator sampled at h with a zero-order hold). Output ``link_rate_command_rad_per_s``: u;
``constraint_slack``: the QP's two slacks [angle rad, link rate rad/s], zero while no constraint
would be broken.

Constraints, at every block's end of the horizon: the modelled link angle in
[``angle_min_rad``, ``angle_max_rad``] (deviation from ``trim_angle_rad``) less the design's
margin, soft; the modelled actual link rate within +-``link_rate_max_rad_per_s``, soft; every
move within +-``link_rate_max_rad_per_s``, hard.

When H2-SAVGS's own plan (c = 0: matrix products) breaks no constraint, it is the QP's solution
and no solver runs; otherwise OSQP solves it (:attr:`qp_steps` counts these). A QP
the solver does not solve is not used: the last plan, shifted, is applied instead and counted
(:attr:`failures`). :attr:`solve_times_s` keeps each OSQP solve's wall time (the benchmark reads
them; they never reach a log, which stays the same on every machine).

AutoDiffXd (``linearise --closed-loop``): u = F x, the QP's solution while no constraint is
active, as at the trim.
"""

import math
import time

import numpy as np
from pydrake.solvers import MathematicalProgram, OsqpSolver, SolverOptions
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS
from savgs_drake.systems.hinf_controller import zoh


@TemplateSystem.define("MpcLinkRate_", T_list=SCALARS)
def MpcLinkRate_(T):
    class Impl(LeafSystem_[T]):
        def _construct(self, design, *, time_step_s: float, trim_deflection_m: float,
                       trim_angle_rad: float, angle_min_rad: float, angle_max_rad: float,
                       link_rate_max_rad_per_s: float, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not (math.isfinite(time_step_s) and time_step_s > 0):
                raise ValueError(f"time_step_s = {time_step_s!r} is outside the allowed range (0, inf)")
            if abs(design.params.block_s - time_step_s) > 1e-12:
                raise ValueError(f"time_step_s = {time_step_s!r}: the design's block_s is "
                                 f"{design.params.block_s!r}; they must be equal")
            if not angle_min_rad < trim_angle_rad < angle_max_rad:
                raise ValueError(f"trim_angle_rad = {trim_angle_rad!r} is outside (angle_min_rad, "
                                 f"angle_max_rad) = ({angle_min_rad!r}, {angle_max_rad!r})")
            if not link_rate_max_rad_per_s > 0:
                raise ValueError(f"link_rate_max_rad_per_s = {link_rate_max_rad_per_s!r} must be > 0")
            self._args = (design, float(time_step_s), float(trim_deflection_m), float(trim_angle_rad),
                          float(angle_min_rad), float(angle_max_rad), float(link_rate_max_rad_per_s))
            d = design
            self._n = n = d.n_states
            Ao, Bo = zoh(d.A + d.L @ d.C2, np.hstack([d.B + d.L @ d.D22, -d.L]), time_step_s)
            self._Ao, self._Bu, self._By = Ao, Bo[:, 0], Bo[:, 1:]
            self._F = np.asarray(d.F)[0]
            self.failures = 0
            self.solve_times_s = []
            if T is float:
                self._qp_setup(d, trim_angle_rad, angle_min_rad, angle_max_rad,
                               link_rate_max_rad_per_s)
            self._inputs = [self.DeclareVectorInputPort(name, 1) for name in
                            ("sprung_acceleration_m_per_s2", "suspension_deflection_m")]
            # State: [estimate (n), command, angle slack, rate slack, last plan (N + 2)]: the plan
            # warm-starts the next solve, and kept in the context it makes every run repeat.
            self.DeclareDiscreteState(BasicVector_[T](np.zeros(n + 3 + d.H.shape[0] + 2)))
            self.DeclarePeriodicDiscreteUpdateEvent(time_step_s, 0.0, self._update)
            self.DeclareVectorOutputPort("link_rate_command_rad_per_s", 1,
                                         lambda c, o: o.SetFromVector(self._state(c)[n:n + 1]),
                                         {self.xd_ticket()})
            self.DeclareVectorOutputPort("constraint_slack", 2,
                                         lambda c, o: o.SetFromVector(self._state(c)[n + 1:n + 3]),
                                         {self.xd_ticket()})

        def _construct_copy(self, other, converter=None):
            d, h, d0, theta0, lo, hi, rate = other._args
            Impl._construct(self, d, time_step_s=h, trim_deflection_m=d0, trim_angle_rad=theta0,
                            angle_min_rad=lo, angle_max_rad=hi, link_rate_max_rad_per_s=rate,
                            converter=converter)

        def _qp_setup(self, d, trim, lo, hi, rate_max):
            N = d.H.shape[0]
            margin = math.radians(d.params.angle_margin_deg)
            self._angle_bounds = (lo - trim + margin, hi - trim - margin)
            self._rate_max = rate_max
            prog = self._prog = MathematicalProgram()
            self._U = prog.NewContinuousVariables(N, "u")
            self._s = prog.NewContinuousVariables(2, "slack")
            w = d.params.slack_weight * d.cost_scale
            H = np.zeros((N + 2, N + 2))
            H[:N, :N] = d.H
            H[N, N] = H[N + 1, N + 1] = 2.0 * w
            self._H = H
            x = np.concatenate([self._U, self._s])
            prog.AddQuadraticCost(H, np.zeros(N + 2), x, is_convex=True)
            one = np.ones((N, 1))
            # angle rows - s_a <= upper;  angle rows + s_a >= lower (and the same for the rate).
            self._rows = []
            for rows, k in ((d.angle_rows, 0), (d.rate_rows, 1)):
                sl = np.zeros((N, 2))
                sl[:, k:k + 1] = one
                up = prog.AddLinearConstraint(np.hstack([rows, -sl]), np.full(N, -np.inf),
                                              np.zeros(N), x)
                down = prog.AddLinearConstraint(np.hstack([rows, sl]), np.zeros(N),
                                                np.full(N, np.inf), x)
                self._rows.append((up, down))
            self._commands = prog.AddLinearConstraint(d.command_rows, np.full(N, -rate_max),
                                                      np.full(N, rate_max), self._U)
            prog.AddBoundingBoxConstraint(0.0, np.inf, self._s)
            self._solver = OsqpSolver()
            self.qp_steps = 0
            self._options = SolverOptions()
            for key, value in (("eps_abs", d.params.solver_tolerance),
                               ("eps_rel", d.params.solver_tolerance), ("verbose", 0)):
                self._options.SetOption(self._solver.id(), key, value)

        def _state(self, context):
            return context.get_discrete_state_vector().CopyToVector()

        def solve(self, x, plan):
            """The QP from the estimate ``x``, warm-started from the last ``plan`` shifted by one
            move: the plan [c_0 .. c_{N-1}, angle slack, rate slack]."""
            d = self._args[0]
            N = d.H.shape[0]
            if self._feasible(x):  # H2-SAVGS's plan (c = 0) keeps every constraint: the optimum
                return np.zeros(N + 2)
            self.qp_steps += 1
            lo, hi = self._angle_bounds
            for (up, down), free, low, high in (
                    (self._rows[0], d.angle_free @ x, lo, hi),
                    (self._rows[1], d.rate_free @ x, -self._rate_max, self._rate_max)):
                up.evaluator().UpdateUpperBound(high - free)
                down.evaluator().UpdateLowerBound(low - free)
            u = d.command_free @ x
            self._commands.evaluator().UpdateLowerBound(-self._rate_max - u)
            self._commands.evaluator().UpdateUpperBound(self._rate_max - u)
            guess = np.concatenate([plan[1:N], [0.0], plan[N:]])
            start = time.perf_counter()
            result = self._solver.Solve(self._prog, guess, self._options)
            self.solve_times_s.append(time.perf_counter() - start)
            if result.is_success():
                return result.GetSolution(np.concatenate([self._U, self._s]))
            self.failures += 1
            return guess

        def _feasible(self, x):
            """H2-SAVGS's plan from ``x`` (c = 0) keeps every constraint."""
            d, r = self._args[0], self._rate_max
            lo, hi = self._angle_bounds
            angle = d.angle_free @ x
            return bool(np.all((angle >= lo) & (angle <= hi)) and np.all(np.abs(d.rate_free @ x) <= r)
                        and np.all(np.abs(d.command_free @ x) <= r))

        def _update(self, context, discrete_state):
            s = self._state(context)
            n = self._n
            x = s[:n]
            y = np.array([self._inputs[0].Eval(context)[0],
                          self._inputs[1].Eval(context)[0] - self._args[2]])
            if T is float:
                plan = self.solve(x, s[n + 3:])
                u, slack = self._F @ x + plan[0], plan[-2:]
            else:  # the unconstrained law; the plan states stay at zero
                plan = np.zeros(len(s) - n - 3)
                u, slack = self._F @ x, np.zeros(2)
            new = self._Ao @ x + self._Bu * u + self._By @ y
            discrete_state.get_mutable_vector().SetFromVector(
                np.concatenate([new, [u], slack, plan]))

    return Impl


MpcLinkRate = MpcLinkRate_[None]
