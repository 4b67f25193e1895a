"""A SAVGS corner driven through its actuator and inner position loop, as one Diagram.

.. pydrake_system::

    name: ActuatedCorner
    input_ports:
    - link_angle_reference_rad
    - road_height_m
    - road_height_rate_m_per_s
    - external_force_N
    output_ports:
    - (every output of the corner plant)
    - link_torque_Nm
    - q_current_A
    - phase_current_A
    - voltage_V
    - electrical_power_W
    - mechanical_power_W
    - losses_W
    - current_command_A
    - torque_reference_Nm
    - angle_reference_clamped_rad

LinkPositionController -> PmsmActuator -> corner plant (torque drive); the plant's link speed and
angle feed back to the controller and the actuator. :func:`start_at_trim` puts a context at the
static equilibrium with the link at an angle.
"""

import dataclasses as dc

from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from savgs_drake.systems.corner_plant import CornerHandles, make_corner_plant
from savgs_drake.systems.link_position_controller import LinkPositionController
from savgs_drake.systems.pmsm_actuator import PmsmActuator

from savgs_drake.params import Actuator, Corner, InnerLoop

PLANT_INPUTS = ("road_height_m", "road_height_rate_m_per_s", "external_force_N")
ACTUATOR_OUTPUTS = ("link_torque_Nm", "q_current_A", "phase_current_A", "voltage_V", "electrical_power_W",
                    "mechanical_power_W", "losses_W")
CONTROLLER_OUTPUTS = ("current_command_A", "torque_reference_Nm", "angle_reference_clamped_rad")


@dc.dataclass
class ActuatedCornerHandles:
    corner: CornerHandles
    corner_diagram: Diagram
    controller: object
    actuator: object
    inner: InnerLoop
    actuator_params: Actuator


def make_actuated_corner(params: Corner, actuator: Actuator, inner: InnerLoop, *,
                         damper_model: str = "nonlinear", time_step_s: float = 1e-3):
    """Build the actuated corner. Returns ``(diagram, handles)``."""
    builder = DiagramBuilder()
    corner, corner_handles = make_corner_plant(params, link_drive="torque",
                                               damper_model=damper_model, time_step_s=time_step_s)
    builder.AddSystem(corner)
    ctrl = builder.AddNamedSystem("link_position_controller", LinkPositionController(
        inner, actuator, params.link.inertia_kg_m2, time_step_s))
    act = builder.AddNamedSystem("pmsm_actuator", PmsmActuator(actuator))
    builder.Connect(corner.GetOutputPort("link_angle_rad"), ctrl.GetInputPort("link_angle_rad"))
    builder.Connect(corner.GetOutputPort("link_speed_rad_per_s"),
                    ctrl.GetInputPort("link_speed_rad_per_s"))
    builder.Connect(ctrl.GetOutputPort("current_command_A"), act.GetInputPort("current_command_A"))
    builder.Connect(corner.GetOutputPort("link_speed_rad_per_s"),
                    act.GetInputPort("link_speed_rad_per_s"))
    builder.Connect(act.GetOutputPort("link_torque_Nm"), corner.GetInputPort("link_torque_Nm"))
    builder.ExportInput(ctrl.GetInputPort("link_angle_reference_rad"), "link_angle_reference_rad")
    for name in PLANT_INPUTS:
        builder.ExportInput(corner.GetInputPort(name), name)
    for i in range(corner.num_output_ports()):
        port = corner.get_output_port(i)
        builder.ExportOutput(port, port.get_name())
    for name in ACTUATOR_OUTPUTS:
        builder.ExportOutput(act.GetOutputPort(name), name)
    for name in CONTROLLER_OUTPUTS:
        builder.ExportOutput(ctrl.GetOutputPort(name), name)
    diagram = builder.Build()
    diagram.set_name(f"actuated_corner_{params.name}")
    return diagram, ActuatedCornerHandles(corner_handles, corner, ctrl, act, inner, actuator)


def start_at_trim(handles: ActuatedCornerHandles, context: Context, angle_deg: float):
    """Set ``context`` (any root context containing the actuated corner) to the static
    equilibrium at link angle ``angle_deg``: plant state from the corner's trim, controller
    integral preloaded with the holding torque. Returns the TrimResult.
    Inputs are not touched (the caller connects or fixes them; road flat and still at the trim)."""
    from savgs_drake.trim import trim

    params = handles.corner.params
    result = trim(params, angle_deg, link_drive="torque",
                  damper_model=handles.corner.damper_model)
    plant = handles.corner.plant
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), result.state)
    ctrl = handles.controller
    ctrl.set_holding_torque(ctrl.GetMyMutableContextFromRoot(context), result.link_torque_Nm)
    return result
