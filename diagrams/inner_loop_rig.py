"""Inner-loop test rig: one actuated corner, loaded at its trim, following a link-angle reference.

.. pydrake_system::

    name: InnerLoopRig
    input_ports: (none; the reference is a TrajectorySource, the road flat)
    output_ports:
    - (every output of the actuated corner)

The corner carries its static load through the strut (the "loaded corner" of the thesis's actuator
tests); the road is flat and still so that the link works against the suspension alone.
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial
from savgs_drake.systems.actuated_corner import (
    PLANT_INPUTS,
    ActuatedCornerHandles,
    make_actuated_corner,
)
from savgs_drake.systems.corner_plant import check_plant_options

from savgs_drake import validate as check
from savgs_drake.analysis.monitor import add_actuator_logging
from savgs_drake.params import Actuator, Corner, InnerLoop


@dc.dataclass
class RigHandles:
    actuated: ActuatedCornerHandles
    corner_system: object
    loggers: dict


def make_inner_loop_rig(params: Corner, actuator: Actuator, inner: InnerLoop,
                        reference_time_s: np.ndarray, reference_rad: np.ndarray, *,
                        damper_model: str = "nonlinear", time_step_s: float = 1e-3):
    """Build the rig for a sampled reference (linear interpolation between samples).
    Returns ``(diagram, handles)``; every actuator signal is logged at every step."""
    check.instance("params", params, Corner)
    check.instance("actuator", actuator, Actuator)
    check.instance("inner", inner, InnerLoop)
    check_plant_options(link_drive="torque", damper_model=damper_model, time_step_s=time_step_s)
    check.finite_array("reference_time_s", reference_time_s, min_length=2)
    check.finite_array("reference_rad", reference_rad)
    t = np.asarray(reference_time_s, float)
    if t.ndim != 1 or np.size(reference_rad) != len(t):
        raise check.ParameterError(f"reference_rad has {np.size(reference_rad)} samples and "
                                   f"reference_time_s {t.size}: give one angle per time")
    if not np.all(np.diff(t) > 0):
        raise check.ParameterError("reference_time_s must be strictly increasing")
    builder = DiagramBuilder()
    corner, handles = make_actuated_corner(params, actuator, inner, damper_model=damper_model,
                                           time_step_s=time_step_s)
    builder.AddSystem(corner)
    ref = PiecewisePolynomial.FirstOrderHold(np.asarray(reference_time_s, float),
                                             np.asarray(reference_rad, float).reshape(1, -1))
    source = builder.AddNamedSystem("link_angle_reference", TrajectorySource(ref))
    builder.Connect(source.get_output_port(), corner.GetInputPort("link_angle_reference_rad"))
    for name in PLANT_INPUTS:
        zero = builder.AddNamedSystem(f"{name}_source", ConstantVectorSource([0.0]))
        builder.Connect(zero.get_output_port(), corner.GetInputPort(name))
    loggers = add_actuator_logging(builder, corner)
    diagram = builder.Build()
    return diagram, RigHandles(handles, corner, loggers)
