"""Full-car schemes: Q1-SAVGS beside passive on a short ISO road and the left-side bump."""

import numpy as np
import pytest
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig, make_full_car_diagram

from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car


@pytest.fixture(scope="module")
def road_a(q1_designs, f_design):
    road = FullCarRoadConfig(kind="A", length_m=120.0, seed=4)
    runs, designs = {}, {"q1-savgs": q1_designs, "f-savgs": f_design}
    for s in ("passive", "q1-savgs", "f-savgs"):
        config = FullCarConfig(scheme=s, road=road)
        runs[s] = simulate_full_car(config, prepare_full_car(config, design=designs.get(s))).metrics
    return runs


def test_q1_savgs_improves_comfort_on_road_a_within_limits(road_a):
    p, a = road_a["passive"], road_a["q1-savgs"]
    assert np.mean(a["rci_m_per_s2"]) < np.mean(p["rci_m_per_s2"])
    assert a["mci_rad_per_s2"] < p["mci_rad_per_s2"]
    assert not a["limits_violated"], a["violations"]
    assert all(w < 500.0 for w in a["power_mean_W"])
    assert len(a["rci_m_per_s2"]) == 4 and len(a["tyre_deflection_peak_m"]) == 4


def test_left_bump_excites_pitch_and_roll_and_only_the_left_wheels():
    cfg = FullCarConfig(scheme="passive", road=FullCarRoadConfig(kind="bump-left", bump_duration_s=2.0))
    m = simulate_full_car(cfg, prepare_full_car(cfg)).metrics
    fl, fr, rl, rr = m["suspension_travel_range_m"]
    assert fl > 1.5 * fr and rl > 1.1 * rr
    t_fl, t_fr, t_rl, t_rr = m["tyre_deflection_peak_m"]
    assert t_fl > t_fr and t_rl > t_rr
    assert m["rms_roll_acceleration_rad_per_s2"] > 0.1 and m["rms_pitch_acceleration_rad_per_s2"] > 0.05


def test_bad_full_car_configuration():
    with pytest.raises(ValueError, match="scheme = 'g-savgs'"):
        make_full_car_diagram(FullCarConfig(scheme="g-savgs"), None)
    with pytest.raises(ValueError, match=r"speed_kmh = 500.0 is outside the allowed range \[1, 300\]"):
        make_full_car_diagram(FullCarConfig(road=FullCarRoadConfig(speed_kmh=500.0)), None)


def test_f_savgs_beats_q1_and_passive_on_road_a(road_a):
    p, q, f = road_a["passive"], road_a["q1-savgs"], road_a["f-savgs"]
    assert np.mean(f["rci_m_per_s2"]) < np.mean(q["rci_m_per_s2"]) < np.mean(p["rci_m_per_s2"])
    assert f["mci_rad_per_s2"] < p["mci_rad_per_s2"]
    assert not f["limits_violated"], f["violations"]


def test_any_four_wheel_system_is_a_road_and_a_wrong_one_is_named():
    """A Drake ``Sine`` with one row per wheel drives the car in place of the ISO road (its value
    and rate as the first two outputs); a one-wheel road is refused with the port and the sizes."""
    import math

    from pydrake.systems.primitives import Sine

    cfg = FullCarConfig(scheme="passive", road=FullCarRoadConfig(kind="flat", length_m=40.0))
    prepared = prepare_full_car(cfg)
    w = 2 * math.pi * np.array([1.0, 1.0, 2.0, 2.0])
    run = simulate_full_car(cfg, prepared, road=Sine(np.full(4, 0.004), w, np.zeros(4)))
    t = run.time_s
    for k, c in enumerate(("front_left", "front_right", "rear_left", "rear_right")):
        np.testing.assert_allclose(run.signals[f"{c}_road_height_m"], 0.004 * np.sin(w[k] * t), atol=1e-12)
    assert run.metrics["rms_heave_acceleration_m_per_s2"] > 0.01
    with pytest.raises(ValueError, match="has 1 rows; the car has 4 wheel"):
        make_full_car_diagram(cfg, prepared, road=Sine(0.004, 2.0, 0.0, 1))


def test_one_logger_and_the_constraint_free_closure_holds_its_trim():
    """The full car logs through one logger (LogBook); with ``loop_closure="bushing"`` the plant
    has no constraint and stays at its own trim on the flat road."""
    from pydrake.systems.analysis import Simulator

    from savgs_drake.analysis.monitor import operating_points

    config = FullCarConfig(scheme="passive", road=FullCarRoadConfig(kind="flat", length_m=20.0))
    prepared = prepare_full_car(config, loop_closure="bushing")
    assert prepared.trim.loop_closure == "bushing"
    diagram, handles = make_full_car_diagram(config, prepared)
    assert handles.car_handles.plant.num_constraints() == 0
    ball_trim = prepare_full_car(config).trim
    with pytest.raises(ValueError, match="trim loop_closure = 'ball' does not match the diagram's"):
        make_full_car_diagram(config, prepared._replace(trim=ball_trim))
    sinks = [s for s in diagram.GetSystems() if type(s).__name__ == "VectorLogSink"]
    assert len(sinks) == 1
    context = diagram.CreateDefaultContext()
    handles.start(context)
    Simulator(diagram, context).AdvanceTo(0.3)
    pts = operating_points(handles.loggers, context)
    assert np.ptp(pts["heave_m"]) < 1e-6 and np.abs(pts["front_left_tyre_deflection_m"] -
                                                   pts["front_left_tyre_deflection_m"][0]).max() < 1e-7
