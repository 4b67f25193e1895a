"""FCL: Drake's linearisation of the velocity-driven full car at its trim (seed 5.3.1), reduced to a
continuous model as the corner's (:mod:`savgs_drake.linear.corner`)."""

import numpy as np
from pydrake.systems.primitives import Linearize

from savgs_drake.analysis.trim import trim_full_car
from savgs_drake.linear.corner import (
    LINEARISATION_TIME_STEP_S,
    LinearCorner,
    augment_road_integrators,
    linearisation_harness,
    reduce_discrete,
)
from savgs_drake.systems.full_car_plant import CORNERS

FCL_ROAD_RATES = [f"{c}_road_height_rate_m_per_s" for c in CORNERS]
FCL_INPUTS = FCL_ROAD_RATES + ["pitch_torque_Nm", "roll_torque_Nm"] + [
    f"{c}_link_rate_rad_per_s" for c in CORNERS]
FCL_OUTPUTS = ([f"{c}_sprung_acceleration_m_per_s2" for c in CORNERS]
               + [f"{c}_tyre_deflection_m" for c in CORNERS]
               + [f"{c}_suspension_deflection_m" for c in CORNERS]
               + ["heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2",
                  "roll_acceleration_rad_per_s2"])


def linearise_full_car(angle_deg: float = 90.0, *, cutoff_hz: float = 100.0,
                       time_step_s: float = None, road_input: str = "rate",
                       rate_filter_hz: float = 100.0, front=None, rear=None,
                       loop_closure: str = "ball", payload_kg: float = 0.0):
    """FCL: Drake's linearisation of the velocity-driven full car at the trim, reduced to a
    continuous model as the corner's (:mod:`savgs_drake.linear.corner`): inputs ``FCL_INPUTS``, outputs
    ``FCL_OUTPUTS``; the four road heights become (integrator) states.

    ``road_input="height"`` instead takes the four road heights as inputs (the thesis's F-SAVGS
    disturbances, seed 5.3.2) and feeds the tyre-damping road-rate path through a filtered
    derivative s / (s / (2 pi rate_filter_hz) + 1): no integrator the controller cannot reach.
    ``front``, ``rear``: corner parameters instead of the packaged ones (e.g. a damper coefficient
    equivalent on a given road); ``payload_kg``: added at the sprung centre of mass (the springs
    not re-set, :func:`savgs_drake.params.varied_vehicle`)."""
    if road_input not in ("rate", "height"):
        raise ValueError(f"road_input = {road_input!r} is not one of ['rate', 'height']")
    h = time_step_s or LINEARISATION_TIME_STEP_S
    tr = trim_full_car(angle_deg, link_drive="velocity", time_step_s=h, front=front, rear=rear,
                       loop_closure=loop_closure, payload_kg=payload_kg)
    harness, context = linearisation_harness(
        tr.diagram, [f"{c}_road_height_m" for c in CORNERS] + FCL_INPUTS, FCL_OUTPUTS,
        zero_inputs=("longitudinal_acceleration_m_per_s2", "lateral_acceleration_m_per_s2"))
    hh = tr.handles
    hh.plant.SetPositionsAndVelocities(hh.plant.GetMyMutableContextFromRoot(context), tr.state)
    for c, src in hh.holding_torque_sources.items():
        src.get_mutable_source_value(src.GetMyMutableContextFromRoot(context)).SetAtIndex(
            0, tr.link_torque_Nm[c])
    lin = Linearize(harness, context, equilibrium_check_tolerance=1e-6)
    Ad, Bd, Cd, Dd = lin.A(), lin.B(), lin.C(), lin.D()
    A, B, C, D, _ = reduce_discrete(Ad, Bd, Cd, Dd, h, cutoff_hz)
    # The four road heights stay states: the car tilted rigidly with its road is seen (weakly,
    # ||C v|| / ||C|| ~ 1e-4) through gravity, and a warped road really loads the springs, so no
    # integrator is unobservable here (unlike the corner's common heave).
    k = len(CORNERS)
    if road_input == "height":
        A, B, C, D = _filtered_road_rate(A, B, C, D, k, 2 * np.pi * rate_filter_hz)
        inputs = [f"{c}_road_height_m" for c in CORNERS] + FCL_INPUTS[k:]
    else:
        A, B, C, D = augment_road_integrators(A, B, C, D, n_roads=k)
        inputs = list(FCL_INPUTS)
    return LinearCorner(corner="full_car", angle_deg=float(angle_deg), A=A, B=B, C=C, D=D,
                        inputs=inputs, outputs=list(FCL_OUTPUTS),
                        discrete=(Ad, Bd, Cd, Dd, h), cutoff_hz=cutoff_hz, n_roads=len(CORNERS))


def _filtered_road_rate(A, B, C, D, k, wf):
    """Inputs [z (k), zdot (k), others] -> [z (k), others], zdot = wf (z - x_f), x_f' = wf (z - x_f)."""
    n = A.shape[0]
    Bz, Bzd, Bo = B[:, :k], B[:, k:2 * k], B[:, 2 * k:]
    Dz, Dzd, Do = D[:, :k], D[:, k:2 * k], D[:, 2 * k:]
    Aa = np.block([[A, -wf * Bzd], [np.zeros((k, n)), -wf * np.eye(k)]])
    Ba = np.block([[Bz + wf * Bzd, Bo], [wf * np.eye(k), np.zeros((k, Bo.shape[1]))]])
    Ca = np.hstack([C, -wf * Dzd])
    Da = np.hstack([Dz + wf * Dzd, Do])
    return Aa, Ba, Ca, Da
