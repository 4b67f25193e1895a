"""Studies on dask: the same numbers as serial, bit for bit, whatever the worker count."""

import control
import numpy as np
import pytest

from savgs_drake.studies.chapter4 import _case as quarter_case
from savgs_drake.studies.full_car import road_case as full_case
from savgs_drake.studies.parallel import CaseFailure, map_cases
from savgs_drake.synthesis.hinf import design_quarter_car, load_weights
from tests.process_probe import argument_and_pid, fails_on_2


def _fingerprint(run):
    return {k: v.tobytes() for k, v in run.signals.items()} | {"time_s": run.time_s.tobytes()}


def _same(serial, parallel):
    for s, p in zip(serial, parallel, strict=True):
        assert _fingerprint(s) == _fingerprint(p)
        assert s.metrics == p.metrics


def _synthesis(lin, weights):
    design = design_quarter_car(lin, weights)
    return design.gamma, {k: getattr(design.K, k).tobytes() for k in "ABCD"}


def test_quarter_car_synthesis_and_cases_on_two_workers_match_serial_bit_for_bit(linear_corners,
                                                                                 rear_qa_design):
    """The QA-SAVGS synthesis (BLAS on one thread per worker against this process's threads) and
    the quarter-car runs with a design shipped to the workers."""
    synthesis = [(linear_corners["rear"], load_weights(None))] * 2
    assert map_cases(_synthesis, synthesis, workers=1, progress=False) == map_cases(
        _synthesis, synthesis, workers=2, progress=False)
    cases = [("qa-savgs", "random", 1, 1.0, rear_qa_design), ("passive", "random", 1, 1.0),
             ("qa-savgs", "bump", 0, 1.0, rear_qa_design)]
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


def test_a_failed_case_raises_its_own_error_or_is_reported_beside_the_others():
    with pytest.raises(ValueError, match="case 2 is bad"):
        map_cases(fails_on_2, [(1,), (2,), (3,)], workers=1, progress=False)
    for workers in (1, 2):
        out = map_cases(fails_on_2, [(1,), (2,), (3,)], workers=workers, progress=False,
                        on_error="return")
        assert out == [1, CaseFailure(1, "ValueError", "case 2 is bad"), 3]
    with pytest.raises(ValueError, match="workers = 0"):
        map_cases(fails_on_2, [(1,)], workers=0)


def test_a_sweep_reports_the_failed_case_and_keeps_the_others(tmp_path, capsys):
    """Road H at 300 km/h diverges (the model's physical bounds): its row says so, road A's row is
    scored, and the CLI exits 1 after writing every row."""
    import json

    from savgs_drake.cli import main
    from savgs_drake.studies.sweep import sweep, sweep_configs

    configs = (sweep_configs(["passive"], "A", [0, 1], [100.0], 30.0)
               + sweep_configs(["passive"], "H", [0], [300.0], 100.0))
    rows = sweep(configs)
    assert [r["ok"] for r in rows] == [True, True, False]
    assert "SimulationDiverged" in rows[2]["error"] and "tyre_deflection" in rows[2]["error"]
    assert rows[0]["rms_heave_acceleration_m_per_s2"] != rows[1]["rms_heave_acceleration_m_per_s2"]
    out = tmp_path / "sweep.json"
    code = main(["sweep", "--scheme", "passive", "--road", "A", "--seed-count", "2", "--length-m", "30",
                 "--workers", "1", "--out", str(out), "--json"])
    assert code == 0
    saved = json.loads(out.read_text())
    assert saved["failed"] == 0 and [r["seed"] for r in saved["rows"]] == [0, 1]
    assert saved["rows"][0]["rms_heave_acceleration_m_per_s2"] == rows[0]["rms_heave_acceleration_m_per_s2"]
    capsys.readouterr()
    code = main(["sweep", "--scheme", "passive", "--road", "H", "--speed-kmh", "300", "--length-m",
                 "100", "--workers", "1", "--out", str(out)])
    assert code == 1 and json.loads(out.read_text())["failed"] == 1
    assert "1 of 1 cases failed" in capsys.readouterr().err


def test_recycled_workers_are_fresh_processes_and_keep_the_order():
    out = map_cases(argument_and_pid, [(k,) for k in range(5)], workers=1, progress=False,
                    recycle_after=2)
    assert [x for x, _ in out] == list(range(5))
    pids = [p for _, p in out]
    assert pids[0] == pids[1] != pids[2] == pids[3] != pids[4]
    # A design's state space goes to the worker and back (its lambdas need cloudpickle).
    (back, _), = map_cases(argument_and_pid, [(control.ss(-1.0, 2.0, 3.0, 0.0),)], workers=1,
                           progress=False, recycle_after=1)
    assert back.B[0, 0] == 2.0 and float(back.dcgain()) == pytest.approx(6.0)
    with pytest.raises(ValueError, match="recycle_after = 0"):
        map_cases(argument_and_pid, [(1,)], recycle_after=0)
