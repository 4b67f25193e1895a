"""``f-h2-savgs`` (ours, issue 22): F-SAVGS's structure with an H2 controller.

The same measurements, integrators, washout and saturation as F-SAVGS (its ``add_controller``); the
controller is the H2 design on F-SAVGS's own synthesis plant with ``h2_full_car.yaml``
(:func:`savgs_drake.synthesis.recipes.full_car_h2_design`).
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes.f_savgs import MEASUREMENTS, add_controller

from savgs_drake.synthesis.h2_full_car import FullCarH2Design
from savgs_drake.synthesis.recipes import full_car_h2_design


def add(rig, design):
    return add_controller(rig, design, "f_h2_savgs_controller")


SCHEME = Scheme(name="f-h2-savgs", cars=("full",), add=add,
                design=lambda request: full_car_h2_design(request.weights or None),
                design_type=FullCarH2Design, weights_file="h2_full_car.yaml",
                measurements=MEASUREMENTS,
                summary="F-SAVGS's measurements and links with an H2 controller on its own plant")
