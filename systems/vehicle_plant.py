"""The GT as a vehicle: the body free in 6 DOF on four SAVGS corners, steered and driven, on
Magic Formula tyres.

.. pydrake_system::

    name: SAVGS vehicle
    input_ports:
    - <corner>_road_height_m, <corner>_road_height_rate_m_per_s   (x4)
    - <corner>_link_torque_Nm | <corner>_link_rate_rad_per_s       (x4)
    - steering_wheel_angle_rad
    - drive_torque_Nm              (requested at the rear wheels, both together)
    - brake_torque_Nm              (requested, all four wheels)
    output_ports:
    - every output of the full car (:mod:`savgs_drake.systems.full_car_plant`) but its load
      inputs' (same names, same units: the ride schemes read the vehicle as they read the car)
    - <corner>_tyre_longitudinal_force_N, <corner>_tyre_lateral_force_N,
      <corner>_longitudinal_slip, <corner>_slip_angle_rad  (x4), and each as a 4-vector
    - vehicle_motion: [x m, y m, yaw rad, forward speed m/s, lateral speed m/s, yaw rate rad/s,
      longitudinal acceleration m/s^2, lateral acceleration m/s^2] (ground plane, in the heading
      frame; accelerations of the body's centre of mass), and ``vehicle_kinematics``, its first
      six (no feedthrough: what a driver reads)
    - steer_angle_rad (2: front left, front right, about the kingpins), wheel_speed_rad_per_s (4)

The full car (the ride model) carries every horizontal reaction in its body's constraint; here
the body (``gt_vehicle_body.sdf``: x, y, yaw, then the full car's heave, pitch, roll) is free,
and only the tyres hold it. Each corner is the full car's calibrated corner, welded to the body
in the same place, with two bodies added on its hub at the wheel centre H (all in the corner's
frame S, so left and right mirror):

* front corners: a **knuckle** on a steer joint whose axis is the kingpin's inclination (the
  hub's ball joints B -> D; ours: through H, so steering moves neither the wheel centre nor the
  vertical tyre force's point, zero scrub and zero caster: the corner is planar), and the wheel
  on it;
* every corner: the **wheel** (wheel and tyre, ``vehicle_dynamics.yaml``) on a spin joint about
  the axle, positive rolling forwards on both sides.

The wheel's mass and diametral inertia (m R^2 / 4, the hub's own formula) are taken out of the
hub's, so the corner's unsprung mass and its inertia in the corner plane are the full car's.
Vertical tyre, struts and sensors are the full car's :class:`SuspensionForces` (exact here too:
the body's x, y and yaw do no work against a vertical force); the horizontal tyre forces are
:class:`MagicFormulaTyres`' at the contact points; steering, drive, brakes and aerodynamics are
:class:`VehicleLoads`'. The road is flat under the horizontal forces (its heights act on the
vertical tyres, as on the full car). Discrete (SAP), as the full car.
"""

from __future__ import annotations

import copy
import dataclasses as dc
import math

import numpy as np
from pydrake.geometry import Box, Cylinder
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.tree import FixedOffsetFrame, RevoluteJoint, SpatialInertia, UnitInertia
from pydrake.systems.primitives import Adder, Demultiplexer, MatrixGain
from savgs_drake.systems.corner_plant import (
    DEFAULT_LOOP_CLOSURE,
    DEFAULT_TIME_STEP_S,
    TYRE_WIDTH_M,
    CornerGeometry,
)
from savgs_drake.systems.full_car_plant import (
    BODY_JOINTS,
    CORNER_JOINTS,
    CORNERS,
    FullCarHandles,
    _add_link_inputs,
    _export_outputs,
    add_corner,
    add_suspension,
    start_car,
)
from savgs_drake.systems.magic_formula_tyres import SIGNALS as TYRE_SIGNALS
from savgs_drake.systems.magic_formula_tyres import MagicFormulaTyres, TyreMount
from savgs_drake.systems.vehicle_loads import VehicleLayout, VehicleLoads
from savgs_drake.systems.vehicle_motion import VehicleMotion

from savgs_drake.params import (
    Corner,
    Vehicle,
    VehicleDynamics,
    load_vehicle_dynamics,
)

PLANAR_JOINTS = ("x", "y", "yaw")
KNUCKLE_MASS_KG = 1.0
"""The steered knuckle (ours, light: the upright's mass stays on the hub), taken out of the hub's
mass as the wheel's is."""


@dc.dataclass
class VehicleHandles(FullCarHandles):
    dynamics: VehicleDynamics = None
    tyres: object = None
    """The :class:`MagicFormulaTyres`."""
    loads: object = None
    """The :class:`VehicleLoads`."""
    steer_joints: tuple = ()
    spin_joints: tuple = ()
    motion: object = None
    """The :class:`VehicleMotion`."""


def _hub_params(p: Corner, removed_kg: float) -> Corner:
    """The corner with ``removed_kg`` of its unsprung mass moved off the hub (onto the wheel)."""
    q = copy.deepcopy(p)
    q.unsprung_mass_kg = p.unsprung_mass_kg - removed_kg
    return q


def _disc(mass, radius, spin=None):
    """A wheel-like body at its frame's origin, spin axis y: diametral m R^2 / 4 (and about the
    axle ``spin``, or the same)."""
    d = mass * radius**2 / 4
    return SpatialInertia(mass, np.zeros(3), UnitInertia(d / mass, (spin or d) / mass, d / mass))


def make_vehicle_plant(vehicle: Vehicle = None, front: Corner = None, rear: Corner = None,
                       dynamics: VehicleDynamics = None, *, link_drive: str = "torque",
                       damper_model: str = "linear", time_step_s: float = DEFAULT_TIME_STEP_S,
                       loop_closure: str = DEFAULT_LOOP_CLOSURE, payload_kg: float = 0.0,
                       friction: float = 1.0):
    """Build the vehicle. Returns ``(diagram, handles)`` (:class:`VehicleHandles`). Defaults as
    :func:`make_full_car_plant`'s, and ``vehicle_dynamics.yaml``; ``friction`` scales the tyres'
    friction coefficients (the road's grip; 1 = the tyre as measured)."""
    dynamics = (dynamics or load_vehicle_dynamics()).validate()
    tyre = dynamics.tyre()
    car = start_car(vehicle, front, rear, link_drive=link_drive, damper_model=damper_model,
                    time_step_s=time_step_s, payload_kg=payload_kg,
                    body_template="gt_vehicle_body.sdf")
    vehicle, params, builder, plant = car.vehicle, car.params, car.builder, car.plant
    wheel = dynamics.wheel
    instances, geometry, steer, spin, carriers, wheels = {}, {}, [], [], {}, {}
    for name in CORNERS:
        axle = name.split("_")[0]
        p = params[axle]
        removed = wheel.mass_kg + (KNUCKLE_MASS_KG if axle == "front" else 0.0)
        inst = instances[name] = add_corner(car, name, p, link_drive=link_drive,
                                            loop_closure=loop_closure,
                                            sdf_params=_hub_params(p, removed), tyre_on_hub=False)
        g = geometry[name] = CornerGeometry.from_params(p)
        hub = plant.GetBodyByName("hub", inst)
        radius = p.tyre.radius_m
        carrier = hub
        at_H = RigidTransform(g.H)
        if axle == "front":
            knuckle = plant.AddRigidBody("knuckle", inst, _disc(KNUCKLE_MASS_KG, radius))
            kingpin = (g.D - g.B) / np.linalg.norm(g.D - g.B)
            joint = plant.AddJoint(RevoluteJoint(
                "steer", plant.AddFrame(FixedOffsetFrame("kingpin", hub.body_frame(), at_H)),
                knuckle.body_frame(), kingpin))
            steer.append(joint)
            carrier = knuckle
            parent = knuckle.body_frame()
        else:
            parent = plant.AddFrame(FixedOffsetFrame("axle", hub.body_frame(), at_H))
        w = plant.AddRigidBody("wheel", inst, _disc(wheel.mass_kg, radius, wheel.spin_inertia_kg_m2))
        _wheel_visuals(plant, w, radius)
        left = np.array([0.0, _side(car.layout, name), 0.0])  # the vehicle's left, in frame S
        spin.append(plant.AddJoint(RevoluteJoint("wheel_spin", parent, w.body_frame(), left)))
        carriers[name], wheels[name] = carrier, w
    plant.SetUseSampledOutputPorts(False)
    plant.Finalize()
    q_index, v_index, forces = add_suspension(car, instances, geometry, damper_model,
                                              PLANAR_JOINTS + BODY_JOINTS,
                                              CORNER_JOINTS + ("steer", "wheel_spin"))
    nq, nv = plant.num_positions(), plant.num_velocities()
    handles = VehicleHandles(vehicle, params, plant, car.layout, instances, geometry, forces,
                             link_drive, damper_model, time_step_s, loop_closure, q_index, v_index,
                             dynamics=dynamics, steer_joints=tuple(steer), spin_joints=tuple(spin))
    _add_tyres(builder, plant, handles, tyre, carriers, wheels, friction)
    _add_loads(builder, plant, handles, car.loaded)
    _add_link_inputs(builder, plant, params, handles)
    _export_outputs(builder, plant, handles, nq, nv)
    _export_vehicle_outputs(builder, plant, handles)
    builder.ExportOutput(car.scene_graph.get_query_output_port(), "geometry_query")
    diagram = builder.Build()
    diagram.set_name("savgs_vehicle")
    return diagram, handles


def _side(layout, name) -> float:
    """+1 for a left corner, -1 for a right one."""
    return 1.0 if layout[name][1] > 0 else -1.0


def _add_tyres(builder, plant, handles, tyre, carriers, wheels, friction):
    mounts = []
    for name in CORNERS:
        p = handles.corner_params[name.split("_")[0]]
        mounts.append(TyreMount(
            wheel_body=int(wheels[name].index()), carrier_body=int(carriers[name].index()),
            side=_side(handles.layout, name), radius_m=p.tyre.radius_m,
            spin_inertia_kg_m2=handles.dynamics.wheel.spin_inertia_kg_m2,
            rolling_radius_loss=handles.dynamics.wheel.rolling_radius_loss))
    tyres = builder.AddNamedSystem("tyres", MagicFormulaTyres(tyre, mounts, handles.time_step_s,
                                                              friction))
    builder.Connect(plant.get_body_poses_output_port(), tyres.GetInputPort("body_poses"))
    builder.Connect(plant.get_body_spatial_velocities_output_port(),
                    tyres.GetInputPort("body_spatial_velocities"))
    for port in ("tyre_force_N", "tyre_deflection_m"):
        builder.Connect(handles.forces.GetOutputPort(port), tyres.GetInputPort(port))
    builder.Connect(tyres.GetOutputPort("spatial_forces"), plant.get_applied_spatial_force_input_port())
    handles.tyres = tyres


def _wheel_visuals(plant, wheel, radius):
    """The tyre on the wheel body (so it steers and spins in a viewer) and a light bar across it
    (so the spin shows); viewers only."""
    turn = RigidTransform(RollPitchYaw(math.pi / 2, 0.0, 0.0), np.zeros(3))
    plant.RegisterVisualGeometry(wheel, turn, Cylinder(radius, TYRE_WIDTH_M), "tyre",
                                 np.array([0.08, 0.08, 0.08, 1.0]))
    plant.RegisterVisualGeometry(wheel, RigidTransform(), Box(1.5 * radius, TYRE_WIDTH_M * 1.02, 0.05),
                                 "spin_mark", np.array([0.8, 0.8, 0.85, 1.0]))


def _add_loads(builder, plant, handles, vehicle):
    qi, vi = handles.q_index, handles.v_index
    a = vehicle.wheelbase_m * (1.0 - vehicle.front_weight_fraction)
    layout = VehicleLayout(
        nq=plant.num_positions(), nv=plant.num_velocities(), x_v=vi["x"], y_v=vi["y"],
        yaw_q=qi["yaw"], heave_v=vi["heave"], pitch_v=vi["pitch"],
        steer_q=tuple(qi[f"{c}/steer"] for c in CORNERS[:2]),
        steer_v=tuple(vi[f"{c}/steer"] for c in CORNERS[:2]),
        spin_v=tuple(vi[f"{c}/wheel_spin"] for c in CORNERS), wheelbase_m=vehicle.wheelbase_m,
        track_front_m=vehicle.track_front_m, cm_to_front_m=a, cm_to_rear_m=vehicle.wheelbase_m - a,
        cm_height_m=vehicle.cm_height_m,
        rolling_radius_m=tuple(handles.corner_params[c.split("_")[0]].tyre.radius_m for c in CORNERS))
    loads = builder.AddNamedSystem("vehicle_loads", VehicleLoads(handles.dynamics, layout))
    builder.Connect(plant.get_state_output_port(), loads.GetInputPort("state"))
    for name in ("steering_wheel_angle_rad", "drive_torque_Nm", "brake_torque_Nm"):
        builder.ExportInput(loads.GetInputPort(name), name)
    builder.Connect(loads.GetOutputPort("wheel_torque_Nm"), handles.tyres.GetInputPort("wheel_torque_Nm"))
    total = builder.AddNamedSystem("generalized_forces", Adder(2, layout.nv))
    builder.Connect(handles.forces.GetOutputPort("generalized_force"), total.get_input_port(0))
    builder.Connect(loads.GetOutputPort("generalized_force"), total.get_input_port(1))
    builder.Connect(total.get_output_port(), plant.get_applied_generalized_force_input_port())
    builder.ExportOutput(loads.GetOutputPort("road_wheel_angle_reference_rad"),
                         "road_wheel_angle_reference_rad")
    handles.loads = loads


def _export_vehicle_outputs(builder, plant, handles):
    """The tyres' signals (per corner and as vectors), the steer angles, wheel speeds and the
    ``vehicle_motion`` (see the module's docstring)."""
    n = len(CORNERS)
    tyres = handles.tyres
    split = builder.AddNamedSystem("tyre_signals", Demultiplexer([n] * len(TYRE_SIGNALS)))
    builder.Connect(tyres.GetOutputPort("tyre_signals"), split.get_input_port())
    for k, signal in enumerate(TYRE_SIGNALS):
        builder.ExportOutput(split.get_output_port(k), signal)
        demux = builder.AddNamedSystem(f"{signal}_by_corner", Demultiplexer(n, 1))
        builder.Connect(split.get_output_port(k), demux.get_input_port())
        for j, name in enumerate(CORNERS):
            builder.ExportOutput(demux.get_output_port(j), f"{name}_{signal}")
    nq, nv = plant.num_positions(), plant.num_velocities()
    qi, vi = handles.q_index, handles.v_index
    for port, rows in (("steer_angle_rad", [qi[f"{c}/steer"] for c in CORNERS[:2]]),
                       ("wheel_speed_rad_per_s", [nq + vi[f"{c}/wheel_spin"] for c in CORNERS])):
        sel = builder.AddNamedSystem(port, MatrixGain(np.eye(nq + nv)[rows, :]))
        builder.Connect(plant.get_state_output_port(), sel.get_input_port())
        builder.ExportOutput(sel.get_output_port(), port)
    motion = builder.AddNamedSystem("vehicle_motion", VehicleMotion(
        qi["x"], qi["y"], qi["yaw"], vi["x"], vi["y"], vi["yaw"], nq, nv))
    builder.Connect(plant.get_state_output_port(), motion.GetInputPort("state"))
    builder.Connect(plant.get_generalized_acceleration_output_port(),
                    motion.GetInputPort("generalized_acceleration"))
    for port in ("vehicle_motion", "vehicle_kinematics"):
        builder.ExportOutput(motion.GetOutputPort(port), port)
    handles.motion = motion
