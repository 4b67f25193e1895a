"""Shared fixtures: corners and their linearisations are built once per test session; edited copies
of the packaged model files for tests of the loaders. The designs are computed once per test run,
also over pytest-xdist's processes (the ``once_per_run`` fixture)."""

# savgs_drake first, before anything loads numpy: its __init__ sets one BLAS thread, as in the
# studies' workers, so a serial run here and one on a worker agree bit for bit.
import savgs_drake  # noqa: F401, I001

import fcntl
import pickle

import cloudpickle
import matplotlib
import pytest

matplotlib.use("Agg")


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
    """The chapter-4 QA-SAVGS design of the rear corner (``quarter_car_design("rear")``: its own
    60 s passive run + synthesis), as a study computes it once for its cases."""
    return chapter4_setup.design


@pytest.fixture(scope="session")
def fe_design(once_per_run):
    """The packaged FE-SAVGS design (FECL from the plant, synthesis, conversion tables), once for
    the session."""
    from savgs_drake.studies.designs import fe_savgs_design

    return once_per_run("fe_design", fe_savgs_design)


@pytest.fixture(scope="session")
def f_design(once_per_run):
    """The packaged F-SAVGS design (FCL from the plant, verified synthesis), once for the session."""
    from savgs_drake.studies.designs import full_car_design

    return once_per_run("f_design", full_car_design)


@pytest.fixture(scope="session")
def q1_designs(once_per_run, rear_qa_design):
    """Q1-SAVGS's two axle designs (each its corner's passive run + synthesis), once."""
    from savgs_drake.studies.designs import quarter_car_design

    return {"front": once_per_run("front_qa_design", lambda: quarter_car_design("front")),
            "rear": rear_qa_design}


@pytest.fixture(scope="session")
def fe_pid_design(once_per_run):
    """The packaged FE-PID-SAVGS design (its FE design and the attitude PID gains), once."""
    from savgs_drake.studies.designs import fe_pid_savgs_design

    return once_per_run("fe_pid_design", fe_pid_savgs_design)


@pytest.fixture(scope="session")
def q2_design(once_per_run):
    """Q2-SAVGS's design (each axle's QECL synthesis and conversion tables), once."""
    from savgs_drake.studies.designs import q2_savgs_design

    return once_per_run("q2_design", q2_savgs_design)


@pytest.fixture(scope="session")
def full_car_designs(q1_designs, q2_design, f_design, fe_design, fe_pid_design):
    """Every full-car scheme's design, by scheme."""
    from savgs_drake.params import load_attitude_pid

    return {"passive": None, "q1-savgs": q1_designs, "q2-savgs": q2_design, "f-savgs": f_design,
            "fe-savgs": fe_design, "pid-savgs": load_attitude_pid(), "fe-pid-savgs": fe_pid_design}
