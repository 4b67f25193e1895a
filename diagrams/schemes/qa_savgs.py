"""``qa-savgs`` (seed 4.3-4.4, Fig 4.1): the quarter car's H-infinity controller.

The corner is driven by its PMSM actuator and inner position loop; their reference is the
integrated, saturated output of the H-infinity controller from the sprung acceleration and the
suspension deflection (:func:`make_hinf_link_reference`, with the design's link washout). The
design (:func:`savgs_drake.synthesis.recipes.quarter_car_design`) is on our linearisation of the
corner at 90 deg with its road-equivalent damper.
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.systems.hinf_controller import make_hinf_link_reference

from savgs_drake.synthesis.hinf import HinfDesign
from savgs_drake.synthesis.recipes import quarter_car_design

MEASUREMENTS = ("sprung_acceleration_m_per_s2", "suspension_deflection_m")


def design(request):
    return quarter_car_design(request.corner, request.weights or None)


def add(rig, design):
    lo, hi = rig.reference_range_rad
    ref = rig.add("qa_savgs_hinf", make_hinf_link_reference(
        design.K, time_step_s=rig.time_step_s,
        trim_outputs=[0.0, rig.trim.outputs["suspension_deflection_m"]],
        trim_angle_rad=rig.trim_angle_rad, angle_min_rad=lo, angle_max_rad=hi,
        washout_hz=design.weights.link_washout_hz))
    for name in MEASUREMENTS:
        rig.connect(rig.measurement(name), ref.GetInputPort(name))
    return ref.GetOutputPort("link_angle_reference_rad")


SCHEME = Scheme(name="qa-savgs", cars=("quarter",), add=add, design=design, design_type=HinfDesign,
                weights_file="hinf_quarter_car.yaml", measurements=MEASUREMENTS,
                summary="H-infinity on the corner's sprung acceleration and suspension deflection")
