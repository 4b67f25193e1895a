"""H2-SAVGS (issue 22): the H2 (LQG) controller of the bound, as a design to run.

The synthesis plant, road shaping filter and cost are the H2 bound's
(:mod:`savgs_drake.synthesis.h2_bound`: our linearisation of the rear corner at 90 deg with its
road-equivalent damper, the 18 Hz inner-loop lag and the 1.5 ms delay, the approach-1 road): the
design is a frontier point at a chosen rms link rate, with RHI not worse than passive
(``h2_quarter_car.yaml``: ``link_rate_budget_rad_per_s``, ``rhi_floor_pct``).

Four robustness choices differ from the bound's problem (``h2_quarter_car.yaml``, measured on
the Drake loop): the command's weight rolls off from 4 to 120 Hz (as W_act3); the filter assumes
a noisier deflection sensor (1e-7 m^2 s instead of 1e-12: with an exact deflection the LQG
controller has a pole at +10.9 rad/s that only the loop holds, and the Drake loop let it go,
+0.4 /s); and the cost weighs the deflection 10x more (eps 1000: the link stays within 33-169 deg
on the chapter-4 road instead of touching its stops). Each costs the linear design < 1 point.

And the link washout (``link_washout_hz``): the scheme integrates the controller's link-rate
command into the link-angle reference with a 0.3 Hz leak, and the synthesis plant carries the
same washout (as QA-SAVGS's). Without it (the bound's plant: the link angle the plain integral,
held near the trim only by the cost's small deflection weight) the LQG loop closed on the Drake
car had a disk margin of 0.002 and a growing 0.08 Hz mode, and the links ran to their stops.

The controller (order 10: the plant, the actuation model, the road filter and the roll-off) maps
the sprung acceleration and the suspension deflection to the link-rate command.

Verification (:attr:`H2Design.verified`): the closed loop on the synthesis plant is stable
(separation: the state-feedback and filter spectra) and its cost from a Lyapunov solve equals the
Riccati optimum to 1e-6. The H2 norm reported is sqrt(J), the norm of the weighted outputs for the
unit-intensity road and noise inputs.
"""

import dataclasses as dc
import math
from pathlib import Path

import control

from savgs_drake.params import _check, load_model_yaml
from savgs_drake.synthesis.h2_bound import FrontierPoint, H2Options, H2Problem
from savgs_drake.synthesis.hinf import with_link_washout

COST_TOLERANCE = 1e-6


@dc.dataclass
class H2Weights:
    """What H2-SAVGS chooses on the bound's frontier (``h2_quarter_car.yaml``)."""

    link_rate_budget_rad_per_s: float
    """rms actual link rate of the design on the synthesis plant (the frontier's budget)."""
    rhi_floor_pct: float
    """Least RHI improvement on passive (%) on the synthesis plant (0: not worse than passive)."""
    link_washout_hz: float
    """The integrated link reference leaks back to the trim at this corner frequency, in the
    implementation and in the synthesis plant (as QA-SAVGS's; 0: a pure integrator)."""
    command_rolloff_zero_hz: float
    command_rolloff_pole_hz: float
    """The command's weight rises from 1 above the zero to pole / zero above the pole
    (:attr:`savgs_drake.synthesis.h2_bound.H2Options.command_rolloff_hz`), as QA-SAVGS's W_act3."""
    deflection_weight: float
    """eps of the cost (s^-4, :attr:`H2Options.deflection_weight`; the bound's is 100)."""
    deflection_noise: float
    """Intensity of the deflection measurement noise the filter assumes, m^2 s
    (:attr:`H2Options.deflection_noise`; the bound's is 1e-12)."""

    def validate(self):
        _check("link_rate_budget_rad_per_s", self.link_rate_budget_rad_per_s, 0.5, 30.0)
        _check("rhi_floor_pct", self.rhi_floor_pct, -50.0, 50.0)
        _check("link_washout_hz", self.link_washout_hz, 0.0, 5.0)
        _check("command_rolloff_zero_hz", self.command_rolloff_zero_hz, 0.0, 1e3, low_open=True)
        _check("command_rolloff_pole_hz", self.command_rolloff_pole_hz,
               self.command_rolloff_zero_hz, 1e4, low_open=True)
        _check("deflection_weight", self.deflection_weight, 0.0, 1e6)
        _check("deflection_noise", self.deflection_noise, 0.0, 1e-3, low_open=True)
        return self

    def options(self, base: H2Options | None = None) -> H2Options:
        """The bound's options (``base``, default :class:`H2Options`) with this roll-off,
        deflection weight and deflection noise."""
        return dc.replace(base or H2Options(), command_rolloff_hz=(self.command_rolloff_zero_hz,
                                                                   self.command_rolloff_pole_hz),
                          deflection_weight=self.deflection_weight,
                          deflection_noise=self.deflection_noise)


def load_h2_weights(path: str | Path | None = None) -> H2Weights:
    return load_model_yaml(H2Weights, path or None, "h2_quarter_car")


@dc.dataclass
class H2Design:
    """An H2 design and its verification."""

    frontier: FrontierPoint
    """Its loop on the synthesis plant is stable: :meth:`H2Problem.solve` refuses any other
    (separated spectra)."""
    weights: H2Weights
    options: H2Options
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
        return bool(abs(p.cost - p.cost_riccati) <= COST_TOLERANCE * p.cost)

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
    """The frontier point of ``weights`` on the bound's problem for ``lin`` (a LinearCorner), its
    link drift mode moved to the washout (:func:`savgs_drake.synthesis.hinf.with_link_washout`)
    and the command weighted by the weights' roll-off (``options``: the bound's, default
    :class:`H2Options`)."""
    w = (weights or load_h2_weights()).validate()
    problem = h2_problem(lin, w, options)
    point = problem.frontier_point(w.link_rate_budget_rad_per_s, w.rhi_floor_pct)
    return H2Design(point, w, problem.options)


def h2_problem(lin, weights: H2Weights, options: H2Options | None = None) -> H2Problem:
    """The H2 problem H2-SAVGS solves on ``lin``: the bound's, its plant's link angle washed out
    at ``weights.link_washout_hz``, with the weights' roll-off, deflection weight and noise."""
    G = lin.ss()
    if weights.link_washout_hz > 0:
        washed = with_link_washout(G, weights.link_washout_hz)
        G = control.ss(washed.A, washed.B, washed.C, washed.D, inputs=list(G.input_labels),
                       outputs=list(G.output_labels))
    return H2Problem(G, weights.options(options))

