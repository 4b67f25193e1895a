"""The corner Diagram: ports, SDF data, static equilibrium and free response through its ports."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from savgs_drake.systems.corner_plant import make_corner_plant, render_sdf

from savgs_drake.analysis.trim import holding_torque_setter, trim_context, zero_inputs
from savgs_drake.params import GRAVITY_M_PER_S2, HARDPOINT_NAMES

OUTPUTS = ["sprung_acceleration_m_per_s2", "sprung_height_m", "suspension_deflection_m",
           "suspension_deflection_rate_m_per_s", "tyre_deflection_m", "tyre_force_N",
           "link_angle_rad", "link_speed_rad_per_s", "strut_length_m", "strut_rate_m_per_s",
           "strut_force_N"]


@pytest.mark.parametrize("drive, command", [("torque", "link_torque_Nm"),
                                            ("velocity", "link_rate_rad_per_s")])
def test_ports_have_documented_names_and_sizes(corner_params, drive, command):
    diagram, handles = make_corner_plant(corner_params["rear"], link_drive=drive)
    inputs = [diagram.get_input_port(i).get_name() for i in range(diagram.num_input_ports())]
    assert inputs == ["road_height_m", "road_height_rate_m_per_s", "external_force_N", command]
    for i in range(diagram.num_input_ports()):
        assert diagram.get_input_port(i).size() == 1
    for name in OUTPUTS:
        assert diagram.GetOutputPort(name).size() == 1
    assert diagram.GetOutputPort("state").size() == 10
    # Only the single link is actuated; every passive joint declared effort 0.
    assert handles.plant.num_actuators() == 1
    assert handles.plant.num_constraints() == 1


# How often each hardpoint's "y z" appears in the rendered SDF, by the elements that place it
# (savgs_corner.sdf and savgs_corner_upper_wishbone.sdf.in, filled by render_sdf):
# A the lower_wishbone_pivot pose; B the lower_ball_joint pose; C the upper_wishbone_pivot pose;
# D both ends of the ball constraint (p_AP on the upper wishbone, p_BQ on the hub: every body frame
# is frame S at q = 0); E none (a strut force-element point, not in the SDF); G twice, the
# single_link's inertial pose (its CM is at its pivot) and the single_link_pivot pose; H twice, the
# hub's inertial pose (the hub's mass is lumped at the wheel centre) and the tyre visual on it.
# With the C-D bushing there is no upper wishbone fragment (no C, no D), and half the upper wishbone's
# mass is lumped at D on the hub, so the hub's CM leaves H: H only in the tyre visual.
SDF_HARDPOINT_COUNTS = {
    "ball": {"A": 1, "B": 1, "C": 1, "D": 2, "E": 0, "G": 2, "H": 2},
    "bushing": {"A": 1, "B": 1, "C": 0, "D": 0, "E": 0, "G": 2, "H": 1},
}


@pytest.mark.parametrize("loop_closure", sorted(SDF_HARDPOINT_COUNTS))
def test_sdf_places_each_hardpoint_where_the_template_says(corner_name, corner_params,
                                                           loop_closure):
    params = corner_params[corner_name]
    text = render_sdf(params, loop_closure=loop_closure)
    expected = SDF_HARDPOINT_COUNTS[loop_closure]
    assert set(expected) == set(HARDPOINT_NAMES)
    for name in HARDPOINT_NAMES:
        y, z = getattr(params.hardpoints_m, name)
        assert text.count(f"{float(y)!r} {float(z)!r}") == expected[name], name
    # The template itself carries no coordinates: every number is a placeholder.
    from savgs_drake.params import models_dir

    template = "".join((models_dir() / f).read_text() for f in
                       ("savgs_corner.sdf", "savgs_corner_upper_wishbone.sdf.in"))
    # E is used by the suspension forces, not the SDF; H enters as the hub's centre of mass.
    for name in HARDPOINT_NAMES:
        if name not in ("E", "H"):
            assert f"${{{name}_y}}" in template, name
    assert "${hub_cm_y}" in template


def test_design_pose_is_static_with_tyre_carrying_the_weight(corner_name, corner_params):
    params = corner_params[corner_name]
    diagram, handles = make_corner_plant(params, link_drive="torque")
    context = diagram.CreateDefaultContext()
    zero_inputs(diagram, context)
    trim = trim_context(diagram, context, handles, 90.0, holding_torque_setter(diagram, handles))
    weight = params.supported_mass_kg * GRAVITY_M_PER_S2
    assert diagram.GetOutputPort("tyre_force_N").Eval(context)[0] == pytest.approx(weight, rel=1e-9)
    assert abs(diagram.GetOutputPort("sprung_acceleration_m_per_s2").Eval(context)[0]) < 1e-8
    # Moment balance on the link: holding torque = strut force x lever arm of F about G.
    x0 = trim.state.copy()
    Simulator(diagram, context).AdvanceTo(1.0)
    np.testing.assert_allclose(handles.plant.GetPositionsAndVelocities(
        handles.plant.GetMyContextFromRoot(context)), x0, atol=1e-9)


def test_road_step_settles_to_the_same_deflections(corner_params):
    """A 2 cm road step lifts the whole corner by 2 cm and leaves the deflections unchanged.

    The link is held by the ideal velocity drive at zero rate (a constant torque would not hold
    it: the strut load changes during the transient)."""
    params = corner_params["rear"]
    diagram, handles = make_corner_plant(params, link_drive="velocity")
    context = diagram.CreateDefaultContext()
    zero_inputs(diagram, context)
    trim_context(diagram, context, handles, 90.0, holding_torque_setter(diagram, handles))
    before = {n: diagram.GetOutputPort(n).Eval(context)[0]
              for n in ("tyre_deflection_m", "suspension_deflection_m", "sprung_height_m")}
    diagram.GetInputPort("road_height_m").FixValue(context, [0.02])
    sim = Simulator(diagram, context)
    sim.AdvanceTo(0.05)
    peak_acc = abs(diagram.GetOutputPort("sprung_acceleration_m_per_s2").Eval(context)[0])
    sim.AdvanceTo(6.0)
    after = {n: diagram.GetOutputPort(n).Eval(context)[0] for n in before}
    assert peak_acc > 0.1  # it did move
    assert after["tyre_deflection_m"] == pytest.approx(before["tyre_deflection_m"], abs=1e-5)
    assert after["suspension_deflection_m"] == pytest.approx(before["suspension_deflection_m"],
                                                             abs=1e-5)
    assert after["sprung_height_m"] - before["sprung_height_m"] == pytest.approx(0.02, abs=1e-5)


def test_static_load_deflects_by_the_series_wheel_rate(corner_params):
    """500 N down on the body (nonlinear damper, link held): the body sinks by
    F / (k_eq k_t / (k_eq + k_t)), with k_eq from the plant's kinematics."""
    from savgs_drake.analysis.kinematics import equivalent_properties

    params = corner_params["front"]
    diagram, handles = make_corner_plant(params, link_drive="velocity", damper_model="nonlinear")
    context = diagram.CreateDefaultContext()
    zero_inputs(diagram, context)
    trim_context(diagram, context, handles, 90.0, holding_torque_setter(diagram, handles))
    z0 = diagram.GetOutputPort("sprung_height_m").Eval(context)[0]
    diagram.GetInputPort("external_force_N").FixValue(context, [-500.0])
    Simulator(diagram, context).AdvanceTo(4.0)
    drop = z0 - diagram.GetOutputPort("sprung_height_m").Eval(context)[0]
    k_eq = equivalent_properties(handles, 90.0, table_step_deg=90.0).k_eq_N_per_m
    k_t = params.tyre.stiffness_N_per_m
    assert abs(diagram.GetOutputPort("sprung_acceleration_m_per_s2").Eval(context)[0]) < 1e-3
    assert drop == pytest.approx(500.0 * (k_eq + k_t) / (k_eq * k_t), rel=0.03)


@pytest.mark.parametrize("kwargs, match", [
    (dict(link_drive="servo"), "link_drive"),
    (dict(damper_model="magic"), "damper_model"),
    (dict(time_step_s=0.1), "time_step_s"),
])
def test_bad_options_raise(corner_params, kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_corner_plant(corner_params["rear"], **kwargs)


@pytest.mark.parametrize("closure, constraints", [("bushing", 0), ("distance", 1)])
def test_other_loop_closures_trim_and_vibrate_like_the_ball(closure, constraints):
    """The measured options (``render_sdf``): the C-D bushing and the rigid C-D distance
    constraint, the upper wishbone's mass lumped at C and D. Same trim to 1e-4 and the body and
    wheel-hop modes within 0.1 % (the bushing adds a hub mode near 100 Hz)."""
    import numpy as np

    from savgs_drake.analysis.trim import trim
    from savgs_drake.linear.corner import linearise

    ball = trim("rear", 90.0, loop_closure="ball")
    other = trim("rear", 90.0, loop_closure=closure)
    assert other.handles.plant.num_constraints() == constraints
    assert not other.handles.plant.HasJointNamed("upper_wishbone_pivot")
    assert other.link_torque_Nm["rear"] == pytest.approx(ball.link_torque_Nm["rear"], rel=1e-4)
    assert other.tyre_force_N["rear"] == pytest.approx(ball.tyre_force_N["rear"], rel=1e-9)

    def modes_hz(loop_closure):
        ev = np.linalg.eigvals(linearise("rear", 90.0, loop_closure=loop_closure).A)
        ev = ev[(np.imag(ev) > 0) & (np.abs(ev) / (2 * np.pi) < 50.0)]
        return np.sort(np.abs(ev)) / (2 * np.pi)

    np.testing.assert_allclose(modes_hz(closure), modes_hz("ball"), rtol=1e-3)
