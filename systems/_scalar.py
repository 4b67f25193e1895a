"""Helpers shared by the scalar-convertible Python systems of this package."""


from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import ValueProducer

SCALARS = [float, AutoDiffXd]
"""Scalar types every system here supports: double for simulation, AutoDiffXd for Linearize."""


# Branching helpers that work for float and AutoDiffXd alike (AutoDiffXd compares by value).
def smin(a, b):
    return a if a <= b else b


def smax(a, b):
    return a if a >= b else b


def sabs(x):
    return x if x >= 0 else -x


def sclip(x, lo, hi):
    return lo if x < lo else (hi if x > hi else x)


def value_of(x):
    """The double value of a float or AutoDiffXd."""
    if type(x) is float:  # the simulation's case, every step: no attribute lookup
        return x
    return float(x.value()) if hasattr(x, "value") else float(x)


def declare_cached(system, description, fn, *, time: bool = False):
    """A cache entry holding ``fn(context)`` (any Python object), recomputed only when an input or
    the state changes (and the time, with ``time``): several output ports and events can share
    one computation."""

    def calc(context, abstract_value):
        abstract_value.set_value(fn(context))

    tickets = {system.all_input_ports_ticket(), system.all_state_ticket()}
    if time:
        tickets.add(system.time_ticket())
    return system.DeclareCacheEntry(
        description, ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=calc), tickets)


def cached_part(cache, k, row=None):
    """An output port's calc copying entry ``k`` (row ``row`` of it, if given) of the value
    ``cache`` (a :func:`declare_cached` entry) holds: one computation, many ports."""
    if row is None:
        def calc(context, output):
            output.SetFromVector(cache.Eval(context)[k])
    else:
        def calc(context, output):
            output.SetFromVector(cache.Eval(context)[k][row])
    return calc
