"""Drake linearisation at the 90 deg trim: names, modes, reduction, finite differences, invariant
point (seed 4.3.1-4.3.2)."""

import numpy as np
import pytest
from savgs_drake.systems.corner_plant import make_corner_plant

from savgs_drake.analysis.kinematics import equivalent_properties
from savgs_drake.linear import lti, qecl
from savgs_drake.linear.corner import INPUT_NAMES, OUTPUT_NAMES, trimmed_harness
from savgs_drake.reporting.corners import reduction_error_db


def test_names_and_size(linear_corners):
    lin = linear_corners["rear"]
    assert lin.inputs == ["road_height_rate_m_per_s", "external_force_N", "link_rate_rad_per_s"]
    assert lin.outputs[:3] == ["tyre_deflection_m", "sprung_acceleration_m_per_s2",
                               "suspension_deflection_m"]
    assert lin.inputs == INPUT_NAMES and lin.outputs == OUTPUT_NAMES
    # Body, wheel hop (2 x 2) and the slow drift of the velocity-held link.
    assert lin.n_states == 5
    assert np.all(np.linalg.eigvals(lin.A).real < 0)


def test_reduced_matches_discrete_within_half_a_db_to_30_hz(corner_name, linear_corners):
    assert reduction_error_db(linear_corners[corner_name], 30.0) < 0.5


def test_modes_agree_with_the_two_mass_model_of_our_equivalent_properties(corner_name, corner_params,
                                                                          linear_corners):
    p = corner_params[corner_name]
    eq = equivalent_properties(make_corner_plant(p)[1], 90.0, table_step_deg=90.0)
    A, *_ = qecl.qecl(p.sprung_mass_kg, p.unsprung_mass_kg, eq.k_eq_N_per_m, eq.c_eq_Ns_per_m,
                      p.tyre.stiffness_N_per_m, p.tyre.damping_Ns_per_m)
    two = lti.modes(A, drop_zero=True)
    ours = [m for m in linear_corners[corner_name].modes() if m["frequency_hz"] > 0.1]
    for m, r in zip(ours, two, strict=True):
        assert m["frequency_hz"] == pytest.approx(r["frequency_hz"], rel=0.03)
        assert m["damping_ratio"] == pytest.approx(r["damping_ratio"], rel=0.05)


def test_invariant_point_of_acceleration_to_link_rate(corner_name, corner_params, linear_corners):
    """Sprung acceleration per link rate has its notch at sqrt(k_t / m_u) (seed 4.3.2)."""
    p = corner_params[corner_name]
    f = np.linspace(6.0, 20.0, 1401)
    G = np.abs(linear_corners[corner_name].frequency_response(f)[1, 2])
    f_notch = f[np.argmin(G)]
    assert f_notch == pytest.approx(np.sqrt(p.tyre.stiffness_N_per_m / p.unsprung_mass_kg)
                                    / (2 * np.pi), rel=0.05)
    # A real notch: at least 20 dB below the body-mode peak.
    peak = np.abs(linear_corners[corner_name].frequency_response(np.linspace(0.5, 5, 200))[1, 2])
    assert G.min() < 0.1 * peak.max()


def test_drake_linearisation_matches_central_differences(corner_params):
    from pydrake.systems.primitives import Linearize

    harness, context, _ = trimmed_harness(corner_params["rear"])
    lin = Linearize(harness, context, equilibrium_check_tolerance=1e-6)
    x0 = context.get_discrete_state_vector().CopyToVector()
    u_port = harness.get_input_port(0)
    u0 = u_port.Eval(context).copy()

    def step(x, u):
        ctx = context.Clone()
        ctx.SetDiscreteState(x)
        u_port.FixValue(ctx, u)
        return harness.EvalUniquePeriodicDiscreteUpdate(ctx).get_vector().CopyToVector()

    eps_x = 1e-7
    A_fd = np.column_stack([(step(x0 + eps_x * e, u0) - step(x0 - eps_x * e, u0)) / (2 * eps_x)
                            for e in np.eye(len(x0))])
    # Perturbations large enough to move the SAP solution beyond its convergence tolerance.
    eps_u = np.array([1e-6, 1e-3, 1e-2, 1e-6])
    B_fd = np.column_stack([(step(x0, u0 + eps_u[k] * e) - step(x0, u0 - eps_u[k] * e))
                            / (2 * eps_u[k]) for k, e in enumerate(np.eye(len(u0)))])
    np.testing.assert_allclose(A_fd, lin.A(), atol=1e-5 * np.abs(lin.A()).max())
    np.testing.assert_allclose(B_fd, lin.B(), atol=1e-5 * np.abs(lin.B()).max())


def test_save_writes_named_arrays(tmp_path, linear_corners):
    path = tmp_path / "rear.npz"
    linear_corners["rear"].save(path)
    data = np.load(path)
    assert list(data["inputs"]) == INPUT_NAMES
    np.testing.assert_array_equal(data["A"], linear_corners["rear"].A)
    assert [p.name for p in tmp_path.iterdir()] == ["rear.npz"]  # no temporary left behind
