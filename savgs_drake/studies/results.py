"""What a chapter study returns (:class:`ChapterResult`) and its target checks (:class:`Check`).

A check that misses carries its ``reason`` when one is known:

* a **short record**: the check judges a statistic of a record (an rms, a PSD, a mean power on a
  random road, a settling time) and the record run is shorter than the one the target is stated
  on; the reason names both lengths (:func:`short_record`). Such a miss says nothing about the
  scheme, only that this run cannot judge it;
* a **recorded miss**: a full-record miss that has been measured and explained, listed per
  chapter in ``recorded_misses.yaml`` beside this module (a regular expression searched in the
  check's name, and the reason, quoted from the README's chapter sections).

A check that misses without either is unexplained: ``ChapterResult.unexplained`` lists them and
the chapter tests fail on any.
"""

import dataclasses as dc
import functools
import re
from pathlib import Path

import yaml

RECORDED_MISSES = Path(__file__).with_name("recorded_misses.yaml")
FULL_ROAD_M = 1000.0
"""The ISO road record chapters 5-7 judge their targets on (their default: 1 km at 100 km/h)."""
FULL_BUMP_S = 4.0
"""The left bump's record chapters 5-7 judge it on (their default)."""


@dc.dataclass
class Check:
    """One target: its text, what this run measured, whether it is met, and why not (if known)."""

    name: str
    measured: str
    met: bool
    reason: str | None = None

    def as_json(self) -> dict:
        """``metrics.json``'s form: ``check``, ``measured``, ``pass`` and ``reason``."""
        return {"check": self.name, "measured": self.measured, "pass": bool(self.met),
                "reason": self.reason}


@dc.dataclass
class ChapterResult:
    """A chapter study's outcome: ``chapter`` (``"chapter4"`` ...), the ``runs`` (as the chapter's
    ``run_chapterN`` returns them), their ``summary``, the ``checks`` and ``data``: everything else
    the report needs (designs, references, frontier, robustness rows, the study's parameters)."""

    chapter: str
    runs: dict
    summary: dict
    checks: list
    data: dict

    @property
    def unexplained(self) -> list:
        """The checks that miss with no reason: each one is a failure to look into."""
        return [c for c in self.checks if not c.met and not c.reason]


def short_record(have: float, need: float, unit: str = "s") -> str | None:
    """The reason a check on a record of ``have`` cannot be judged when the target is stated on
    records of ``need`` (None when the record is long enough)."""
    if have >= need:
        return None
    return f"short record, not judged: {have:g} {unit} here, the target is judged on {need:g} {unit}"


@functools.cache
def _recorded(chapter: str) -> tuple:
    data = yaml.safe_load(RECORDED_MISSES.read_text()) or {}
    return tuple((re.compile(m["check"]), " ".join(str(m["reason"]).split()))
                 for m in data.get(chapter) or ())


def recorded_misses(chapter: str) -> list:
    """``(pattern, reason)`` of every recorded miss of ``chapter``."""
    return list(_recorded(chapter))


def explain(chapter: str, checks: list) -> list:
    """``checks`` with the recorded reason attached to every miss that has none yet (the first
    pattern of ``chapter`` found in its name); met checks keep no reason."""
    for c in checks:
        if c.met:
            c.reason = None
        elif not c.reason:
            c.reason = next((why for pattern, why in _recorded(chapter) if pattern.search(c.name)), None)
    return checks
