"""What a car's builder hands a scheme: the :class:`Rig`.

A scheme's ``add(rig, design)`` (:mod:`savgs_drake.diagrams.schemes`) adds its controllers to
``rig.builder``, reads the car's measurements through ``rig.measurement(name)`` (the same port a
sensor fault intercepts), logs what it wants kept with ``rig.log``, keeps named parts for its
caller in ``rig.parts``, and returns its link-angle references (an output port of one row per
corner of ``rig.corners``, rad); a scheme whose links are held (not ``actuated``) connects
``rig.drive_link_rates`` instead and returns None. Everything else (plant, road, drives, fault
supervision, the common logs) is the builder's.
"""

import dataclasses as dc
import math
import typing
from collections.abc import Callable

from pydrake.systems.framework import System
from pydrake.systems.primitives import PassThrough

from savgs_drake import validate as check
from savgs_drake.analysis.monitor import LogBook


@dc.dataclass
class Rig:
    car_kind: str
    """``"quarter"`` or ``"full"``."""
    builder: object
    car: object
    """The car's plant (a Drake Diagram; the quarter car's includes its drive)."""
    corners: tuple
    """The corners, in the order of every link vector (quarter car: one)."""
    corner_params: dict
    """Corner name -> :class:`savgs_drake.params.Corner` of the simulated car."""
    trim: object
    """The car's :class:`savgs_drake.analysis.trim.Trim` (``trim.outputs[...]``: the trim's
    measurements)."""
    time_step_s: float
    reference_range_rad: tuple
    """(low, high) of the link-angle references the inner loop accepts (rad)."""
    link_speed_limit_rad_per_s: float
    """The inner loop's link-speed limit (its ``limits.link_speed_rad_per_s``)."""
    loggers: LogBook
    """Where the diagram's logs are gathered (:meth:`log`)."""
    parts: dict
    """Named Systems a scheme keeps for its caller (e.g. FE-SAVGS's ``z_lin_reference``)."""
    measure: Callable
    """name -> the output port the controllers read."""
    link_rate_inputs: Callable | None = None
    """Not actuated: port -> connect it to the link-rate inputs (one row per corner)."""
    trim_angle_deg: float = 90.0

    @property
    def trim_angle_rad(self) -> float:
        return math.radians(self.trim_angle_deg)

    @property
    def n(self) -> int:
        return len(self.corners)

    def measurement(self, name: str):
        """The car output port ``name`` as the controllers read it."""
        return self.measure(name)

    def axle(self, corner: str) -> str:
        return corner.split("_")[0]

    def add(self, name: str, system):
        """``builder.AddNamedSystem(name, system)``."""
        return self.builder.AddNamedSystem(name, system)

    def connect(self, output_port, input_port):
        self.builder.Connect(output_port, input_port)

    def log(self, name: str, port, rows=None):
        """Log ``port`` every step under ``name`` (or as the row signals ``rows``)."""
        self.loggers.add(name, port, rows)

    def per_corner(self, stem: str) -> list:
        """``[f"{corner}_{stem}" ...]`` (the quarter car's signals carry no corner prefix)."""
        return [stem] if self.car_kind == "quarter" else [f"{c}_{stem}" for c in self.corners]

    def drive_link_rates(self, port):
        """Connect ``port`` (one link rate per corner, rad/s) to the car's link-rate inputs."""
        if self.link_rate_inputs is None:
            raise ValueError("this rig's links are driven by actuators: return the link-angle "
                             "references instead")
        self.link_rate_inputs(port)


class Prepared(typing.NamedTuple):
    """Everything a car's builder takes besides the config: the loaded parameters
    (:class:`savgs_drake.diagrams.full_car.FullCarParams` or
    :class:`savgs_drake.diagrams.quarter_car.QuarterCarParams`), the trim and the scheme's design,
    with the design's cache key and where it came from (``"given"`` when the caller brought it).
    ``prepared._replace(design=mine)`` runs a scheme with another design."""

    params: object
    trim: object
    design: object = None
    design_key: str = ""
    design_source: str = "given"


LOOP_INPUT = "drive_link_angle_reference_rad"
"""With the loop broken (``open_loop=True`` in a car's builder): the drives' link-angle references,
an input of the diagram (rad, one row per corner)."""
LOOP_OUTPUT = "scheme_link_angle_reference_rad"
"""With the loop broken: the scheme's link-angle references, an output of the diagram (rad)."""


def connect_references(builder, references, drive_input, *, open_loop: bool = False):
    """The scheme's link-angle references (output port) into the drives' reference input; with
    ``open_loop`` the two are exported instead (as :data:`LOOP_OUTPUT` and :data:`LOOP_INPUT`), so
    the diagram is the loop broken at the plant input (loop gains and margins,
    :func:`savgs_drake.studies.closed_loop.open_loop`)."""
    if open_loop:
        builder.ExportInput(drive_input, LOOP_INPUT)
        builder.ExportOutput(references, LOOP_OUTPUT)
    else:
        builder.Connect(references, drive_input)


def check_road_system(name: str, system, *, exported: bool = False):
    """``system`` if it is None or a Drake System (or, ``exported``, a str: the builder checks
    it is ``"exported"``), else ParameterTypeError naming ``name``."""
    if system is None or isinstance(system, System) or (exported and isinstance(system, str)):
        return system
    allowed = "a Drake System, None or 'exported'" if exported else "a Drake System or None"
    raise check.ParameterTypeError(f"{name} = {check._shown(system)} is not {allowed}")


def export_inputs(builder, names, size: int) -> list:
    """Each of ``names`` as an input port of the diagram being built (``size`` rows, through a
    ``PassThrough``); returns the output ports the car is connected to."""
    ports = []
    for name in names:
        through = builder.AddNamedSystem(f"{name}_input", PassThrough(size))
        builder.ExportInput(through.get_input_port(), name)
        ports.append(through.get_output_port())
    return ports


def road_output_ports(system, size: int) -> list:
    """A road System's height and height-rate output ports: those named ``road_height_m`` and
    ``road_height_rate_m_per_s``, else its first two outputs (a ``pydrake`` ``Sine``'s value and
    first derivative); each must have ``size`` rows (one per wheel)."""
    check.instance("system", system, System, "a Drake System")
    check.integer("size", size, 1)
    names = [system.get_output_port(k).get_name() for k in range(system.num_output_ports())]
    if {"road_height_m", "road_height_rate_m_per_s"} <= set(names):
        ports = [system.GetOutputPort("road_height_m"), system.GetOutputPort("road_height_rate_m_per_s")]
    elif system.num_output_ports() >= 2:
        ports = [system.get_output_port(0), system.get_output_port(1)]
    else:
        raise ValueError(f"road System {system.get_name()!r} has outputs {names}: it needs "
                         "road_height_m and road_height_rate_m_per_s (or a height and a rate first)")
    for p in ports:
        if p.size() != size:
            raise ValueError(f"road System {system.get_name()!r} output {p.get_name()!r} has "
                             f"{p.size()} rows; the car has {size} wheel(s)")
    return ports
