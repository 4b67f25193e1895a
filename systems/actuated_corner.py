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

LinkDrives (the inner position loop and PMSM actuator of one corner) -> corner plant (torque
drive); the plant's link speed and angle feed back. :func:`start_at_trim` puts a context at the
static equilibrium with the link at an angle.
"""

import dataclasses as dc

from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from savgs_drake.systems.corner_plant import CornerHandles, make_corner_plant
from savgs_drake.systems.link_drives import LinkDrives, split_drive_signals

from savgs_drake.params import Actuator, Corner, InnerLoop

PLANT_INPUTS = ("road_height_m", "road_height_rate_m_per_s", "external_force_N")
ACTUATOR_OUTPUTS = ("link_torque_Nm", "q_current_A", "phase_current_A", "voltage_V", "electrical_power_W",
                    "mechanical_power_W", "losses_W")
CONTROLLER_OUTPUTS = ("current_command_A", "torque_reference_Nm", "angle_reference_clamped_rad")


@dc.dataclass
class ActuatedCornerHandles:
    corner: CornerHandles
    corner_diagram: Diagram
    drive: object
    """The corner's :class:`LinkDrives` (inner loop + actuator, one corner)."""
    inner: InnerLoop
    actuator_params: Actuator


def make_actuated_corner(params: Corner, actuator: Actuator, inner: InnerLoop, *,
                         damper_model: str = "nonlinear", time_step_s: float = 1e-3):
    """Build the actuated corner. Returns ``(diagram, handles)``."""
    builder = DiagramBuilder()
    corner, corner_handles = make_corner_plant(params, link_drive="torque",
                                               damper_model=damper_model, time_step_s=time_step_s)
    builder.AddSystem(corner)
    drive = builder.AddNamedSystem("link_drive", LinkDrives(
        inner, actuator, [params.link.inertia_kg_m2], time_step_s))
    builder.Connect(corner.GetOutputPort("link_angle_rad"), drive.GetInputPort("link_angle_rad"))
    builder.Connect(corner.GetOutputPort("link_speed_rad_per_s"),
                    drive.GetInputPort("link_speed_rad_per_s"))
    signals = split_drive_signals(builder, drive)
    builder.Connect(signals["link_torque_Nm"], corner.GetInputPort("link_torque_Nm"))
    builder.ExportInput(drive.GetInputPort("link_angle_reference_rad"), "link_angle_reference_rad")
    for name in PLANT_INPUTS:
        builder.ExportInput(corner.GetInputPort(name), name)
    for i in range(corner.num_output_ports()):
        port = corner.get_output_port(i)
        builder.ExportOutput(port, port.get_name())
    for name in ACTUATOR_OUTPUTS + CONTROLLER_OUTPUTS:
        builder.ExportOutput(signals[name], name)
    diagram = builder.Build()
    diagram.set_name(f"actuated_corner_{params.name}")
    return diagram, ActuatedCornerHandles(corner_handles, corner, drive, inner, actuator)


def start_at_trim(handles: ActuatedCornerHandles, context: Context, trim):
    """Set ``context`` (any root context containing the actuated corner) to the static equilibrium
    ``trim`` (a :class:`savgs_drake.analysis.trim.Trim` of this corner, computed by the caller): plant state,
    and the inner loop's integral preloaded with the holding torque. Inputs are not touched (the
    caller connects or fixes them; road flat and still at the trim)."""
    params = handles.corner.params
    trim.check_matches(params.name, handles.corner.damper_model, trim.angle_deg)
    plant = handles.corner.plant
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), trim.state)
    drive = handles.drive
    drive.set_holding_torques(drive.GetMyMutableContextFromRoot(context),
                              [trim.link_torque_Nm[params.name]])
    return trim
