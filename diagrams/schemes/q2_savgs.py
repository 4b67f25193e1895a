"""``q2-savgs`` (seed Table 3.7): each axle's design on its hand-derived QECL.

Per corner, its axle's QECL design from [sprung acceleration, suspension deflection] to the
equivalent link rate v (z_lin rate = -alpha_trim v), through alpha^-1 at the present angle
(:class:`LinkConversion`), integrated (with the design's washout) and saturated into the link
reference.
"""

import control
import numpy as np
from pydrake.systems.primitives import MatrixGain, Multiplexer
from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes._parts import add_conversion_and_references
from savgs_drake.diagrams.schemes.q1_savgs import CORNER_PORTS
from savgs_drake.systems.hinf_controller import discrete_controller

from savgs_drake.synthesis.recipes import Q2SavgsDesign, q2_savgs_design


def add(rig, design):
    """The four corners' controllers as one block-diagonal discrete system (``control.append``),
    each on its corner's measurements, then -alpha_trim per corner into z_lin rates."""
    conv, references = add_conversion_and_references(
        rig, design.tables, washout_hz=design.hinf["rear"].weights.link_washout_hz)
    names = [f"{c}_{s}" for c in rig.corners
             for s in ("sprung_acceleration_m_per_s2", "suspension_deflection_m")]
    K = rig.add("q2_savgs_hinf", discrete_controller(
        control.append(*(design.hinf[rig.axle(c)].K for c in rig.corners)),
        time_step_s=rig.time_step_s,
        input_offsets=[rig.trim.outputs[n] if n.endswith("suspension_deflection_m") else 0.0
                       for n in names]))
    meas = rig.add("q2_measurements", Multiplexer(len(names)))
    for k, name in enumerate(names):
        rig.connect(rig.measurement(name), meas.get_input_port(k))
    rig.connect(meas.get_output_port(), K.get_input_port())
    to_zlin = rig.add("equivalent_rates", MatrixGain(np.diag(
        [-design.alpha_trim[rig.axle(c)] for c in rig.corners])))
    rig.connect(K.get_output_port(), to_zlin.get_input_port())
    rig.connect(to_zlin.get_output_port(), conv.GetInputPort("z_lin_rate_m_per_s"))
    return references


SCHEME = Scheme(name="q2-savgs", cars=("full",), add=add, design=lambda request: q2_savgs_design(),
                design_type=Q2SavgsDesign, weights_file="hinf_quarter_car.yaml", measurements=CORNER_PORTS,
                summary="each axle's H-infinity design on its hand-derived QECL")
