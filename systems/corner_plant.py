"""One SAVGS corner as a Drake Diagram: MultibodyPlant from SDF, strut, tyre and sensors.

.. pydrake_system::

    name: SAVGS corner
    input_ports:
    - road_height_m
    - road_height_rate_m_per_s
    - external_force_N
    - link_torque_Nm  (link_drive="torque") | link_rate_rad_per_s  (link_drive="velocity")
    output_ports:
    - sprung_acceleration_m_per_s2
    - sprung_height_m
    - suspension_deflection_m
    - suspension_deflection_rate_m_per_s
    - tyre_deflection_m
    - tyre_force_N
    - link_angle_rad
    - link_speed_rad_per_s
    - strut_length_m
    - strut_rate_m_per_s
    - strut_force_N
    - damper_force_N
    - state
    - geometry_query (the SceneGraph's QueryObject: the visual geometry, for viewers)

The topology is the SDF template ``models/savgs_corner.sdf`` (sprung mass on a vertical slider,
lower and upper wishbones, hub closing the loop with a ball constraint at D, single link at G); the
numbers come from the corner YAML. Loop constraints need a discrete plant with the SAP solver.

``link_angle_rad`` is Delta theta_SL (0 with the link pointing from G towards E, where the strut is
shortest). ``external_force_N`` acts upward on the sprung mass. In ``velocity`` drive the link
joint carries a large implicit damping b and the actuation is b * link_rate + holding torque: an
ideal velocity source (seed 4.2 (a)); the holding torque lives in the ``link_holding_torque``
ConstantVectorSource and is set by :func:`savgs_drake.analysis.trim.trim`.
"""

from __future__ import annotations

import dataclasses as dc
import math
from string import Template

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    DiscreteContactApproximation,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import JacobianWrtVariable, LinearSpringDamper
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, AffineSystem, ConstantVectorSource, Gain, MatrixGain
from savgs_drake.systems.suspension_forces import (
    DAMPER_MODELS,
    CornerLinkage,
    Mount,
    SuspensionForces,
    split_signals,
)

from savgs_drake import validate as check
from savgs_drake.params import GRAVITY_M_PER_S2, Corner, models_dir

LINK_DRIVES = ("torque", "velocity")
DEFAULT_TIME_STEP_S = 1e-3
MAX_TIME_STEP_S = 5e-3
"""The longest plant step allowed (the corner's and the cars' discrete SAP plants)."""
FORCE_OUTPUTS = ("suspension_deflection_m", "suspension_deflection_rate_m_per_s",
                 "tyre_deflection_m", "tyre_force_N", "strut_length_m", "strut_rate_m_per_s",
                 "strut_force_N", "damper_force_N")
"""Outputs of :class:`SuspensionForces` that the corner and the car export (one per corner)."""
JOINTS = ("heave", "lower_wishbone_pivot", "lower_ball_joint", "upper_wishbone_pivot",
          "single_link_pivot")


def _yz(p):
    """A planar [y, z] hardpoint as a 3-vector in frame S (x = 0)."""
    return np.array([0.0, float(p[0]), float(p[1])])


@dc.dataclass(frozen=True)
class CornerGeometry:
    """Hardpoints in frame S (3-vectors) and the points derived from them.

    ``F0`` is the link tip with the joint at zero (link pointing from G towards E); ``I`` the tyre
    contact point below H.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    E: np.ndarray
    G: np.ndarray
    H: np.ndarray
    F0: np.ndarray
    I: np.ndarray

    @staticmethod
    def from_params(params: Corner) -> CornerGeometry:
        hp = params.hardpoints_m
        pts = {name: _yz(getattr(hp, name)) for name in ("A", "B", "C", "D", "E", "G", "H")}
        u0 = pts["E"] - pts["G"]
        u0 /= np.linalg.norm(u0)
        F0 = pts["G"] + params.link.length_m * u0
        I = pts["H"] - np.array([0.0, 0.0, params.tyre.radius_m])
        return CornerGeometry(F0=F0, I=I, **pts)

    def link_tip(self, angle_rad: float) -> np.ndarray:
        """F in frame S for link angle Delta theta_SL = ``angle_rad`` (rotation about +x at G)."""
        c, s = math.cos(angle_rad), math.sin(angle_rad)
        d = self.F0 - self.G
        return self.G + np.array([0.0, c * d[1] - s * d[2], s * d[1] + c * d[2]])


HEAVE_JOINT = """<joint name="heave" type="prismatic">
      <parent>world</parent>
      <child>chassis</child>
      <axis><xyz>0 0 1</xyz><limit><effort>0</effort></limit></axis>
    </joint>"""
LOOP_CLOSURES = ("ball", "distance", "bushing")
DEFAULT_LOOP_CLOSURE = "ball"
LOOP_BUSHING_STIFFNESS_N_PER_M = 1e7
"""Axial stiffness of the C-D bushing (numerical model, not vehicle data): 0.3-0.5 mm under the
static upper-arm force, its hub mode far above the suspension's (k 2e7 diverges at a 2 ms step)."""
LOOP_BUSHING_DAMPING_NS_PER_M = 1e4
MOUNT_MASS_KG = 0.1
"""Mass of the corner's chassis link when it is a mount welded to the full car's body."""


VISUAL_COLOURS = {"chassis": "0.55 0.6 0.7 0.35", "wishbone": "0.3 0.3 0.32 1", "hub": "0.6 0.6 0.6 1",
                  "tyre": "0.08 0.08 0.08 1", "link": "0.85 0.2 0.1 1", "damper": "0.95 0.75 0.1 1",
                  "rod": "0.8 0.8 0.85 1"}
"""Diffuse RGBA of the corner's visual geometry (for viewers; no physics)."""
TYRE_WIDTH_M = 0.22


def _visual(name: str, shape: str, y: float, z: float, roll: float, colour: str) -> str:
    return (f'<visual name="{name}"><pose>0 {y!r} {z!r} {roll!r} 0 0</pose><geometry>{shape}</geometry>'
            f'<material><diffuse>{VISUAL_COLOURS[colour]}</diffuse></material></visual>')


def _rod(name: str, p, q, radius: float, colour: str) -> str:
    """A cylinder from ``p`` to ``q`` (frame S points, the y-z plane)."""
    d = np.asarray(q, float) - np.asarray(p, float)
    length = float(np.linalg.norm(d))
    roll = math.atan2(-d[1], d[2])  # the cylinder's z axis onto d, a rotation about x
    mid = (np.asarray(p, float) + np.asarray(q, float)) / 2
    shape = f"<cylinder><radius>{radius!r}</radius><length>{length!r}</length></cylinder>"
    return _visual(name, shape, float(mid[1]), float(mid[2]), roll, colour)


def corner_visuals(params: Corner, g: CornerGeometry, *, mounted: bool,
                   tyre_on_hub: bool = True) -> dict:
    """The SDF ``<visual>`` elements of each body, sized from the hardpoints (viewers only): the
    quarter car's chassis block, the wishbones, the upright and the tyre on the hub (unless
    ``tyre_on_hub`` is False: the vehicle's tyre turns on its own wheel body), the link and the
    strut as a damper body on the lower wishbone and a rod on the link (both aimed along the
    strut at the trim angle, so they telescope)."""
    trim = math.radians(params.link.trim_angle_deg)
    f_trim = g.link_tip(trim)
    # The strut's direction at the trim, seen from the link's frame (rotated back by the trim).
    d = g.E - f_trim
    c, s_ = math.cos(-trim), math.sin(-trim)
    d_link = np.array([0.0, c * d[1] - s_ * d[2], s_ * d[1] + c * d[2]])
    half = 0.5 * float(np.linalg.norm(d))
    r = params.tyre.radius_m
    tyre = f"<cylinder><radius>{r!r}</radius><length>{TYRE_WIDTH_M!r}</length></cylinder>"
    cm = params.sprung_cm_m
    block = "<box><size>0.45 0.35 0.12</size></box>"
    return {
        "chassis_visual": "" if mounted else _visual("body_block", block, float(cm[0]), float(cm[1]),
                                                     0.0, "chassis"),
        "lower_wishbone_visual": _rod("arm", g.A, g.B, 0.015, "wishbone")
                                 + _rod("damper_body", g.E, g.E + (f_trim - g.E) * 0.55, 0.03, "damper"),
        "upper_wishbone_visual": _rod("arm", g.C, g.D, 0.012, "wishbone"),
        "hub_visual": _rod("upright", g.B, g.D, 0.02, "hub")
                      + (_visual("tyre", tyre, float(g.H[1]), float(g.H[2]), math.pi / 2, "tyre")
                         if tyre_on_hub else ""),
        "link_visual": _rod("link", g.G, g.F0, 0.014, "link")
                       + _rod("strut_rod", g.F0, g.F0 + d_link / np.linalg.norm(d_link) * half * 1.1,
                              0.011, "rod"),
    }


def _lumped(masses):
    """Mass, CM (y, z) and planar-offset inertia terms of point masses and bodies in frame S:
    ``masses`` = [(m, (y, z), (ixx, iyy, izz) about its own CM)]. Returns (m, y, z, ixx, iyy, izz,
    iyz) about the combined CM."""
    m = sum(mi for mi, _, _ in masses)
    y = sum(mi * p[0] for mi, p, _ in masses) / m
    z = sum(mi * p[1] for mi, p, _ in masses) / m
    ixx = iyy = izz = iyz = 0.0
    for mi, p, (jx, jy, jz) in masses:
        dy, dz = p[0] - y, p[1] - z
        ixx += jx + mi * (dy * dy + dz * dz)
        iyy += jy + mi * dz * dz
        izz += jz + mi * dy * dy
        iyz -= mi * dy * dz
    return m, y, z, ixx, iyy, izz, iyz


def render_sdf(params: Corner, *, link_drive: str = "torque", mounted: bool = False,
               model_name: str | None = None, loop_closure: str = "ball",
               tyre_on_hub: bool = True) -> str:
    """The corner SDF text: the template filled with this corner's numbers. ``mounted``: no heave
    slider, the chassis link is a light mount for welding to a car body. ``loop_closure``:
    ``ball`` (upper wishbone body and a ball constraint at D) or ``bushing`` (no upper wishbone
    body: its mass lumped half at C on the chassis, half at D on the hub; the caller adds the C-D
    spring-damper, :func:`add_loop_closure`). ``tyre_on_hub``: as :func:`corner_visuals`."""
    check.instance("params", params, Corner)
    check.choice("link_drive", link_drive, LINK_DRIVES)
    if loop_closure not in LOOP_CLOSURES:
        raise ValueError(f"loop_closure = {loop_closure!r} is not one of {list(LOOP_CLOSURES)}")
    g = CornerGeometry.from_params(params)
    lw_len = np.linalg.norm(g.B - g.A)
    uw_len = np.linalg.norm(g.D - g.C)
    mw = params.wishbone_mass_kg
    damping = params.link.velocity_servo_damping_Nms_per_rad if link_drive == "velocity" else 0.0
    # Hub and wheel about the longitudinal axis: a disc of tyre radius about its diameter.
    hub_i = params.unsprung_mass_kg * params.tyre.radius_m**2 / 4
    hub = [(params.unsprung_mass_kg, g.H[1:], (hub_i,) * 3)]
    chassis = [(MOUNT_MASS_KG if mounted else params.sprung_mass_kg + params.payload_kg,
                tuple(params.sprung_cm_m),
                (10.0,) * 3)]
    if loop_closure != "ball":
        hub.append((mw / 2, g.D[1:], (0.0,) * 3))
        chassis.append((mw / 2, g.C[1:], (0.0,) * 3))
    hub_m, hub_y, hub_z, hub_ixx, hub_iyy, hub_izz, hub_iyz = _lumped(hub)
    ch_m, ch_y, ch_z, *_ = _lumped(chassis)
    values = dict(
        model_name=model_name or f"savgs_corner_{params.name}",
        chassis_joint="" if mounted else HEAVE_JOINT,
        chassis_mass=ch_m, chassis_cm_y=ch_y, chassis_cm_z=ch_z,
        wishbone_mass=mw,
        lw_cm_y=(g.A[1] + g.B[1]) / 2, lw_cm_z=(g.A[2] + g.B[2]) / 2, lw_ixx=mw * lw_len**2 / 12,
        uw_cm_y=(g.C[1] + g.D[1]) / 2, uw_cm_z=(g.C[2] + g.D[2]) / 2, uw_ixx=mw * uw_len**2 / 12,
        hub_mass=hub_m, hub_cm_y=hub_y, hub_cm_z=hub_z, hub_ixx=hub_ixx, hub_iyy=hub_iyy,
        hub_izz=hub_izz, hub_iyz=hub_iyz,
        link_mass=params.link.mass_kg,
        link_inertia=params.link.inertia_kg_m2,
        link_effort=1e5,
        link_damping=damping,
    )
    for name in ("A", "B", "C", "D", "G", "H"):
        p = getattr(g, name)
        values[f"{name}_y"], values[f"{name}_z"] = p[1], p[2]
    values = {k: v if isinstance(v, str) else repr(float(v)) for k, v in values.items()}
    values.update(corner_visuals(params, g, mounted=mounted, tyre_on_hub=tyre_on_hub))
    fragment = ""
    if loop_closure == "ball":
        fragment = Template((models_dir() / "savgs_corner_upper_wishbone.sdf.in").read_text())
        fragment = fragment.substitute(values)
    template = Template((models_dir() / "savgs_corner.sdf").read_text())
    return template.substitute(values, upper_wishbone=fragment)


def add_loop_closure(plant, instance, params: Corner, loop_closure: str):
    """With ``loop_closure = "bushing"``, the C-D spring-damper of the corner model ``instance``
    (before ``Finalize``): the upper wishbone, a two-force member, as a stiff Drake
    ``LinearSpringDamper`` of its length. Nothing to add for ``ball`` (the SDF has it)."""
    if loop_closure == "ball":
        return None
    g = CornerGeometry.from_params(params)
    if loop_closure == "distance":
        return plant.AddDistanceConstraint(
            plant.GetBodyByName("chassis", instance), g.C, plant.GetBodyByName("hub", instance), g.D,
            float(np.linalg.norm(g.D - g.C)))
    return plant.AddForceElement(LinearSpringDamper(
        plant.GetBodyByName("chassis", instance), g.C, plant.GetBodyByName("hub", instance), g.D,
        float(np.linalg.norm(g.D - g.C)), LOOP_BUSHING_STIFFNESS_N_PER_M,
        LOOP_BUSHING_DAMPING_NS_PER_M))


@dc.dataclass
class CornerHandles:
    """What callers of :func:`make_corner_plant` need besides the Diagram."""

    params: Corner
    geometry: CornerGeometry
    plant: object
    forces: object
    """The :class:`SuspensionForces` system (strut, tyre and sensor)."""
    link_drive: str
    damper_model: str
    time_step_s: float
    loop_closure: str
    spring_free_length_m: float
    design_strut_force_N: float
    q_index: dict
    v_index: dict
    holding_torque_source: object = None

    def body_index(self, name):
        return self.plant.GetBodyByName(name).index()


def design_static_balance(plant, geometry: CornerGeometry, params: Corner, angle_rad: float):
    """Static balance of the ideal (rigid-loop) corner in the design pose at link angle ``angle_rad``.

    The tyre carries the whole supported weight at I. Unknowns: strut compression force F_SD, link
    torque and the ball-joint force at D; the balance of generalised forces (virtual work, with
    Drake's gravity forces and point Jacobians) is solved in least squares.
    Returns ``(F_SD, link_torque, residual_norm)``.
    """
    context = plant.CreateDefaultContext()
    q = np.zeros(plant.num_positions())
    q[plant.GetJointByName("single_link_pivot").position_start()] = angle_rad
    plant.SetPositions(context, q)
    world = plant.world_frame()

    def jac(body, p):
        return plant.CalcJacobianTranslationalVelocity(
            context, JacobianWrtVariable.kV, plant.GetBodyByName(body).body_frame(), p, world, world)

    F = geometry.link_tip(angle_rad)
    u = (F - geometry.E) / np.linalg.norm(F - geometry.E)
    weight = params.supported_mass_kg * GRAVITY_M_PER_S2
    known = plant.CalcGravityGeneralizedForces(context) + jac("hub", geometry.I).T @ [0, 0, weight]
    # F is fixed to the link; its position in the link frame is F0 (joint at zero = frame S).
    col_strut = jac("single_link", geometry.F0).T @ u - jac("lower_wishbone", geometry.E).T @ u
    col_torque = np.zeros(plant.num_velocities())
    col_torque[plant.GetJointByName("single_link_pivot").velocity_start()] = 1.0
    J_ball = jac("hub", geometry.D) - jac("upper_wishbone", geometry.D)
    M = np.column_stack([col_strut, col_torque, J_ball[1:].T])
    x, *_ = np.linalg.lstsq(M, -known, rcond=None)
    residual = float(np.linalg.norm(M @ x + known))
    return float(x[0]), float(x[1]), residual


def spring_free_length(plant, geometry: CornerGeometry, params: Corner):
    """Free length making the design pose the static equilibrium at the trim link angle, and the
    strut force there: ``(free_length_m, strut_force_N)`` (``plant``: a finalised corner plant)."""
    trim_angle = math.radians(params.link.trim_angle_deg)
    f_sd, _, _ = design_static_balance(plant, geometry, params, trim_angle)
    l_design = float(np.linalg.norm(geometry.link_tip(trim_angle) - geometry.E))
    return l_design + f_sd / params.spring_stiffness_N_per_m, f_sd


def corner_linkage(plant, instance, params: Corner, geometry: CornerGeometry,
                   free_length_m: float, damper_model: str, mount: Mount) -> CornerLinkage:
    """The :class:`CornerLinkage` of the corner model ``instance`` (joints found by name in it)."""
    joints = [plant.GetJointByName(j, instance) for j in
              ("lower_wishbone_pivot", "lower_ball_joint", "single_link_pivot")]

    def yz(p):
        return (float(p[1]), float(p[2]))

    g = geometry
    return CornerLinkage(
        params=params, mount=mount, A=yz(g.A), B=yz(g.B), E=yz(g.E), G=yz(g.G), H=yz(g.H),
        F0=yz(g.F0), cm=tuple(float(c) for c in params.sprung_cm_m), free_length_m=free_length_m,
        damper_model=damper_model, q=tuple(j.position_start() for j in joints),
        v=tuple(j.velocity_start() for j in joints))


def rigid_corner_plant(params: Corner):
    """A bare finalised MultibodyPlant of the corner with the ball-constrained (rigid) loop, for
    kinematics and the design-pose balance, whatever loop closure the simulated plant uses."""
    check.instance("params", params, Corner)
    plant = MultibodyPlant(DEFAULT_TIME_STEP_S)
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kSap)
    plant.mutable_gravity_field().set_gravity_vector([0, 0, -GRAVITY_M_PER_S2])
    Parser(plant).AddModelsFromString(render_sdf(params), "sdf")
    plant.Finalize()
    return plant


def check_plant_options(*, link_drive: str, damper_model: str, time_step_s: float,
                        loop_closure: str = DEFAULT_LOOP_CLOSURE):
    """ParameterError (TypeError for a wrong type) unless the plant options are allowed: the
    checks of :func:`make_corner_plant` and of the cars' plants
    (:func:`savgs_drake.systems.full_car_plant.make_full_car_plant`, the vehicle's), in one place
    so a car refuses exactly what the corner refuses."""
    check.choice("link_drive", link_drive, LINK_DRIVES)
    check.choice("damper_model", damper_model, DAMPER_MODELS)
    check.positive("time_step_s", time_step_s, MAX_TIME_STEP_S)
    check.choice("loop_closure", loop_closure, LOOP_CLOSURES)


def make_corner_plant(params: Corner, *, link_drive: str = "torque", damper_model: str = "linear",
                      time_step_s: float = DEFAULT_TIME_STEP_S,
                      loop_closure: str = DEFAULT_LOOP_CLOSURE):
    """Build the corner Diagram. Returns ``(diagram, handles)``.

    ``link_drive``: ``torque`` (input ``link_torque_Nm``) or ``velocity`` (ideal velocity drive,
    input ``link_rate_rad_per_s``). ``damper_model``: ``linear`` or ``nonlinear``.
    ``loop_closure``: ``ball`` or ``bushing`` (:func:`render_sdf`).
    The spring free length is chosen so that the design pose is the static equilibrium with the
    link at its trim angle (the thesis's nominal equilibrium, seed 3.1.6).
    """
    check_plant_options(link_drive=link_drive, damper_model=damper_model, time_step_s=time_step_s,
                        loop_closure=loop_closure)
    check.instance("params", params, Corner, "a Corner (load_corner('rear') gives one)")
    params.validate()
    geometry = CornerGeometry.from_params(params)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=time_step_s, discrete_contact_approximation="sap"), builder)
    plant.mutable_gravity_field().set_gravity_vector([0, 0, -GRAVITY_M_PER_S2])
    (instance,) = Parser(plant).AddModelsFromString(
        render_sdf(params, link_drive=link_drive, loop_closure=loop_closure), "sdf")
    add_loop_closure(plant, instance, params, loop_closure)
    plant.SetUseSampledOutputPorts(False)  # Linearize needs direct-feedthrough outputs
    plant.Finalize()

    # Set for the corner without its payload: a payload lowers it (Corner.payload_kg).
    free_length, f_sd = spring_free_length(rigid_corner_plant(params.unloaded), geometry,
                                           params.unloaded)
    nq, nv = plant.num_positions(), plant.num_velocities()
    q_index = {j: plant.GetJointByName(j).position_start() for j in JOINTS if plant.HasJointNamed(j)}
    v_index = {j: plant.GetJointByName(j).velocity_start() for j in JOINTS if plant.HasJointNamed(j)}
    linkage = corner_linkage(plant, plant.GetModelInstanceByName(f"savgs_corner_{params.name}"),
                             params, geometry, free_length, damper_model,
                             Mount(heave_q=q_index["heave"], heave_v=v_index["heave"]))
    forces = builder.AddNamedSystem("suspension_forces", SuspensionForces([linkage], nq, nv))
    builder.Connect(plant.get_state_output_port(), forces.GetInputPort("state"))

    def selector(rows, width):
        return MatrixGain(np.eye(width)[rows, :].reshape(len(rows), width))

    ext = builder.AddNamedSystem("external_force_map",
                                 MatrixGain(np.eye(nv)[:, [v_index["heave"]]]))
    total = builder.AddNamedSystem("generalized_forces", Adder(2, nv))
    builder.Connect(forces.GetOutputPort("generalized_force"), total.get_input_port(0))
    builder.Connect(ext.get_output_port(), total.get_input_port(1))
    builder.Connect(total.get_output_port(), plant.get_applied_generalized_force_input_port())

    accel = builder.AddNamedSystem("sprung_acceleration", selector([v_index["heave"]], nv))
    builder.Connect(plant.get_generalized_acceleration_output_port(), accel.get_input_port())
    nx = nq + nv
    height = builder.AddNamedSystem("sprung_height", selector([q_index["heave"]], nx))
    angle = builder.AddNamedSystem("link_angle", selector([q_index["single_link_pivot"]], nx))
    speed = builder.AddNamedSystem(
        "link_speed", selector([nq + v_index["single_link_pivot"]], nx))
    for s in (height, angle, speed):
        builder.Connect(plant.get_state_output_port(), s.get_input_port())

    holding = None
    signals = split_signals(builder, forces)
    builder.ExportInput(forces.GetInputPort("road_height_m"), "road_height_m")
    builder.ExportInput(forces.GetInputPort("road_height_rate_m_per_s"), "road_height_rate_m_per_s")
    builder.ExportInput(ext.get_input_port(), "external_force_N")
    if link_drive == "torque":
        builder.ExportInput(plant.get_actuation_input_port(), "link_torque_Nm")
    else:
        b = params.link.velocity_servo_damping_Nms_per_rad
        gain = builder.AddNamedSystem("link_velocity_servo", Gain(b, 1))
        holding = builder.AddNamedSystem("link_holding_torque", ConstantVectorSource([0.0]))
        adder = builder.AddNamedSystem("link_torque", Adder(2, 1))
        builder.Connect(gain.get_output_port(), adder.get_input_port(0))
        builder.Connect(holding.get_output_port(), adder.get_input_port(1))
        builder.Connect(adder.get_output_port(), plant.get_actuation_input_port())
        builder.ExportInput(gain.get_input_port(), "link_rate_rad_per_s")
    for port, name in [
        (accel.get_output_port(), "sprung_acceleration_m_per_s2"),
        (height.get_output_port(), "sprung_height_m"),
        (angle.get_output_port(), "link_angle_rad"),
        (speed.get_output_port(), "link_speed_rad_per_s"),
        (plant.get_state_output_port(), "state"),
        (scene_graph.get_query_output_port(), "geometry_query"),
    ] + [(signals[n], n) for n in FORCE_OUTPUTS]:
        builder.ExportOutput(port, name)
    handles = CornerHandles(
        params=params, geometry=geometry, plant=plant, forces=forces,
        link_drive=link_drive, damper_model=damper_model, time_step_s=time_step_s,
        loop_closure=loop_closure, spring_free_length_m=free_length, design_strut_force_N=f_sd,
        q_index=q_index, v_index=v_index, holding_torque_source=holding)
    diagram = builder.Build()
    diagram.set_name(f"savgs_corner_{params.name}")
    return diagram, handles


def link_lock(links) -> AffineSystem:
    """The passive cars' link lock for the ideal velocity drive: link rate commands
    2 pi f (theta_trim - theta) for each of ``links`` (:class:`savgs_drake.params.SingleLink`,
    f = its ``lock_bandwidth_hz``); input ``link_angle_rad``, output ``link_rate_rad_per_s``, one
    entry per link. A native Drake ``AffineSystem`` (no state), so it converts to AutoDiffXd."""
    k = np.array([2 * math.pi * link.lock_bandwidth_hz for link in links])
    theta0 = np.radians([link.trim_angle_deg for link in links])
    n = len(k)
    lock = AffineSystem(np.zeros((0, 0)), np.zeros((0, n)), np.zeros(0), np.zeros((n, 0)),
                        -np.diag(k), k * theta0)
    lock.set_name("link_lock")
    return lock
