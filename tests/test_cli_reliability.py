"""Issue 25, classes 5-8: what the command line accepts it does as asked or refuses before any
work; long work is estimated and shown; signals, debris and the environment."""

import os
import signal
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from savgs_drake.atomic import TEMPORARY_PREFIX, atomic_folder, atomic_write_text, remove_stale_temporaries
from savgs_drake.cli import main
from savgs_drake.params import ParameterError

CLI = [sys.executable, "-m", "savgs_drake.cli"]


def _run(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    return code, capsys.readouterr().err


def _one_line(err, text):
    lines = err.strip().splitlines()
    assert len(lines) == 1 and text in lines[0] and "Traceback" not in err, err


# class 5: flags accepted and then ignored or contradicted

@pytest.mark.parametrize("flag", ["--save", "--out"])
def test_a_dangling_link_as_the_output_is_refused_and_left_alone(flag, tmp_path, capsys):
    link = tmp_path / ("road.csv" if flag == "--save" else "chapter")
    link.symlink_to(tmp_path / "gone" / "target")
    argv = (["road", "--save", str(link)] if flag == "--save"
            else ["reproduce", "chapter4", "--out", str(link / "inner")])
    code, err = _run(argv, capsys)
    assert code == 2
    _one_line(err, "which does not exist")
    assert link.is_symlink() and sorted(os.listdir(tmp_path)) == [link.name]


def test_the_longest_legal_file_name_is_written(tmp_path, capsys):
    path = tmp_path / ("r" * 251 + ".csv")  # 255 bytes: the temporary beside it must fit too
    code, err = _run(["road", "--length-m", "2", "--save", str(path)], capsys)
    assert code == 0, err
    assert path.read_text().startswith("distance_m,")
    assert sorted(os.listdir(tmp_path)) == [path.name]


@pytest.mark.parametrize("suffix, start", [(".DOT", "digraph"), (".SVG", "<?xml")])
def test_an_output_suffix_in_capitals_writes_the_format_it_names(suffix, start, tmp_path):
    import shutil

    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    from savgs_drake.reporting.diagram_picture import write_diagram_picture

    if suffix == ".SVG" and shutil.which("dot") is None:
        pytest.skip("Graphviz's dot is not installed")
    builder = DiagramBuilder()
    builder.AddSystem(ConstantVectorSource([1.0]))
    path = write_diagram_picture(builder.Build(), tmp_path / f"d{suffix}")
    assert path.read_text().lstrip().startswith(start)


def test_a_target_lateral_acceleration_outside_the_manoeuvre_s_range_is_refused_by_the_config():
    from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig

    cfg = FullCarConfig(scheme="passive", road=FullCarRoadConfig(kind="flat"),
                        manoeuvre="steady-cornering", lateral_acceleration_m_per_s2=0.2)
    with pytest.raises(ParameterError, match=r"lateral_acceleration_m_per_s2 = 0.2 is outside"):
        cfg.validate()


# class 6: long or endless work

def test_a_long_run_is_estimated_and_refused_unless_asked_for():
    from savgs_drake.studies.work import LIMIT_WALL_S, check_work

    assert check_work("x", "full", 60.0) == pytest.approx(30.0)
    with pytest.raises(ParameterError, match=r"--long-run"):
        check_work("x", "full", 3 * LIMIT_WALL_S)
    assert check_work("x", "full", 3 * LIMIT_WALL_S, long_run=True) > LIMIT_WALL_S
    assert check_work("x", "full", 3 * LIMIT_WALL_S, workers=2) < LIMIT_WALL_S


def test_the_progress_bar_shows_and_changes_no_bit_of_the_run(capsys):
    from savgs_drake import progress
    from savgs_drake.studies.designs import prepare_quarter_car
    from savgs_drake.studies.quarter_car import case_config, simulate_quarter_car

    cfg = case_config("passive", "random", seed=3, duration_s=1.5)
    prepared = prepare_quarter_car(cfg)
    quiet = simulate_quarter_car(cfg, prepared)
    assert "sim s" not in capsys.readouterr().err
    with progress.shown():
        shown = simulate_quarter_car(cfg, prepared)
    assert "sim s" in capsys.readouterr().err
    assert quiet.signals.keys() == shown.signals.keys()
    for k in quiet.signals:
        assert np.array_equal(quiet.signals[k], shown.signals[k]), k


@pytest.fixture
def server():
    """A local TCP server that answers each connection with ``reply`` (None: accepts and stays
    silent); yields its address setter."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    held, state = [], {"reply": None}

    def serve():
        while True:
            try:
                conn, _ = srv.accept()
            except OSError:
                return
            held.append(conn)
            if state["reply"] is not None:
                conn.sendall(state["reply"])

    threading.Thread(target=serve, daemon=True).start()

    def address(reply):
        state["reply"] = reply
        return f"tcp://127.0.0.1:{srv.getsockname()[1]}"

    yield address
    srv.close()
    for c in held:
        c.close()


@pytest.mark.parametrize("reply, text", [
    (None, "accepted the connection but sent nothing"),
    (b"HTTP/1.1 400 Bad Request\r\n\r\n", "not as a dask scheduler"),
    ((5).to_bytes(8, "little") + b"hello", "not a dask handshake")])
def test_a_scheduler_that_is_not_one_is_refused_within_the_timeout(reply, text, server, monkeypatch,
                                                                   capsys):
    from savgs_drake.studies import parallel

    monkeypatch.setattr(parallel, "SCHEDULER_TIMEOUT_S", 1.0)
    t0 = time.monotonic()
    code, err = _run(["sweep", "--scheduler", server(reply)], capsys)
    assert code == 2 and time.monotonic() - t0 < 30
    _one_line(err, text)


def test_a_real_scheduler_passes_the_check():
    from dask.distributed import LocalCluster

    from savgs_drake.studies.parallel import check_scheduler

    with LocalCluster(n_workers=0, dashboard_address=None, processes=True) as cluster:
        assert check_scheduler(cluster.scheduler_address) == cluster.scheduler_address


# class 7: signals and debris

@pytest.mark.parametrize("after_s", [0.3, 1.5])
def test_sigterm_while_the_cli_starts_is_one_line_and_status_130(after_s, tmp_path):
    proc = subprocess.Popen([*CLI, "simulate", "--car", "full", "--road", "A"], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(after_s)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    _one_line(err, "interrupted")
    assert os.listdir(tmp_path) == []


def _dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def test_a_killed_writer_s_temporaries_are_removed_at_the_next_write_and_nothing_else(tmp_path):
    dead = _dead_pid()
    stale_file = tmp_path / f"{TEMPORARY_PREFIX}{dead}-abc.npz"
    stale_dir = tmp_path / f"{TEMPORARY_PREFIX}{dead}-def"
    live = tmp_path / f"{TEMPORARY_PREFIX}{os.getppid()}-ghi.tmp"  # a running process's
    users = [tmp_path / ".road.abc.npz", tmp_path / f"{TEMPORARY_PREFIX}x-1.tmp"]
    stale_file.write_text("partial")
    stale_dir.mkdir()
    for p in (live, *users):
        p.write_text("keep")
    atomic_write_text(tmp_path / "new.txt", "x\n")
    assert not stale_file.exists() and not stale_dir.exists()
    assert live.exists() and all(p.exists() for p in users)
    assert remove_stale_temporaries(tmp_path) == []


def test_a_failed_set_creates_none_of_the_missing_folders_on_the_way(tmp_path):
    with pytest.raises(RuntimeError), atomic_folder(tmp_path / "a" / "b" / "c") as tmp:
        atomic_write_text(tmp / "report.md", "r\n")
        raise RuntimeError("the study failed")
    assert os.listdir(tmp_path) == []
    with atomic_folder(tmp_path / "a" / "b" / "c") as tmp:
        atomic_write_text(tmp / "report.md", "r\n")
    assert (tmp_path / "a" / "b" / "c" / "report.md").read_text() == "r\n"
    assert os.listdir(tmp_path) == ["a"]


# class 8: environment

@pytest.mark.parametrize("argv", [["road", "--length-m", "2", "--save", "r.csv"],
                                  ["fecl", "--json"]])  # python-control imports pyplot
def test_a_bad_mplbackend_does_not_break_the_cli(argv, tmp_path):
    res = subprocess.run([*CLI, *argv], capture_output=True, text=True, cwd=tmp_path,
                         env={**os.environ, "MPLBACKEND": "nonsense"}, timeout=120)
    assert res.returncode == 0, res.stderr
    assert "Traceback" not in res.stderr


def test_a_closed_stdout_is_refused_before_any_work(tmp_path):
    res = subprocess.run([*CLI, "road", "--length-m", "2", "--save", str(tmp_path / "r.csv")],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: os.close(1), timeout=120)
    assert res.returncode == 2
    _one_line(res.stderr, "standard output is closed")
    assert os.listdir(tmp_path) == []
