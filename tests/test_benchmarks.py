"""The benchmarks keep running and print what they promise (no timing is asserted: speed is
measured by running them, README "Speed")."""

import importlib.util
import json
from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_full_car_benchmark_prints_every_scheme_asked_and_the_targets(capsys):
    bench = _load("bench_full_car")
    bench.main(["--length-m", "10", "--repeats", "1", "--schemes", "q1-savgs,f-savgs"])
    out = json.loads(capsys.readouterr().out)
    for key in ("passive", "q1_savgs", "f_savgs"):  # passive always, as the reference
        assert out[f"{key}_sim_s_per_wall_s"] > 0.0
    assert out["f_over_passive_wall_time"] == pytest.approx(
        out["passive_sim_s_per_wall_s"] / out["f_savgs_sim_s_per_wall_s"])
    targets = out["targets"]
    assert targets["f_savgs >= 5x real time"] == (out["f_savgs_sim_s_per_wall_s"] >= 5.0)
    assert "fe_pid_savgs >= 5x real time" not in targets  # not run, not judged
    assert targets["slowest controller"] in ("q1_savgs", "f_savgs")
    assert set(out["estimated_wall_s_for_1km_at_100kmh"]) == {"passive", "q1-savgs", "f-savgs"}


def test_full_car_benchmark_refuses_an_unknown_scheme_in_one_line(capsys):
    bench = _load("bench_full_car")
    with pytest.raises(SystemExit) as exit_info:
        bench.main(["--schemes", "passive,warp-drive"])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "scheme = 'warp-drive' is not one of" in err


def test_systems_benchmark_times_every_python_system():
    out = _load("bench_systems").measure(steps=20, repeats=3)  # min of 3: a preempted batch
    for key in ("suspension_forces_us", "link_drives_us", "inner_loop_law_x4_us",
                "link_conversion_us", "attitude_pid_us"):
        assert out[key] > 0.0, key


def test_vehicle_benchmark_reports_both_cars_and_their_ratio():
    out = _load("bench_vehicle").run(length_m=10.0, repeats=1, schemes=("passive",))
    assert out["vehicle_passive_sim_s_per_wall_s"] > 0.0
    assert out["vehicle_over_full_car_wall_time_passive"] == pytest.approx(
        out["full_car_passive_sim_s_per_wall_s"] / out["vehicle_passive_sim_s_per_wall_s"])
