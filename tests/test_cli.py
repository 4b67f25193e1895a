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


def test_reproduce_writes_report_metrics_and_figures(tmp_path, chapter4_setup):
    from savgs_drake.studies.chapter4 import write_chapter4

    short = {"sine": 2.0, "random": 2.0, "bump": 1.5, "force-sine": 1.5, "force-random": 2.0}
    data = write_chapter4(tmp_path, seeds=(0,), progress=lambda m: None, durations=short,
                          setup=chapter4_setup)
    names = {p.name for p in tmp_path.iterdir()}
    assert {"report.md", "metrics.json", "fig4_6_singular_values.png", "fig4_7_controller_bode.png",
            "fig4_8_sine.png", "fig4_10_random.png", "fig4_11_random_psd.png", "fig4_12_bump.png",
            "fig4_13_force_sine.png", "fig4_15_force_random_psd.png", "fig4_16_envelope.png",
            "fig_frontier.png"} <= names
    assert not [n for n in names if n.endswith(".tmp") or n.startswith("tmp")]
    report = (tmp_path / "report.md").read_text()
    assert "Tables 4.2, 4.3" in report and "1.433" in report  # thesis values beside ours
    assert "H2 bound" in report and "equivalent" in report
    # The bound is monotone in the link-rate budget, and the sweep is reported point by point.
    bound = [p["rci_improvement_pct"] for p in data["frontier"]["h2"]["no_rhi_floor"]]
    assert all(b >= a - 1e-6 for a, b in zip(bound, bound[1:], strict=False))
    assert len(data["frontier"]["sweep"]) == 5
    assert {c["check"] for c in data["checks"]} and all(isinstance(c["pass"], bool)
                                                       for c in data["checks"])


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


def test_reproduce_chapter5_short(tmp_path, q1_designs, f_design):
    from savgs_drake.studies.chapter5 import write_chapter5

    data = write_chapter5(tmp_path, seeds=(0,), length_m=30.0, progress=lambda m: None,
                          bump_duration_s=1.5, workers=1, designs={"passive": None, "q1-savgs": q1_designs,
                                                        "f-savgs": f_design})
    names = {p.name for p in tmp_path.iterdir()}
    assert {"report.md", "metrics.json", "fig5_7_acc_psd_road_C.png", "fig5_8_acc_psd_road_A.png",
            "fig5_9_pitch_roll_psd_road_C.png", "fig5_14_envelope_road_C.png"} <= names
    report = (tmp_path / "report.md").read_text()
    assert "0.78463" in report  # thesis Table 5.2 beside ours
    assert any("no actuator limit broken" in c["check"] for c in data["checks"])
    # The robustness table: both SAVGS schemes at every payload / damper point, each scored on
    # the passive car with the same variation, with its closed-loop poles.
    from savgs_drake.studies.robustness import BOX

    rob = data["robustness"]
    assert [(r["scheme"], r["damper_scale"]) for r in rob] == [
        (s, d) for _, d in BOX for s in ("q1-savgs", "f-savgs")]
    for r in rob:
        assert r["improvement_pct"]["heave"] == pytest.approx(
            100 * (1 - r["rms"]["heave_acceleration_m_per_s2"]
                   / r["passive_rms"]["heave_acceleration_m_per_s2"]))
        assert r["poles"]["max_abs_eigenvalue"] > 0.99 and "stable" in r["poles_at_rest"]
    assert "## Robustness: payload and damper spread" in report
    page = (tmp_path / "report.html").read_text()  # one file: the figures inline, nothing fetched
    assert page.count("data:image/png;base64,") >= 7 and 'src="http' not in page
    assert "<h2>Robustness: payload and damper spread</h2>" in page
    assert sum(line.startswith("| f-savgs | ") for line in report.splitlines()) >= len(BOX)
    assert any(c["check"].startswith("f-savgs: linearised closed loop (road-equivalent damper) stable")
               for c in data["checks"])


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


def test_reproduce_chapter6_short(tmp_path, f_design, fe_design):
    from savgs_drake.studies.chapter6 import write_chapter6

    data = write_chapter6(tmp_path, seeds=(0,), length_m=30.0, progress=lambda m: None,
                          bump_duration_s=1.5, robustness=False, workers=1,  # chapter 5's test covers it
                          designs={"passive": None, "f-savgs": f_design, "fe-savgs": fe_design})
    names = {p.name for p in tmp_path.iterdir()}
    assert {"report.md", "metrics.json", "fig6_10_body_psd_road_A.png",
            "fig6_11_tyre_psd_road_C.png", "fig6_12_road_C_time.png", "fig6_13_bump_left.png",
            "fig6_14_envelope_road_C.png"} <= names
    report = (tmp_path / "report.md").read_text()
    assert "FE-SAVGS heave rms improvement >= 46.0 %" in report  # the thesis target beside ours
    checks = {c["check"]: c for c in data["checks"]}
    assert checks["no actuator limit broken"]["pass"] and checks["links within 0-160 deg"]["pass"]
    row = data["summary"]["A"][0]["fe-savgs"]
    assert set(row["improvement_pct"]) == {"heave", "pitch", "roll"}


def test_reproduce_chapter7_short(tmp_path, fe_design, fe_pid_design):
    from savgs_drake.params import load_attitude_pid
    from savgs_drake.studies.chapter7 import write_chapter7

    data = write_chapter7(tmp_path, seeds=(0,), length_m=30.0, progress=lambda m: None,
                          steady_ay=(3.0,), step_ay=(3.0,), bump_duration_s=1.5, workers=1,
                          longitudinal_schemes=("passive", "pid-savgs"), robustness=False,
                          designs={"passive": None, "pid-savgs": load_attitude_pid(),
                                   "fe-savgs": fe_design, "fe-pid-savgs": fe_pid_design})
    names = {p.name for p in tmp_path.iterdir()}
    assert {"report.md", "metrics.json", "fig7_2_body_psd_road_A.png", "fig7_5_steady_cornering.png",
            "fig7_6_step_steer.png", "fig7_8_accel_brake.png", "fig7_9b_envelope_accel_brake.png"} <= names
    report = (tmp_path / "report.md").read_text()
    assert "FE-PID-SAVGS heave rms improvement >= 39.55 %" in report  # the thesis target beside ours
    moves = data["summary"]["manoeuvres"]
    assert set(moves) == {"steady-cornering", "step-steer", "accel-brake", "brake-in-turn"}
    sc = moves["steady-cornering"]
    assert sc["passive"]["3.0"]["roll_angle_steady_deg"] > 0.5  # a left turn rolls left side up
    # PID-SAVGS neutralises the moderate steady corner, within the limits (the links 0-160 deg).
    pid = sc["pid-savgs"]["3.0"]
    assert abs(pid["roll_angle_steady_deg"]) < 0.1 * sc["passive"]["3.0"]["roll_angle_steady_deg"]
    assert not pid["limits_violated"]
    assert all(0.0 <= lo and hi <= 160.0 for lo, hi in pid["link_angle_range_deg"])
    assert "pitch_angle_peak_braking_deg" in moves["accel-brake"]["passive"]["0.0"]
