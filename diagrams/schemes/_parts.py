"""Wiring that several schemes share (not a scheme: the registry skips ``_`` modules)."""

import numpy as np
from pydrake.systems.primitives import Adder, ConstantVectorSource, MatrixGain, Multiplexer
from savgs_drake.systems.attitude_pid import AttitudePid
from savgs_drake.systems.hinf_controller import (
    discrete_controller,
    link_angle_integrator,
    make_hinf_link_reference,
)
from savgs_drake.systems.link_conversion import LinkConversion

PID_MEASUREMENTS = ("body_pose", "body_rate", "body_acceleration")
CORNER_MEASUREMENTS = ("sprung_acceleration_m_per_s2", "suspension_deflection_m")


def add_corner_link_reference(rig, name, design):
    """The quarter car's linear controller ``design.K`` (from :data:`CORNER_MEASUREMENTS`, deviations
    from the trim) integrated with ``design.weights.link_washout_hz`` and saturated into the link
    reference (:func:`make_hinf_link_reference`), added as ``name``; returns its output port."""
    lo, hi = rig.reference_range_rad
    ref = rig.add(name, make_hinf_link_reference(
        design.K, time_step_s=rig.time_step_s,
        trim_outputs=[0.0, rig.trim.outputs["suspension_deflection_m"]],
        trim_angle_rad=rig.trim_angle_rad, angle_min_rad=lo, angle_max_rad=hi,
        washout_hz=design.weights.link_washout_hz))
    for m in CORNER_MEASUREMENTS:
        rig.connect(rig.measurement(m), ref.GetInputPort(m))
    return ref.GetOutputPort("link_angle_reference_rad")


def add_conversion_and_references(rig, tables, *, washout_hz):
    """The alpha/beta :class:`LinkConversion` of the links (fed their angles) and, from its link
    rates, the integrated and saturated link-angle references; returns ``(conversion,
    references)``: the conversion's ``z_lin_rate_m_per_s`` input is the scheme's to drive, the
    references port is what the scheme returns."""
    lo, hi = rig.reference_range_rad
    conv = rig.add("link_conversion", LinkConversion([tables[rig.axle(c)] for c in rig.corners], lo, hi))
    rig.connect(rig.car.GetOutputPort("link_angle_rad"), conv.GetInputPort("link_angle_rad"))
    integ = rig.add("link_angle_integrator", link_angle_integrator(
        rig.n, time_step_s=rig.time_step_s, trim_angle_rad=rig.trim_angle_rad, angle_min_rad=lo,
        angle_max_rad=hi, washout_hz=washout_hz))
    rig.connect(conv.GetOutputPort("link_rate_rad_per_s"),
                integ.GetInputPort("link_rate_reference_rad_per_s"))
    return conv, integ.GetOutputPort("link_angle_reference_rad")


def add_attitude_pid(rig, gains):
    """The attitude PID (seed 7.1.2) on the body pose, rates and accelerations; returns the
    output port of its link references: the trim angle plus its increments, which it holds so
    that they stay in the inner loop's reference range."""
    lo, hi = rig.reference_range_rad
    tr, trim_rad = rig.trim, rig.trim_angle_rad
    pid = rig.add("attitude_pid", AttitudePid(
        gains, time_step_s=rig.time_step_s,
        trim_pose=[tr.outputs["heave_m"], tr.outputs["pitch_rad"], tr.outputs["roll_rad"]],
        increment_min_rad=lo - trim_rad, increment_max_rad=hi - trim_rad))
    for name in PID_MEASUREMENTS:
        rig.connect(rig.measurement(name), pid.GetInputPort(name))
    increments = pid.GetOutputPort("link_angle_reference_increment_rad")
    rig.log("link_angle_reference_increment_rad", increments,
            rig.per_corner("link_angle_reference_increment_rad"))
    mid = rig.add("trim_link_angles", ConstantVectorSource(np.full(rig.n, trim_rad)))
    total = rig.add("pid_link_angle_references", Adder(2, rig.n))
    rig.connect(mid.get_output_port(), total.get_input_port(0))
    rig.connect(increments, total.get_input_port(1))
    return total.get_output_port()


FE_MEASUREMENTS = ("suspension_deflection_rate_m_per_s", "body_rate", "body_acceleration")


def add_fe_loop(rig, design, z_lin_reference):
    """FE-SAVGS's loop (seed 6.3, Fig 6.8): the FECL controller of ``design`` (a
    :class:`savgs_drake.synthesis.recipes.FeSavgsDesign`) from [z_lin tracking errors, suspension
    extension rates at the wheels, heave/pitch/roll accelerations] to z_lin rate commands,
    alpha^-1 at each link, integrated and saturated; ``z_lin_reference(rig)`` adds the source of
    the four z_lin references (m) and returns its port (called once the conversion is in place,
    so the states keep the order of the first build). Returns the link-angle references."""
    n = rig.n
    conv, references = add_conversion_and_references(rig, design.tables, washout_hz=0.0)
    both = rig.add("z_lin_and_reference", Multiplexer([n, n]))
    rig.connect(z_lin_reference(rig), both.get_input_port(0))
    rig.connect(conv.GetOutputPort("z_lin_m"), both.get_input_port(1))
    err = rig.add("tracking_error", MatrixGain(np.hstack([np.eye(n), -np.eye(n)])))
    rig.connect(both.get_output_port(), err.get_input_port())
    # The FECL's dl_s' is between the body point above each wheel and the wheel; the plant's
    # sensor sits at the corner's sprung reference point S, laterally offset: remove S's roll part.
    offsets = []
    for c in rig.corners:
        p = rig.corner_params[c]
        mirror = 1.0 if c.endswith("left") else -1.0
        offsets.append(mirror * (p.sprung_cm_m[0] - p.hardpoints_m.H[0]))
    rates = rig.add("suspension_and_body_rates", Multiplexer([n, 3]))
    rig.connect(rig.measurement("suspension_deflection_rate_m_per_s"), rates.get_input_port(0))
    rig.connect(rig.measurement("body_rate"), rates.get_input_port(1))
    at_wheel = np.hstack([np.eye(n), np.zeros((n, 3))])
    at_wheel[:, n + 2] = -np.array(offsets)
    wheel = rig.add("suspension_rate_at_wheels", MatrixGain(at_wheel))
    rig.connect(rates.get_output_port(), wheel.get_input_port())
    meas = rig.add("fe_measurements", Multiplexer([n, n, 3]))
    rig.connect(err.get_output_port(), meas.get_input_port(0))
    rig.connect(wheel.get_output_port(), meas.get_input_port(1))
    rig.connect(rig.measurement("body_acceleration"), meas.get_input_port(2))
    K = rig.add("fe_savgs_hinf", discrete_controller(
        design.hinf.K, time_step_s=rig.time_step_s, input_offsets=np.zeros(2 * n + 3)))
    rig.connect(meas.get_output_port(), K.get_input_port())
    rig.connect(K.get_output_port(), conv.GetInputPort("z_lin_rate_m_per_s"))
    rig.log("z_lin_m", conv.GetOutputPort("z_lin_m"), rig.per_corner("z_lin_m"))
    return references
