"""``q1-savgs`` (seed 4.4.2, method 1): the quarter-car H-infinity design repeated at each corner.

Each corner's PMSM actuator and inner position loop follow the integrated output of its axle's
chapter-4 design (our front and rear corner linearisations, each with its road-equivalent damper),
fed by that corner's sprung acceleration and suspension deflection.
"""

from pydrake.systems.primitives import Multiplexer
from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.systems.hinf_controller import make_hinf_link_reference

from savgs_drake.synthesis.recipes import AxleDesigns, q1_savgs_design

SIGNALS = ("sprung_acceleration_m_per_s2", "suspension_deflection_m")
CORNER_PORTS = tuple(f"{c}_{s}" for c in ("front_left", "front_right", "rear_left", "rear_right")
                     for s in SIGNALS)


def add(rig, design):
    lo, hi = rig.reference_range_rad
    refs = rig.add("link_angle_references", Multiplexer(rig.n))
    for k, c in enumerate(rig.corners):
        d = design.of(c)
        ref = rig.add(f"{c}_hinf", make_hinf_link_reference(
            d.K, time_step_s=rig.time_step_s,
            trim_outputs=[0.0, rig.trim.outputs[f"{c}_suspension_deflection_m"]],
            trim_angle_rad=rig.trim_angle_rad, angle_min_rad=lo, angle_max_rad=hi,
            washout_hz=d.weights.link_washout_hz))
        for name in SIGNALS:
            rig.connect(rig.measurement(f"{c}_{name}"), ref.GetInputPort(name))
        rig.connect(ref.GetOutputPort("link_angle_reference_rad"), refs.get_input_port(k))
    return refs.get_output_port()


SCHEME = Scheme(name="q1-savgs", cars=("full",), add=add, design=lambda request: q1_savgs_design(),
                design_type=AxleDesigns, weights_file="hinf_quarter_car.yaml", measurements=CORNER_PORTS,
                summary="each axle's quarter-car H-infinity design at its two corners")
