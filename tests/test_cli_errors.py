"""Bad input on the command line: exit status 2, one line on stderr naming the parameter, its value
and what is allowed, no traceback, nothing written (issue 12)."""

import os
import subprocess
import sys

import pytest

from savgs_drake.cli import main


def _run(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own refusals
        code = exc.code
    err = capsys.readouterr().err
    return code, err


BAD = [  # (argv with {tmp} for the test's folder, what the one line must name)
    (["road", "--save", "{tmp}"], "--save"),
    (["road", "--save", "/proc/a.csv"], "--save = '/proc/a.csv'"),
    (["road", "--save", ""], "--save = ''"),
    (["road", "--save", "{tmp}/road.txt"], "must end in .csv"),
    (["road", "--save", "{tmp}/missing/road.csv"], "does not exist"),
    (["linearise", "--save", "{tmp}"], "--save"),
    (["reproduce", "chapter4", "--out", "/proc/x"], "--out = '/proc/x'"),
    (["reproduce", "chapter4", "--out", "{tmp}/a_file"], "is a file, not a folder"),
    (["report", "--out", "{tmp}/a_file"], "is a file, not a folder"),
    (["simulate", "--save", "{tmp}/run.csv"], "must end in .npz"),
    (["actuator", "--plot", "{tmp}/x.txt"], "--plot"),
    (["simulate", "--car", "full", "--road", "gravel"], "--road = 'gravel'"),
    (["simulate", "--car", "quarter", "--scheme", "f-savgs"], "--scheme = 'f-savgs'"),
    (["simulate", "--car", "quarter", "--road", "sine", "--duration", "0.5"], "duration_s = 0.5"),
    (["simulate", "--car", "quarter", "--road", "bump", "--duration", "0.5"], "duration_s = 0.5"),
    (["simulate", "--car", "full", "--road", "A", "--length-m", "10", "--speed-kmh", "300"],
     "length_m = 10 at speed_kmh = 300"),
    (["simulate", "--car", "full", "--duration", "5"], "--duration = 5.0 does not apply"),
    (["simulate", "--car", "quarter", "--length-m", "100"], "--length-m = 100.0 does not apply"),
    (["simulate", "--car", "quarter", "--speed-kmh", "50"], "--speed-kmh = 50.0 does not apply"),
    (["simulate", "--car", "quarter", "--road", "bump", "--seed", "3"], "--seed = 3 does not apply"),
    (["simulate", "--car", "full", "--road", "bump-left", "--speed-kmh", "50"],
     "--speed-kmh = 50.0 does not apply"),
    (["simulate", "--car", "full", "--manoeuvre", "accel-brake",
      "--lateral-acceleration-m-per-s2", "3"], "--lateral-acceleration-m-per-s2 = 3.0 does not apply"),
    (["simulate", "--car", "full", "--manoeuvre", "step-steer", "--length-m", "100"],
     "--length-m = 100.0 does not apply"),
    (["simulate", "--duration", "abc"], "--duration = 'abc' is not a number"),
    (["simulate", "--car", "full", "--fault", "jam:rear_left:1"], "kind 'jam' is not one of"),
    (["simulate", "--car", "full", "--fault", "link-jam:rear:1"], "corner 'rear' is not one of"),
    (["simulate", "--car", "full", "--fault", "link-jam:rear_left:soon"], "time 'soon' is not"),
    (["simulate", "--car", "full", "--fault", "link-jam:rear_left"], "is not KIND:TARGET:TIME"),
    (["simulate", "--car", "full", "--fault", "power-loss:rear_left:nan"], "must be a finite"),
    (["simulate", "--car", "full", "--scheme", "passive", "--fault", "link-jam:rear_left:1"],
     "not the passive car"),
    (["simulate", "--car", "full", "--scheme", "fe-savgs", "--fault",
      "sensor-loss:rear_left_suspension_deflection_m:1"], "is not one this scheme measures"),
    (["simulate", "--car", "full", "--length-m", "100", "--fault", "link-jam:rear_left:5"],
     "not before the end of the run"),
    (["simulate", "--car", "quarter", "--fault", "link-jam:rear_left:1"], "--fault ="),
    (["simulate", "--car", "full", "--scheme", "passive", "--supervise"], "--supervise"),
    # issue 25, class 5: refused before the run, not after it
    (["simulate", "--car", "full", "--manoeuvre", "steady-cornering",
      "--lateral-acceleration-m-per-s2", "0.2"], "0.5 <= |a_y| <= 10"),
    (["animate", "--car", "full", "--road", "A", "--length-m", "30", "--duration", "5",
      "--out", "{tmp}/a.html"], "--duration = 5.0 is longer than the case (1.08 s"),
    (["road", "--save", "{tmp}/" + "r" * 252 + ".csv"], "256 bytes, over the 255 allowed"),
    (["reproduce", "chapter4", "--no-robustness", "--out", "{tmp}/a/b/c"], "--no-robustness"),
    (["reproduce", "chapter4", "--length-m", "500"], "--length-m = 500.0 does not apply"),
    (["reproduce", "robustness", "--seeds", "3", "4"], "give one seed"),
    (["reproduce", "chapter5", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"],
     "--workers = 2 with --scheduler"),
    (["sweep", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "--workers = 2 with --scheduler"),
    # class 6: work estimated over the limit needs --long-run; a scheduler that cannot answer
    (["simulate", "--car", "full", "--speed-kmh", "1", "--length-m", "100000"],
     "360000 s of simulation, about 50.0 h"),
    (["sweep", "--seed-count", "40", "--length-m", "100000", "--workers", "2"], "--long-run"),
    (["reproduce", "chapter5", "--length-m", "100000", "--out", "{tmp}/a/b"], "--long-run"),
    (["sweep", "--scheduler", "tcp://127.0.0.1:1"], "--scheduler = 'tcp://127.0.0.1:1': cannot connect"),
    (["reproduce", "chapter5", "--scheduler", "http://x"], "is not a dask scheduler address"),
]


@pytest.mark.parametrize("argv, names", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_call_is_one_line_exit_2_and_writes_nothing(argv, names, tmp_path, capsys):
    (tmp_path / "a_file").write_text("keep me\n")
    before = sorted(os.listdir(tmp_path))
    code, err = _run([a.replace("{tmp}", str(tmp_path)) for a in argv], capsys)
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert names in lines[0] and "Traceback" not in err
    assert sorted(os.listdir(tmp_path)) == before
    assert (tmp_path / "a_file").read_text() == "keep me\n"


def test_a_bad_call_in_a_real_process_has_no_traceback(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "savgs_drake.cli", "simulate", "--car", "full",
                           "--road", "gravel"], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "--road = 'gravel' is not one of" in proc.stderr
    assert os.listdir(tmp_path) == []


def test_a_run_beyond_the_model_s_physical_range_is_reported_not_scored(capsys):
    """Road H at 300 km/h throws the passive car's wheels metres off the trim (tyre deflection
    0.81 m used to be printed as a result): a diverged run, exit 1, one line, no JSON."""
    code, err = _run(["simulate", "--car", "full", "--scheme", "passive", "--road", "H",
                      "--speed-kmh", "300", "--length-m", "100", "--json"], capsys)
    assert code == 1
    assert err.count("\n") == 1 and "tyre_deflection_m moved" in err and "physical range" in err
