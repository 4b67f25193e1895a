"""Run a benchmark script of an older commit beside the current one (before/after in one run).

``baseline(ref, script, args)`` checks ``ref`` out into a temporary git worktree, lays its
``savgs_drake``, ``systems`` and ``diagrams`` folders out as the installed namespace
(``savgs_drake.systems``, ``savgs_drake.diagrams``) on ``PYTHONPATH``, runs that commit's own
``benchmarks/<script>`` with ``args`` in a fresh interpreter (same Python, same packages) and
returns its JSON. Nothing outside the temporary folder is touched.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def baseline(ref: str, script: str, args: list[str]) -> dict:
    with tempfile.TemporaryDirectory(prefix="savgs-baseline-") as tmp:
        tree, pkg = Path(tmp) / "tree", Path(tmp) / "pkg"
        subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", "-q", str(tree), ref],
                       check=True)
        try:
            shutil.copytree(tree / "savgs_drake", pkg / "savgs_drake")
            shutil.copytree(tree / "systems", pkg / "savgs_drake" / "systems")
            shutil.copytree(tree / "diagrams", pkg / "savgs_drake" / "diagrams")
            env = {**os.environ, "PYTHONPATH": str(pkg)}
            out = subprocess.run([sys.executable, str(tree / "benchmarks" / script), *args],
                                 check=True, capture_output=True, text=True, env=env, cwd=tmp)
            return json.loads(out.stdout)
        finally:
            subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force", str(tree)],
                           check=False)


def best(runs: list[dict]) -> dict:
    """Per key, the best (largest) simulated-seconds-per-wall-second of several runs (the least
    disturbed by other load); other keys from the first run."""
    out = dict(runs[0])
    for key in out:
        if key.endswith("_sim_s_per_wall_s"):
            out[key] = max(r[key] for r in runs)
    return out


def speedups(current: dict, base: dict) -> dict:
    """current / baseline for every rate both report."""
    return {k: current[k] / base[k] for k in current
            if k.endswith("_sim_s_per_wall_s") and k in base}
