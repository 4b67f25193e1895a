"""The README's "Writing your own scheme" and "Your own road or load", run as written: the user's
scheme file, its package metadata (the ``savgs_drake.schemes`` entry point) and its own test come
out of README.md; ``simulate`` finds the scheme by name and the scheme's test passes on the
plugin's fixtures alone."""

import json
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


def _section(title: str) -> str:
    """The README's ``### title`` section, up to the next heading."""
    text = README.read_text()
    start = text.index(f"\n### {title}") + 1
    nxt = re.search(r"^##+ ", text[start + 4:], re.MULTILINE)
    return text[start:start + 4 + nxt.start()] if nxt else text[start:]


def _files(section: str) -> dict:
    """``path -> text`` of every fenced block introduced by a line naming a file in backticks."""
    pattern = re.compile(r"^`([\w./-]+)`[^`]*?:\n\n```\w*\n(.*?)^```", re.MULTILINE | re.DOTALL)
    return dict(pattern.findall(section))


@pytest.fixture(scope="module")
def user_package(tmp_path_factory):
    """The README's files in a fresh folder, and a ``dist-info`` declaring its entry points as
    ``pip install -e my_scheme`` would (importlib.metadata reads both the same way)."""
    root = tmp_path_factory.mktemp("user")
    files = _files(_section("Writing your own scheme"))
    assert set(files) == {"my_scheme/levelling.py", "my_scheme/pyproject.toml",
                          "my_scheme/test_levelling.py"}
    for name, text in files.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(text)
    meta = tomllib.loads(files["my_scheme/pyproject.toml"])["project"]
    info = root / "site" / f"{meta['name']}-{meta['version']}.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {meta['name']}\n"
                                   f"Version: {meta['version']}\n")
    (info / "entry_points.txt").write_text("".join(
        f"[{group}]\n" + "".join(f"{k} = {v}\n" for k, v in eps.items())
        for group, eps in meta["entry-points"].items()))
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(root / "my_scheme"), str(root / "site")]))
    return root, env


def test_simulate_runs_the_users_scheme_by_name(user_package):
    root, env = user_package
    commands = [line for line in _section("Writing your own scheme").splitlines()
                if line.startswith(".venv/bin/savgs-drake simulate")]
    assert len(commands) == 1
    argv = commands[0].split()[1:] + ["--duration", "4"]  # the README's line, on a shorter record
    done = subprocess.run([sys.executable, "-m", "savgs_drake.cli", *argv], env=env, cwd=root,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    m = json.loads(done.stdout)
    assert m["scheme"] == "levelling" and m["design_source"] in ("computed", "cache")
    assert not m["limits_violated"]
    # The scheme is listed where the shipped ones are.
    helped = subprocess.run([sys.executable, "-m", "savgs_drake.cli", "simulate", "--help"], env=env,
                            capture_output=True, text=True, timeout=600)
    assert "levelling" in helped.stdout


def test_the_users_own_test_passes_on_the_plugins_fixtures(user_package):
    root, env = user_package
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           str(root / "my_scheme" / "test_levelling.py")], env=env, cwd=root,
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert "2 passed" in done.stdout


def test_the_readme_road_and_load_example_runs(capsys):
    (code,) = re.findall(r"```python\n(.*?)```", _section("Your own road or load"), re.DOTALL)
    exec(compile(code, "README.md (Your own road or load)", "exec"), {})
    rci, broken = capsys.readouterr().out.split()
    assert float(rci) > 0.0 and broken == "False"
