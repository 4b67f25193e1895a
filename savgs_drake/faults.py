"""Fault specifications for the full car (issue 12): ``KIND:TARGET:TIME``.

* ``link-jam:CORNER:T``: that corner's actuator gearbox seizes at time T (s); the link stays at
  its angle.
* ``power-loss:CORNER:T``: that corner's actuator loses its DC bus at T: no current, its holding
  brake engages.
* ``sensor-loss:SIGNAL:T``: the measurement SIGNAL (named as the car's port or port entry, e.g.
  ``heave_acceleration_m_per_s2``, ``rear_left_suspension_deflection_m``) reads NaN from T.

The physics of each is in :mod:`savgs_drake.systems.link_drives` and
:mod:`savgs_drake.systems.sensor_loss`; detection and fall-back in
:mod:`savgs_drake.systems.fault_supervisor`.

Time: the plant is sampled (period ``time_step_s``, Drake's grid ``k * time_step_s``), so a fault
acts at the first sample at or after its time (:func:`first_sample`), and the simulation stops
only on that grid (issue 25): a fault between two samples, or on a decimal time that is not a
binary multiple of the step, is the fault at the next sample, and adds no sample to the logs.
"""

import dataclasses as dc
import math
import numbers

from savgs_drake.params import ParameterError
from savgs_drake.systems.full_car_plant import CORNERS

FAULT_KINDS = ("link-jam", "power-loss", "sensor-loss")


@dc.dataclass(frozen=True)
class Fault:
    kind: str
    target: str
    """A corner (``link-jam``, ``power-loss``) or a measurement (``sensor-loss``)."""
    time_s: float

    def __str__(self):
        time = (f"{self.time_s:g}" if isinstance(self.time_s, numbers.Real)
                else repr(self.time_s))  # a time that is not a number, to be refused
        return f"{self.kind}:{self.target}:{time}"

    def validate(self, signals=None):
        """ParameterError unless the kind is known, the target is a corner (link faults) or one of
        ``signals`` (sensor loss; every name when None), and the time is finite and >= 0."""
        if self.kind not in FAULT_KINDS:
            raise ParameterError(f"fault = {str(self)!r}: kind {self.kind!r} is not one of "
                                 f"{list(FAULT_KINDS)}")
        if self.kind != "sensor-loss" and self.target not in CORNERS:
            raise ParameterError(f"fault = {str(self)!r}: corner {self.target!r} is not one of "
                                 f"{list(CORNERS)}")
        if self.kind == "sensor-loss" and signals is not None and self.target not in signals:
            raise ParameterError(f"fault = {str(self)!r}: signal {self.target!r} is not one this "
                                 f"scheme measures: {list(signals)}")
        if not (isinstance(self.time_s, numbers.Real) and not isinstance(self.time_s, bool)
                and math.isfinite(self.time_s) and self.time_s >= 0.0):
            raise ParameterError(f"fault = {str(self)!r}: time {self.time_s!r} must be a finite "
                                 "number of seconds >= 0")
        return self


def parse_fault(text: str) -> Fault:
    """``KIND:TARGET:TIME`` as a :class:`Fault` (ParameterError naming the text otherwise)."""
    parts = str(text).split(":")
    if len(parts) != 3:
        raise ParameterError(f"fault = {text!r} is not KIND:TARGET:TIME (KIND one of "
                             f"{list(FAULT_KINDS)}, e.g. link-jam:rear_left:1.0)")
    try:
        time_s = float(parts[2])
    except ValueError:
        raise ParameterError(f"fault = {text!r}: time {parts[2]!r} is not a number of seconds") from None
    return Fault(parts[0], parts[1], time_s + 0.0).validate()  # + 0.0: -0 is 0


LINK_LOCKS = ("link-jam", "power-loss")
"""The kinds that lock the link in the plant (a seized gearbox; the holding brake of a lost bus)."""


def first_sample(time_s: float, time_step_s: float) -> int:
    """The index ``k`` of the plant's first sample at or after ``time_s``: the least ``k`` with
    ``k * time_step_s >= time_s``, in floating point as Drake's periodic events compute their
    times, so a stop at ``k * time_step_s`` is a stop on the grid (0.009 s is sample 9 although
    ``9 * 1e-3 > 0.009``)."""
    k = max(0, math.ceil(time_s / time_step_s))
    while k > 0 and (k - 1) * time_step_s >= time_s:
        k -= 1
    while k * time_step_s < time_s:
        k += 1
    return k


def link_lock_samples(faults, time_step_s: float) -> list:
    """``(k, corners)`` in sample order: the corners whose link is locked at sample ``k`` (its
    link-jam or power-loss faults' :func:`first_sample`); a corner faulted twice is locked once, at
    its first."""
    first = {}
    for f in faults:
        if f.kind in LINK_LOCKS:
            k = first_sample(f.time_s, time_step_s)
            first[f.target] = min(k, first.get(f.target, k))
    samples = sorted(set(first.values()))
    return [(k, sorted(c for c, kc in first.items() if kc == k)) for k in samples]


def check_fault_times(faults, time_step_s: float, end_s: float):
    """ParameterError unless every fault acts on the run: its first sample is before the end
    ``end_s`` (the plant's last update before the end is the last that can feel it; a fault in the
    last step, or at or after the end, would be reported and change nothing)."""
    for f in faults:
        k = first_sample(f.time_s, time_step_s)
        if k * time_step_s >= end_s:
            last = first_sample(end_s, time_step_s) - 1
            when = (f"{f.time_s:g} s" if k * time_step_s == f.time_s else
                    f"{f.time_s:g} s (it acts at the plant's next sample, {k * time_step_s:g} s)")
            raise ParameterError(
                f"fault = {str(f)!r}: time {when} is not before the end of the run ({end_s:g} s); "
                f"a fault must be at a time from 0 to {last * time_step_s:g} s "
                f"(samples every {time_step_s:g} s)")
