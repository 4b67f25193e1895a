"""The design cache: a design is computed once and reused while nothing it depends on changes; the
key is the content (of the model files, of a weights file given by path, of the code), never a path;
``--no-cache`` bypasses it; ``design`` and ``simulate`` name the same design."""

import json
import shutil

import pytest
from savgs_drake.diagrams import schemes

from savgs_drake.cli import main
from savgs_drake.params import models_dir
from savgs_drake.synthesis import cache


@pytest.fixture
def fresh_cache(tmp_path, monkeypatch):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "cache"))
    return tmp_path / "cache"


def _request(weights=""):
    return schemes.DesignRequest(car="quarter", corner="rear", weights=str(weights))


def test_a_design_is_computed_once_then_read_back_identical(fresh_cache):
    first = schemes.design_for("qa-savgs", _request())
    again = schemes.design_for("qa-savgs", _request())
    assert (first.source, again.source) == ("computed", "cache")
    assert first.key == again.key
    assert again.design.gamma == first.design.gamma
    assert (again.design.K.A == first.design.K.A).all() and (again.design.K.B == first.design.K.B).all()
    assert sorted(p.suffix for p in (fresh_cache / "designs").glob(f"{first.key}.*")) == [
        ".json", ".lock", ".pickle"]
    # Bypassed: computed again, nothing read or written.
    plain = schemes.design_for("qa-savgs", _request(), use_cache=False)
    assert plain.source == "computed, not cached" and plain.design.gamma == first.design.gamma


def test_the_key_is_the_content_not_the_path(fresh_cache, tmp_path):
    packaged = models_dir() / "hinf_quarter_car.yaml"
    copy = tmp_path / "elsewhere" / "my_weights.yaml"
    copy.parent.mkdir()
    shutil.copy(packaged, copy)
    same = cache.design_key("qa-savgs", _request(copy).options())
    assert same == cache.design_key("qa-savgs", _request(packaged).options())
    # Any edit (even a comment) is another key: a stale design is never read back.
    copy.write_text(copy.read_text() + "\n# a comment is content too\n")
    assert cache.design_key("qa-savgs", _request(copy).options()) != same
    assert cache.design_key("qa-savgs", _request().options()) != cache.design_key(
        "qa-savgs", schemes.DesignRequest(car="quarter", corner="front").options())


def test_an_unreadable_cache_entry_is_recomputed(fresh_cache):
    first = schemes.design_for("pid-savgs", schemes.DesignRequest(car="full"))
    (fresh_cache / "designs" / f"{first.key}.pickle").write_bytes(b"not a pickle")
    again = schemes.design_for("pid-savgs", schemes.DesignRequest(car="full"))
    assert again.source == "computed" and again.design == first.design


def test_design_and_simulate_use_the_same_design_and_say_so(fresh_cache, capsys):
    assert main(["design", "--car", "quarter", "--json"]) == 0
    designed = json.loads(capsys.readouterr().out)
    assert designed["scheme"] == "qa-savgs" and designed["design_source"] == "computed"
    assert main(["simulate", "--car", "quarter", "--scheme", "qa-savgs", "--road", "bump",
                 "--duration", "2", "--json"]) == 0
    run = json.loads(capsys.readouterr().out)
    assert (run["design_key"], run["design_source"]) == (designed["design_key"], "cache")
    assert main(["simulate", "--car", "quarter", "--scheme", "qa-savgs", "--road", "bump",
                 "--duration", "2", "--json", "--no-cache"]) == 0
    uncached = json.loads(capsys.readouterr().out)
    assert uncached["design_source"] == "computed, not cached"
    assert uncached["rci_m_per_s2"] == run["rci_m_per_s2"]  # the same design, bit for bit
