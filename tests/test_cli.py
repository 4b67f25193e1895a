"""The savgs-drake command line: stable JSON keys, errors with a one-line reason."""

import json
import subprocess
import sys

import numpy as np
import pytest

from savgs_drake.cli import main


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_equivalent_json_keys(capsys):
    data = _json(capsys, ["equivalent", "--corner", "front", "--json"])
    assert set(data) == {"corner", "angle_deg", "installation_ratio", "alpha_m_per_rad",
                         "k_eq_N_per_m", "c_eq_Ns_per_m", "alpha_table", "beta_table"}
    assert set(data["alpha_table"]) == {"angle_deg", "alpha_m_per_rad"}
    assert set(data["beta_table"]) == {"angle_deg", "beta_m"}
    assert data["corner"] == "front" and data["angle_deg"] == 90.0


def test_trim_json_keys(capsys):
    data = _json(capsys, ["trim", "--corner", "rear", "--angle-deg", "60", "--json"])
    assert set(data) == {"model", "angle_deg", "link_drive", "damper_model", "loop_closure",
                         "link_torque_Nm", "tyre_force_N", "supported_weight_N", "residual",
                         "acceleration_residual", "iterations"}
    assert data["model"] == "rear" and set(data["link_torque_Nm"]) == {"rear"}
    assert data["tyre_force_N"]["rear"] == pytest.approx(data["supported_weight_N"])


def test_linearise_json_and_save(capsys, tmp_path):
    path = tmp_path / "lin.npz"
    data = _json(capsys, ["linearise", "--corner", "rear", "--json", "--save", str(path)])
    assert set(data) == {"corner", "angle_deg", "n_states", "inputs", "outputs", "modes"}
    assert data["inputs"] == ["road_height_rate_m_per_s", "external_force_N", "link_rate_rad_per_s"]
    assert data["outputs"][:3] == ["tyre_deflection_m", "sprung_acceleration_m_per_s2",
                                   "suspension_deflection_m"]
    assert all(set(m) == {"frequency_hz", "damping_ratio"} for m in data["modes"])
    saved = np.load(path)
    assert saved["A"].shape == (data["n_states"], data["n_states"])
    assert {"A", "B", "C", "D", "inputs", "outputs"} <= set(saved.files)


@pytest.mark.parametrize("argv, needle", [
    (["trim", "--angle-deg", "200"], "--angle-deg = 200.0 is outside the allowed range [0, 180]"),
    (["trim", "--corner", "middle"], "invalid choice: 'middle'"),
    (["equivalent", "--angle-deg", "abc"], "--angle-deg = 'abc' is not a number"),
    (["linearise", "--save", "/no/such/folder/x.npz"], "folder does not exist"),
    (["simulate", "--car", "vehicle", "--manoeuvre", "lane-change", "--speed-kmh", "10"],
     "--speed-kmh = 10.0 is outside the lane change's allowed range 20..120"),
    (["reproduce", "chapter5", "--car", "vehicle"], "--car = 'vehicle' does not apply to chapter5"),
    (["animate", "--car", "full", "--manoeuvre", "lane-change", "--out", "x.html"],
     "needs a car that steers: --car vehicle"),
])
def test_bad_arguments_exit_nonzero_with_one_line(argv, needle):
    proc = subprocess.run([sys.executable, "-m", "savgs_drake.cli", *argv],
                          capture_output=True, text=True)
    assert proc.returncode != 0
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0]


def test_report_writes_table_and_plots(tmp_path, capsys):
    assert main(["report", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "k_eq (N/m)" in out
    names = {p.name for p in tmp_path.iterdir()}
    assert {"report.md", "metrics.json", "geometry.png", "alpha_beta.png", "bode_front.png",
            "bode_rear.png"} <= names
    assert not [n for n in names if "tmp" in n]
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert [m["corner"] for m in metrics] == ["front", "rear"]


def test_actuator_json_keys(capsys):
    data = _json(capsys, ["actuator", "--corner", "front", "--json"])
    assert {"bandwidth_hz", "max_abs_torque_Nm", "max_abs_link_speed_rad_per_s", "max_power_W",
            "min_power_W", "energy_balance_error", "limits_violated"} <= set(data)
    assert data["limits_violated"] is False and data["energy_balance_error"] < 0.01
    assert 16.0 < data["bandwidth_hz"] < 20.0


SIMULATE_KEYS = {"rci_m_per_s2", "max_abs_acc_m_per_s2", "rhi_m", "tyre_deflection_p2p_m",
                 "wk_rms_m_per_s2", "link_angle_min_deg", "link_angle_max_deg", "power_mean_W",
                 "max_abs_torque_Nm", "max_abs_link_speed_rad_per_s", "limits_violated"}


@pytest.mark.parametrize("scheme", ["passive", "qa-savgs"])
def test_simulate_json_keys(capsys, scheme):
    data = _json(capsys, ["simulate", "--car", "quarter", "--scheme", scheme, "--road", "bump",
                          "--duration", "1.5", "--json"])
    assert SIMULATE_KEYS <= set(data)
    assert data["scheme"] == scheme and data["road"] == "bump"


def test_simulate_rejects_bad_duration():
    proc = subprocess.run([sys.executable, "-m", "savgs_drake.cli", "simulate", "--duration", "0"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "--duration = 0.0 is outside the allowed range [0.5, 600]" in proc.stderr


def test_road_csv(tmp_path, capsys):
    path = tmp_path / "c.csv"
    assert main(["road", "--class", "C", "--length-m", "50", "--seed", "2", "--save", str(path)]) == 0
    lines = path.read_text().splitlines()
    assert lines[0] == "distance_m,left_height_m,right_height_m"
    assert len(lines) == 5002
    assert [p.name for p in tmp_path.iterdir()] == ["c.csv"]


def test_simulate_full_car_json_lists_per_corner(capsys):
    data = _json(capsys, ["simulate", "--car", "full", "--scheme", "passive", "--road", "C",
                          "--length-m", "40", "--json"])
    for key in ("rci_m_per_s2", "tyre_deflection_peak_m", "power_mean_W", "power_peak_W"):
        assert len(data[key]) == 4
    assert {"rms_heave_acceleration_m_per_s2", "rms_pitch_acceleration_rad_per_s2",
            "rms_roll_acceleration_rad_per_s2", "mci_rad_per_s2", "limits_violated"} <= set(data)


def test_simulate_save_writes_every_logged_signal_under_its_port_name(tmp_path, capsys):
    quarter = tmp_path / "q.npz"
    data = _json(capsys, ["simulate", "--car", "quarter", "--scheme", "passive", "--road", "bump",
                          "--duration", "1.5", "--json", "--save", str(quarter)])
    saved = np.load(quarter)
    assert {"time_s", "sprung_acceleration_m_per_s2", "tyre_deflection_m", "strut_rate_m_per_s",
            "damper_force_N", "road_height_m"} <= set(saved.files)
    assert saved["time_s"].shape == saved["damper_force_N"].shape
    # Anyone can recompute a metric from the file.
    assert np.sqrt(np.mean(saved["sprung_acceleration_m_per_s2"] ** 2)) == pytest.approx(
        data["rci_m_per_s2"], rel=1e-12)
    full = tmp_path / "f.npz"
    _json(capsys, ["simulate", "--car", "full", "--scheme", "passive", "--road", "C",
                   "--length-m", "30", "--json", "--save", str(full)])
    saved = np.load(full)
    for c in ("front_left", "front_right", "rear_left", "rear_right"):
        assert {f"{c}_strut_rate_m_per_s", f"{c}_damper_force_N", f"{c}_tyre_deflection_m",
                f"{c}_road_height_m"} <= set(saved.files)
    assert {"time_s", "heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
            "roll_acceleration_rad_per_s2"} <= set(saved.files)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.npz", "q.npz"]


@pytest.mark.parametrize("save, needle", [("out.csv", "must end in .npz"), (".", "is a folder"),
                                          ("/no/such/folder/x.npz", "folder does not exist")])
def test_simulate_save_refuses_bad_paths_before_any_work(save, needle, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "savgs_drake.cli", "simulate", "--car", "quarter",
                           "--road", "bump", "--save", save], capture_output=True, text=True,
                          cwd=tmp_path)
    assert proc.returncode != 0
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0]
    assert list(tmp_path.iterdir()) == []


def test_calibrate_damper_check_only_json(capsys):
    data = _json(capsys, ["calibrate-damper", "--check-only", "--length-m", "100", "--json"])
    check = data["check"]
    assert set(check["equivalent_ratio"]) == {"front_left", "front_right", "rear_left", "rear_right"}
    assert {"max_equivalent_error", "max_psd_error_db", "met", "knee_m_per_s"} <= set(check)
    assert check["road"] == "C" and check["speed_kmh"] == 100.0


def test_only_the_scheme_commands_load_the_registry():
    """``--help``, ``road``, ``sdf``...: no scheme registry (pydrake.systems and the syntheses) is
    imported to build their parser; ``simulate`` lists every registered scheme."""
    code = ("import atexit, sys; from savgs_drake import cli; atexit.register(lambda: print('REGISTRY', "
            "'savgs_drake.diagrams.schemes' in sys.modules)); cli.main(sys.argv[1:])")
    for argv, loaded in ((["road", "--help"], False), (["simulate", "--help"], True)):
        out = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True,
                             timeout=300)
        assert out.returncode == 0, out.stderr
        assert f"REGISTRY {loaded}" in out.stdout, (argv, out.stdout[-300:])
    assert "fe-pid-savgs" in out.stdout
