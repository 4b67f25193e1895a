"""``savgs-drake robust``: a scheme's structured-singular-value analysis on its own design.

The scheme's design comes from the registry (through the design cache, the one ``simulate`` uses);
its :attr:`~savgs_drake.diagrams.schemes.Scheme.robust` hook builds the closed loop with the
uncertainty pulled out (:mod:`savgs_drake.analysis.robust`), for the ranges of
``uncertainty.yaml`` with the payload and damper ranges of the call.
"""

from pathlib import Path

import numpy as np

from savgs_drake.analysis.robust import (
    FREQUENCIES_HZ,
    RobustResult,
    UncertaintyRequest,
    analyse,
    frequency_grid,
)
from savgs_drake.linear.uncertainty import load_uncertainty
from savgs_drake.params import DAMPER_SCALE_RANGE, MAX_PAYLOAD_KG, ParameterError

DEFAULT_SCHEME = {"quarter": "qa-savgs", "full": "fe-savgs"}


def check_ranges(payload_range_kg, damper_range):
    """ParameterError unless each given range is (low, high), low < high, within what the models
    describe (payload 0 .. MAX_PAYLOAD_KG kg added; damper scale within DAMPER_SCALE_RANGE)."""
    for name, r, (lo, hi) in (("--payload-range", payload_range_kg, (0.0, MAX_PAYLOAD_KG)),
                              ("--damper-range", damper_range, DAMPER_SCALE_RANGE)):
        if r is None:
            continue
        a, b = (float(v) for v in r)
        if not (np.isfinite(a) and np.isfinite(b) and lo <= a < b <= hi):
            raise ParameterError(f"{name} = {a:g} {b:g}: allowed is LOW HIGH with {lo:g} <= LOW "
                                 f"< HIGH <= {hi:g}")


def robust_schemes(car: str) -> list:
    """The schemes for ``car`` that have a mu analysis (a ``robust`` hook)."""
    from savgs_drake.diagrams import schemes

    return [n for n in schemes.names(car) if schemes.get(n).robust is not None]


def robust_scheme(scheme: str | None, car: str):
    """The registered :class:`~savgs_drake.diagrams.schemes.Scheme` ``scheme`` (default
    fe-savgs / qa-savgs) for ``car``; ParameterError naming what is allowed unless it fits the
    car and has a mu analysis."""
    from savgs_drake.diagrams import schemes

    name = scheme or DEFAULT_SCHEME[car]
    spec = schemes.get(name, car)
    if spec.robust is None:
        raise ParameterError(f"--scheme = {name!r} has no mu analysis; allowed for --car {car}: "
                             f"{robust_schemes(car)}")
    return spec


def robust_analysis(scheme: str | None = None, car: str = "full", *, corner: str = "rear",
                    payload_range_kg=None, damper_range=None, frequencies_hz=None,
                    uncertainty: str | Path | None = None, use_cache: bool = True) -> RobustResult:
    """mu analysis of ``scheme`` (default fe-savgs / qa-savgs) on ``car``: robust stability and
    performance over ``frequencies_hz`` (default :data:`~savgs_drake.analysis.robust.
    FREQUENCIES_HZ`) for the payload range (kg added; default ``uncertainty.yaml``'s share of
    the sprung mass) and the damper range (x each damper's coefficient)."""
    from savgs_drake.diagrams import schemes
    from savgs_drake.studies.designs import scheme_design

    spec = robust_scheme(scheme, car)
    name = spec.name
    check_ranges(payload_range_kg, damper_range)
    request = UncertaintyRequest(load_uncertainty(uncertainty), payload_range_kg and tuple(payload_range_kg),
                                 damper_range and tuple(damper_range))
    got = scheme_design(name, car, corner=corner, use_cache=use_cache)
    case = spec.robust(got.design, schemes.DesignRequest(car=car, corner=str(corner)), request)
    return analyse(case, FREQUENCIES_HZ if frequencies_hz is None else frequencies_hz)


MU_FREQUENCIES = 40
"""Points of the mu grid in the reports' studies (0.05-200 Hz; each peak refined between its
neighbours)."""


def mu_case(scheme: str, car: str, payload_range_kg, damper_range, frequencies: int) -> dict:
    """One scheme's mu analysis on a log grid of ``frequencies`` points (a top-level function of
    plain arguments, for dask workers): ``scheme``, its ``json`` and its ``curves``."""
    res = robust_analysis(scheme, car, payload_range_kg=payload_range_kg,
                          damper_range=damper_range, frequencies_hz=frequency_grid(frequencies))
    return {"scheme": scheme, "json": res.as_json(), "curves": res.curves()}
