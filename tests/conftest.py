"""Shared fixtures: corners and their linearisations are built once per test session."""

import matplotlib
import pytest

matplotlib.use("Agg")


@pytest.fixture(scope="session", params=["front", "rear"])
def corner_name(request):
    return request.param


@pytest.fixture(scope="session")
def corner_params():
    from savgs_drake.params import load_corner

    return {c: load_corner(c) for c in ("front", "rear")}


@pytest.fixture(scope="session")
def linear_corners():
    from savgs_drake.linearise import linearise

    return {c: linearise(c) for c in ("front", "rear")}
