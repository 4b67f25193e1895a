"""PMSM + gearbox actuator through its ports: torque, losses, limits, energy identity."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydrake.autodiffutils import AutoDiffXd
from savgs_drake.systems.pmsm_actuator import LOSS_NAMES, PmsmActuator, PmsmActuator_, PmsmModel

from savgs_drake.params import load_actuator

P = load_actuator()


def _eval(i_cmd, w_link):
    act = PmsmActuator(P)
    ctx = act.CreateDefaultContext()
    act.GetInputPort("current_command_A").FixValue(ctx, [i_cmd])
    act.GetInputPort("link_speed_rad_per_s").FixValue(ctx, [w_link])
    out = {act.get_output_port(k).get_name(): act.get_output_port(k).Eval(ctx)
           for k in range(act.num_output_ports())}
    return {k: (v[0] if len(v) == 1 else v) for k, v in out.items()}


def test_standstill_torque_and_copper_loss():
    out = _eval(5.0, 0.0)
    kt = 1.5 * P.pole_pairs * P.magnet_flux_Vs_per_rad
    assert out["link_torque_Nm"] == pytest.approx(P.gear_efficiency * P.gear_ratio * kt * 5.0)
    losses = dict(zip(LOSS_NAMES, out["losses_W"], strict=True))
    assert losses["copper"] == pytest.approx(1.5 * P.resistance_ohm * 25.0)
    assert losses["core"] == 0.0 and losses["gearbox"] == 0.0
    # At standstill all electrical power is copper loss, drawn through both converters.
    assert out["electrical_power_W"] == pytest.approx(
        losses["copper"] / (P.dcac_efficiency * P.dcdc_efficiency))


def test_core_loss_is_back_emf_across_the_core_resistance():
    w_link = 10.0
    w_e = P.pole_pairs * P.gear_ratio * w_link
    out = _eval(0.0, w_link)
    core = dict(zip(LOSS_NAMES, out["losses_W"], strict=True))["core"]
    assert core == pytest.approx(1.5 * (w_e * P.magnet_flux_Vs_per_rad) ** 2 / P.core_resistance_ohm)


def test_gearbox_efficiency_in_both_directions():
    m = PmsmModel(P)
    drive = m.evaluate(8.0, 5.0)    # motor drives the link
    brake = m.evaluate(-8.0, 5.0)   # link drives the motor
    assert drive.link_torque_Nm == pytest.approx(P.gear_efficiency * P.gear_ratio * drive.motor_torque_Nm)
    assert brake.link_torque_Nm == pytest.approx(P.gear_ratio * brake.motor_torque_Nm / P.gear_efficiency)
    assert brake.electrical_power_W < 0  # regenerating


def test_current_is_limited_to_the_peak_and_by_the_bus_voltage():
    assert _eval(40.0, 0.0)["q_current_A"] == pytest.approx(P.current_peak_A)
    assert _eval(-40.0, 0.0)["phase_current_A"] == pytest.approx(P.current_peak_A)
    # Beyond the gearbox speed the back-EMF eats the bus: less current can be driven.
    fast = _eval(21.0, 16.0)
    assert fast["voltage_V"] == pytest.approx(P.dc_voltage_V / math.sqrt(3), rel=1e-9)
    assert fast["q_current_A"] < 21.0


@settings(max_examples=200, deadline=None)
@given(st.floats(-25.0, 25.0), st.floats(-14.0, 14.0))
def test_power_balances_at_every_operating_point(i_cmd, w_link):
    op = PmsmModel(P).evaluate(i_cmd, w_link)
    assert all(loss >= -1e-9 for loss in op.losses_W)
    assert op.electrical_power_W == pytest.approx(op.link_torque_Nm * w_link + op.loss_power_W,
                                                  abs=1e-9)


@settings(max_examples=200, deadline=None)
@given(st.floats(-200.0, 200.0), st.floats(-13.0, 13.0))
def test_inverse_torque_map_is_exact(torque, w_link):
    m = PmsmModel(P)
    i = m.current_for_torque(torque, w_link)
    if abs(i) < P.current_peak_A:
        assert m.evaluate(i, w_link).link_torque_Nm == pytest.approx(torque, abs=1e-9)


def test_power_band_holds_the_bus_power_inside_the_limits():
    m = PmsmModel(P)
    for w in np.linspace(-13, 13, 27):
        for i_wanted in (-21.0, -5.0, 0.0, 5.0, 21.0):
            lo, hi = m.current_range_for_power(w, -1500.0, 500.0, i_wanted)
            i = min(max(i_wanted, lo), hi)
            p = m.evaluate(i, w).electrical_power_W
            assert -1500.0 - 1e-6 <= p <= 500.0 + 1e-6


def test_scalar_conversion():
    assert isinstance(PmsmActuator(P).ToAutoDiffXd(), PmsmActuator_[AutoDiffXd])
