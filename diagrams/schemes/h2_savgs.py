"""``h2-savgs`` (ours, issue 22): the quarter car's H2 (LQG) controller.

As QA-SAVGS (the PMSM actuator and inner position loop follow an integrated, saturated link
reference from the sprung acceleration and the suspension deflection), with the controller of
the H2 bound's frontier at the rms link rate of ``h2_quarter_car.yaml``
(:func:`savgs_drake.synthesis.recipes.h2_savgs_design`, on the same synthesis plant as QA-SAVGS
and the bound). The reference leaks back to the trim with the design's washout, which the
synthesis plant carries too.
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.systems.hinf_controller import make_hinf_link_reference

from savgs_drake.synthesis.h2_design import H2Design
from savgs_drake.synthesis.recipes import h2_savgs_design

MEASUREMENTS = ("sprung_acceleration_m_per_s2", "suspension_deflection_m")


def design(request):
    return h2_savgs_design(request.corner, request.weights or None)


def add(rig, design):
    lo, hi = rig.reference_range_rad
    ref = rig.add("h2_savgs_controller", make_hinf_link_reference(
        design.K, time_step_s=rig.time_step_s,
        trim_outputs=[0.0, rig.trim.outputs["suspension_deflection_m"]],
        trim_angle_rad=rig.trim_angle_rad, angle_min_rad=lo, angle_max_rad=hi,
        washout_hz=design.weights.link_washout_hz))
    for name in MEASUREMENTS:
        rig.connect(rig.measurement(name), ref.GetInputPort(name))
    return ref.GetOutputPort("link_angle_reference_rad")


SCHEME = Scheme(name="h2-savgs", cars=("quarter",), add=add, design=design, design_type=H2Design,
                weights_file="h2_quarter_car.yaml", measurements=MEASUREMENTS,
                summary="H2 (LQG) on the sprung acceleration and suspension deflection, from the "
                        "H2 bound's frontier")
