"""F-H2-PREVIEW-SAVGS (issue 22, ours): wheelbase preview by the augmented delay-chain H2 design.

The rear wheels meet the front wheels' road a wheelbase later, tau = l / V (93.6 ms at 100 km/h
on the GT car). The standard preview formulation puts that delay into the generalised plant's road
model: per side, one white road rate d drives the front height through the road shaping filter of
:func:`savgs_drake.synthesis.hinf_full_car.road_shaping`, and the rear height is that height through
a delay chain::

    d_left  --> shaping --+--> front_left height
                          +--> [delay tau] --(+)--> rear_left height   (and the same on the right)
    r_left  --> rear_residual x shaping ------'

Everything else is F-H2-SAVGS's problem (:func:`savgs_drake.synthesis.h2_full_car.design_full_car_h2`,
the weights of ``h2_full_car.yaml``): the H2 controller's estimator reads the front corners'
measurements, infers their road, and the delay chain (states of the controller) carries it to
the rear corners' commands on time. No new sensor: only the speed.

The delay chain is Pade sections of ``pade_order`` in series, each of tau / n, n as near
``tau / section_s`` as gives a stable controller (ours; ``h2_preview_full_car.yaml``). The
controller must be stable: on road C the link stops open the loop, and an unstable controller
then winds up. Measured on our plant at 100 km/h (H2 norm of the synthesis loop, the
controller's right-half-plane poles): one Pade section of order 3 or 6 gives an unstable
controller (two and four poles at 13-28 Hz), which wound the links to their stops on every road
(RCI -15 % on road A); four sections of order 2 (8 states a side, its phase within 1
deg of the delay's to 8 Hz, 4.5 deg at 12 Hz) a
stable one with the same norm (20.97 against 21.74 without preview), as do 5, 6 or 8 of order 1
or 2. A chain of first-order lags is stable too, but it smooths the modelled rear road (norm
13.5-16.9: a plant that is not ours). Long delays are harder: at 20 km/h (468 ms) most counts
give an unstable controller and from ~16 sections sb10hd's Riccati solvers fail, so the count
is searched outward from the nominal one (:func:`design_wheelbase_preview`).

Why the residual (``rear_residual``, 0.5): with the rear roads wholly the delayed front ones, the
rear corners' estimator sees no process noise of its own and its poles lose their damping: the
synthesis loop's least damped mode was 16.9 Hz at zeta 0.015 (0.020 in Drake's closed loop at
rest), and on road C, where the links reach their stops, the rear corners scored 3-7 % RCI (19.5 %
without preview). Letting each rear road differ from the delayed front one by 0.5 x an independent
road (wheel paths are not one line, the chain is approximate, the speed drifts) gives zeta 0.07 in
Drake's closed loop (0.3: 0.046), costs 9 % of H2 norm (22.9 against 21.0) and, on the roads
(seed 0, 400 m), scored better on both: road A rear RCI 46.6 / 46.6 % (without residual 47.0 /
46.3, without preview 43.7 / 43.0), rear RHI -2.9 / -2.3 %; road C rear 20.1 / 20.4 %.

The design is for one speed (``design_speed_kmh``): at another speed the chain is mistimed.
"""

import dataclasses as dc
import math
from pathlib import Path

import control
import numpy as np
from slycot.exceptions import SlycotError

from savgs_drake.params import (
    RoadSensor,
    _check,
    load_model_yaml,
    load_packaged_or_path,
    load_road_sensor,
    load_vehicle,
)
from savgs_drake.synthesis.h2_full_car import FullCarH2Design, design_full_car_h2
from savgs_drake.synthesis.hinf_full_car import FullCarWeights, road_shaping
from savgs_drake.systems.road_sources import SOURCE_STEP_S

SIDES = ("left", "right")


@dc.dataclass
class PreviewParams:
    """The preview design's own parameters (``h2_preview_full_car.yaml``); the feedback weights
    stay in their file (``weights``)."""

    weights: str
    """The H2 weights: a packaged file's name (``h2_full_car.yaml``) or a YAML path."""
    design_speed_kmh: float
    """The forward speed the wheelbase delay is set for."""
    section_s: float
    """The nominal length of one Pade section of the delay chain."""
    pade_order: int
    max_sections: int
    """The search for a stable controller tries 1..max_sections sections."""
    rear_residual: float
    """Each rear road is the delayed front one plus this fraction of an independent road (of the
    same shaping): the estimator's allowance for what the delay does not carry."""

    def validate(self):
        _check("design_speed_kmh", self.design_speed_kmh, 1.0, 300.0)
        _check("section_s", self.section_s, 1e-3, 1.0)
        _check("pade_order", self.pade_order, 1, 4)
        _check("max_sections", self.max_sections, 1, 32)
        _check("rear_residual", self.rear_residual, 0.0, 1.0)
        return self

    def sections(self, delay_s: float) -> int:
        """The nominal section count of a ``delay_s`` chain: delay / ``section_s``, 1 to
        ``max_sections``."""
        return min(max(1, round(delay_s / self.section_s)), self.max_sections)

    def section_counts(self, delay_s: float) -> list:
        """The section counts to try, nearest :meth:`sections` first (the larger on a tie)."""
        nominal = self.sections(delay_s)
        return sorted(range(1, self.max_sections + 1), key=lambda n: (abs(n - nominal), -n))

    def feedback_weights(self) -> FullCarWeights:
        return load_packaged_or_path(FullCarWeights, self.weights, "weights")

    def delay_s(self, wheelbase_m: float) -> float:
        return wheelbase_m / (self.design_speed_kmh / 3.6)


def load_preview_params(path: str | Path | None = None) -> PreviewParams:
    """``h2_preview_full_car.yaml`` unless ``path``."""
    return load_model_yaml(PreviewParams, path or None, "h2_preview_full_car")


def delay_chain(delay_s: float, sections: int, order: int) -> control.StateSpace:
    """e^(-s delay) as ``sections`` Pade approximants of ``order`` in series (unit DC gain)."""
    num, den = control.pade(delay_s / sections, order)
    section = control.ss(control.tf(num, den))
    chain = section
    for _ in range(sections - 1):
        chain = control.series(chain, section)
    return chain


def _named(sys, inp, out):
    return control.ss(sys.A, sys.B, sys.C, sys.D, inputs=[inp], outputs=[out])


def _rear(side, shaping, chain, residual):
    """One side's rear height: its front height through ``chain``, plus ``residual`` x an
    independent shaped road (input ``r_<side>``) when ``residual`` > 0."""
    blocks = [_named(chain, f"front_{side}", f"delayed_{side}")]
    terms = [f"delayed_{side}"]
    if residual > 0:
        scaled = control.ss(shaping.A, shaping.B, residual * shaping.C, residual * shaping.D)
        blocks.append(_named(scaled, f"r_{side}", f"residual_{side}"))
        terms.append(f"residual_{side}")
    return blocks + [control.summing_junction(terms, f"rear_{side}")]


def wheelbase_road(w: FullCarWeights, delay_s: float, sections: int, order: int,
                   residual: float = 0.0) -> control.StateSpace:
    """The preview road model: inputs [d_left, d_right] (unit white road rates) and, when
    ``residual`` > 0, [r_left, r_right]; outputs the four corner heights (front_left,
    front_right, rear_left, rear_right). Each rear height is its front one delayed by
    ``delay_s`` plus ``residual`` x an independent shaped road (module docstring)."""
    shaping, chain = road_shaping(w), delay_chain(delay_s, sections, order)
    blocks = []
    for side in SIDES:
        blocks.append(_named(shaping, f"d_{side}", f"front_{side}"))
        blocks += _rear(side, shaping, chain, residual)
    inputs = [f"{k}_{s}" for k in (("d", "r") if residual > 0 else ("d",)) for s in SIDES]
    road = control.interconnect(blocks, inplist=inputs,
                                outlist=[f"{a}_{s}" for a in ("front", "rear") for s in SIDES])
    return control.ss(road.A, road.B, road.C, road.D)


def look_ahead_road(w: FullCarWeights, sensor: RoadSensor, speed_m_per_s: float,
                    wheelbase_m: float, params: PreviewParams) -> control.StateSpace:
    """The look-ahead preview's road model: per side one white road rate d drives the height s at
    the point the sensor reads now, ``look_ahead_m`` ahead of the front wheel; the sensor reports
    it ``latency_s`` late, the front wheel meets it look_ahead / V later and the rear one a
    wheelbase / V after that (plus the rear residual). Inputs [d_left, d_right, r_left, r_right],
    outputs [front_left, front_right, rear_left, rear_right, sensed_left, sensed_right] (each a
    chain of Pade sections of about ``section_s``)."""
    shaping = road_shaping(w)

    def chain(delay_s):
        return delay_chain(delay_s, params.sections(delay_s), params.pade_order)

    to_front = chain(sensor.look_ahead_m / speed_m_per_s)
    to_rear = chain(wheelbase_m / speed_m_per_s)
    late = chain(sensor.latency_s) if sensor.latency_s > 0 else None
    blocks = []
    for side in SIDES:
        blocks.append(_named(shaping, f"d_{side}", f"ahead_{side}"))
        blocks.append(_named(to_front, f"ahead_{side}", f"front_{side}"))
        blocks += _rear(side, shaping, to_rear, params.rear_residual)
        blocks.append(_named(late, f"ahead_{side}", f"sensed_{side}") if late is not None
                      else control.summing_junction([f"ahead_{side}"], f"sensed_{side}"))
    inputs = [f"{k}_{s}" for k in (("d", "r") if params.rear_residual > 0 else ("d",)) for s in SIDES]
    road = control.interconnect(
        blocks, inplist=inputs, outlist=[f"{a}_{s}" for a in ("front", "rear", "sensed") for s in SIDES])
    return control.ss(road.A, road.B, road.C, road.D)


def design_look_ahead_preview(fcl_height, params: PreviewParams | None = None,
                              sensor: RoadSensor | None = None, *,
                              wheelbase_m: float | None = None) -> FullCarH2Design:
    """The look-ahead preview H2 design (:func:`look_ahead_road`) on ``fcl_height`` with the
    preview file ``params`` (its speed, sections, residual; default ``h2_preview_full_car.yaml``)
    and ``sensor`` (default ``road_sensor.yaml``): F-SAVGS's seven measurements and, after them,
    the two sensed heights (white noise of the sensor's rms per source sample).
    :class:`PreviewSynthesisError` unless its controller is stable and its loop verifies."""
    p = (params or load_preview_params()).validate()
    s = (sensor or load_road_sensor()).validate()
    w = p.feedback_weights().validate()
    v = p.design_speed_kmh / 3.6
    s.ahead_s(v)  # the reading must arrive before the wheel does
    wb = load_vehicle().wheelbase_m if wheelbase_m is None else wheelbase_m
    road = look_ahead_road(w, s, v, wb, p)
    where = f"look_ahead_m = {s.look_ahead_m:g} at design_speed_kmh = {p.design_speed_kmh:g}"
    try:
        d = design_full_car_h2(fcl_height, w, road=road, preview_delay_s=wb / v,
                               road_measurement_noise=s.noise_rms_m * math.sqrt(SOURCE_STEP_S))
    except SlycotError as err:
        raise PreviewSynthesisError(f"{where}: the look-ahead synthesis failed "
                                    f"({type(err).__name__})") from err
    unstable = int(np.sum(d.K.poles().real >= 0))
    if not d.verified or unstable:
        raise PreviewSynthesisError(f"{where}: the look-ahead controller has {unstable} unstable "
                                    f"poles (verified: {d.verified})")
    return dc.replace(d, delay_sections=p.sections(wb / v))


class PreviewSynthesisError(ValueError):
    """No delay chain of the allowed section counts gave a verified, stable preview controller."""


def design_wheelbase_preview(fcl_height, params: PreviewParams | None = None, *,
                             wheelbase_m: float | None = None) -> FullCarH2Design:
    """The preview H2 design on ``fcl_height`` (F-SAVGS's synthesis plant) with ``params``
    (default ``h2_preview_full_car.yaml``) and the vehicle's wheelbase (``vehicle_gt.yaml`` when
    None): the first section count of :meth:`PreviewParams.section_counts` whose controller is
    stable and whose synthesis loop verifies; :class:`PreviewSynthesisError` when none does."""
    p = (params or load_preview_params()).validate()
    w = p.feedback_weights().validate()
    tau = p.delay_s(load_vehicle().wheelbase_m if wheelbase_m is None else wheelbase_m)
    tried = []
    for n in p.section_counts(tau):
        road = wheelbase_road(w, tau, n, p.pade_order, p.rear_residual)
        try:
            d = design_full_car_h2(fcl_height, w, road=road, preview_delay_s=tau)
        except SlycotError as err:  # the Riccati solvers fail on long, fine chains
            tried.append(f"{n}: {type(err).__name__}")
            continue
        unstable = int(np.sum(d.K.poles().real >= 0))
        if d.verified and unstable == 0:
            return dc.replace(d, delay_sections=n)
        tried.append(f"{n}: {unstable} unstable controller poles" if d.verified else f"{n}: not verified")
    raise PreviewSynthesisError(
        f"design_speed_kmh = {p.design_speed_kmh:g} (delay {tau * 1e3:.0f} ms): no stable preview "
        f"controller with 1..{p.max_sections} Pade sections of order {p.pade_order} "
        f"({'; '.join(tried[:6])}{'; ...' if len(tried) > 6 else ''})")
