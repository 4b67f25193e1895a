"""How long a run will take, estimated before it starts, and the limit beyond which the CLI asks
for ``--long-run`` (issue 25: the longest road the flags allow at the lowest speed was a 100-hour
simulation that started without a word).

The estimate is simulated seconds x a car's wall seconds per simulated second, divided by the
workers that share the cases. The rates are the slowest of the benchmarked schemes with a margin
for a loaded machine (README, "Speed"), so the estimate errs long:

* quarter car: the actuated corner runs 5.5 simulated s per wall s (``bench_actuator.py``);
* full car: the slowest scheme (FE-PID-SAVGS) 2.6x real time (``bench_full_car.py``);
* vehicle: 0.80x real time for F-SAVGS (``bench_vehicle.py``).
"""

import math

from savgs_drake.errors import ParameterError

WALL_S_PER_SIMULATED_S = {"quarter": 0.25, "full": 0.5, "vehicle": 1.5}
"""Estimated wall seconds per simulated second, per car (module docstring)."""
LIMIT_WALL_S = 3600.0
"""Work estimated above this many wall seconds needs ``--long-run``."""


def estimate_wall_s(car: str, simulated_s: float, *, workers: int = 1) -> float:
    """Estimated wall seconds of ``simulated_s`` simulated seconds of ``car`` (summed over the
    cases) shared by ``workers``."""
    if car not in WALL_S_PER_SIMULATED_S:
        raise ParameterError(f"car = {car!r} is not one of {list(WALL_S_PER_SIMULATED_S)}")
    return WALL_S_PER_SIMULATED_S[car] * simulated_s / max(1, workers)


def _hours(seconds: float) -> str:
    return f"{seconds / 3600:.1f} h" if seconds >= 3600 else f"{math.ceil(seconds / 60):.0f} min"


def check_work(what: str, car: str, simulated_s: float, *, workers: int = 1,
               long_run: bool = False) -> float:
    """The estimate (:func:`estimate_wall_s`); ParameterError naming ``what`` (the flags that set
    the work) when it exceeds ``LIMIT_WALL_S`` and ``long_run`` is not given."""
    wall = estimate_wall_s(car, simulated_s, workers=workers)
    if wall > LIMIT_WALL_S and not long_run:
        raise ParameterError(
            f"{what} is {simulated_s:.0f} s of simulation, about {_hours(wall)} here (the {car} "
            f"car at ~{WALL_S_PER_SIMULATED_S[car]:g} wall s per simulated s"
            + (f", {workers} workers" if workers > 1 else "") + f"), over the "
            f"{_hours(LIMIT_WALL_S)} limit: give --long-run to run it anyway, or less work")
    return wall
