"""Static equilibrium (trim) of a corner or of the full car with the single links held at an angle.

The trim is the fixed point of the plant's own discrete (SAP) update: with all velocities zero, the
next velocities must vanish. Unknowns: heave, lower-wishbone, hub and upper-wishbone angles and the
link holding torque; the link angle is imposed. Newton's method on Drake's discrete update, started
from the rigid-loop kinematic solution, converges in a few iterations.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.systems.framework import Context, Diagram

from savgs_drake.analysis.kinematics import CornerKinematics, TrimError
from savgs_drake.params import GRAVITY_M_PER_S2, Corner, ParameterError, load_corner
from savgs_drake.systems.corner_plant import (
    CornerGeometry,
    CornerHandles,
    make_corner_plant,
    rigid_corner_plant,
    spring_free_length,
)
from savgs_drake.systems.full_car_plant import CORNERS, make_full_car_plant
from savgs_drake.systems.suspension_forces import SIGNALS

__all__ = ["Trim", "TrimError", "trim", "trim_context", "trim_full_car", "zero_inputs"]


@dc.dataclass
class Trim:
    """A static equilibrium of a corner (``model`` = its name) or of the full car
    (``model = "full_car"``) with every link at ``angle_deg``: one type for both.

    ``link_torque_Nm`` and ``tyre_force_N`` hold one value per corner (the corner's name, or the
    car's ``CORNERS``); ``outputs`` the suspension outputs at the trim (:func:`force_outputs`:
    ``suspension_deflection_m`` for a corner, ``front_left_suspension_deflection_m`` for the car),
    which controllers take as their operating point. Pickles without its Drake objects
    (``diagram``, ``handles``, ``context``), so studies can ship it to workers."""

    model: str
    angle_deg: float
    link_drive: str
    damper_model: str
    loop_closure: str
    state: np.ndarray
    link_torque_Nm: dict
    tyre_force_N: dict
    supported_weight_N: float
    acceleration_residual: float
    """Largest generalised acceleration left at the fixed point of the discrete step (m/s^2 or
    rad/s^2). SAP's regularisation rounds small imbalances away, so this reads 0 at any trim it
    accepts: :attr:`residual` is the figure that means something."""
    iterations: int
    outputs: dict
    diagram: Diagram = dc.field(repr=False, default=None, compare=False)
    handles: object = dc.field(repr=False, default=None, compare=False)
    context: Context = dc.field(repr=False, default=None, compare=False)

    def __getstate__(self):
        return {**self.__dict__, "diagram": None, "handles": None, "context": None}

    @property
    def residual(self) -> float:
        """The static force balance the trim must satisfy: |sum of the tyre forces - the supported
        weight| / the supported weight (dimensionless; from the tyre deflections of the solved
        configuration, so an equilibrium the step only rounds to zero still shows here)."""
        return abs(sum(self.tyre_force_N.values()) - self.supported_weight_N) / self.supported_weight_N

    @property
    def front_share(self) -> float:
        """Fraction of the tyre load on the front axle (full car)."""
        front = sum(f for c, f in self.tyre_force_N.items() if c.startswith("front"))
        return front / sum(self.tyre_force_N.values())

    def check_matches(self, model: str, damper_model: str, angle_deg: float,
                      loop_closure: str | None = None):
        """ValueError unless this trim is of ``model`` with ``damper_model`` at ``angle_deg`` (and,
        when given, with the wishbone loop closed by ``loop_closure``)."""
        mine = (self.model, self.damper_model, self.angle_deg)
        if mine != (model, damper_model, float(angle_deg)):
            raise ValueError(f"trim = (model {self.model!r}, damper_model {self.damper_model!r}, "
                             f"angle_deg {self.angle_deg}) does not match the diagram's (model "
                             f"{model!r}, damper_model {damper_model!r}, angle_deg {angle_deg})")
        if loop_closure is not None and self.loop_closure != loop_closure:
            raise ValueError(f"trim loop_closure = {self.loop_closure!r} does not match the "
                             f"diagram's ({loop_closure!r}): trim the car it simulates")
        return self

    def as_json(self):
        d = {"model": self.model, "angle_deg": self.angle_deg, "link_drive": self.link_drive,
             "damper_model": self.damper_model, "loop_closure": self.loop_closure,
             "link_torque_Nm": self.link_torque_Nm, "tyre_force_N": self.tyre_force_N,
             "supported_weight_N": self.supported_weight_N, "residual": self.residual,
             "acceleration_residual": self.acceleration_residual, "iterations": self.iterations}
        if self.model == "full_car":
            d["front_share"] = self.front_share
        return d


def force_outputs(forces, root_context: Context, corners, *, prefixed: bool = True) -> dict:
    """The :class:`~savgs_drake.systems.suspension_forces.SuspensionForces` outputs at the trim
    (suspension and tyre deflections, strut length, rate and forces), by name: one entry per
    corner, ``<corner>_<name>`` when ``prefixed``."""
    ctx = forces.GetMyContextFromRoot(root_context)
    out = {}
    for name in SIGNALS:
        for corner, value in zip(corners, forces.GetOutputPort(name).Eval(ctx), strict=True):
            out[f"{corner}_{name}" if prefixed else name] = float(value)
    return out


def zero_inputs(diagram: Diagram, context: Context):
    """Fix every input port of ``diagram`` to zero (road flat and still, no force, no command)."""
    for i in range(diagram.num_input_ports()):
        port = diagram.get_input_port(i)
        port.FixValue(context, np.zeros(port.size()))


MAX_SPRING_COMPRESSION_SHARE = 0.5
"""The static compression a strut's spring may carry at the design pose, as a share of the strut's
design length E-F: a coil spring shorter than its strut cannot be compressed by half the strut's
length (the packaged corners: 0.07 front, 0.06 rear). Beyond it the spring is too soft for the
corner's load and its free length comes out metres (a 1 N/m spring: 5.2 km)."""


def check_spring(params: Corner, free_length_m: float, strut_force_N: float):
    """ParameterError unless the corner's spring, set for its design pose, is compressed there by
    more than nothing and at most :data:`MAX_SPRING_COMPRESSION_SHARE` of the strut's length."""
    compression = strut_force_N / params.spring_stiffness_N_per_m
    design_length = free_length_m - compression
    if not 0.0 < compression <= MAX_SPRING_COMPRESSION_SHARE * design_length:
        raise ParameterError(
            f"{params.name} corner: the spring (spring_stiffness_N_per_m = "
            f"{params.spring_stiffness_N_per_m:g} N/m) carries the design strut force "
            f"{strut_force_N:.4g} N with a static compression {compression:.4g} m, outside (0, "
            f"{MAX_SPRING_COMPRESSION_SHARE:g} x the strut's {design_length:.4g} m]: its free length "
            f"{free_length_m:.4g} m is not a spring that carries this corner")


def _check_angle(angle_deg):
    if not (0.0 <= angle_deg <= 180.0):
        raise ValueError(f"angle_deg = {angle_deg!r} is outside the allowed range [0, 180]")


FORCE_RESIDUAL_TOL = 1e-6
"""Largest relative vertical force imbalance a trim may keep (:attr:`Trim.residual`)."""


def _balanced(result: "Trim") -> "Trim":
    """``result`` unless its static force balance fails (TrimError naming the imbalance)."""
    if not result.residual <= FORCE_RESIDUAL_TOL:
        raise TrimError(f"{result.model} at {result.angle_deg} deg: the tyres carry "
                        f"{sum(result.tyre_force_N.values()):.6g} N of {result.supported_weight_N:.6g} N "
                        f"supported (relative imbalance {result.residual:.3g} > {FORCE_RESIDUAL_TOL:g})")
    return result


def newton_fixed_point(residual, x, step, tol, max_iter, failure):
    """Newton on ``residual(x) = 0`` with central-difference Jacobians (steps ``step``); raises
    TrimError(``failure`` + the residual) when ``max_iter`` iterations do not reach ``tol``."""
    r = residual(x)
    for iteration in range(1, max_iter + 1):  # noqa: B007 (used after the loop)
        J = np.column_stack([(residual(x + dx) - residual(x - dx)) / (2 * dx[k])
                             for k, dx in enumerate(np.diag(step))])
        x = x + np.linalg.lstsq(J, -r, rcond=None)[0]
        r = residual(x)
        if np.max(np.abs(r)) < tol:
            return x, r, iteration
    raise TrimError(f"{failure}: largest acceleration residual {np.max(np.abs(r)):.3g} after "
                    f"{max_iter} Newton iterations")


def trim_context(root: Diagram, context: Context, handles: CornerHandles, angle_deg: float,
                 set_link_torque, *, tol=1e-9, max_iter=25) -> Trim:
    """Put ``context`` (of ``root``, whose inputs are already fixed) at the trim; return the result.

    ``set_link_torque(context, torque_Nm)`` writes the link holding torque wherever ``root`` takes
    it (actuation input or the velocity drive's holding-torque source).
    """
    _check_angle(angle_deg)
    plant = handles.plant
    params = handles.params
    pc = plant.GetMyMutableContextFromRoot(context)
    theta = math.radians(angle_deg)
    qi = handles.q_index
    weight = params.supported_mass_kg * GRAVITY_M_PER_S2
    # Start from the rigid loop's configuration (the ball-constrained corner's kinematics).
    kin = CornerKinematics(handles)
    rigid = kin.h
    q_rigid = kin.configuration(0.0, theta, heave_m=-weight / params.tyre.stiffness_N_per_m)
    ratio = kin.installation_ratio(q_rigid)
    if not ratio > 0:
        raise ParameterError(
            f"{params.name} corner: installation ratio R_SD = {ratio:.3g} at link angle "
            f"{angle_deg} deg; the strut must shorten in jounce (R_SD > 0): check hardpoints_m")
    check_spring(params, handles.spring_free_length_m, handles.design_strut_force_N)
    q = np.zeros(plant.num_positions())
    for joint, i in qi.items():
        q[i] = q_rigid[rigid.q_index[joint]]
    unknown = [qi[j] for j in ("heave", "lower_wishbone_pivot", "lower_ball_joint",
                               "upper_wishbone_pivot") if j in qi]
    n = len(unknown)
    torque = 0.0
    nq = plant.num_positions()
    h = handles.time_step_s

    def residual(x):
        qq = q.copy()
        qq[unknown] = x[:n]
        plant.SetPositions(pc, qq)
        plant.SetVelocities(pc, np.zeros(plant.num_velocities()))
        set_link_torque(context, x[n])
        return plant.EvalUniquePeriodicDiscreteUpdate(pc).value()[nq:] / h

    x, r, iteration = newton_fixed_point(
        residual, np.concatenate([q[unknown], [torque]]), np.array([1e-6] * n + [1e-3]), tol,
        max_iter, f"no static equilibrium found at angle_deg = {angle_deg}")
    outputs = force_outputs(handles.forces, context, [params.name], prefixed=False)
    tyre_force = outputs["tyre_force_N"]
    return _balanced(Trim(
        model=params.name, angle_deg=float(angle_deg), link_drive=handles.link_drive,
        damper_model=handles.damper_model, loop_closure=handles.loop_closure,
        state=plant.GetPositionsAndVelocities(pc).copy(),
        link_torque_Nm={params.name: float(x[n])}, tyre_force_N={params.name: tyre_force},
        supported_weight_N=float(weight), acceleration_residual=float(np.max(np.abs(r))),
        iterations=iteration, outputs=outputs, diagram=root, handles=handles, context=context))


def trim(corner: str | Corner = "rear", link_angle_deg: float = 90.0, *,
         link_drive: str = "velocity", damper_model: str = "linear",
         **plant_kwargs) -> Trim:
    """Trim a freshly built corner Diagram at ``link_angle_deg`` (Delta theta_SL, 0..180 deg);
    ``plant_kwargs`` go to :func:`make_corner_plant` (``loop_closure``, ``time_step_s``)."""
    _check_angle(link_angle_deg)
    params = load_corner(corner) if isinstance(corner, str) else corner
    diagram, handles = make_corner_plant(params, link_drive=link_drive, damper_model=damper_model,
                                         **plant_kwargs)
    context = diagram.CreateDefaultContext()
    zero_inputs(diagram, context)
    return trim_context(diagram, context, handles, link_angle_deg,
                        holding_torque_setter(diagram, handles))


def holding_torque_setter(diagram: Diagram, handles: CornerHandles):
    """A ``set_link_torque(context, value)`` for a corner Diagram built by make_corner_plant."""
    if handles.link_drive == "velocity":
        source = handles.holding_torque_source

        def set_torque(context, value):
            source.get_mutable_source_value(
                source.GetMyMutableContextFromRoot(context)).SetAtIndex(0, value)
    else:
        port = diagram.GetInputPort("link_torque_Nm")

        def set_torque(context, value):
            port.FixValue(context, [value])
    return set_torque


def supported_weight_N(handles) -> float:
    """Total weight on the four tyres: body plus every corner's unsprung mass, linkage and mount
    (every body the heave joint moves; the vehicle's ground-plane carriers below it are held by
    their own joints)."""
    plant = handles.plant
    moved = plant.GetBodiesKinematicallyAffectedBy([plant.GetJointByName("heave").index()])
    return float(sum(plant.get_body(b).default_mass() for b in moved) * GRAVITY_M_PER_S2)


def trim_full_car(link_angle_deg: float = 90.0, *, link_drive: str = "velocity",
                  damper_model: str = "linear", tol: float = 1e-8, max_iter: int = 25,
                  make_plant=make_full_car_plant, model: str = "full_car", **plant_kwargs) -> Trim:
    """Static equilibrium of the full car with every link at ``link_angle_deg`` (0..180): the fixed
    point of Drake's discrete update, by Newton on body heave/pitch/roll, the corners' wishbone and
    hub angles and the four link holding torques. ``make_plant``: the car's builder (the
    full car's, or :func:`savgs_drake.systems.vehicle_plant.make_vehicle_plant` with ``model``
    "vehicle": at rest, its other joints at zero, its inputs zero)."""
    if not 0.0 <= link_angle_deg <= 180.0:
        raise ValueError(f"link_angle_deg = {link_angle_deg!r} is outside the allowed range [0, 180]")
    diagram, h = make_plant(link_drive=link_drive, damper_model=damper_model, **plant_kwargs)
    context = diagram.CreateDefaultContext()
    zero_inputs(diagram, context)
    plant = h.plant
    for p in h.corner_params.values():
        check_spring(p, *spring_free_length(rigid_corner_plant(p), CornerGeometry.from_params(p), p))
    pc = plant.GetMyMutableContextFromRoot(context)
    nq, nv = plant.num_positions(), plant.num_velocities()
    q0 = np.zeros(nq)
    theta = math.radians(link_angle_deg)
    for c in CORNERS:
        q0[h.q_index[f"{c}/single_link_pivot"]] = theta
    weight = supported_weight_N(h)
    q0[h.q_index["heave"]] = -weight / (4 * h.corner_params["front"].tyre.stiffness_N_per_m)
    unknown = [h.q_index[j] for j in ("heave", "pitch", "roll")] + [
        h.q_index[f"{c}/{j}"] for c in CORNERS
        for j in ("lower_wishbone_pivot", "lower_ball_joint", "upper_wishbone_pivot")
        if f"{c}/{j}" in h.q_index]
    n = len(unknown)

    def set_torques(torques):
        for c, t in zip(CORNERS, torques, strict=True):
            if link_drive == "velocity":
                src = h.holding_torque_sources[c]
                src.get_mutable_source_value(src.GetMyMutableContextFromRoot(context)).SetAtIndex(0, t)
            else:
                diagram.GetInputPort(f"{c}_link_torque_Nm").FixValue(context, [t])

    def residual(x):
        q = q0.copy()
        q[unknown] = x[:n]
        plant.SetPositions(pc, q)
        plant.SetVelocities(pc, np.zeros(nv))
        set_torques(x[n:])
        return plant.EvalUniquePeriodicDiscreteUpdate(pc).value()[nq:] / h.time_step_s

    x0 = np.concatenate([q0[unknown], np.zeros(len(CORNERS))])
    step = np.array([1e-6] * n + [1e-3] * len(CORNERS))
    x, r, iterations = newton_fixed_point(
        residual, x0, step, tol, max_iter,
        f"no full-car static equilibrium found at link_angle_deg = {link_angle_deg}")
    residual(x)
    outputs = force_outputs(h.forces, context, CORNERS)
    pose = diagram.GetOutputPort("body_pose").Eval(context)
    outputs.update(heave_m=float(pose[0]), pitch_rad=float(pose[1]), roll_rad=float(pose[2]))
    return _balanced(Trim(model=model, angle_deg=float(link_angle_deg), link_drive=h.link_drive,
                damper_model=h.damper_model, loop_closure=h.loop_closure,
                state=plant.GetPositionsAndVelocities(pc).copy(),
                link_torque_Nm={c: float(t) for c, t in zip(CORNERS, x[n:], strict=True)},
                tyre_force_N={c: outputs[f"{c}_tyre_force_N"] for c in CORNERS},
                supported_weight_N=weight, acceleration_residual=float(np.max(np.abs(r))),
                iterations=iterations, outputs=outputs, diagram=diagram, handles=h,
                context=context))
