"""``q1-savgs`` (seed 4.4.2, method 1): the quarter-car H-infinity design repeated at each corner.

Each corner's PMSM actuator and inner position loop follow the integrated output of its axle's
chapter-4 design (our front and rear corner linearisations, each with its road-equivalent damper),
fed by that corner's sprung acceleration and suspension deflection; the four controllers run side
by side as one discrete system.
"""

import control
from pydrake.systems.primitives import Multiplexer
from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.systems.hinf_controller import make_hinf_link_reference

from savgs_drake.synthesis.recipes import AxleDesigns, q1_savgs_design

SIGNALS = ("sprung_acceleration_m_per_s2", "suspension_deflection_m")
CORNER_PORTS = tuple(f"{c}_{s}" for c in ("front_left", "front_right", "rear_left", "rear_right")
                     for s in SIGNALS)


def add(rig, design):
    """The four corners' controllers as one block-diagonal discrete system (``control.append``),
    each on its corner's measurements."""
    lo, hi = rig.reference_range_rad
    designs = [design.of(c) for c in rig.corners]
    names = [f"{c}_{s}" for c in rig.corners for s in SIGNALS]
    ref = rig.add("q1_savgs_hinf", make_hinf_link_reference(
        control.append(*(d.K for d in designs)), time_step_s=rig.time_step_s,
        trim_outputs=[rig.trim.outputs[n] if n.endswith("suspension_deflection_m") else 0.0
                      for n in names],
        trim_angle_rad=rig.trim_angle_rad, angle_min_rad=lo, angle_max_rad=hi,
        washout_hz=[d.weights.link_washout_hz for d in designs], input_names=names,
        output_names=[f"{c}_link_angle_reference_rad" for c in rig.corners]))
    for name in names:
        rig.connect(rig.measurement(name), ref.GetInputPort(name))
    refs = rig.add("link_angle_references", Multiplexer(rig.n))
    for k, c in enumerate(rig.corners):
        rig.connect(ref.GetOutputPort(f"{c}_link_angle_reference_rad"), refs.get_input_port(k))
    return refs.get_output_port()


SCHEME = Scheme(name="q1-savgs", cars=("full",), add=add, design=lambda request: q1_savgs_design(),
                design_type=AxleDesigns, weights_file="hinf_quarter_car.yaml", measurements=CORNER_PORTS,
                summary="each axle's quarter-car H-infinity design at its two corners")
