"""Progress bars (tqdm on standard error) for work long enough that silence looks like a hang:
one simulation, in simulated seconds (:func:`simulation_progress`), or a long loop that is not a
simulation (:func:`steps`: the mu analysis's frequencies).

Off unless a caller turns it on for a block (:func:`shown`; the CLI does on a terminal), so
library calls, tests and dask workers print nothing. The bar rides on Drake's simulator monitor,
which is called after every step and changes nothing in the run (same bytes with and without);
it redraws at most every ``UPDATE_S`` of simulated time.
"""

import contextlib
import contextvars
import sys

_SHOWN = contextvars.ContextVar("savgs_drake_progress_shown", default=False)
UPDATE_S = 0.1
"""Simulated seconds between two updates of the bar."""


@contextlib.contextmanager
def shown(enabled: bool = True):
    """Progress bars on the simulations run inside the block (when ``enabled``)."""
    token = _SHOWN.set(bool(enabled))
    try:
        yield
    finally:
        _SHOWN.reset(token)


@contextlib.contextmanager
def simulation_progress(simulator, end_s: float, desc: str = "simulating"):
    """Inside :func:`shown`: a bar from the simulator's time now to ``end_s`` while the block
    advances ``simulator``; otherwise nothing."""
    if not _SHOWN.get():
        yield
        return
    from pydrake.systems.framework import EventStatus
    from tqdm import tqdm

    start = simulator.get_context().get_time()
    bar = tqdm(total=round(end_s - start, 3), desc=desc, unit="sim s", leave=False, file=sys.stderr,
               bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} sim s "
                          "[{elapsed}<{remaining}]")
    shown_s = [start]

    def monitor(context):
        t = context.get_time()
        if t - shown_s[0] >= UPDATE_S:
            bar.update(t - shown_s[0])
            shown_s[0] = t
        return EventStatus.Succeeded()

    simulator.set_monitor(monitor)
    try:
        yield
    finally:
        simulator.clear_monitor()
        bar.close()


def steps(iterable, total: int, desc: str, unit: str = "step"):
    """``iterable`` as it is, or inside :func:`shown` with a bar of its ``total`` items (a long
    loop that is not a simulation: the mu analysis's frequencies)."""
    if not _SHOWN.get():
        return iterable
    from tqdm import tqdm

    return tqdm(iterable, total=total, desc=desc, unit=unit, leave=False, file=sys.stderr)
