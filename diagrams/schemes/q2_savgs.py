"""``q2-savgs`` (seed Table 3.7): each axle's design on its hand-derived QECL.

Per corner, its axle's QECL design from [sprung acceleration, suspension deflection] to the
equivalent link rate v (z_lin rate = -alpha_trim v), through alpha^-1 at the present angle
(:class:`LinkConversion`), integrated (with the design's washout) and saturated into the link
reference.
"""

from pydrake.systems.primitives import Gain, Multiplexer
from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes._parts import add_conversion_and_references
from savgs_drake.diagrams.schemes.q1_savgs import CORNER_PORTS
from savgs_drake.systems.hinf_controller import discrete_controller

from savgs_drake.synthesis.recipes import Q2SavgsDesign, q2_savgs_design


def add(rig, design):
    conv, references = add_conversion_and_references(
        rig, design.tables, washout_hz=design.hinf["rear"].weights.link_washout_hz)
    zlin_rates = rig.add("z_lin_rate_commands", Multiplexer(rig.n))
    for k, c in enumerate(rig.corners):
        axle = rig.axle(c)
        K = rig.add(f"{c}_q2_hinf", discrete_controller(
            design.hinf[axle].K, time_step_s=rig.time_step_s,
            input_offsets=[0.0, rig.trim.outputs[f"{c}_suspension_deflection_m"]]))
        meas = rig.add(f"{c}_q2_measurements", Multiplexer(2))
        rig.connect(rig.measurement(f"{c}_sprung_acceleration_m_per_s2"), meas.get_input_port(0))
        rig.connect(rig.measurement(f"{c}_suspension_deflection_m"), meas.get_input_port(1))
        rig.connect(meas.get_output_port(), K.get_input_port())
        to_zlin = rig.add(f"{c}_equivalent_rate", Gain(-design.alpha_trim[axle], 1))
        rig.connect(K.get_output_port(), to_zlin.get_input_port())
        rig.connect(to_zlin.get_output_port(), zlin_rates.get_input_port(k))
    rig.connect(zlin_rates.get_output_port(), conv.GetInputPort("z_lin_rate_m_per_s"))
    return references


SCHEME = Scheme(name="q2-savgs", cars=("full",), add=add, design=lambda request: q2_savgs_design(),
                design_type=Q2SavgsDesign, weights_file="hinf_quarter_car.yaml", measurements=CORNER_PORTS,
                summary="each axle's H-infinity design on its hand-derived QECL")
