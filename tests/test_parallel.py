"""Studies on dask: the same numbers as serial, bit for bit, whatever the worker count."""

import numpy as np
import pytest

from savgs_drake.studies.chapter4 import _case as quarter_case
from savgs_drake.studies.full_car import road_case as full_case
from savgs_drake.studies.parallel import map_cases


def _fingerprint(run):
    return {k: v.tobytes() for k, v in run.signals.items()} | {"time_s": run.time_s.tobytes()}


def _same(serial, parallel):
    for s, p in zip(serial, parallel, strict=True):
        assert _fingerprint(s) == _fingerprint(p)
        assert s.metrics == p.metrics


def test_quarter_car_cases_on_two_workers_match_serial_bit_for_bit():
    """QA-SAVGS: synthesis (BLAS, one thread per worker vs this process's threads) and runs."""
    cases = [("qa-savgs", "random", 1, 1.0), ("passive", "random", 1, 1.0), ("qa-savgs", "bump", 0, 1.0)]
    serial = map_cases(quarter_case, cases, workers=1, progress=False)
    parallel = map_cases(quarter_case, cases, workers=2, progress=False)
    _same(serial, parallel)
    # Results come back in the order of the cases, not of completion.
    assert [(r.config.scheme, r.config.road.kind) for r in parallel] == [
        (c[0], c[1]) for c in cases]


def test_full_car_cases_on_two_workers_match_serial_bit_for_bit():
    cases = [("C", 3, "passive", 12.0, 1.0), ("A", 4, "passive", 12.0, 1.0)]
    serial = map_cases(full_case, cases, workers=1, progress=False)
    parallel = map_cases(full_case, cases, workers=2, progress=False)
    _same(serial, parallel)
    assert not np.array_equal(serial[0].signals["front_left_road_height_m"],
                              serial[1].signals["front_left_road_height_m"])


def _fails(x):
    if x == 2:
        raise ValueError("case 2 is bad")
    return x


def test_a_failed_case_raises_its_own_error():
    with pytest.raises(ValueError, match="case 2 is bad"):
        map_cases(_fails, [(1,), (2,), (3,)], workers=2, progress=False)
    with pytest.raises(ValueError, match="workers = 0"):
        map_cases(_fails, [(1,)], workers=0)
