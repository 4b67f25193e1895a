"""``h2-savgs`` (ours, issue 22): the quarter car's H2 (LQG) controller.

As QA-SAVGS (the PMSM actuator and inner position loop follow an integrated, saturated link
reference from the sprung acceleration and the suspension deflection), with the controller of
the H2 bound's frontier at the rms link rate of ``h2_quarter_car.yaml``
(:func:`savgs_drake.synthesis.recipes.h2_savgs_design`, on the same synthesis plant as QA-SAVGS
and the bound). The reference leaks back to the trim with the design's washout, which the
synthesis plant carries too.
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes._parts import CORNER_MEASUREMENTS as MEASUREMENTS
from savgs_drake.diagrams.schemes._parts import add_corner_link_reference

from savgs_drake.synthesis.h2_design import H2Design
from savgs_drake.synthesis.recipes import h2_savgs_design


def design(request):
    return h2_savgs_design(request.corner, request.weights or None)


def add(rig, design):
    return add_corner_link_reference(rig, "h2_savgs_controller", design)


SCHEME = Scheme(name="h2-savgs", cars=("quarter",), add=add, design=design, design_type=H2Design,
                weights_file="h2_quarter_car.yaml", measurements=MEASUREMENTS,
                summary="H2 (LQG) on the sprung acceleration and suspension deflection, from the "
                        "H2 bound's frontier")
