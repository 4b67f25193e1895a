"""H2-SAVGS (issue 22): the H2 (LQG) controller of the bound, as a design to run.

The synthesis plant, road shaping filter, noise and cost are exactly the H2 bound's
(:mod:`savgs_drake.synthesis.h2_bound`: our linearisation of the rear corner at 90 deg with its
road-equivalent damper, the 18 Hz inner-loop lag and the 1.5 ms delay, the approach-1 road): the
design is the bound's frontier point at a chosen rms link rate, with RHI not worse than passive
(``h2_quarter_car.yaml``: ``link_rate_budget_rad_per_s``, ``rhi_floor_pct``). So the frontier
figure's H2 point and the bound differ only by what the nonlinear loop costs.

The controller (order 9: the plant, the actuation model and the road filter) maps the sprung
acceleration and the suspension deflection to the link-rate command; the scheme integrates it
into the link-angle reference without a washout (the synthesis plant's link angle is the plain
integral, held near the trim by the cost's small deflection weight).

Verification (:attr:`H2Design.verified`): the closed loop on the synthesis plant is stable
(separation: the state-feedback and filter spectra) and its cost from a Lyapunov solve equals the
Riccati optimum to 1e-6. The H2 norm reported is sqrt(J), the norm of the weighted outputs for the
unit-intensity road and noise inputs.
"""

import dataclasses as dc
import math
from pathlib import Path

import control
import numpy as np

from savgs_drake.params import _check, load_model_yaml
from savgs_drake.synthesis.h2_bound import FrontierPoint, H2Options, H2Problem

COST_TOLERANCE = 1e-6


@dc.dataclass
class H2Weights:
    """What H2-SAVGS chooses on the bound's frontier (``h2_quarter_car.yaml``)."""

    link_rate_budget_rad_per_s: float
    """rms actual link rate of the design on the synthesis plant (the frontier's budget)."""
    rhi_floor_pct: float
    """Least RHI improvement on passive (%) on the synthesis plant (0: not worse than passive)."""

    def validate(self):
        _check("link_rate_budget_rad_per_s", self.link_rate_budget_rad_per_s, 0.5, 30.0)
        _check("rhi_floor_pct", self.rhi_floor_pct, -50.0, 50.0)
        return self


def load_h2_weights(path: str | Path | None = None) -> H2Weights:
    return load_model_yaml(H2Weights, path or None, "h2_quarter_car")


@dc.dataclass
class H2Design:
    """An H2 design and its verification."""

    frontier: FrontierPoint
    weights: H2Weights
    options: H2Options
    stable: bool
    """The synthesis plant's closed loop with ``K`` (separated spectra) decays."""
    n_measurements = 2
    n_controls = 1

    @property
    def K(self) -> control.StateSpace:
        """Inputs [sprung acceleration m/s^2, suspension deflection m] (deviations from the trim),
        output the link-rate command, rad/s; strictly proper."""
        return self.frontier.point.controller

    @property
    def h2_norm(self) -> float:
        return math.sqrt(self.frontier.point.cost)

    @property
    def verified(self) -> bool:
        p = self.frontier.point
        return bool(self.stable and abs(p.cost - p.cost_riccati) <= COST_TOLERANCE * p.cost)

    def as_json(self):
        p = self.frontier.point
        return {"h2_norm": self.h2_norm, "cost": p.cost, "cost_riccati": p.cost_riccati,
                "verified": self.verified, "order": self.K.nstates, "rho": p.rho, "mu": p.mu,
                "link_rate_budget_rad_per_s": self.weights.link_rate_budget_rad_per_s,
                "budget_binding": self.frontier.budget_binding,
                "rhi_floor_pct": self.weights.rhi_floor_pct,
                "rhi_floor_met": self.frontier.rhi_floor_met,
                "linear_rci_improvement_pct": p.rci_improvement_pct,
                "linear_rhi_improvement_pct": p.rhi_improvement_pct,
                "linear_link_rate_rms_rad_per_s": p.active.link_rate_rad_per_s}


def design_h2(lin, weights: H2Weights | None = None, options: H2Options | None = None) -> H2Design:
    """The frontier point of ``weights`` on the bound's problem for ``lin`` (a LinearCorner)."""
    w = (weights or load_h2_weights()).validate()
    problem = H2Problem(lin, options)
    point = problem.frontier_point(w.link_rate_budget_rad_per_s, w.rhi_floor_pct)
    return H2Design(point, w, problem.options, _separated_stable(problem, point))


def _separated_stable(problem, point) -> bool:
    """The observer-based loop's spectrum is the state feedback's and the filter's (the stiff
    closed-loop matrix's own eigenvalues can stray across the axis at the slow link mode)."""
    K = point.point.controller
    # K = (A + B2 F + L C2 + L D22 F, -L, F): recover F and L from it.
    F, L = K.C, -K.B
    A, B2, C2 = problem.A, problem.B2, problem.C2
    return bool(max(np.linalg.eigvals(A + B2 @ F).real.max(),
                    np.linalg.eigvals(A + L @ C2).real.max()) < 0)
