"""``f-h2-preview-savgs`` (ours, issue 22): F-H2-SAVGS with wheelbase preview.

The same measurements, integrators, washout and saturation as F-SAVGS (its ``add_controller``);
the controller is the H2 design whose road model delays the front roads by a wheelbase / V into the
rear ones (:mod:`savgs_drake.synthesis.h2_preview`, ``h2_preview_full_car.yaml``): its estimator
infers the front corners' road from their measurements and the rear corners act on it on time.
It needs no sensor beyond F-SAVGS's, only the speed: the design is for the road's speed
(``speed_dependent``; ``design_speed_kmh`` of the file when a request names none).
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes.f_savgs import MEASUREMENTS, add_controller

from savgs_drake.synthesis.h2_full_car import FullCarH2Design
from savgs_drake.synthesis.recipes import full_car_preview_design


def add(rig, design):
    return add_controller(rig, design, "f_h2_preview_savgs_controller")


SCHEME = Scheme(name="f-h2-preview-savgs", cars=("full",), add=add,
                design=lambda request: full_car_preview_design(request.weights or None,
                                                               speed_kmh=request.speed_kmh),
                speed_dependent=True,
                design_type=FullCarH2Design, weights_file="h2_preview_full_car.yaml",
                measurements=MEASUREMENTS,
                summary="F-H2-SAVGS whose rear corners act on the front corners' road a wheelbase later")
