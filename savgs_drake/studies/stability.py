"""Is every shipped design stable at its trim, over the operating box? (issue 22)

For a scheme on a car, its closed loop is linearised at the trim
(:func:`savgs_drake.studies.closed_loop.closed_loop`) at every point of

* three damper operating points (:data:`DAMPERS`): the digressive curve linearised at rest (its
  steepest slope, c0 = c / 0.41: what the car has, briefly, at every reversal of a strut's speed),
  and the linear damper at the equivalent -E[F v] / E[v^2] of road A and of road C, measured on
  the passive full car (:func:`road_equivalent_scale`: 2.16 c and 0.99 c at 100 km/h; c is road
  C's by its calibration, road A's strokes are slow and see nearly c0);
* times the damper spread 0.8, 1.0, 1.2, and payload 0 and +20 % of the sprung mass.

A point is stable when every mode decays apart from the held integrators (FE-PID- and
PID-SAVGS's warp combination of the PID increments, :attr:`ClosedLoop.marginal_integrators`).
:func:`stability_sweep` returns the points; ``tests/test_stability.py`` asserts every one.

The loops' margins come from the same loop broken at the link references
(:func:`savgs_drake.studies.closed_loop.loop_margins`).
"""

import dataclasses as dc

import numpy as np

from savgs_drake.diagrams import schemes
from savgs_drake.params import load_corner, load_vehicle
from savgs_drake.studies.closed_loop import closed_loop
from savgs_drake.studies.full_car import road_case
from savgs_drake.studies.robustness import pole_summary
from savgs_drake.systems.full_car_plant import CORNERS

DAMPERS = ("rest", "road-A", "road-C")
DAMPER_SPREAD = (0.8, 1.0, 1.2)
PAYLOAD_SHARES = (0.0, 0.2)
EQUIVALENT_LENGTH_M = 300.0
"""The passive run that measures a road's damper equivalent (seed 0, 100 km/h)."""


def road_equivalent_scale(road: str, *, seed: int = 0, length_m: float = EQUIVALENT_LENGTH_M) -> float:
    """The dampers' equivalent linear coefficient on ISO road ``road`` as a multiple of c (the
    YAML's ``linear_Ns_per_m``): -E[F v] / E[v^2] of each corner's damper force F and strut rate v
    on the passive full car, averaged over the four corners."""
    run = road_case(road, seed, "passive", length_m, 3.0)
    ratios = []
    for c in CORNERS:
        F, v = run.signals[f"{c}_damper_force_N"], run.signals[f"{c}_strut_rate_m_per_s"]
        ratios.append(-np.mean(F * v) / np.mean(v * v) / load_corner(c.split("_")[0]).damper.linear_Ns_per_m)
    return float(np.mean(ratios))


@dc.dataclass
class StabilityPoint:
    car: str
    scheme: str
    damper: str
    """One of :data:`DAMPERS`."""
    damper_scale: float
    """The spread (x the operating point's coefficient)."""
    payload_kg: float
    stable: bool
    max_abs_eigenvalue: float
    """Over the modes that move (the held integrators left out)."""
    slowest_time_constant_s: float
    least_damping_ratio: float | None
    """Of the modes above 0.5 Hz."""
    marginal_integrators: int

    def as_json(self):
        return dc.asdict(self)


def damper_settings(damper: str, spread: float, road_scales: dict) -> dict:
    """``closed_loop``'s ``damper_model`` and ``damper_scale`` for an operating point."""
    if damper == "rest":
        return {"damper_model": "nonlinear", "damper_scale": spread}
    return {"damper_model": "linear", "damper_scale": spread * road_scales[damper]}


def stability_sweep(car: str, scheme_names=None, *, road_scales: dict | None = None,
                    spreads=DAMPER_SPREAD, payload_shares=PAYLOAD_SHARES) -> list:
    """:class:`StabilityPoint` of every scheme of ``scheme_names`` (default: every registered one
    that fits ``car``) at every damper operating point x spread x payload. ``road_scales``:
    ``{"road-A": x, "road-C": y}`` (default: measured, :func:`road_equivalent_scale`)."""
    if road_scales is None:
        road_scales = {f"road-{r}": road_equivalent_scale(r) for r in ("A", "C")}
    sprung = (load_vehicle().sprung_mass_kg if car == "full"
              else load_corner("rear").sprung_mass_kg)
    points = []
    for name in scheme_names or schemes.names(car):
        for damper in DAMPERS:
            for spread in spreads:
                for share in payload_shares:
                    settings = damper_settings(damper, spread, road_scales)
                    cl = closed_loop(car, name, payload_kg=share * sprung, **settings)
                    poles = pole_summary(cl)
                    points.append(StabilityPoint(car, name, damper, spread, share * sprung,
                                                 poles["stable"], poles["max_abs_eigenvalue"],
                                                 poles["slowest_time_constant_s"],
                                                 poles["least_damping_ratio"],
                                                 cl.marginal_integrators))
    return points
