"""PMSM + gearbox actuator through its ports: torque, losses, limits, and its powers against
the dq terminal equations and hand-computed losses (stall and no-load in closed form)."""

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


# Independent references: the dq terminal equations and the loss terms of the module docstring,
# written out here from the parameters (none of PmsmModel's own sums is reused).
W_S = 1.0  # rad/s, the Coulomb-friction smoothing speed of the module docstring
ETA_CONV = P.dcac_efficiency * P.dcdc_efficiency
V_MAX = P.dc_voltage_V / math.sqrt(3.0)


def _terminal(i_q, w_link):
    """(v_d, v_q, P_ac) of the dq voltage equations at steady current, i_d = 0."""
    w_e = P.pole_pairs * P.gear_ratio * w_link
    v_d = -w_e * P.inductance_H * i_q
    v_q = P.resistance_ohm * i_q + w_e * P.magnet_flux_Vs_per_rad
    return v_d, v_q, 1.5 * (v_d * 0.0 + v_q * i_q)


def _bus(p_ac):
    return p_ac / ETA_CONV if p_ac >= 0 else p_ac * ETA_CONV


def _shaft(i_q, w_link):
    """Hand-computed shaft powers: (air-gap T_em w_m, core, stray, mechanical) in W."""
    w_m = P.gear_ratio * w_link
    s = math.tanh(w_m / W_S)
    t_em = 1.5 * P.pole_pairs * P.magnet_flux_Vs_per_rad * i_q
    c_core = 1.5 * (P.pole_pairs * P.magnet_flux_Vs_per_rad) ** 2 / P.core_resistance_ohm
    return (t_em * w_m, c_core * w_m**2,
            1.5 * P.pole_pairs * P.stray_loss_Vs_per_rad * abs(i_q) * s * w_m,
            (P.static_friction_Nm * s + P.winding_damping_Nms_per_rad * w_m) * w_m)


@settings(max_examples=200, deadline=None)
@given(st.floats(-25.0, 25.0), st.floats(-14.0, 14.0))
def test_losses_are_never_negative(i_cmd, w_link):
    op = PmsmModel(P).evaluate(i_cmd, w_link)
    assert all(loss >= -1e-9 for loss in op.losses_W)


@settings(max_examples=200, deadline=None)
@given(st.floats(-25.0, 25.0), st.floats(-14.0, 14.0))
def test_bus_power_is_the_terminal_power_through_the_converters(i_cmd, w_link):
    """P_bus against 3/2 (v_d i_d + v_q i_q) from the dq voltage equations, and the delivered
    current against the drive's two limits."""
    out = _eval(i_cmd, w_link)
    i_q = out["q_current_A"]
    v_d, v_q, p_ac = _terminal(i_q, w_link)
    v = math.hypot(v_d, v_q)
    assert out["voltage_V"] == pytest.approx(v, rel=1e-12, abs=1e-12)
    assert abs(i_q) <= P.current_peak_A * (1 + 1e-12) and v <= V_MAX * (1 + 1e-9)
    if i_q != i_cmd:  # limited: on the peak current or on the bus voltage, and towards zero
        assert (abs(i_q) == pytest.approx(P.current_peak_A, rel=1e-12)
                or v == pytest.approx(V_MAX, rel=1e-9))
        assert abs(i_q) < abs(i_cmd) and i_q * i_cmd >= 0
    assert out["electrical_power_W"] == pytest.approx(_bus(p_ac), rel=1e-12, abs=1e-9)


@settings(max_examples=200, deadline=None)
@given(st.floats(-25.0, 25.0), st.floats(-14.0, 14.0))
def test_link_power_is_the_terminal_power_less_the_hand_computed_losses(i_cmd, w_link):
    """Torque x speed at the link against the terminal power less the copper loss 3/2 R i_q^2,
    the shaft drags and the gearbox efficiency, each written out from the parameters; every loss
    port against its hand value; and the bus power against link power plus the hand losses."""
    out = _eval(i_cmd, w_link)
    i_q = out["q_current_A"]
    _, _, p_ac = _terminal(i_q, w_link)
    p_cu = 1.5 * P.resistance_ohm * i_q**2
    p_em, p_core, p_stray, p_mech = _shaft(i_q, w_link)
    assert p_ac == pytest.approx(p_cu + p_em, rel=1e-12, abs=1e-9)  # the dq power identity
    p_shaft = p_ac - p_cu - p_core - p_stray - p_mech  # motor shaft power into the gearbox
    p_link = P.gear_efficiency * p_shaft if p_shaft >= 0 else p_shaft / P.gear_efficiency
    assert out["mechanical_power_W"] == pytest.approx(p_link, rel=1e-9, abs=1e-9)
    assert out["link_torque_Nm"] * w_link == pytest.approx(p_link, rel=1e-9, abs=1e-9)
    hand = {"copper": p_cu, "core": p_core, "stray": p_stray, "mechanical": p_mech,
            "gearbox": p_shaft - p_link, "converters": _bus(p_ac) - p_ac}
    model = dict(zip(LOSS_NAMES, out["losses_W"], strict=True))
    for name in LOSS_NAMES:
        assert model[name] == pytest.approx(hand[name], rel=1e-9, abs=1e-9), name
    assert out["electrical_power_W"] == pytest.approx(p_link + sum(hand.values()), rel=1e-9,
                                                      abs=1e-9)


@pytest.mark.parametrize("i_q", [-21.0, -3.0, 0.5, 12.0])
def test_stall_power_is_all_copper_loss(i_q):
    """Closed form at standstill: v = R i_q (no back-EMF, no d-axis voltage), no link power, and
    the bus supplies 3/2 R i_q^2 through both converters."""
    out = _eval(i_q, 0.0)
    assert out["voltage_V"] == pytest.approx(P.resistance_ohm * abs(i_q), rel=1e-12)
    assert out["mechanical_power_W"] == 0.0
    p_cu = 1.5 * P.resistance_ohm * i_q**2
    assert out["electrical_power_W"] == pytest.approx(p_cu / ETA_CONV, rel=1e-12)
    losses = dict(zip(LOSS_NAMES, out["losses_W"], strict=True))
    assert losses["copper"] == pytest.approx(p_cu, rel=1e-12)
    assert losses["converters"] == pytest.approx(p_cu * (1 / ETA_CONV - 1), rel=1e-9)
    assert all(losses[k] == 0.0 for k in ("core", "stray", "mechanical", "gearbox"))


@pytest.mark.parametrize("w_link", [-12.0, -0.3, 0.3, 5.0, 12.0])
def test_no_load_drag_is_paid_by_the_link(w_link):
    """Closed form with no current: the terminal voltage is the back-EMF w_e psi, the bus gives
    and takes nothing, and the link drives the motor against the core, friction and winding
    drags through the gearbox: T_l w_l = -(c_core w_m^2 + T_s tanh(w_m / w_s) w_m + b_w w_m^2) / eta."""
    out = _eval(0.0, w_link)
    w_m = P.gear_ratio * w_link
    w_e = P.pole_pairs * w_m
    assert out["voltage_V"] == pytest.approx(abs(w_e) * P.magnet_flux_Vs_per_rad, rel=1e-12)
    assert out["electrical_power_W"] == 0.0
    c_core = 1.5 * P.pole_pairs**2 * P.magnet_flux_Vs_per_rad**2 / P.core_resistance_ohm
    drag = (c_core * w_m**2 + P.static_friction_Nm * math.tanh(w_m / W_S) * w_m
            + P.winding_damping_Nms_per_rad * w_m**2)
    assert out["mechanical_power_W"] == pytest.approx(-drag / P.gear_efficiency, rel=1e-12)
    assert sum(out["losses_W"]) == pytest.approx(drag / P.gear_efficiency, rel=1e-12)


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


@pytest.mark.parametrize("w_link", [-5e-324, 5e-324, -1e-310, -0.0])
def test_inverse_torque_map_agrees_at_subnormal_speeds(w_link):
    """The gearbox's power direction is read from the signs of torque and speed: their product
    underflows to -0.0 at a subnormal speed, which once made the inverse take the link as driving
    the motor while the forward model took the motor as driving the link (0.5 N m came back as
    0.5 eta^2)."""
    m = PmsmModel(P)
    for torque in (0.5, -0.5):
        assert m.evaluate(m.current_for_torque(torque, w_link), w_link).link_torque_Nm == pytest.approx(
            torque, abs=1e-9)
