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
from pydrake.systems.primitives import AffineSystem, Demultiplexer, Multiplexer, Saturation


def make_hinf_link_reference(K, *, time_step_s: float, trim_outputs, trim_angle_rad,
                             angle_min_rad: float, angle_max_rad: float, washout_hz: float = 0.0,
                             input_names=("sprung_acceleration_m_per_s2", "suspension_deflection_m"),
                             output_names=("link_angle_reference_rad",)):
    """``K``: python-control StateSpace from the measurements ``input_names`` (SI deviations from
    the trim values ``trim_outputs``) to link rates (rad/s), one per name in ``output_names``.
    Each rate is integrated (leaking back to ``trim_angle_rad`` with ``washout_hz`` > 0) and
    saturated to [angle_min_rad, angle_max_rad]. Returns the Diagram."""
    A, B, C, D = (np.asarray(M, float) for M in (K.A, K.B, K.C, K.D))
    if np.abs(D).max() > 0:
        raise ValueError("the controller must be strictly proper (D = 0)")
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    if m != len(input_names) or p != len(output_names):
        raise ValueError(f"controller is {p}x{m}, names are {len(output_names)}x{len(input_names)}")
    leak = -2 * np.pi * washout_hz * np.eye(p)
    Aa = np.block([[A, np.zeros((n, p))], [C, leak]])
    Ba = np.vstack([B, np.zeros((p, m))])
    M = np.zeros((n + p + m, n + p + m))
    M[:n + p, :n + p] = Aa * time_step_s
    M[:n + p, n + p:] = Ba * time_step_s
    E = sla.expm(M)
    Ad, Bd = E[:n + p, :n + p], E[:n + p, n + p:]
    Cd = np.hstack([np.zeros((p, n)), np.eye(p)])
    y0 = np.asarray(trim_outputs, float)
    theta0 = np.broadcast_to(np.asarray(trim_angle_rad, float), (p,)).copy()
    system = AffineSystem(Ad, Bd, -Bd @ y0, Cd, np.zeros((p, m)), theta0, time_step_s)
    builder = DiagramBuilder()
    affine = builder.AddNamedSystem("hinf_controller_and_integrators", system)
    mux = builder.AddNamedSystem("measurements", Multiplexer(m))
    sat = builder.AddNamedSystem("link_angle_saturation",
                                 Saturation([angle_min_rad] * p, [angle_max_rad] * p))
    demux = builder.AddNamedSystem("link_angle_references", Demultiplexer(p, 1))
    builder.Connect(mux.get_output_port(), affine.get_input_port())
    builder.Connect(affine.get_output_port(), sat.get_input_port())
    builder.Connect(sat.get_output_port(), demux.get_input_port())
    for k, name in enumerate(input_names):
        builder.ExportInput(mux.get_input_port(k), name)
    for k, name in enumerate(output_names):
        builder.ExportOutput(demux.get_output_port(k), name)
    diagram = builder.Build()
    diagram.set_name("hinf_link_reference")
    return diagram
