"""Faults (issue 12): a jammed link, a lost bus, a lost measurement. The supervisor detects each,
falls back to its safe mode, and the car stays stable inside every limit."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from savgs_drake.diagrams.full_car import (
    PORT_ENTRIES,
    FullCarConfig,
    FullCarRoadConfig,
    make_full_car_diagram,
    measured_signals,
)
from savgs_drake.systems.fault_supervisor import (
    SAFE_RETURN_DEG_PER_S,
    STALL_CONFIRM_S,
    FaultSupervisor,
    supervisor_report,
)
from savgs_drake.systems.full_car_plant import CORNERS
from savgs_drake.systems.sensor_loss import SensorLoss

from savgs_drake.faults import Fault, parse_fault
from savgs_drake.params import ParameterError
from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car

H = 1e-3
RAD = math.radians


def test_a_lost_sensor_reports_nan_and_holds_its_last_sample_for_the_controllers():
    loss = SensorLoss(3, 1, 0.5, H)
    ctx = loss.CreateDefaultContext()
    sim = Simulator(loss, ctx)
    loss.get_input_port().FixValue(ctx, [1.0, 2.0, 3.0])
    sim.AdvanceTo(0.4)
    np.testing.assert_array_equal(loss.GetOutputPort("reported").Eval(ctx), [1.0, 2.0, 3.0])
    loss.get_input_port().FixValue(ctx, [1.5, 7.0, 3.5])
    sim.AdvanceTo(0.5 - H / 2)  # the last sample before the loss sees 7.0
    loss.get_input_port().FixValue(ctx, [1.0, 9.0, 3.0])
    sim.AdvanceTo(0.8)
    y = loss.GetOutputPort("reported").Eval(ctx)
    assert y[0] == 1.0 and math.isnan(y[1]) and y[2] == 3.0
    np.testing.assert_array_equal(loss.GetOutputPort("held").Eval(ctx), [1.0, 7.0, 3.0])
    assert loss.ToAutoDiffXd() is not None


def _supervisor(reference_deg, angle_deg, speed, measurements):
    sup = FaultSupervisor(2, len(measurements), time_step_s=H, angle_min_rad=0.0,
                          angle_max_rad=RAD(160), safe_angle_rad=RAD(90),
                          initial_angles_rad=[RAD(90)] * 2)
    ctx = sup.CreateDefaultContext()
    for name, value in (("link_angle_reference_rad", np.radians(reference_deg)),
                        ("link_angle_rad", np.radians(angle_deg)),
                        ("link_speed_rad_per_s", speed), ("measurements", measurements)):
        sup.GetInputPort(name).FixValue(ctx, np.asarray(value, dtype=float))
    return sup, ctx, Simulator(sup, ctx)


def test_a_still_link_away_from_its_reference_is_detected_after_the_confirmation_time():
    sup, ctx, sim = _supervisor([100.0, 90.0], [120.0, 91.0], [0.0, 0.0], [0.1])
    sim.AdvanceTo(STALL_CONFIRM_S - 5 * H)
    assert supervisor_report(sup, ctx, ["a", "b"], ["m"])["fault_detected_s"] is None
    np.testing.assert_allclose(sup.GetOutputPort("supervised_link_angle_reference_rad").Eval(ctx),
                               np.radians([100.0, 90.0]))
    sim.AdvanceTo(0.2)
    rep = supervisor_report(sup, ctx, ["a", "b"], ["m"])
    assert rep["fault_cause"] == "link" and rep["failed_corners"] == ["a"]
    assert STALL_CONFIRM_S - 2 * H <= rep["fault_detected_s"] <= STALL_CONFIRM_S + 2 * H
    np.testing.assert_array_equal(sup.GetOutputPort("drive_enabled").Eval(ctx), [0.0, 1.0])
    # The failed link is held where it stopped; the healthy one goes to 90 deg, slowly.
    ref = np.degrees(sup.GetOutputPort("supervised_link_angle_reference_rad").Eval(ctx))
    assert ref[0] == pytest.approx(120.0) and ref[1] == pytest.approx(90.0)
    # Latched: the inputs recovering changes nothing.
    sup.GetInputPort("link_angle_rad").FixValue(ctx, np.radians([100.0, 90.0]))
    sim.AdvanceTo(0.4)
    assert supervisor_report(sup, ctx, ["a", "b"], ["m"])["failed_corners"] == ["a"]


def test_a_moving_link_with_the_same_error_is_healthy():
    sup, ctx, sim = _supervisor([100.0, 90.0], [120.0, 91.0], [-3.0, 0.0], [0.1])
    sim.AdvanceTo(1.0)
    assert supervisor_report(sup, ctx, ["a", "b"], ["m"])["fault_detected_s"] is None


def test_a_lost_measurement_is_detected_at_once_and_nothing_non_finite_passes():
    sup, ctx, sim = _supervisor([100.0, 80.0], [100.0, 80.0], [0.0, 0.0], [0.1, 0.2])
    sim.AdvanceTo(0.1)
    sup.GetInputPort("measurements").FixValue(ctx, [0.1, np.nan])
    sup.GetInputPort("link_angle_reference_rad").FixValue(ctx, [np.nan, np.nan])
    # Before the update sees it: the last finite references.
    np.testing.assert_allclose(sup.GetOutputPort("supervised_link_angle_reference_rad").Eval(ctx),
                               np.radians([100.0, 80.0]))
    sim.AdvanceTo(0.1 + H)
    rep = supervisor_report(sup, ctx, ["a", "b"], ["m0", "m1"])
    assert rep["fault_cause"] == "measurement" and rep["lost_measurement"] == "m1"
    assert rep["failed_corners"] == [] and rep["fault_detected_s"] == pytest.approx(0.1, abs=1.1 * H)
    # Both links return to 90 deg at the safe rate, then stay.
    sim.AdvanceTo(0.6)
    ref = np.degrees(sup.GetOutputPort("supervised_link_angle_reference_rad").Eval(ctx))
    np.testing.assert_allclose(ref, [100.0 - 5.0, 80.0 + 5.0], atol=SAFE_RETURN_DEG_PER_S * 2 * H)
    sim.AdvanceTo(3.0)
    ref = np.degrees(sup.GetOutputPort("supervised_link_angle_reference_rad").Eval(ctx))
    np.testing.assert_allclose(ref, [90.0, 90.0])


def test_fault_specs_parse_and_refuse():
    assert parse_fault("link-jam:rear_left:1.5") == Fault("link-jam", "rear_left", 1.5)
    for bad in ("link-jam:rear_left", "stuck:rear_left:1", "link-jam:rear:1", "power-loss:front_left:-1"):
        with pytest.raises(ParameterError, match="fault = "):
            parse_fault(bad)
    # Every scheme's measurements are named entries of the car's ports.
    assert set(measured_signals("fe-savgs")) >= {"heave_acceleration_m_per_s2",
                                                 "rear_left_suspension_deflection_rate_m_per_s"}
    assert "rear_left_suspension_deflection_m" in measured_signals("f-savgs")
    from savgs_drake.diagrams import schemes

    for name in schemes.names("full"):  # every actuated scheme reads named ports of the car
        scheme = schemes.get(name, "full")
        assert set(scheme.measurements) <= set(PORT_ENTRIES), name
        assert bool(scheme.measurements) == scheme.actuated, name


@pytest.fixture(scope="module")
def fe_case(fe_design):
    road = FullCarRoadConfig(kind="A", length_m=60.0, seed=1)
    return road, prepare_full_car(FullCarConfig(scheme="passive", road=road)), fe_design


def _run(case, *faults, supervise=False):
    road, base, design = case
    cfg = FullCarConfig(scheme="fe-savgs", road=road, faults=tuple(map(parse_fault, faults)),
                        supervise=supervise)
    return simulate_full_car(cfg, base._replace(design=design))


def test_the_supervisor_is_transparent_to_a_healthy_run(fe_case):
    """Every measurement it reads is the scheme's own: the same run, to the last bit."""
    plain, watched = _run(fe_case), _run(fe_case, supervise=True)
    assert watched.metrics["fault_detected_s"] is None and watched.metrics["faults"] == []
    for key in ("rms_heave_acceleration_m_per_s2", "mci_rad_per_s2", "power_mean_W"):
        assert watched.metrics[key] == plain.metrics[key]
    # The diagram reads, and watches, exactly the measurements the scheme declares.
    _, handles = make_full_car_diagram(FullCarConfig(scheme="fe-savgs", road=fe_case[0],
                                                     supervise=True),
                                       fe_case[1]._replace(design=fe_case[2]))
    assert handles.sensors.signals() == measured_signals("fe-savgs")


T_FAULT = 0.8


@pytest.mark.parametrize("fault", ["link-jam:rear_left", "power-loss:front_right"])
def test_a_failed_link_is_held_the_others_go_back_to_90_deg(fe_case, fault):
    run = _run(fe_case, f"{fault}:{T_FAULT}")
    m, s, t = run.metrics, run.signals, run.time_s
    corner = fault.split(":")[1]
    assert m["fault_cause"] == "link" and m["failed_corners"] == [corner]
    assert T_FAULT < m["fault_detected_s"] < T_FAULT + 0.15
    assert not m["limits_violated"], m["violations"]
    # Jammed, or caught by its brake when its bus went: the plant's joint is locked from T.
    held = s[f"{corner}_link_angle_rad"][t >= T_FAULT + H]
    assert np.ptp(held) < 1e-9 and np.all(s[f"{corner}_link_speed_rad_per_s"][t >= T_FAULT + H] == 0.0)
    after = t >= m["fault_detected_s"] + 0.3
    for c in CORNERS:
        if c == corner:
            continue
        a = np.degrees(s[f"{c}_link_angle_rad"][after])
        rate = np.abs(np.diff(a)) / H
        assert rate.max() < 1.5 * SAFE_RETURN_DEG_PER_S
        assert abs(a[-1] - 90.0) <= abs(a[0] - 90.0) + 0.2
    if fault.startswith("power-loss"):  # no bus, no current, no power
        after_loss = t >= T_FAULT + 2 * H
        assert np.all(s[f"{corner}_electrical_power_W"][after_loss] == 0.0)
    assert np.all(np.abs(s[f"{corner}_tyre_deflection_m"] - s[f"{corner}_tyre_deflection_m"][0]) < 0.02)


def test_a_lost_measurement_returns_every_link_to_90_deg(fe_case):
    run = _run(fe_case, f"sensor-loss:heave_acceleration_m_per_s2:{T_FAULT}")
    m, s, t = run.metrics, run.signals, run.time_s
    assert m["fault_cause"] == "measurement" and m["failed_corners"] == []
    assert m["lost_measurement"] == "heave_acceleration_m_per_s2"
    assert m["fault_detected_s"] == pytest.approx(T_FAULT, abs=1.5 * H)
    assert not m["limits_violated"], m["violations"]
    # The logs keep the true signal; every metric is a number.
    assert np.all(np.isfinite(s["heave_acceleration_m_per_s2"]))
    assert math.isfinite(m["rms_heave_acceleration_m_per_s2"])
    end = t >= m["fault_detected_s"] + 1.3   # >= 13 deg of return at 10 deg/s
    for c in CORNERS:
        assert np.degrees(s[f"{c}_link_angle_rad"][end][-1]) == pytest.approx(90.0, abs=0.5)


def test_a_fault_must_fit_the_scheme_and_the_run(fe_case):
    road = fe_case[0]
    for cfg, match in (
            (FullCarConfig(scheme="passive", road=road, faults=(parse_fault("link-jam:rear_left:1"),)),
             "not the passive car"),
            (FullCarConfig(scheme="fe-savgs", road=road,
                           faults=(parse_fault("sensor-loss:heave_m:1"),)), "not one this scheme"),
            (FullCarConfig(scheme="fe-savgs", road=road, faults=(parse_fault("link-jam:rear_left:9"),)),
             "is not before the end of the run"),
            (FullCarConfig(scheme="fe-savgs", road=road, faults=("link-jam:rear_left:1",)),
             "is not a savgs_drake.faults.Fault")):
        with pytest.raises(ParameterError, match=match):
            cfg.validate()


def test_a_lost_measurement_never_reaches_a_controller(fe_case):
    """PID-SAVGS integrates its pose errors: a NaN input would poison its states (and FE-PID's
    conversion tables); the controllers read the held sample, the supervisor the report."""
    from savgs_drake.params import load_attitude_pid

    road, base, _ = fe_case
    cfg = FullCarConfig(scheme="pid-savgs", road=road,
                        faults=(parse_fault(f"sensor-loss:roll_angle_rad:{T_FAULT}"),))
    run = simulate_full_car(cfg, base._replace(design=load_attitude_pid()))
    m = run.metrics
    assert m["lost_measurement"] == "roll_angle_rad" and not m["limits_violated"]
    assert all(np.all(np.isfinite(v)) for v in run.signals.values())
