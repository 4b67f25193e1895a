"""``mpc-savgs`` (ours, issue 22): the quarter car's link driven by a constrained linear MPC.

The MPC (:class:`savgs_drake.systems.mpc_link_reference.MpcLinkReference`) is H2-SAVGS's
controller and reference integrator (from the sprung acceleration and the suspension deflection)
with a QP, at the steps where H2-SAVGS's plan would take the link-angle reference out of the
inner loop's range less a margin or a command past the inner loop's speed limit, that changes
that plan least (``mpc_quarter_car.yaml``, :mod:`savgs_drake.synthesis.mpc_design`).
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes._parts import CORNER_MEASUREMENTS as MEASUREMENTS
from savgs_drake.systems.mpc_link_reference import MpcLinkReference

from savgs_drake.synthesis.mpc_design import MpcDesign
from savgs_drake.synthesis.recipes import mpc_savgs_design


def add(rig, design):
    lo, hi = rig.reference_range_rad
    mpc = rig.add("mpc_savgs_controller", MpcLinkReference(
        design, time_step_s=rig.time_step_s,
        trim_deflection_m=rig.trim.outputs["suspension_deflection_m"],
        trim_angle_rad=rig.trim_angle_rad, angle_min_rad=lo, angle_max_rad=hi,
        link_rate_max_rad_per_s=rig.link_speed_limit_rad_per_s))
    for name in MEASUREMENTS:
        rig.connect(rig.measurement(name), mpc.GetInputPort(name))
    rig.log("mpc_angle_slack_rad", mpc.GetOutputPort("angle_slack_rad"))
    return mpc.GetOutputPort("link_angle_reference_rad")


SCHEME = Scheme(name="mpc-savgs", cars=("quarter",), add=add,
                design=lambda request: mpc_savgs_design(request.corner, request.weights or None),
                design_type=MpcDesign, weights_file="mpc_quarter_car.yaml",
                measurements=MEASUREMENTS,
                summary="constrained linear MPC on H2-SAVGS's model and cost (the link-angle range "
                        "and speed limit in a QP)")
