"""MPC-SAVGS's controller: H2-SAVGS's estimator and integrator, and a constrained QP at every
step (issue 22).

.. pydrake_system::

    name: MpcLinkReference
    input_ports:
    - sprung_acceleration_m_per_s2
    - suspension_deflection_m
    output_ports:
    - link_angle_reference_rad
    - angle_slack_rad

Inputs as the quarter car's ports (the deflection's trim value is subtracted here). State z =
[estimate x, reference r] (deviations from the trim; :attr:`MpcDesign.Az`), the QP's last slack
and its last plan, updated at the step h: from z_k the QP of
:class:`savgs_drake.synthesis.mpc_design.MpcDesign` gives the move c_k (the command is
u_k = F x_k + c_k), then z_{k+1} = Az z_k + Bc c_k + By y_k. With c = 0 this is H2-SAVGS's
discrete controller and reference integrator, matrix for matrix. Output
``link_angle_reference_rad``: the trim angle plus r, clamped to [``angle_min_rad``,
``angle_max_rad``]; ``angle_slack_rad``: the QP's slack, zero while no constraint is broken.

Constraints over the horizon: the reference r within the range less the design's margin (soft:
the slack, weighed heavily, keeps the QP feasible) and every command within
+-``link_rate_max_rad_per_s`` (hard). When H2-SAVGS's own plan (c = 0: matrix products) keeps
them, it is the QP's solution and no solver runs; otherwise the design's solver (Drake's
``MathematicalProgram``; OSQP warm-started from the last plan shifted by one move, or Clarabel)
solves it, counted in :attr:`qp_steps`. A
QP the solver does not solve is not used: the shifted last plan is applied and counted in
:attr:`failures`. :attr:`solve_times_s` keeps each solve's wall time (the benchmark reads them;
they never reach a log, which stays the same on every machine).

AutoDiffXd (``linearise --closed-loop``): c = 0, the QP's solution while no constraint is
active, as at the trim.
"""

import math
import time

import numpy as np
from pydrake.solvers import ClarabelSolver, MathematicalProgram, OsqpSolver, SolverOptions
from pydrake.systems.framework import BasicVector_, LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS, sclip


@TemplateSystem.define("MpcLinkReference_", T_list=SCALARS)
def MpcLinkReference_(T):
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
            self._nz = nz = d.n_states
            self._N = N = d.H.shape[0]
            self.failures = 0
            self.qp_steps = 0
            self.solve_times_s = []
            if T is float:
                self._qp_setup(d, trim_angle_rad, angle_min_rad, angle_max_rad,
                               link_rate_max_rad_per_s)
            self._inputs = [self.DeclareVectorInputPort(name, 1) for name in
                            ("sprung_acceleration_m_per_s2", "suspension_deflection_m")]
            # State: [z (estimate, reference), slack, last plan (N moves, slack)]: the plan
            # warm-starts the next solve, and kept in the context it makes every run repeat.
            self.DeclareDiscreteState(BasicVector_[T](np.zeros(nz + 1 + N + 1)))
            self.DeclarePeriodicDiscreteUpdateEvent(time_step_s, 0.0, self._update)
            self.DeclareVectorOutputPort("link_angle_reference_rad", 1, self._calc_reference,
                                         {self.xd_ticket()})
            self.DeclareVectorOutputPort("angle_slack_rad", 1,
                                         lambda c, o: o.SetFromVector(self._state(c)[nz:nz + 1]),
                                         {self.xd_ticket()})

        def _construct_copy(self, other, converter=None):
            d, h, d0, theta0, lo, hi, rate = other._args
            Impl._construct(self, d, time_step_s=h, trim_deflection_m=d0, trim_angle_rad=theta0,
                            angle_min_rad=lo, angle_max_rad=hi, link_rate_max_rad_per_s=rate,
                            converter=converter)

        def _qp_setup(self, d, trim, lo, hi, rate_max):
            N = self._N
            margin = math.radians(d.params.angle_margin_deg)
            self._angle_bounds = (lo - trim + margin, hi - trim - margin)
            if not self._angle_bounds[0] < 0.0 < self._angle_bounds[1]:
                raise ValueError(f"angle_margin_deg = {d.params.angle_margin_deg!r} leaves no room "
                                 f"around the trim in [{lo!r}, {hi!r}] rad")
            self._rate_max = rate_max
            prog = self._prog = MathematicalProgram()
            self._c = prog.NewContinuousVariables(N, "c")
            self._s = prog.NewContinuousVariables(1, "slack")
            # Scaled so that one move's cost is ~1 (H's mean diagonal): OSQP converges on it.
            scale = 1.0 / float(np.mean(np.diag(d.H)))
            H = np.zeros((N + 1, N + 1))
            H[:N, :N] = scale * d.H
            w = d.params.slack_weight
            H[N, N] = 2.0 * w
            b = np.zeros(N + 1)
            b[N] = w  # a linear term too: the penalty is exact, no slack while one is not needed
            x = np.concatenate([self._c, self._s])
            prog.AddQuadraticCost(H, b, x, is_convex=True)
            # reference rows - s <= upper;  reference rows + s >= lower.
            ones = np.ones((d.angle_rows.shape[0], 1))
            self._up = prog.AddLinearConstraint(np.hstack([d.angle_rows, -ones]),
                                                np.full(len(ones), -np.inf), np.zeros(len(ones)), x)
            self._down = prog.AddLinearConstraint(np.hstack([d.angle_rows, ones]), np.zeros(len(ones)),
                                                  np.full(len(ones), np.inf), x)
            self._commands = prog.AddLinearConstraint(d.command_rows, np.full(N, -rate_max),
                                                      np.full(N, rate_max), self._c)
            prog.AddBoundingBoxConstraint(0.0, np.inf, self._s)
            self._options = SolverOptions()
            tol = d.params.solver_tolerance
            if d.params.solver == "osqp":
                self._solver, self._warm = OsqpSolver(), True
                settings = (("eps_abs", tol), ("eps_rel", tol), ("verbose", 0), ("max_iter", 20000))
            else:
                self._solver, self._warm = ClarabelSolver(), False
                settings = (("tol_gap_abs", tol), ("tol_gap_rel", tol), ("tol_feas", tol))
            for key, value in settings:
                self._options.SetOption(self._solver.id(), key, value)

        def _state(self, context):
            return context.get_discrete_state_vector().CopyToVector()

        def feasible(self, z) -> bool:
            """H2-SAVGS's plan from ``z`` (c = 0) keeps every constraint."""
            d, (lo, hi) = self._args[0], self._angle_bounds
            r = d.angle_free @ z
            return bool(np.all((r >= lo) & (r <= hi))
                        and np.all(np.abs(d.command_free @ z) <= self._rate_max))

        def solve(self, z, plan):
            """The plan [c_0 .. c_{N-1}, slack] from ``z``, warm-started from the last ``plan``
            shifted by one move."""
            d, N = self._args[0], self._N
            if self.feasible(z):
                return np.zeros(N + 1)
            self.qp_steps += 1
            lo, hi = self._angle_bounds
            r = d.angle_free @ z
            self._up.evaluator().UpdateUpperBound(hi - r)
            self._down.evaluator().UpdateLowerBound(lo - r)
            u = d.command_free @ z
            self._commands.evaluator().UpdateLowerBound(-self._rate_max - u)
            self._commands.evaluator().UpdateUpperBound(self._rate_max - u)
            guess = np.concatenate([plan[1:N], [0.0], plan[N:]])
            start = time.perf_counter()
            result = self._solver.Solve(self._prog, guess if self._warm else None, self._options)
            self.solve_times_s.append(time.perf_counter() - start)
            if result.is_success():
                return result.GetSolution(np.concatenate([self._c, self._s]))
            self.failures += 1
            return guess

        def _update(self, context, discrete_state):
            s = self._state(context)
            d, nz = self._args[0], self._nz
            z = s[:nz]
            y = np.array([self._inputs[0].Eval(context)[0],
                          self._inputs[1].Eval(context)[0] - self._args[2]])
            if T is float:
                plan = self.solve(z, s[nz + 1:])
            else:  # c = 0; the plan states stay at zero
                plan = np.zeros(self._N + 1)
            new = d.Az @ z + d.Bc[:, 0] * plan[0] + d.By @ y
            discrete_state.get_mutable_vector().SetFromVector(
                np.concatenate([new, plan[-1:], plan]))

        def _calc_reference(self, context, output):
            _, _, _, theta0, lo, hi, _ = self._args
            r = self._state(context)[self._nz - 1]
            output.SetFromVector(np.array([sclip(theta0 + r, lo, hi)]))

    return Impl


MpcLinkReference = MpcLinkReference_[None]
