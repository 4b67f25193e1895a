"""``mpc-savgs`` (ours, issue 22): the quarter car's link driven by a constrained linear MPC.

The MPC (:class:`savgs_drake.systems.mpc_link_rate.MpcLinkRate`) estimates H2-SAVGS's model
state from the sprung acceleration and the suspension deflection and, at every step, solves the
QP of H2-SAVGS's cost with the link angle (the inner loop's reference range less a margin) and
the link rate (the inner loop's speed limit) as constraints (``mpc_quarter_car.yaml``,
:mod:`savgs_drake.synthesis.mpc_design`). Its link-rate command is integrated into the link-angle
reference with H2-SAVGS's washout, which the model carries, and clamped to the range.
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes._parts import CORNER_MEASUREMENTS as MEASUREMENTS
from savgs_drake.systems.hinf_controller import link_angle_integrator
from savgs_drake.systems.mpc_link_rate import MpcLinkRate

from savgs_drake.synthesis.mpc_design import MpcDesign
from savgs_drake.synthesis.recipes import mpc_savgs_design


def add(rig, design):
    lo, hi = rig.reference_range_rad
    mpc = rig.add("mpc_savgs_controller", MpcLinkRate(
        design, time_step_s=rig.time_step_s,
        trim_deflection_m=rig.trim.outputs["suspension_deflection_m"],
        trim_angle_rad=rig.trim_angle_rad, angle_min_rad=lo, angle_max_rad=hi,
        link_rate_max_rad_per_s=rig.link_speed_limit_rad_per_s))
    for name in MEASUREMENTS:
        rig.connect(rig.measurement(name), mpc.GetInputPort(name))
    integ = rig.add("link_angle_integrator", link_angle_integrator(
        1, time_step_s=rig.time_step_s, trim_angle_rad=rig.trim_angle_rad, angle_min_rad=lo,
        angle_max_rad=hi, washout_hz=design.h2.weights.link_washout_hz))
    rig.connect(mpc.GetOutputPort("link_rate_command_rad_per_s"),
                integ.GetInputPort("link_rate_reference_rad_per_s"))
    rig.log("mpc_constraint_slack", mpc.GetOutputPort("constraint_slack"),
            ["angle_slack_rad", "link_rate_slack_rad_per_s"])
    return integ.GetOutputPort("link_angle_reference_rad")


SCHEME = Scheme(name="mpc-savgs", cars=("quarter",), add=add,
                design=lambda request: mpc_savgs_design(request.corner, request.weights or None),
                design_type=MpcDesign, weights_file="mpc_quarter_car.yaml",
                measurements=MEASUREMENTS,
                summary="constrained linear MPC on H2-SAVGS's model and cost (link angle and rate "
                        "limits in the QP, OSQP)")
