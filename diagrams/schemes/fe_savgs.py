"""``fe-savgs`` (seed 6.2-6.3, Fig 6.8): H-infinity on the hand-derived FECL.

The controller drives the four equivalent actuators' z_lin rates from the z_lin tracking errors
(references zero: ``rig.parts["z_lin_reference"]``), the suspension extension rates at the wheels
and the heave, pitch and roll accelerations; the alpha/beta conversion of each link turns them into
link rates, integrated and saturated into the references.
"""

import numpy as np
from pydrake.systems.primitives import ConstantVectorSource
from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes._parts import FE_MEASUREMENTS, add_fe_loop

from savgs_drake.synthesis.recipes import FeSavgsDesign, fe_savgs_design


def _zero_references(rig):
    ref = rig.parts["z_lin_reference"] = rig.add("z_lin_reference", ConstantVectorSource(np.zeros(rig.n)))
    return ref.get_output_port()


def robust(design, request, uncertainty):
    from savgs_drake.analysis.robust import full_car_case

    return full_car_case("fe-savgs", design.hinf, design.fecl, uncertainty)


def add(rig, design):
    return add_fe_loop(rig, design, _zero_references)


SCHEME = Scheme(name="fe-savgs", cars=("full",), add=add,
                design=lambda request: fe_savgs_design(request.weights or None),
                design_type=FeSavgsDesign, robust=robust, weights_file="hinf_fe_savgs.yaml",
                measurements=FE_MEASUREMENTS,
                summary="H-infinity on the hand-derived FECL through the alpha/beta link conversion")
