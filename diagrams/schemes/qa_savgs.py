"""``qa-savgs`` (seed 4.3-4.4, Fig 4.1): the quarter car's H-infinity controller.

The corner is driven by its PMSM actuator and inner position loop; their reference is the
integrated, saturated output of the H-infinity controller from the sprung acceleration and the
suspension deflection (:func:`make_hinf_link_reference`, with the design's link washout). The
design (:func:`savgs_drake.synthesis.recipes.quarter_car_design`) is on our linearisation of the
corner at 90 deg with its road-equivalent damper.
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes._parts import CORNER_MEASUREMENTS as MEASUREMENTS
from savgs_drake.diagrams.schemes._parts import add_corner_link_reference

from savgs_drake.synthesis.hinf import HinfDesign
from savgs_drake.synthesis.recipes import quarter_car_design


def design(request):
    return quarter_car_design(request.corner, request.weights or None)


def robust(design, request, uncertainty):
    """The controller on the corner's QECL (its road-equivalent damper, as the design's)."""
    from savgs_drake.analysis.robust import quarter_car_case
    from savgs_drake.linear.qecl import corner_qecl
    from savgs_drake.synthesis.recipes import design_corner

    return quarter_car_case("qa-savgs", design, corner_qecl(design_corner(request.corner)).parameters,
                            uncertainty)


def add(rig, design):
    return add_corner_link_reference(rig, "qa_savgs_hinf", design)


SCHEME = Scheme(name="qa-savgs", cars=("quarter",), add=add, design=design, design_type=HinfDesign,
                robust=robust, weights_file="hinf_quarter_car.yaml", measurements=MEASUREMENTS,
                summary="H-infinity on the corner's sprung acceleration and suspension deflection")
