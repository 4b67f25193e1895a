"""The QA-SAVGS outer controller as a Drake system: H-infinity controller, integrator, saturation.

.. pydrake_system::

    name: HinfLinkReference
    input_ports:
    - sprung_acceleration_m_per_s2
    - suspension_deflection_m
    output_ports:
    - link_angle_reference_rad

Seed Fig 4.1: the controller K (from [sprung acceleration, suspension deflection] deviations from
the trim to link rate) is followed by an integrator giving the link angle reference, saturated to
the design range. An optional washout (ours) pulls the reference slowly back to the trim angle.
Controller and integrator are discretised together with a zero-order hold at the
plant step (exact for the held samples) into one Drake discrete ``AffineSystem`` whose offsets
remove the trim values; a Drake ``Saturation`` follows. K is strictly proper, so the reference does
not feed through from the measurements (no algebraic loop with the plant's acceleration output).
"""

import numpy as np
import scipy.linalg as sla
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import AffineSystem, Multiplexer, Saturation


def make_hinf_link_reference(K, *, time_step_s: float, trim_outputs, trim_angle_rad: float,
                             angle_min_rad: float, angle_max_rad: float, washout_hz: float = 0.0):
    """``K``: python-control StateSpace, inputs [acc, deflection] (SI), output link rate (rad/s).
    ``trim_outputs``: [acc, deflection] at the trim. ``washout_hz`` > 0 makes the integrator leak
    back to the trim angle: theta_ref' = u - 2 pi washout_hz (theta_ref - theta_trim).
    Returns the Diagram."""
    A, B, C, D = (np.asarray(M, float) for M in (K.A, K.B, K.C, K.D))
    if np.abs(D).max() > 0:
        raise ValueError("the controller must be strictly proper (D = 0)")
    n, m = A.shape[0], B.shape[1]
    # Augment the integrator: theta_dot = C x.
    Aa = np.block([[A, np.zeros((n, 1))], [C, -2 * np.pi * washout_hz * np.ones((1, 1))]])
    Ba = np.vstack([B, np.zeros((1, m))])
    M = np.zeros((n + 1 + m, n + 1 + m))
    M[:n + 1, :n + 1] = Aa * time_step_s
    M[:n + 1, n + 1:] = Ba * time_step_s
    E = sla.expm(M)
    Ad, Bd = E[:n + 1, :n + 1], E[:n + 1, n + 1:]
    Cd = np.zeros((1, n + 1))
    Cd[0, n] = 1.0
    y0 = np.asarray(trim_outputs, float)
    system = AffineSystem(Ad, Bd, -Bd @ y0, Cd, np.zeros((1, m)), [trim_angle_rad], time_step_s)
    builder = DiagramBuilder()
    affine = builder.AddNamedSystem("hinf_controller_and_integrator", system)
    mux = builder.AddNamedSystem("measurements", Multiplexer(2))
    sat = builder.AddNamedSystem("link_angle_saturation",
                                 Saturation([angle_min_rad], [angle_max_rad]))
    builder.Connect(mux.get_output_port(), affine.get_input_port())
    builder.Connect(affine.get_output_port(), sat.get_input_port())
    builder.ExportInput(mux.get_input_port(0), "sprung_acceleration_m_per_s2")
    builder.ExportInput(mux.get_input_port(1), "suspension_deflection_m")
    builder.ExportOutput(sat.get_output_port(), "link_angle_reference_rad")
    diagram = builder.Build()
    diagram.set_name("hinf_link_reference")
    return diagram
