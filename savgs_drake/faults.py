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
"""

import dataclasses as dc
import math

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
        return f"{self.kind}:{self.target}:{self.time_s:g}"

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
        if not (math.isfinite(self.time_s) and self.time_s >= 0.0):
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
    return Fault(parts[0], parts[1], time_s).validate()
