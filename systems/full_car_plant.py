"""The GT full car as a Drake Diagram: body on heave / pitch / roll and four SAVGS corners.

.. pydrake_system::

    name: SAVGS full car
    input_ports:
    - <corner>_road_height_m, <corner>_road_height_rate_m_per_s   (x4)
    - pitch_torque_Nm
    - roll_torque_Nm
    - longitudinal_acceleration_m_per_s2
    - lateral_acceleration_m_per_s2
    - <corner>_link_torque_Nm | <corner>_link_rate_rad_per_s       (x4)
    output_ports:
    - sprung_acceleration_m_per_s2, link_angle_rad, link_speed_rad_per_s, tyre_deflection_m,
      tyre_force_N, suspension_deflection_m, suspension_deflection_rate_m_per_s, strut_length_m,
      strut_rate_m_per_s, strut_force_N, damper_force_N   (one entry per corner, CORNERS order)
    - body_pose ([heave m, pitch rad, roll rad]), body_rate, body_acceleration
    - <corner>_sprung_acceleration_m_per_s2, <corner>_tyre_deflection_m, <corner>_tyre_force_N,
      <corner>_suspension_deflection_m, <corner>_link_angle_rad, <corner>_link_speed_rad_per_s,
      <corner>_strut_force_N, <corner>_strut_rate_m_per_s, <corner>_damper_force_N  (x4)
    - heave_m, pitch_rad, roll_rad (and _rate, _acceleration)
    - state
    - geometry_query (the SceneGraph's QueryObject: the bodies' visual geometry, for viewers)

Corners in the thesis's numbering (seed 3.1.3): 1 front_left, 2 front_right, 3 rear_left,
4 rear_right. Each corner is the calibrated corner SDF (``savgs_corner.sdf``) with its chassis link
as a light mount welded to the body; the right corners are the left ones turned by 180 deg about
the vertical (the mechanism is planar, so this is its mirror image). The body (``gt_body.sdf``,
Table 3.5) moves in heave, pitch and roll; tyres are vertical point contacts, so the body is not
floated in 6 DOF (a vertical-only tyre cannot hold it horizontally).

Load-transfer inputs: ``pitch_torque_Nm`` and ``roll_torque_Nm`` act on the pitch and roll joints
(the thesis's T_p, T_r, SAE signs converted: positive pitch = nose down, positive roll = left side
up, Drake's +y and +x). The acceleration inputs are D'Alembert loads: the inertial force -m_s a at
the centre of mass, whose horizontal reactions at the contact patches are carried by the
horizontal constraint of the body (no horizontal DOF), so what acts is its moment about the ground:
pitch torque -m_s h a_x and roll torque +m_s h a_y (h = CM height).

Corner sprung accelerations are the vertical acceleration of the body at each wheel centre's
(x, y), linearised in the body angles (z'' - x theta'' + y phi'').
"""

import copy
import dataclasses as dc
import math
from string import Template

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Demultiplexer,
    Gain,
    MatrixGain,
    Multiplexer,
)
from savgs_drake.systems.corner_plant import (
    DEFAULT_LOOP_CLOSURE,
    DEFAULT_TIME_STEP_S,
    FORCE_OUTPUTS,
    CornerGeometry,
    add_loop_closure,
    check_plant_options,
    corner_linkage,
    render_sdf,
    rigid_corner_plant,
    spring_free_length,
)
from savgs_drake.systems.suspension_forces import Mount, SuspensionForces, split_signals

from savgs_drake import validate as check
from savgs_drake.params import (
    GRAVITY_M_PER_S2,
    Corner,
    Vehicle,
    load_corner,
    load_vehicle,
    models_dir,
    varied_vehicle,
)

CORNERS = ("front_left", "front_right", "rear_left", "rear_right")
"""Seed 3.1.3 numbering: 1 FL, 2 FR, 3 RL, 4 RR."""
CORNER_JOINTS = ("lower_wishbone_pivot", "lower_ball_joint", "upper_wishbone_pivot",
                 "single_link_pivot")
BODY_JOINTS = ("heave", "pitch", "roll")


def corner_layout(vehicle: Vehicle):
    """(x, y) of each wheel centre relative to the centre of mass, m (x forward, y left)."""
    a = vehicle.wheelbase_m * (1.0 - vehicle.front_weight_fraction)  # CM to front axle
    b = vehicle.wheelbase_m * vehicle.front_weight_fraction          # CM to rear axle
    return {"front_left": (a, vehicle.track_front_m / 2), "front_right": (a, -vehicle.track_front_m / 2),
            "rear_left": (-b, vehicle.track_rear_m / 2), "rear_right": (-b, -vehicle.track_rear_m / 2)}


def full_car_corner_params(vehicle: Vehicle, front: Corner, rear: Corner):
    """Front / rear corner parameters with the full car's static loads (Table 3.5): sprung share
    m_s * (57 | 43 %) / 2 and the full car's unsprung masses."""
    for c in (front, rear):
        if c.payload_kg:
            raise ValueError(f"{c.name} corner payload_kg = {c.payload_kg!r}: the full car takes "
                             "its payload on the body (make_full_car_plant(payload_kg=...))")
    f, r = copy.deepcopy(front), copy.deepcopy(rear)
    f.sprung_mass_kg = vehicle.corner_sprung_mass_front_kg
    r.sprung_mass_kg = vehicle.corner_sprung_mass_rear_kg
    f.unsprung_mass_kg = vehicle.unsprung_mass_front_kg
    r.unsprung_mass_kg = vehicle.unsprung_mass_rear_kg
    return {"front": f.validate(), "rear": r.validate()}


@dc.dataclass
class FullCarHandles:
    vehicle: Vehicle
    corner_params: dict
    """Per axle ("front", "rear") parameters with the full car's loads."""
    plant: object
    layout: dict
    instances: dict
    geometry: dict
    forces: object
    """The :class:`SuspensionForces` system of the four corners (``CORNERS`` order)."""
    link_drive: str
    damper_model: str
    time_step_s: float
    loop_closure: str
    q_index: dict
    v_index: dict
    holding_torque_sources: dict = dc.field(default_factory=dict)

    def axle(self, corner):
        return corner.split("_")[0]


BODY_OVERHANG_M = 0.8
"""The body's length beyond each axle, ours (the GT's drawings give none): its visual block and the
footprint the lane change's cones are checked against."""


def render_body_sdf(vehicle: Vehicle, template: str = "gt_body.sdf") -> str:
    """The body SDF (``template``: the full car's heave / pitch / roll chain, or the vehicle's
    ``gt_vehicle_body.sdf``). Its visual block (viewers only) spans the wheelbase plus
    ``BODY_OVERHANG_M`` at each end and the wider track plus 0.1 m, 0.5 m tall, centred between the
    axles 0.1 m above the centre of mass."""
    template = Template((models_dir() / template).read_text())
    a = vehicle.wheelbase_m * (1.0 - vehicle.front_weight_fraction)  # CM to the front axle
    b = vehicle.wheelbase_m - a
    width = max(vehicle.track_front_m, vehicle.track_rear_m) + 0.1
    return template.substitute(
        mass=repr(vehicle.sprung_mass_kg), ixx=repr(vehicle.Ixx_kg_m2), iyy=repr(vehicle.Iyy_kg_m2),
        izz=repr(vehicle.Izz_kg_m2), cm_height=repr(vehicle.cm_height_m),
        shell_x=repr((a - b) / 2), shell_z=repr(0.1),
        shell_length=repr(vehicle.wheelbase_m + 2 * BODY_OVERHANG_M),
        shell_width=repr(width), shell_height=repr(0.5))


@dc.dataclass
class CarStart:
    """A car's plant as :func:`start_car` leaves it: the body parsed, nothing else yet."""

    vehicle: Vehicle
    params: dict
    """Per axle, the corners with the full car's loads (:func:`full_car_corner_params`)."""
    loaded: Vehicle
    """``vehicle`` with the payload."""
    layout: dict
    builder: object
    plant: object
    scene_graph: object
    parser: object
    body: object


def start_car(vehicle, front, rear, *, link_drive, damper_model, time_step_s, payload_kg,
              body_template: str = "gt_body.sdf",
              loop_closure: str = DEFAULT_LOOP_CLOSURE) -> CarStart:
    """The arguments checked (the plant options as the corner's, :func:`check_plant_options`)
    and a discrete SAP plant with the body of ``body_template`` parsed (the full car's and the
    vehicle's builders start alike)."""
    check_plant_options(link_drive=link_drive, damper_model=damper_model, time_step_s=time_step_s,
                        loop_closure=loop_closure)
    check.optional_instance("vehicle", vehicle, Vehicle, "a Vehicle (load_vehicle()) or None")
    check.optional_instance("front", front, Corner, "a Corner (load_corner('front')) or None")
    check.optional_instance("rear", rear, Corner, "a Corner (load_corner('rear')) or None")
    check.number("payload_kg", payload_kg)
    vehicle = (vehicle or load_vehicle()).validate()
    params = full_car_corner_params(vehicle, front or load_corner("front"), rear or load_corner("rear"))
    loaded = varied_vehicle(vehicle, payload_kg=payload_kg)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=time_step_s, discrete_contact_approximation="sap"), builder)
    plant.mutable_gravity_field().set_gravity_vector([0, 0, -GRAVITY_M_PER_S2])
    parser = Parser(plant)
    parser.AddModelsFromString(render_body_sdf(loaded, body_template), "sdf")
    return CarStart(vehicle, params, loaded, corner_layout(vehicle), builder, plant, scene_graph,
                    parser, plant.GetBodyByName("body"))


def add_corner(car: CarStart, name: str, p: Corner, *, link_drive: str, loop_closure: str,
               sdf_params: Corner | None = None, tyre_on_hub: bool = True):
    """Corner ``name`` (parameters ``p``; its SDF rendered from ``sdf_params``, ``p`` unless
    given; ``tyre_on_hub`` as :func:`render_sdf`) welded to the body with its chassis frame S on
    the ground below the wheel centre, y outward (turned 180 deg about the vertical on the
    right). Returns its model instance."""
    plant = car.plant
    (inst,) = car.parser.AddModelsFromString(render_sdf(
        sdf_params or p, link_drive=link_drive, mounted=True, model_name=name,
        loop_closure=loop_closure, tyre_on_hub=tyre_on_hub), "sdf")
    add_loop_closure(plant, inst, p, loop_closure)
    x, y = car.layout[name]
    R = RotationMatrix() if y > 0 else RotationMatrix.MakeZRotation(math.pi)
    plant.WeldFrames(car.body.body_frame(), plant.GetBodyByName("chassis", inst).body_frame(),
                     RigidTransform(R, [x, y, -car.vehicle.cm_height_m]))
    return inst


def add_suspension(car: CarStart, instances, geometry, damper_model, body_joints, corner_joints):
    """After ``Finalize``: ``(q_index, v_index, forces)``, the position and velocity index of
    each of ``body_joints`` and of each corner's ``corner_joints`` it has (as ``corner/joint``),
    and the four corners' :class:`SuspensionForces` on the plant's state."""
    plant, vehicle = car.plant, car.vehicle
    q_index = {j: plant.GetJointByName(j).position_start() for j in body_joints}
    v_index = {j: plant.GetJointByName(j).velocity_start() for j in body_joints}
    for name in CORNERS:
        for j in corner_joints:
            if not plant.HasJointNamed(j, instances[name]):
                continue  # the upper wishbone with the bushing loop closure, a rear steer
            joint = plant.GetJointByName(j, instances[name])
            q_index[f"{name}/{j}"] = joint.position_start()
            v_index[f"{name}/{j}"] = joint.velocity_start()
    free = {axle: spring_free_length(rigid_corner_plant(p), CornerGeometry.from_params(p), p)[0]
            for axle, p in car.params.items()}
    linkages = []
    for name in CORNERS:
        x, y = car.layout[name]
        mount = Mount(heave_q=q_index["heave"], heave_v=v_index["heave"],
                      pitch_q=q_index["pitch"], pitch_v=v_index["pitch"],
                      roll_q=q_index["roll"], roll_v=v_index["roll"],
                      p_BS=(x, y, -vehicle.cm_height_m), mirror=1.0 if y > 0 else -1.0,
                      body_height_m=vehicle.cm_height_m)
        axle = name.split("_")[0]
        linkages.append(corner_linkage(plant, instances[name], car.params[axle], geometry[name],
                                       free[axle], damper_model, mount))
    forces = car.builder.AddNamedSystem("suspension_forces", SuspensionForces(
        linkages, plant.num_positions(), plant.num_velocities()))
    car.builder.Connect(plant.get_state_output_port(), forces.GetInputPort("state"))
    return q_index, v_index, forces


def make_full_car_plant(vehicle: Vehicle = None, front: Corner = None, rear: Corner = None, *,
                        link_drive: str = "torque", damper_model: str = "linear",
                        time_step_s: float = DEFAULT_TIME_STEP_S,
                        loop_closure: str = DEFAULT_LOOP_CLOSURE, payload_kg: float = 0.0):
    """Build the full car. Returns ``(diagram, handles)``. Defaults: the GT of Table 3.5 with the
    calibrated front and rear corners; ``loop_closure`` as the corner's
    (:func:`savgs_drake.systems.corner_plant.render_sdf`). ``payload_kg``: extra mass at the sprung
    centre of mass that the springs were not set for (their free lengths stay ``vehicle``'s, so
    the car sits lower; the D'Alembert loads of manoeuvres carry it)."""
    car = start_car(vehicle, front, rear, link_drive=link_drive, damper_model=damper_model,
                    time_step_s=time_step_s, payload_kg=payload_kg, loop_closure=loop_closure)
    vehicle, params, loaded, layout = car.vehicle, car.params, car.loaded, car.layout
    builder, plant, scene_graph = car.builder, car.plant, car.scene_graph
    instances, geometry = {}, {}
    for name in CORNERS:
        p = params[name.split("_")[0]]
        instances[name] = add_corner(car, name, p, link_drive=link_drive, loop_closure=loop_closure)
        geometry[name] = CornerGeometry.from_params(p)
    plant.SetUseSampledOutputPorts(False)
    plant.Finalize()
    q_index, v_index, forces = add_suspension(car, instances, geometry, damper_model, BODY_JOINTS,
                                              CORNER_JOINTS)
    nq, nv = plant.num_positions(), plant.num_velocities()
    handles = FullCarHandles(vehicle, params, plant, layout, instances, geometry, forces,
                             link_drive, damper_model, time_step_s, loop_closure, q_index, v_index)
    _add_loads(builder, plant, loaded, v_index, nv, forces)
    _add_link_inputs(builder, plant, params, handles)
    _export_outputs(builder, plant, handles, nq, nv)
    builder.ExportOutput(scene_graph.get_query_output_port(), "geometry_query")
    diagram = builder.Build()
    diagram.set_name("savgs_full_car")
    return diagram, handles


def _add_loads(builder, plant, vehicle, v_index, nv, forces):
    """pitch/roll torques and D'Alembert acceleration loads -> generalised forces, added to the
    suspension forces'."""
    m_h = vehicle.sprung_mass_kg * vehicle.cm_height_m
    M = np.zeros((nv, 4))
    M[v_index["pitch"], 0] = 1.0
    M[v_index["roll"], 1] = 1.0
    M[v_index["pitch"], 2] = -m_h
    M[v_index["roll"], 3] = m_h
    loads = builder.AddNamedSystem("load_map", MatrixGain(M))
    total = builder.AddNamedSystem("generalized_forces", Adder(2, nv))
    builder.Connect(forces.GetOutputPort("generalized_force"), total.get_input_port(0))
    builder.Connect(loads.get_output_port(), total.get_input_port(1))
    builder.Connect(total.get_output_port(), plant.get_applied_generalized_force_input_port())
    mux = builder.AddNamedSystem("load_inputs", Multiplexer(4))
    builder.Connect(mux.get_output_port(), loads.get_input_port())
    for k, name in enumerate(("pitch_torque_Nm", "roll_torque_Nm",
                              "longitudinal_acceleration_m_per_s2", "lateral_acceleration_m_per_s2")):
        builder.ExportInput(mux.get_input_port(k), name)


def _add_link_inputs(builder, plant, params, handles):
    """Per-corner link torque (torque drive) or link rate (ideal velocity drive) into actuation."""
    actuator_order = [plant.get_joint_actuator(i).joint().model_instance()
                      for i in plant.GetJointActuatorIndices()]
    mux = builder.AddNamedSystem("link_actuation", Multiplexer(len(CORNERS)))
    by_instance = {handles.instances[c]: c for c in CORNERS}
    order = [by_instance[inst] for inst in actuator_order]
    builder.Connect(mux.get_output_port(), plant.get_actuation_input_port())
    for k, name in enumerate(order):
        if handles.link_drive == "torque":
            builder.ExportInput(mux.get_input_port(k), f"{name}_link_torque_Nm")
            continue
        b = params[name.split("_")[0]].link.velocity_servo_damping_Nms_per_rad
        gain = builder.AddNamedSystem(f"{name}_link_velocity_servo", Gain(b, 1))
        hold = builder.AddNamedSystem(f"{name}_link_holding_torque", ConstantVectorSource([0.0]))
        add = builder.AddNamedSystem(f"{name}_link_torque", Adder(2, 1))
        builder.Connect(gain.get_output_port(), add.get_input_port(0))
        builder.Connect(hold.get_output_port(), add.get_input_port(1))
        builder.Connect(add.get_output_port(), mux.get_input_port(k))
        builder.ExportInput(gain.get_input_port(), f"{name}_link_rate_rad_per_s")
        handles.holding_torque_sources[name] = hold


def _export_outputs(builder, plant, handles, nq, nv):
    def selector(rows, width):
        return MatrixGain(np.eye(width)[rows, :].reshape(len(rows), width))

    qi, vi = handles.q_index, handles.v_index
    nx = nq + nv
    forces = handles.forces
    n = len(CORNERS)
    signals = split_signals(builder, forces)
    for signal in FORCE_OUTPUTS:
        builder.ExportOutput(signals[signal], signal)
        demux = builder.AddNamedSystem(f"{signal}_by_corner", Demultiplexer(n, 1))
        builder.Connect(signals[signal], demux.get_input_port())
        for k, name in enumerate(CORNERS):
            builder.ExportOutput(demux.get_output_port(k), f"{name}_{signal}")
    for port in ("road_height_m", "road_height_rate_m_per_s"):
        mux = builder.AddNamedSystem(f"{port}_by_corner", Multiplexer(n))
        builder.Connect(mux.get_output_port(), forces.GetInputPort(port))
        for k, name in enumerate(CORNERS):
            builder.ExportInput(mux.get_input_port(k), f"{name}_{port}")
    acc = np.zeros((n, nv))
    for k, name in enumerate(CORNERS):
        x, y = handles.layout[name]
        acc[k, vi["heave"]], acc[k, vi["pitch"]], acc[k, vi["roll"]] = 1.0, -x, y
    a = builder.AddNamedSystem("sprung_acceleration", MatrixGain(acc))
    builder.Connect(plant.get_generalized_acceleration_output_port(), a.get_input_port())
    links = [qi[f"{c}/single_link_pivot"] for c in CORNERS]
    ang = builder.AddNamedSystem("link_angle", selector(links, nx))
    spd = builder.AddNamedSystem("link_speed", selector([nq + vi[f"{c}/single_link_pivot"]
                                                         for c in CORNERS], nx))
    for sys in (ang, spd):
        builder.Connect(plant.get_state_output_port(), sys.get_input_port())
    for port, signal in ((a.get_output_port(), "sprung_acceleration_m_per_s2"),
                         (ang.get_output_port(), "link_angle_rad"),
                         (spd.get_output_port(), "link_speed_rad_per_s")):
        builder.ExportOutput(port, signal)
        demux = builder.AddNamedSystem(f"{signal}_by_corner", Demultiplexer(n, 1))
        builder.Connect(port, demux.get_input_port())
        for k, name in enumerate(CORNERS):
            builder.ExportOutput(demux.get_output_port(k), f"{name}_{signal}")
    body = [qi[j] for j in BODY_JOINTS]
    for sys_name, rows, width, src, signal in (
            ("body_pose", body, nx, plant.get_state_output_port(), "body_pose"),
            ("body_rate", [nq + i for i in [vi[j] for j in BODY_JOINTS]], nx,
             plant.get_state_output_port(), "body_rate"),
            ("body_acceleration", [vi[j] for j in BODY_JOINTS], nv,
             plant.get_generalized_acceleration_output_port(), "body_acceleration")):
        sel = builder.AddNamedSystem(sys_name, selector(rows, width))
        builder.Connect(src, sel.get_input_port())
        builder.ExportOutput(sel.get_output_port(), signal)
    for j, unit in (("heave", "m"), ("pitch", "rad"), ("roll", "rad")):
        pos = builder.AddNamedSystem(f"{j}_position", selector([qi[j]], nx))
        rate = builder.AddNamedSystem(f"{j}_rate", selector([nq + vi[j]], nx))
        acc = builder.AddNamedSystem(f"{j}_acceleration_selector", selector([vi[j]], nv))
        builder.Connect(plant.get_state_output_port(), pos.get_input_port())
        builder.Connect(plant.get_state_output_port(), rate.get_input_port())
        builder.Connect(plant.get_generalized_acceleration_output_port(), acc.get_input_port())
        builder.ExportOutput(pos.get_output_port(), f"{j}_{unit}")
        builder.ExportOutput(rate.get_output_port(), f"{j}_rate_{unit}_per_s")
        builder.ExportOutput(acc.get_output_port(), f"{j}_acceleration_{unit}_per_s2")
    builder.ExportOutput(plant.get_state_output_port(), "state")
