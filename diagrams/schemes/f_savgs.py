"""``f-savgs`` (seed 5.2-5.3): one full-car H-infinity controller.

From the four suspension deflections and the heave, pitch and roll accelerations to the four link
rates, integrated (with the design's washout) and saturated into the four link references; the
design (:func:`savgs_drake.synthesis.recipes.full_car_design`) is on our FCL with the seed 5.3.2
weights.
"""

from pydrake.systems.primitives import Multiplexer
from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.systems.hinf_controller import make_hinf_link_reference

from savgs_drake.synthesis.hinf_full_car import FullCarDesign
from savgs_drake.synthesis.recipes import full_car_design

CORNERS = ("front_left", "front_right", "rear_left", "rear_right")
BODY = ("heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2", "roll_acceleration_rad_per_s2")
MEASUREMENTS = tuple(f"{c}_suspension_deflection_m" for c in CORNERS) + BODY


def add(rig, design):
    return add_controller(rig, design, "f_savgs_hinf")


def add_controller(rig, design, name, measurements=MEASUREMENTS):
    """The full-car controller ``design.K`` on ``measurements`` (deviations from the trim: a
    suspension deflection's trim value, zero for the rest), integrated with
    ``design.weights.link_washout_hz`` and saturated into the four link references, added as
    ``name``; returns the references' output port (F-SAVGS's and the H2 designs' wiring)."""
    lo, hi = rig.reference_range_rad
    trim = [rig.trim.outputs[n] if "suspension" in n else 0.0 for n in measurements]
    refs = rig.add("link_angle_references", Multiplexer(rig.n))
    ref = rig.add(name, make_hinf_link_reference(
        design.K, time_step_s=rig.time_step_s, trim_outputs=trim, trim_angle_rad=rig.trim_angle_rad,
        angle_min_rad=lo, angle_max_rad=hi, washout_hz=design.weights.link_washout_hz,
        input_names=list(measurements),
        output_names=[f"{c}_link_angle_reference_rad" for c in rig.corners]))
    for name in measurements:
        rig.connect(rig.measurement(name), ref.GetInputPort(name))
    for k, c in enumerate(rig.corners):
        rig.connect(ref.GetOutputPort(f"{c}_link_angle_reference_rad"), refs.get_input_port(k))
    return refs.get_output_port()


SCHEME = Scheme(name="f-savgs", cars=("full",), add=add,
                design=lambda request: full_car_design(request.weights or None),
                design_type=FullCarDesign, weights_file="hinf_full_car.yaml", measurements=MEASUREMENTS,
                summary="one full-car H-infinity controller on the FCL (deflections, body accelerations)")
