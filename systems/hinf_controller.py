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
                             angle_min_rad: float, angle_max_rad: float, washout_hz=0.0,
                             input_names=("sprung_acceleration_m_per_s2", "suspension_deflection_m"),
                             output_names=("link_angle_reference_rad",)):
    """``K``: python-control StateSpace from the measurements ``input_names`` (SI deviations from
    the trim values ``trim_outputs``) to link rates (rad/s), one per name in ``output_names``.
    Each rate is integrated (leaking back to ``trim_angle_rad`` with ``washout_hz`` > 0, one value
    or one per output) and saturated to [angle_min_rad, angle_max_rad]. Returns the Diagram.
    Several controllers side by side are one ``K`` (``control.append``): one discrete system and
    one event per step instead of one each."""
    A, B, C = _strictly_proper(K)
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    if m != len(input_names) or p != len(output_names):
        raise ValueError(f"controller is {p}x{m}, names are {len(output_names)}x{len(input_names)}")
    leak = -2 * np.pi * np.diag(np.broadcast_to(np.asarray(washout_hz, float), (p,)))
    Aa = np.block([[A, np.zeros((n, p))], [C, leak]])
    Ba = np.vstack([B, np.zeros((p, m))])
    Ad, Bd = zoh(Aa, Ba, time_step_s)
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


def _strictly_proper(K):
    """(A, B, C) of the controller ``K``; ValueError unless D = 0 (no feedthrough from the
    measurements, so no algebraic loop with the plant's acceleration outputs)."""
    A, B, C, D = (np.asarray(M, float) for M in (K.A, K.B, K.C, K.D))
    if np.abs(D).max() > 0:
        raise ValueError("the controller must be strictly proper (D = 0)")
    return A, B, C


def zoh(A, B, time_step_s):
    """Zero-order-hold discretisation (exact for inputs held over the step)."""
    n, m = A.shape[0], B.shape[1]
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = A * time_step_s, B * time_step_s
    E = sla.expm(M)
    return E[:n, :n], E[:n, n:]


def discrete_controller(K, *, time_step_s: float, input_offsets) -> AffineSystem:
    """The strictly proper controller ``K`` (python-control StateSpace) sampled at the plant step
    (zero-order hold) as a Drake discrete ``AffineSystem`` from the measurements, minus their trim
    values ``input_offsets``, to its outputs."""
    A, B, C = _strictly_proper(K)
    Ad, Bd = zoh(A, B, time_step_s)
    y0 = np.asarray(input_offsets, float)
    return AffineSystem(Ad, Bd, -Bd @ y0, C, np.zeros((C.shape[0], B.shape[1])),
                        np.zeros(C.shape[0]), time_step_s)


def link_angle_integrator(n: int, *, time_step_s: float, trim_angle_rad: float,
                          angle_min_rad: float, angle_max_rad: float, washout_hz: float = 0.0):
    """Link rate references (n) -> link angle references (n): a discrete integrator of the
    deviation from the trim angle (forward Euler at the plant step; the state starts at zero, the
    trim; leaking back to it at ``washout_hz``) and a Drake ``Saturation`` to the design range."""
    builder = DiagramBuilder()
    integ = builder.AddNamedSystem("link_rate_integrators", AffineSystem(
        np.exp(-2 * np.pi * washout_hz * time_step_s) * np.eye(n), time_step_s * np.eye(n),
        np.zeros(n), np.eye(n), np.zeros((n, n)),
        np.full(n, trim_angle_rad), time_step_s))
    sat = builder.AddNamedSystem("link_angle_saturation",
                                 Saturation([angle_min_rad] * n, [angle_max_rad] * n))
    builder.Connect(integ.get_output_port(), sat.get_input_port())
    builder.ExportInput(integ.get_input_port(), "link_rate_reference_rad_per_s")
    builder.ExportOutput(sat.get_output_port(), "link_angle_reference_rad")
    diagram = builder.Build()
    diagram.set_name("link_angle_integrator")
    return diagram
