"""Static equilibrium (trim) of a corner with the single link held at an angle.

The trim is the fixed point of the plant's own discrete (SAP) update: with all velocities zero, the
next velocities must vanish. Unknowns: heave, lower-wishbone, hub and upper-wishbone angles and the
link holding torque; the link angle is imposed. Newton's method on Drake's discrete update, started
from the rigid-loop kinematic solution, converges in a few iterations.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.systems.framework import Context, Diagram

from savgs_drake.kinematics import CornerKinematics, TrimError
from savgs_drake.params import GRAVITY_M_PER_S2, Corner, load_corner
from savgs_drake.systems.corner_plant import CornerHandles, make_corner_plant

__all__ = ["TrimError", "TrimResult", "trim", "trim_context", "zero_inputs"]


@dc.dataclass
class TrimResult:
    corner: str
    angle_deg: float
    state: np.ndarray
    link_torque_Nm: float
    tyre_force_N: float
    supported_weight_N: float
    residual: float
    """Largest generalised acceleration left at the fixed point (m/s^2 or rad/s^2)."""
    iterations: int
    diagram: Diagram = dc.field(repr=False, default=None)
    handles: CornerHandles = dc.field(repr=False, default=None)
    context: Context = dc.field(repr=False, default=None)

    def as_json(self):
        return {"corner": self.corner, "angle_deg": self.angle_deg,
                "link_torque_Nm": self.link_torque_Nm, "tyre_force_N": self.tyre_force_N,
                "supported_weight_N": self.supported_weight_N, "residual": self.residual}


def zero_inputs(diagram: Diagram, context: Context):
    """Fix every input port of ``diagram`` to zero (road flat and still, no force, no command)."""
    for i in range(diagram.num_input_ports()):
        port = diagram.get_input_port(i)
        port.FixValue(context, np.zeros(port.size()))


def _check_angle(angle_deg):
    if not (0.0 <= angle_deg <= 180.0):
        raise ValueError(f"angle_deg = {angle_deg!r} is outside the allowed range [0, 180]")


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
                 set_link_torque, *, tol=1e-9, max_iter=25) -> TrimResult:
    """Put ``context`` (of ``root``, whose inputs are already fixed) at the trim; return the result.

    ``set_link_torque(context, torque_Nm)`` writes the link holding torque wherever ``root`` takes
    it (actuation input or the velocity drive's holding-torque source).
    """
    _check_angle(angle_deg)
    plant = handles.plant
    params = handles.params
    pc = plant.GetMyMutableContextFromRoot(context)
    kin = CornerKinematics(handles)
    theta = math.radians(angle_deg)
    qi = handles.q_index
    weight = params.supported_mass_kg * GRAVITY_M_PER_S2
    q = kin.configuration(0.0, theta, heave_m=-weight / params.tyre.stiffness_N_per_m)
    unknown = [qi["heave"], qi["lower_wishbone_pivot"], qi["lower_ball_joint"],
               qi["upper_wishbone_pivot"]]
    torque = 0.0
    nq = plant.num_positions()
    h = handles.time_step_s

    def residual(x):
        qq = q.copy()
        qq[unknown] = x[:4]
        plant.SetPositions(pc, qq)
        plant.SetVelocities(pc, np.zeros(plant.num_velocities()))
        set_link_torque(context, x[4])
        return plant.EvalUniquePeriodicDiscreteUpdate(pc).value()[nq:] / h

    x, r, iteration = newton_fixed_point(
        residual, np.concatenate([q[unknown], [torque]]), np.array([1e-6] * 4 + [1e-3]), tol,
        max_iter, f"no static equilibrium found at angle_deg = {angle_deg}")
    tyre_force = float(handles.tyre.GetOutputPort("tyre_force_N").Eval(
        handles.tyre.GetMyContextFromRoot(context))[0])
    return TrimResult(
        corner=params.name, angle_deg=float(angle_deg),
        state=plant.GetPositionsAndVelocities(pc).copy(), link_torque_Nm=float(x[4]),
        tyre_force_N=tyre_force, supported_weight_N=float(weight),
        residual=float(np.max(np.abs(r))), iterations=iteration, diagram=root, handles=handles,
        context=context)


def trim(corner: str | Corner = "rear", link_angle_deg: float = 90.0, *,
         link_drive: str = "velocity", damper_model: str = "linear") -> TrimResult:
    """Trim a freshly built corner Diagram at ``link_angle_deg`` (Delta theta_SL, 0..180 deg)."""
    _check_angle(link_angle_deg)
    params = load_corner(corner) if isinstance(corner, str) else corner
    diagram, handles = make_corner_plant(params, link_drive=link_drive, damper_model=damper_model)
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
