"""``fe-pid-savgs`` (seed 7.1, Fig 7.1): FE-SAVGS for the ride, the attitude PID for the pose.

The PID's link-angle references pass through beta (the alpha/beta conversion) into FE-SAVGS's
z_lin references (``rig.parts["z_lin_reference"]``); FE-SAVGS's own design uses the heavier
tracking weight of ``hinf_fe_pid_savgs.yaml`` so that it does not yield to the moments the PID
corrects.
"""

import numpy as np
from pydrake.systems.primitives import ConstantVectorSource
from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes._parts import (
    FE_MEASUREMENTS,
    PID_MEASUREMENTS,
    add_attitude_pid,
    add_fe_loop,
)
from savgs_drake.systems.link_conversion import LinkConversion

from savgs_drake.synthesis.recipes import FePidSavgsDesign, fe_pid_savgs_design


def add(rig, design):
    def pid_references_through_beta(rig):
        lo, hi = rig.reference_range_rad
        pid_references = add_attitude_pid(rig, design.pid)
        beta = rig.parts["z_lin_reference"] = rig.add("z_lin_reference", LinkConversion(
            [design.fe.tables[rig.axle(c)] for c in rig.corners], lo, hi))
        rig.connect(pid_references, beta.GetInputPort("link_angle_rad"))
        still = rig.add("z_lin_reference_rate_unused", ConstantVectorSource(np.zeros(rig.n)))
        rig.connect(still.get_output_port(), beta.GetInputPort("z_lin_rate_m_per_s"))
        return beta.GetOutputPort("z_lin_m")

    return add_fe_loop(rig, design.fe, pid_references_through_beta)


def robust(design, request, uncertainty):
    """The ride loop's H-infinity design (the attitude PID acts on top of it and is not in N)."""
    from savgs_drake.analysis.robust import full_car_case

    return full_car_case("fe-pid-savgs (H-infinity part)", design.fe.hinf, design.fe.fecl,
                         uncertainty)


SCHEME = Scheme(name="fe-pid-savgs", cars=("full",), add=add,
                design=lambda request: fe_pid_savgs_design(request.weights or None),
                design_type=FePidSavgsDesign, robust=robust, weights_file="hinf_fe_pid_savgs.yaml",
                measurements=tuple(dict.fromkeys(FE_MEASUREMENTS + PID_MEASUREMENTS)),
                summary="FE-SAVGS for the ride with the attitude PID's references through beta")
