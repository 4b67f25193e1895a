"""``savgs-drake design``: each saved plant and controller reproduce the reported closed-loop norm
when rebuilt independently with python-control; bad arguments exit 2 before any work."""

import json
import subprocess
import sys

import control
import numpy as np
import pytest

from savgs_drake.cli import main


def _independent_norm(saved):
    """F_l(P, K) built with python-control's interconnect from the saved matrices, and its peak
    singular value over a dense log sweep refined around its maximum."""
    ny, nu = int(saved["n_measurements"]), int(saved["n_controls"])
    P = control.ss(saved["P_A"], saved["P_B"], saved["P_C"], saved["P_D"])
    nw, nz = P.ninputs - nu, P.noutputs - ny
    w, z = [f"w{i}" for i in range(nw)], [f"z{i}" for i in range(nz)]
    y, u = [f"y{i}" for i in range(ny)], [f"u{i}" for i in range(nu)]
    Pn = control.ss(P.A, P.B, P.C, P.D, inputs=w + u, outputs=z + y)
    Kn = control.ss(saved["K_A"], saved["K_B"], saved["K_C"], saved["K_D"], inputs=y, outputs=u)
    CL = control.interconnect([Pn, Kn], inplist=w, outlist=z)
    assert np.linalg.eigvals(CL.A).real.max() < 0

    def peak(omega):
        H = np.moveaxis(CL.frequency_response(omega).frdata, -1, 0)  # (frequency, out, in)
        s = np.linalg.svd(H, compute_uv=False)[:, 0]
        return s, omega[np.argmax(s)]

    s, w0 = peak(np.logspace(-3, 6, 3000))
    fine, _ = peak(w0 * np.linspace(0.99, 1.01, 801))
    return max(s.max(), fine.max())


@pytest.mark.parametrize("argv", [
    ["--car", "quarter", "--plant", "thesis-qcl", "--weights", "thesis"],
    ["--car", "quarter", "--plant", "ours", "--weights", "retuned"],
    ["--car", "full"],
], ids=["qcl-thesis", "ours-retuned", "full"])
def test_saved_design_reproduces_its_closed_loop_norm(argv, tmp_path, capsys):
    path = tmp_path / "design.npz"
    assert main(["design", *argv, "--json", "--save", str(path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"gamma_opt", "gamma", "order", "closed_loop_norm", "verified", "n_states",
            "synthesis_time_s"} <= set(data)
    assert data["verified"] and data["closed_loop_norm"] < data["gamma"]
    # 1.1 x gamma_opt, or a few 2 % steps above when the central controller's stable part
    # needs them (hinf.solve_hinf)
    steps = np.log(data["gamma"] / (1.1 * data["gamma_opt"])) / np.log(1.02)
    assert steps == pytest.approx(round(steps), abs=1e-6) and 0 <= round(steps) <= 5
    saved = np.load(path)
    assert {"P_A", "P_B", "P_C", "P_D", "K_A", "K_B", "K_C", "K_D", "n_measurements",
            "n_controls"} <= set(saved.files)
    assert saved["P_A"].shape == (data["n_states"],) * 2
    assert int(saved["n_measurements"]) == saved["K_B"].shape[1] == data["n_measurements"]
    assert int(saved["n_controls"]) == saved["K_C"].shape[0] == data["n_controls"]
    norm = _independent_norm(saved)
    assert norm == pytest.approx(data["closed_loop_norm"], rel=1e-3)
    assert norm < data["gamma"]
    assert [p.name for p in tmp_path.iterdir()] == ["design.npz"]


def test_thesis_qcl_json_reports_the_verified_optimum(capsys):
    assert main(["design", "--plant", "thesis-qcl", "--weights", "thesis", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["gamma_opt"] == pytest.approx(2.55, rel=0.01)
    assert data["weights_file"] == "hinf_quarter_car_thesis.yaml" and data["ab13dd_agrees"]


@pytest.mark.parametrize("argv, needle", [
    (["--car", "full", "--plant", "thesis-qcl"],
     "--plant = 'thesis-qcl' is not allowed with --car full; allowed: ours"),
    (["--car", "bicycle"], "invalid choice: 'bicycle'"),
    (["--weights", "mine"], "invalid choice: 'mine'"),
    (["--save", "out.txt"], "the file name must end in .npz"),
    (["--save", "{tmp}/folder.npz"], "is a folder"),
    (["--save", "/no/such/folder/x.npz"], "folder does not exist"),
])
def test_bad_arguments_exit_2_with_one_line(argv, needle, tmp_path):
    (tmp_path / "folder.npz").mkdir()
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    proc = subprocess.run([sys.executable, "-m", "savgs_drake.cli", "design", *argv, "--json"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0]
    assert proc.stdout == ""
