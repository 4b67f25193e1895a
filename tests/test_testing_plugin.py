"""The pytest plugin of ``savgs_drake.testing``: a user's test file gets its fixtures through the
installed entry point, and each assertion helper passes a good case and fails a bad one."""

import dataclasses as dc
import math

import numpy as np
import pytest
from pydrake.systems.framework import LeafSystem, LeafSystem_
from pydrake.systems.primitives import Gain, LinearSystem
from pydrake.systems.scalar_conversion import TemplateSystem
from savgs_drake.systems._scalar import SCALARS
from savgs_drake.systems.pmsm_actuator import LOSS_NAMES, PmsmActuator

from savgs_drake.params import load_actuator
from savgs_drake.testing import (
    assert_closed_loop_stable,
    assert_linearisation_matches_central_differences,
    assert_ports,
    assert_stable,
    assert_trim_holds,
)

pytest_plugins = ["pytester"]

USER_TESTS = '''
import pytest
from pydrake.systems.primitives import Gain
from savgs_drake.systems.pmsm_actuator import PmsmActuator
from savgs_drake.params import load_actuator
from savgs_drake.testing import assert_closed_loop_stable, assert_ports, assert_trim_holds


def test_corner_and_car(savgs_corner, savgs_full_car_params):
    front = savgs_corner("front")
    front.sprung_mass_kg += 100.0  # a copy: the next call is the packaged corner again
    assert savgs_corner("front").sprung_mass_kg == front.sprung_mass_kg - 100.0
    assert savgs_full_car_params().front.name == "front"


def test_trim(savgs_trim):
    assert_trim_holds(savgs_trim("rear", 60.0), link_angle_deg=60.0)
    assert savgs_trim("rear", 60.0) is savgs_trim("rear", 60.0)  # once per session


def test_prepared_passive_quarter_car_is_stable(savgs_prepare):
    config, prepared = savgs_prepare("quarter", "passive")
    assert config.scheme == "passive" and prepared.design is None
    assert_trim_holds(prepared.trim, link_angle_deg=90.0)
    assert_closed_loop_stable("quarter", "passive", trim=prepared.trim)


def test_actuator_ports():
    assert_ports(PmsmActuator(load_actuator()),
                 inputs={"current_command_A": 1, "link_speed_rad_per_s": 1})


def test_a_port_without_units_fails():
    assert_ports(Gain(2.0, 1))
'''


@pytest.fixture
def user_tests(pytester, monkeypatch):
    """USER_TESTS as a test file in a folder of its own (none of this repository's conftest);
    plugins load as they do for a user."""
    monkeypatch.delenv("PYTEST_DISABLE_PLUGIN_AUTOLOAD", raising=False)
    pytester.makepyfile(test_user=USER_TESTS)
    return pytester


def test_a_users_test_file_gets_fixtures_and_helpers_from_the_entry_point(user_tests):
    # A fresh process: the plugin can only come from the installed entry point.
    result = user_tests.runpytest_subprocess("-q", "-p", "no:cacheprovider")
    result.assert_outcomes(passed=4, failed=1)
    result.stdout.fnmatch_lines(["E *AssertionError: System * (Gain): *input port 'u0' has no unit suffix*",
                                 "FAILED *test_a_port_without_units_fails*"])


def test_without_the_plugin_the_fixtures_are_missing(user_tests):
    result = user_tests.runpytest_inprocess("-q", "-p", "no:cacheprovider", "-p", "no:savgs_drake",
                                            "-k", "test_trim")
    result.assert_outcomes(errors=1)
    result.stdout.fnmatch_lines(["*fixture 'savgs_trim' not found*"])


# -- assert_ports --------------------------------------------------------------------------------

ACTUATOR_OUTPUTS = {"link_torque_Nm": 1, "q_current_A": 1, "phase_current_A": 1, "voltage_V": 1,
                    "electrical_power_W": 1, "mechanical_power_W": 1, "losses_W": len(LOSS_NAMES)}


def test_assert_ports_passes_the_actuator_with_its_exact_ports():
    actuator = PmsmActuator(load_actuator())
    assert_ports(actuator, inputs={"current_command_A": 1, "link_speed_rad_per_s": 1},
                 outputs=ACTUATOR_OUTPUTS)
    assert_ports(actuator, inputs=["link_speed_rad_per_s", "current_command_A"],
                 outputs=list(ACTUATOR_OUTPUTS))


def test_assert_ports_fails_a_port_without_units_unless_declared_unitless():
    with pytest.raises(AssertionError, match=r"output port 'y0' has no unit suffix"):
        assert_ports(Gain(2.0, 1))
    assert_ports(Gain(2.0, 1), inputs=["u0"], outputs={"y0": 1}, unitless=("u0", "y0"))


def test_assert_ports_fails_a_missing_an_unexpected_and_a_resized_port():
    actuator = PmsmActuator(load_actuator())
    with pytest.raises(AssertionError) as err:
        assert_ports(actuator, inputs={"current_command_A": 2, "link_angle_rad": 1})
    text = str(err.value)
    assert "input ports missing: ['link_angle_rad']" in text
    assert "unexpected input ports: ['link_speed_rad_per_s']" in text
    assert "input port 'current_command_A' has size 1, expected 2" in text


# -- assert_trim_holds ---------------------------------------------------------------------------

def test_assert_trim_holds_on_the_rear_corner_at_60_deg(savgs_trim):
    assert_trim_holds(savgs_trim("rear", 60.0), link_angle_deg=60.0)


def test_assert_trim_holds_fails_a_wrong_angle(savgs_trim):
    with pytest.raises(AssertionError, match=r"link 'single_link_pivot' is at 60 deg, expected 90"):
        assert_trim_holds(savgs_trim("rear", 60.0), link_angle_deg=90.0)


def test_assert_trim_holds_fails_an_unbalanced_or_moving_trim(savgs_trim):
    good = savgs_trim("rear", 60.0)
    heavier = dc.replace(good, tyre_force_N={"rear": good.tyre_force_N["rear"] + 1e-3})
    with pytest.raises(AssertionError, match=r"imbalance 0.001 N > residual_N = 1e-06 N"):
        assert_trim_holds(heavier)
    state = good.state.copy()
    state[good.handles.q_index["heave"]] += 1e-4  # 0.1 mm lower: the tyre pushes back
    with pytest.raises(AssertionError, match=r"not a fixed point of the plant's discrete update"):
        assert_trim_holds(dc.replace(good, state=state))


# -- assert_linearisation_matches_central_differences --------------------------------------------

@TemplateSystem.define("MassSpringDamper_", T_list=SCALARS)
def MassSpringDamper_(T):
    """m x'' = -k x^3 / x_0^2 - c x' + f: a hardening spring, so A depends on the state. ``bug``:
    how its AutoDiffXd path may go wrong (``"chain-rule"``: x^2 taken as a constant; ``"double"``:
    the spring computed from the position's double value)."""

    class Impl(LeafSystem_[T]):
        def _construct(self, bug="", converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._bug = bug
            self.DeclareVectorInputPort("force_N", 1)
            self.DeclareContinuousState(1, 1, 0)
            self.DeclareVectorOutputPort("spring_force_N", 1, self._spring_output,
                                         {self.all_state_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._bug, converter=converter)

        def _spring(self, x):
            cube = x**3
            if hasattr(x, "value") and self._bug == "chain-rule":
                cube = x * x.value() ** 2
            elif hasattr(x, "value") and self._bug == "double":
                cube = x.value() ** 3
            return 4000.0 * cube / 0.01**2

        def DoCalcTimeDerivatives(self, context, derivatives):
            x, v = context.get_continuous_state_vector().CopyToVector()
            f = self.get_input_port(0).Eval(context)[0]
            derivatives.get_mutable_vector().SetFromVector(
                [v, (-self._spring(x) - 300.0 * v + f) / 250.0])

        def _spring_output(self, context, output):
            output.SetAtIndex(0, self._spring(context.get_continuous_state_vector()[0]))

    return Impl


MassSpringDamper = MassSpringDamper_[None]


def _spring_context(system):
    context = system.CreateDefaultContext()
    context.SetContinuousState([0.02, -0.3])
    system.get_input_port(0).FixValue(context, [50.0])
    return context


def test_assert_linearisation_passes_a_continuous_system_against_its_hand_derived_a():
    system = MassSpringDamper()
    lin = assert_linearisation_matches_central_differences(system, _spring_context(system),
                                                           rtol=1e-6, atol=1e-9)
    k = 3 * 4000.0 * 0.02**2 / 0.01**2
    np.testing.assert_allclose(lin.A(), [[0.0, 1.0], [-k / 250.0, -300.0 / 250.0]], rtol=1e-12)


def test_assert_linearisation_fails_a_wrong_derivative_in_the_autodiff_path():
    system = MassSpringDamper(bug="chain-rule")
    with pytest.raises(AssertionError) as err:
        assert_linearisation_matches_central_differences(system, _spring_context(system),
                                                         rtol=1e-6, atol=1e-9)
    assert "worst A[1, 0] = -64 (Drake) vs -192" in str(err.value)
    assert "worst C[0, 0] = 16000 (Drake) vs 48000" in str(err.value)


def test_assert_linearisation_fails_an_output_without_derivatives_before_drake_crashes():
    system = MassSpringDamper(bug="double")
    with pytest.raises(AssertionError, match=r"\['spring_force_N\[0\]'\] carry no derivatives"):
        assert_linearisation_matches_central_differences(system, _spring_context(system))


def test_assert_linearisation_of_a_stateless_project_system_and_of_the_discrete_corner(savgs_corner):
    from savgs_drake.linear.corner import trimmed_harness

    actuator = PmsmActuator(load_actuator())
    context = actuator.CreateDefaultContext()
    actuator.get_input_port(0).FixValue(context, [4.0])
    actuator.get_input_port(1).FixValue(context, [2.0])
    lin = assert_linearisation_matches_central_differences(actuator, context, rtol=1e-6, atol=1e-9)
    assert lin.D()[0, 0] > 0  # more current, more link torque
    harness, context, _ = trimmed_harness(savgs_corner("rear"))
    # SAP converges to a tolerance: the external force (N, the third input) needs a step of 1e-2.
    assert_linearisation_matches_central_differences(harness, context, rtol=1e-4, atol=1e-6,
                                                     input_step=[1e-5, 1e-5, 1e-2, 1e-5])
    with pytest.raises(AssertionError, match=r"exactly 0: a step below a solver's tolerance"):
        assert_linearisation_matches_central_differences(harness, context, rtol=1e-4, atol=1e-6,
                                                         state_step=1e-7)


def test_assert_linearisation_fails_a_double_only_python_system():
    class DoubleOnly(LeafSystem):
        def __init__(self):
            super().__init__()
            self.DeclareVectorInputPort("force_N", 1)
            self.DeclareDiscreteState(1)

    system = DoubleOnly()
    context = system.CreateDefaultContext()
    system.get_input_port(0).FixValue(context, [0.0])
    with pytest.raises(AssertionError, match=r"does not convert to AutoDiffXd"):
        assert_linearisation_matches_central_differences(system, context)


# -- assert_stable, assert_closed_loop_stable ----------------------------------------------------

def test_assert_closed_loop_stable_passes_qa_savgs_on_the_quarter_car(savgs_prepare):
    _, prepared = savgs_prepare("quarter", "qa-savgs")
    loop = assert_closed_loop_stable("quarter", "qa-savgs", design=prepared.design,
                                     trim=prepared.trim, allow_marginal=False)
    assert loop.max_abs_eigenvalue < 1.0


def test_assert_stable_fails_an_unstable_discrete_loop_and_lists_its_modes():
    h = 1e-3
    # A 2 Hz mode growing at 1/s, beside a well-damped real pole.
    s = complex(1.0, 2 * math.pi * 2.0)
    z = np.exp(s * h)
    A = np.array([[z.real, -z.imag, 0.0], [z.imag, z.real, 0.0], [0.0, 0.0, 0.5]])
    system = LinearSystem(A, np.zeros((3, 0)), np.zeros((0, 3)), np.zeros((0, 0)), h)
    with pytest.raises(AssertionError) as err:
        assert_stable(system)
    text = str(err.value)
    assert "2 eigenvalue(s) on or outside the stability boundary" in text
    assert f"least-damped modes: {abs(s) / (2 * math.pi):.4g} Hz, zeta {-s.real / abs(s):.4g}" in text


def test_assert_stable_allows_an_integrator_at_rest_only_when_asked():
    A = np.diag([1.0, 0.5])
    system = LinearSystem(A, np.zeros((2, 0)), np.zeros((0, 2)), np.zeros((0, 0)), 1e-3)
    assert_stable(system)
    with pytest.raises(AssertionError, match=r"1 marginal integrator\(s\) \(not allowed\)"):
        assert_stable(system, allow_marginal=False)


def test_assert_stable_of_a_continuous_system():
    stable = LinearSystem(np.array([[0.0, 1.0], [-100.0, -2.0]]), np.zeros((2, 0)), np.zeros((0, 2)),
                          np.zeros((0, 0)))
    assert_stable(stable)
    unstable = LinearSystem(np.array([[0.0, 1.0], [-100.0, 2.0]]), np.zeros((2, 0)),
                            np.zeros((0, 2)), np.zeros((0, 0)))
    with pytest.raises(AssertionError, match=r"largest Re s = 1 1/s"):
        assert_stable(unstable)
