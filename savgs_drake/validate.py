"""Argument checks for the library's public entry points (issue 25): builders, configs, roads,
manoeuvres, plants and studies check what they are given before any work and refuse it in one line,
``<name> = <value!r> <what is allowed>``.

* A value of the wrong type (a string or None where a number goes, a float or a bool for a seed,
  a str for a Corner): :class:`ParameterTypeError`, both a ``TypeError`` and a
  :class:`savgs_drake.params.ParameterError`.
* A value of the right type that is not allowed (out of range, NaN or infinite, not one of the
  names): :class:`savgs_drake.params.ParameterError`, a ``ValueError``.

The CLI turns either into exit 2 (it catches ``ParameterError``). Each check returns the value
unchanged, so a valid call behaves exactly as before.
"""

import math
import numbers

import numpy as np

from savgs_drake.errors import ParameterError

SEED_LIMIT = 2**32
"""Seeds are whole numbers in [0, 2^32), as the CLI's ``--seed`` and :class:`RoadConfig`'s."""


class ParameterTypeError(ParameterError, TypeError):
    """An argument of the wrong type (a ``TypeError``; a ``ParameterError`` for the CLI)."""


def _shown(value) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _bound(x) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


def number(name: str, value, low=-math.inf, high=math.inf, *, low_open=False, high_open=False,
           allowed: str | None = None):
    """``value`` if it is a finite real number (not a bool) within [low, high] (ends open as
    asked; an infinite end is always open), else ParameterTypeError / ParameterError.
    ``allowed``: the range as the message states it (default ``[low, high]``)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ParameterTypeError(f"{name} = {_shown(value)} is not a number")
    v = float(value)
    ok_low = v > low if low_open else v >= low
    ok_high = v < high if high_open else v <= high
    if math.isfinite(v) and ok_low and ok_high:
        return value
    if allowed is None and math.isinf(low) and math.isinf(high):
        raise ParameterError(f"{name} = {_shown(value)} is not a finite number")
    lo = "(" if low_open or math.isinf(low) else "["
    hi = ")" if high_open or math.isinf(high) else "]"
    raise ParameterError(f"{name} = {_shown(value)} is outside the allowed range "
                         f"{allowed or f'{lo}{_bound(low)}, {_bound(high)}{hi}'}")


def positive(name: str, value, high=math.inf, *, high_open=False):
    """``value`` if it is a finite number > 0 (and <= ``high``)."""
    return number(name, value, 0.0, high, low_open=True, high_open=high_open)


def non_negative(name: str, value, high=math.inf):
    """``value`` if it is a finite number >= 0 (and <= ``high``)."""
    return number(name, value, 0.0, high)


def optional_number(name: str, value, *args, **kwargs):
    """None, or a :func:`number` (same arguments)."""
    return None if value is None else number(name, value, *args, **kwargs)


def integer(name: str, value, low=None, high=None, *, allowed: str | None = None):
    """``value`` if it is a whole number (an int or a numpy integer, not a bool) within
    [low, high] (None: unbounded)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise ParameterTypeError(f"{name} = {_shown(value)} is not a whole number")
    if (low is not None and value < low) or (high is not None and value > high):
        if allowed is None:
            allowed = (f"[{low}, {high}]" if low is not None and high is not None
                       else f">= {low}" if low is not None else f"<= {high}")
        raise ParameterError(f"{name} = {_shown(value)} is outside the allowed range {allowed}")
    return value


def seed(name: str, value, *, sequence_ok: bool = False):
    """``value`` if it is a seed: a whole number in [0, 2^32) (``sequence_ok``: or a
    ``numpy.random.SeedSequence``)."""
    if sequence_ok and isinstance(value, np.random.SeedSequence):
        return value
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        what = "a whole number in [0, 2^32)" + (" or a numpy SeedSequence" if sequence_ok else "")
        raise ParameterTypeError(f"{name} = {_shown(value)} is not {what}")
    return integer(name, value, 0, SEED_LIMIT - 1, allowed="[0, 2^32)")


def choice(name: str, value, allowed):
    """``value`` if it is one of ``allowed`` (compared whole: a str of letters is its letters,
    never a substring)."""
    options = list(allowed)
    if not isinstance(value, str) or value not in options:
        raise ParameterError(f"{name} = {_shown(value)} is not one of {options}")
    return value


def instance(name: str, value, cls, what: str | None = None):
    """``value`` if it is an instance of ``cls`` (a class or a tuple of them); ``what``: how the
    message names what is needed (default the class's name)."""
    if not isinstance(value, cls):
        if what is None:
            names = [c.__name__ for c in (cls if isinstance(cls, tuple) else (cls,))]
            what = "a " + " or a ".join(names)
        raise ParameterTypeError(f"{name} = {_shown(value)} is not {what}")
    return value


def optional_instance(name: str, value, cls, what: str | None = None):
    """None, or an :func:`instance`."""
    return None if value is None else instance(name, value, cls, what)


def boolean(name: str, value):
    """``value`` if it is True or False."""
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterTypeError(f"{name} = {_shown(value)} is not True or False")
    return value


def finite_array(name: str, value, *, min_length: int = 0):
    """``value`` if it converts to a numeric array whose entries are all finite (and, 1-D or more,
    whose last axis has at least ``min_length`` entries)."""
    try:
        if value is None or isinstance(value, (str, bytes)):
            raise TypeError
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterTypeError(f"{name} = {_shown(value)} is not an array of numbers") from None
    if not np.all(np.isfinite(a)):
        raise ParameterError(f"{name} = {_shown(value)} has entries that are not finite")
    if min_length and (a.ndim == 0 or a.shape[-1] < min_length):
        raise ParameterError(f"{name} = {_shown(value)} needs at least {min_length} samples")
    return value


def items(name: str, value, *, nonempty: bool = True) -> list:
    """``value`` as a list if it is a list, tuple or other iterable of items that is not a
    string or a mapping (and, ``nonempty``, has at least one)."""
    if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__iter__"):
        raise ParameterTypeError(f"{name} = {_shown(value)} is not a list")
    out = list(value)
    if nonempty and not out:
        raise ParameterError(f"{name} = {_shown(value)} is empty: give at least one")
    return out
