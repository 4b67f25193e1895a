"""Shared fixtures: corners and their linearisations are built once per test session; edited copies
of the packaged model files for tests of the loaders. The designs are computed once per test run,
also over pytest-xdist's processes (the ``once_per_run`` fixture)."""

# savgs_drake first, before anything loads numpy: its __init__ sets one BLAS thread, as in the
# studies' workers, so a serial run here and one on a worker agree bit for bit.
import savgs_drake  # noqa: F401, I001

import fcntl
import os
import pickle
import tempfile
import uuid

import cloudpickle
import matplotlib
import pytest

matplotlib.use("Agg")


def pytest_configure(config):
    """One empty design cache per test run (shared by its pytest-xdist processes, whose design
    fixtures then compute each design once), unless SAVGS_DRAKE_CACHE names one."""
    if not os.environ.get("SAVGS_DRAKE_CACHE"):
        run = os.environ.get("PYTEST_XDIST_TESTRUNUID") or uuid.uuid4().hex
        os.environ["SAVGS_DRAKE_CACHE"] = os.path.join(tempfile.gettempdir(), f"savgs-drake-tests-{run}")


@pytest.fixture(scope="session")
def once_per_run(tmp_path_factory, worker_id):
    """``once_per_run(name, compute)``: ``compute()``, computed by the first pytest-xdist process
    that asks and unpickled by the others (a file lock in the run's shared temporary folder), so
    two processes never both spend a minute on the same design."""
    if worker_id == "master":  # not under xdist: the session fixture is the run's only copy
        return lambda name, compute: compute()
    root = tmp_path_factory.getbasetemp().parent

    def get(name, compute):
        with open(root / f"{name}.lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            path = root / f"{name}.pickle"
            if path.exists():
                return pickle.loads(path.read_bytes())
            value = compute()
            path.write_bytes(cloudpickle.dumps(value))  # control.StateSpace holds lambdas
            return value

    return get


@pytest.fixture(scope="session", params=["front", "rear"])
def corner_name(request):
    return request.param


@pytest.fixture(scope="session")
def corner_params():
    from savgs_drake.params import load_corner

    return {c: load_corner(c) for c in ("front", "rear")}


@pytest.fixture(scope="session")
def linear_corners():
    from savgs_drake.linear.corner import linearise

    return {c: linearise(c) for c in ("front", "rear")}


def _merge(into: dict, change: dict):
    for key, value in change.items():
        if isinstance(value, dict) and isinstance(into.get(key), dict):
            _merge(into[key], value)
        else:
            into[key] = value


@pytest.fixture
def packaged_yaml(tmp_path):
    """``packaged_yaml(stem, change="", drop=(), name=None)``: a copy of ``systems/models/<stem>.yaml``
    in tmp_path (as ``name``, default ``<stem>.yaml``) with the YAML text ``change`` merged in and the
    dotted keys of ``drop`` removed; returns its path. The files hold every value (no defaults), so a
    test changes one key of a complete file rather than writing a partial one."""
    from pydrake.common.yaml import yaml_dump, yaml_load

    from savgs_drake.params import models_dir

    def make(stem, change="", drop=(), name=None):
        data = yaml_load(filename=str(models_dir() / f"{stem}.yaml"))
        _merge(data, yaml_load(data=change) if change else {})
        for key in drop:
            *parents, leaf = key.split(".")
            node = data
            for p in parents:
                node = node[p]
            del node[leaf]
        path = tmp_path / (name or f"{stem}.yaml")
        path.write_text(yaml_dump(data))
        return path

    return make


@pytest.fixture(scope="session")
def chapter4_setup(once_per_run):
    """The chapter-4 setup of the rear corner (its road-equivalent damper from a 60 s passive run,
    the linearisation and the QA-SAVGS design), once."""
    from savgs_drake.studies.chapter4 import chapter4_setup as setup

    return once_per_run("chapter4_setup", setup)


@pytest.fixture(scope="session")
def rear_qa_design(chapter4_setup):
    """The chapter-4 QA-SAVGS design of the rear corner (the registry's, through the run's design
    cache), as a study computes it once for its cases."""
    return chapter4_setup.design


def _design(scheme, car="full", **request):
    from savgs_drake.studies.designs import scheme_design

    return scheme_design(scheme, car, **request).design


@pytest.fixture(scope="session")
def fe_design():
    """The packaged FE-SAVGS design (FECL from the plant, synthesis, conversion tables)."""
    return _design("fe-savgs")


@pytest.fixture(scope="session")
def f_design():
    """The packaged F-SAVGS design (FCL from the plant, verified synthesis)."""
    return _design("f-savgs")


@pytest.fixture(scope="session")
def q1_designs():
    """Q1-SAVGS's two axle designs."""
    return _design("q1-savgs")


@pytest.fixture(scope="session")
def fe_pid_design():
    """The packaged FE-PID-SAVGS design (its FE design and the attitude PID gains)."""
    return _design("fe-pid-savgs")


@pytest.fixture(scope="session")
def q2_design():
    """Q2-SAVGS's design (each axle's QECL synthesis and conversion tables)."""
    return _design("q2-savgs")


@pytest.fixture(scope="session")
def full_car_designs(q1_designs, q2_design, f_design, fe_design, fe_pid_design):
    """Every shipped full-car scheme's design, by scheme."""
    from savgs_drake.diagrams import schemes

    return {name: _design(name) for name in schemes.names("full")}
