"""``fuzzy-savgs`` (ours, issue 22; seed 8.2 names fuzzy control): the quarter car's link driven
by a Sugeno blend of skyhook and groundhook laws.

As QA-SAVGS the PMSM actuator and inner position loop follow a link-angle reference made from the
sprung acceleration and the suspension deflection; here the reference comes from
:class:`savgs_drake.systems.fuzzy_link_reference.FuzzyLinkReference`, its gains, memberships and
rules the data of ``fuzzy_quarter_car.yaml`` (the "design": loaded, nothing synthesised).
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes._parts import CORNER_MEASUREMENTS as MEASUREMENTS
from savgs_drake.systems.fuzzy_link_reference import FuzzyLinkReference

from savgs_drake.params import FuzzyBlend, load_fuzzy_blend


def add(rig, design):
    lo, hi = rig.reference_range_rad
    ref = rig.add("fuzzy_savgs_controller", FuzzyLinkReference(
        design, time_step_s=rig.time_step_s,
        trim_deflection_m=rig.trim.outputs["suspension_deflection_m"],
        trim_angle_rad=rig.trim_angle_rad, angle_min_rad=lo, angle_max_rad=hi))
    for name in MEASUREMENTS:
        rig.connect(rig.measurement(name), ref.GetInputPort(name))
    rig.log("skyhook_share", ref.GetOutputPort("skyhook_share"))
    return ref.GetOutputPort("link_angle_reference_rad")


SCHEME = Scheme(name="fuzzy-savgs", cars=("quarter",), add=add,
                design=lambda request: load_fuzzy_blend(request.weights or None),
                design_type=FuzzyBlend, weights_file="fuzzy_quarter_car.yaml",
                measurements=MEASUREMENTS,
                summary="a Sugeno blend of skyhook and groundhook link-rate laws (rules as data)")
