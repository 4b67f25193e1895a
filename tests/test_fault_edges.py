"""Faults at the edges of time and several faults in one run (issue 25, classes 1 and 2).

1. A fault acts at the plant's first sample at or after its time, and the logs stay on the plant's
   sample grid whatever the time: at the start, between two samples, on a decimal time that is not
   a binary multiple of the step, two at the same sample or within one. A fault the run cannot
   feel (in its last sample) is refused, as is a time that is not a number.
2. Every failed corner is found, reported and switched off, and every lost measurement named,
   however many fail and in whatever order.
"""

import math

import numpy as np
import pytest
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig
from savgs_drake.systems.fault_supervisor import STALL_CONFIRM_S, supervisor_report
from savgs_drake.systems.full_car_plant import CORNERS

from savgs_drake.analysis import metrics as mt
from savgs_drake.faults import Fault, parse_fault
from savgs_drake.params import ParameterError
from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car
from tests.test_faults import _supervisor  # the supervisor alone, its inputs fixed

H = 1e-3
RAD = math.radians
ROAD = FullCarRoadConfig(kind="A", length_m=30.0, seed=0)  # 1.08 s at 100 km/h
N_SAMPLES = 1081


@pytest.fixture(scope="module")
def f_case(f_design):
    return prepare_full_car(FullCarConfig(scheme="passive", road=ROAD))._replace(design=f_design)


def _run(prepared, *faults):
    cfg = FullCarConfig(scheme="f-savgs", road=ROAD, faults=tuple(map(parse_fault, faults)))
    return simulate_full_car(cfg, prepared)


def _assert_on_the_grid(t):
    """One sample per plant step from 0 to the end: no extra, no repeated, no missing sample."""
    assert len(t) == N_SAMPLES
    np.testing.assert_allclose(t, np.arange(N_SAMPLES) * H, rtol=0, atol=1e-12)


@pytest.mark.parametrize("faults", [
    ("link-jam:rear_left:0",),                                  # ZeroDivisionError in the PSD
    ("power-loss:front_right:0",),
    ("link-jam:rear_left:1e-9",),                               # a 1 ns first step: PSD None
    ("link-jam:rear_left:0.009",),                              # 9 * 1e-3 != 0.009 in binary
    ("link-jam:rear_left:0.5", "power-loss:front_right:0.5"),   # a repeated sample
    ("link-jam:rear_left:0.5002", "link-jam:front_right:0.5004"),
])
def test_the_logs_stay_on_the_plant_grid_whatever_the_fault_times(f_case, faults):
    run = _run(f_case, *faults)
    _assert_on_the_grid(run.time_s)
    assert all(p is not None and math.isfinite(p) for p in run.metrics["acc_psd_2hz_m2_per_s4_per_hz"])
    # Every faulted link is locked from the first sample at or after its time, all at once.
    for f in map(parse_fault, faults):
        k = math.ceil(f.time_s / H - 1e-9)
        held = run.signals[f"{f.target}_link_angle_rad"][k:]
        assert np.ptp(held) < 1e-9, f
        assert np.all(run.signals[f"{f.target}_link_speed_rad_per_s"][k + 1:] == 0.0), f


def test_a_fault_between_two_samples_is_the_fault_at_the_next_one(f_case):
    """Half a step after the start: the same run as at the first step, metric for metric (the PSD
    of the whole run was an order of magnitude off with the extra sample)."""
    between, at = _run(f_case, "link-jam:rear_left:0.0005"), _run(f_case, "link-jam:rear_left:0.001")
    _assert_on_the_grid(between.time_s)
    np.testing.assert_array_equal(between.time_s, at.time_s)
    for key, value in at.metrics.items():
        if key != "faults":
            assert between.metrics[key] == value, key


def test_a_fault_the_run_cannot_feel_is_refused(f_case):
    """In the last step (it would act at the end, on no sample) or at or after the end."""
    for time_s in (1.0795, 1.08, 2.0):
        with pytest.raises(ValueError, match=r"fault = 'link-jam:rear_left:"):
            _run(f_case, f"link-jam:rear_left:{time_s}")


def test_fault_times_that_are_not_numbers_are_refused_and_minus_zero_is_zero():
    assert str(parse_fault("link-jam:rear_left:-0")) == "link-jam:rear_left:0"
    for bad in ("1.0", None, True):
        with pytest.raises(ParameterError, match=r"fault = .*time .* seconds"):
            Fault("link-jam", "rear_left", bad).validate()
    for bad in ("nan", "inf", "-1e-9"):
        with pytest.raises(ParameterError, match="time"):
            parse_fault(f"link-jam:rear_left:{bad}")


def test_the_ride_metrics_refuse_a_record_off_its_sample_grid():
    """A repeated or an extra sample is a broken log, not a number (the ZeroDivisionError and the
    silently wrong PSD of issue 25)."""
    t = np.arange(2001) * H
    sig = {f"{c}_{s}": np.sin(2 * np.pi * 2.0 * t) for c in CORNERS for s in (
        "sprung_acceleration_m_per_s2", "tyre_deflection_m", "suspension_deflection_m",
        "link_angle_rad")}
    sig.update({k: np.sin(t) for k in ("heave_acceleration_m_per_s2",
                                       "pitch_acceleration_rad_per_s2",
                                       "roll_acceleration_rad_per_s2")})
    assert mt.full_car_ride_metrics(t, sig, CORNERS)["acc_psd_2hz_m2_per_s4_per_hz"][0] > 0
    for broken in (np.insert(t, 0, 0.0)[:-1], np.insert(t, 1, 0.5 * H)[:-1],
                   np.insert(t, 700, t[700])[:-1]):
        with pytest.raises(ValueError, match="time_s"):
            mt.full_car_ride_metrics(broken, sig, CORNERS)
        with pytest.raises(ValueError, match="time_s"):
            mt.ride_metrics(broken, sig["front_left_sprung_acceleration_m_per_s2"],
                            *(sig[f"front_left_{s}"] for s in ("tyre_deflection_m",
                                                               "suspension_deflection_m",
                                                               "link_angle_rad")))


# -- Several faults ------------------------------------------------------------------------------

def test_a_second_link_that_stops_after_the_first_is_found_and_switched_off():
    sup, ctx, sim = _supervisor([100.0, 90.0], [120.0, 91.0], [0.0, 0.0], [0.1])
    sim.AdvanceTo(0.2)
    assert supervisor_report(sup, ctx, ["a", "b"], ["m"])["failed_corners"] == ["a"]
    t_first = supervisor_report(sup, ctx, ["a", "b"], ["m"])["fault_detected_s"]
    # Link b jams at 60 deg: its safe reference (90 deg) is 30 deg away and it does not move.
    sup.GetInputPort("link_angle_rad").FixValue(ctx, np.radians([120.0, 60.0]))
    sim.AdvanceTo(0.2 + STALL_CONFIRM_S - 5 * H)
    assert supervisor_report(sup, ctx, ["a", "b"], ["m"])["failed_corners"] == ["a"]
    sim.AdvanceTo(0.4)
    rep = supervisor_report(sup, ctx, ["a", "b"], ["m"])
    assert rep["failed_corners"] == ["a", "b"] and rep["fault_detected_s"] == t_first
    np.testing.assert_array_equal(sup.GetOutputPort("drive_enabled").Eval(ctx), [0.0, 0.0])
    # The first is held where it stopped; the second's drive is off (its reference is unread).
    assert np.degrees(sup.GetOutputPort("supervised_link_angle_reference_rad").Eval(ctx)[0]) == \
        pytest.approx(120.0)


def test_a_link_that_stops_after_a_lost_measurement_is_found_and_every_loss_named():
    sup, ctx, sim = _supervisor([90.0, 80.0], [90.0, 80.0], [0.0, 0.0], [0.1, 0.2, 0.3])
    sim.AdvanceTo(0.1)
    sup.GetInputPort("measurements").FixValue(ctx, [0.1, np.nan, 0.3])
    sim.AdvanceTo(0.3)
    sup.GetInputPort("measurements").FixValue(ctx, [np.nan, np.nan, 0.3])
    sup.GetInputPort("link_angle_rad").FixValue(ctx, np.radians([90.0, 70.0]))  # b jams at 70
    sim.AdvanceTo(0.6)
    rep = supervisor_report(sup, ctx, ["a", "b"], ["m0", "m1", "m2"])
    assert rep["fault_cause"] == "measurement" and rep["lost_measurement"] == "m1"
    assert rep["lost_measurements"] == ["m0", "m1"]
    assert rep["failed_corners"] == ["b"]
    np.testing.assert_array_equal(sup.GetOutputPort("drive_enabled").Eval(ctx), [1.0, 0.0])


def test_a_link_following_the_safe_return_is_not_blamed():
    """After a lost measurement both links follow their slow return to 90 deg: neither fails."""
    sup, ctx, sim = _supervisor([100.0, 80.0], [100.0, 80.0], [0.0, 0.0], [0.1])
    sim.AdvanceTo(0.1)
    sup.GetInputPort("measurements").FixValue(ctx, [np.nan])
    sim.AdvanceTo(0.1 + 2 * H)
    for _ in range(200):  # the links track their references exactly, at the safe rate
        ref = sup.GetOutputPort("supervised_link_angle_reference_rad").Eval(ctx)
        sup.GetInputPort("link_angle_rad").FixValue(ctx, ref)
        sup.GetInputPort("link_speed_rad_per_s").FixValue(ctx, [RAD(10.0)] * 2)
        sim.AdvanceTo(ctx.get_time() + 5 * H)
    assert supervisor_report(sup, ctx, ["a", "b"], ["m"])["failed_corners"] == []


def test_two_jams_in_one_car_are_both_reported_and_both_drives_stop(f_case):
    """The second jam, after the first was detected, was never found: its drive pushed against
    the locked link at 329 W to the end of the run. Now it is found once its safe return has left
    it 3 deg behind (about 0.3 s at 10 deg/s), and switched off."""
    run = _run(f_case, "link-jam:rear_left:0.3", "link-jam:front_right:0.6")
    m, s, t = run.metrics, run.signals, run.time_s
    assert m["failed_corners"] == ["front_right", "rear_left"]
    assert m["fault_cause"] == "link" and 0.3 < m["fault_detected_s"] < 0.45
    assert not m["limits_violated"], m["violations"]
    end = t >= 1.0
    for corner in ("rear_left", "front_right"):
        assert np.all(s[f"{corner}_electrical_power_W"][end] == 0.0), corner
