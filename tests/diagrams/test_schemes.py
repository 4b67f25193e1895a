"""The scheme registry: every shipped scheme is its own module, found by name; a bad registration
or a wrong design is one clear error."""

from pathlib import Path

import pytest
from savgs_drake.diagrams import schemes

from savgs_drake.params import ParameterError


def test_every_module_of_the_package_is_one_registered_scheme():
    folder = Path(schemes.__file__).parent
    modules = sorted(p.stem for p in folder.glob("*.py") if not p.stem.startswith("_"))
    shipped = [n for n in schemes.names() if schemes.get(n).add.__module__.startswith(schemes.__name__)]
    assert modules == sorted(n.replace("-", "_") for n in shipped)  # one module each, named after it
    # shipped first (by module name), then any plug-in
    assert schemes.names("quarter")[:5] == ["fuzzy-savgs", "h2-savgs", "mpc-savgs", "passive", "qa-savgs"]
    assert {"passive", "q1-savgs", "q2-savgs", "f-savgs", "fe-savgs", "pid-savgs",
            "fe-pid-savgs"} <= set(schemes.names("full"))
    for name in schemes.names():
        s = schemes.get(name)
        assert s.summary and (s.design is None) == (not s.actuated), name  # only passive holds links


def test_bad_names_registrations_and_designs_are_refused():
    with pytest.raises(ParameterError, match=r"scheme = 'qa-savgs' is not one of .* for car = 'full'"):
        schemes.get("qa-savgs", "full")
    with pytest.raises(TypeError, match="is not a savgs_drake.diagrams.schemes.Scheme"):
        schemes.register(object())
    passive = schemes.get("passive")
    with pytest.raises(ValueError, match="'passive' is already registered"):
        schemes.register(schemes.Scheme(name="passive", cars=("full",), add=passive.add, summary="x"))
    with pytest.raises(ValueError, match=r"cars = \('bus',\)"):
        schemes.register(schemes.Scheme(name="bus-savgs", cars=("bus",), add=passive.add, summary="x"))
    with pytest.raises(ValueError, match="needs design = FullCarDesign .* got dict"):
        schemes.get("f-savgs").check_design({"front": None})


def test_a_scheme_registered_at_run_time_is_built_by_name():
    """A notebook's scheme: registered, then simulated like a shipped one (here passive's wiring
    under another name, so the run must be passive's, bit for bit)."""
    from savgs_drake.studies.designs import prepare_quarter_car
    from savgs_drake.studies.quarter_car import case_config, simulate_quarter_car

    passive = schemes.get("passive")
    mine = schemes.register(schemes.Scheme(name="held-link", cars=("quarter",), add=passive.add,
                                           actuated=False, summary="passive under another name"),
                            replace=True)
    try:
        runs = {}
        for name in ("passive", "held-link"):
            cfg = case_config(name, "bump", duration_s=1.5)
            runs[name] = simulate_quarter_car(cfg, prepare_quarter_car(cfg)).signals
        assert (runs["held-link"]["sprung_acceleration_m_per_s2"]
                == runs["passive"]["sprung_acceleration_m_per_s2"]).all()
    finally:
        schemes._REGISTRY.pop(mine.name)


def test_a_broken_plug_in_is_named_and_skipped(monkeypatch):
    import importlib.metadata

    broken = importlib.metadata.EntryPoint("broken", "no_such_module_here:SCHEME", schemes.ENTRY_POINT_GROUP)
    not_a_scheme = importlib.metadata.EntryPoint("odd", "math:pi", schemes.ENTRY_POINT_GROUP)
    monkeypatch.setattr(importlib.metadata, "entry_points",
                        lambda group: [broken, not_a_scheme] if group == schemes.ENTRY_POINT_GROUP else [])
    monkeypatch.setattr(schemes, "_REGISTRY", {})
    monkeypatch.setattr(schemes, "_LOADED", False)
    with pytest.warns(UserWarning) as seen:
        names = schemes.names()
    assert "passive" in names and "broken" not in names
    said = " | ".join(str(w.message) for w in seen)
    assert "'broken' = 'no_such_module_here:SCHEME'" in said and "ModuleNotFoundError" in said
    assert "'odd' = 'math:pi'" in said and "TypeError" in said
