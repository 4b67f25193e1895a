"""Quarter-car diagrams: both schemes start at rest at the trim; QA-SAVGS beats passive."""

import numpy as np
import pytest
from savgs_drake.diagrams.quarter_car import QuarterCarConfig, RoadConfig, make_quarter_car_diagram

from savgs_drake.studies.chapter4 import run_case
from savgs_drake.studies.designs import prepare_quarter_car
from savgs_drake.studies.quarter_car import simulate_quarter_car


@pytest.mark.parametrize("scheme", ["passive", "qa-savgs"])
def test_scheme_rests_at_the_trim_on_a_still_load(scheme, rear_qa_design):
    # force-sine before its start time: nothing excites the car.
    cfg = QuarterCarConfig(scheme=scheme, road=RoadConfig(kind="force-sine", duration_s=0.5,
                                                          start_s=10.0))
    design = rear_qa_design if scheme != "passive" else None
    run = simulate_quarter_car(cfg, prepare_quarter_car(cfg, design=design))
    assert np.max(np.abs(run.signals["sprung_acceleration_m_per_s2"])) < 1e-3
    assert run.metrics["link_angle_min_deg"] == pytest.approx(90.0, abs=0.01)


def test_qa_savgs_improves_comfort_on_a_short_random_road(rear_qa_design):
    p = run_case("passive", "random", seed=5, duration_s=4.0).metrics
    a = run_case("qa-savgs", "random", seed=5, duration_s=4.0, design=rear_qa_design).metrics
    assert a["rci_m_per_s2"] < p["rci_m_per_s2"]
    assert not a["limits_violated"]
    assert a["energy_balance_error"] < 0.01


def test_bad_configuration_is_rejected():
    with pytest.raises(ValueError, match="scheme = 'magic'"):
        make_quarter_car_diagram(QuarterCarConfig(scheme="magic"), None)
    with pytest.raises(ValueError, match="road = 'ice'"):
        make_quarter_car_diagram(QuarterCarConfig(road=RoadConfig(kind="ice")), None)
    with pytest.raises(ValueError, match=r"duration_s = 0.1 is outside the allowed range \[0.5, 600\]"):
        make_quarter_car_diagram(QuarterCarConfig(road=RoadConfig(duration_s=0.1)), None)


def test_after_the_bump_the_corner_returns_to_its_trim(rear_qa_design):
    """The link and the suspension come back after the bump (no slow wind-up of the reference)."""
    run = run_case("qa-savgs", "bump", duration_s=5.0, design=rear_qa_design)
    susp = run.signals["suspension_deflection_m"]
    link_deg = np.degrees(run.signals["link_angle_rad"])
    assert abs(susp[-1] - susp[0]) < 3e-3
    assert abs(link_deg[-1] - 90.0) < 10.0


def test_a_users_road_and_load_plug_into_a_shipped_scheme_and_the_ports_can_be_exported(rear_qa_design):
    """The builder composes: a Drake ``Sine`` is a road (value and rate as its first two outputs),
    a ``ConstantVectorSource`` a load; the same road fed through exported input ports gives the
    same run, bit for bit."""
    import math

    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource, Sine

    from savgs_drake.analysis.monitor import operating_points

    cfg = QuarterCarConfig(scheme="qa-savgs", road=RoadConfig(kind="flat", duration_s=1.0))
    prepared = prepare_quarter_car(cfg, design=rear_qa_design)
    w = 2 * math.pi * 1.5
    own = simulate_quarter_car(cfg, prepared, road=Sine(0.005, w, 0.0, 1),
                               force=ConstantVectorSource([-300.0]))
    t = own.time_s
    np.testing.assert_allclose(own.signals["road_height_m"], 0.005 * np.sin(w * t), atol=1e-12)
    np.testing.assert_array_equal(own.signals["external_force_N"], -300.0)
    assert own.metrics["rci_m_per_s2"] > 0.05 and not own.metrics["limits_violated"]

    # The ports exported: the car is a block of the user's own diagram, driven from outside.
    car, handles = make_quarter_car_diagram(cfg, prepared, road="exported")
    names = [car.get_input_port(k).get_name() for k in range(car.num_input_ports())]
    assert names == ["road_height_m", "road_height_rate_m_per_s", "external_force_N"]
    builder = DiagramBuilder()
    builder.AddSystem(car)
    sine = builder.AddSystem(Sine(0.005, w, 0.0, 1))
    load = builder.AddSystem(ConstantVectorSource([-300.0]))
    builder.Connect(sine.get_output_port(0), car.GetInputPort("road_height_m"))
    builder.Connect(sine.get_output_port(1), car.GetInputPort("road_height_rate_m_per_s"))
    builder.Connect(load.get_output_port(), car.GetInputPort("external_force_N"))
    outer = builder.Build()
    context = outer.CreateDefaultContext()
    handles.start(context)  # any root context that holds the car
    Simulator(outer, context).AdvanceTo(cfg.road.duration_s)
    fed = operating_points(handles.loggers, context).signals
    for name in ("sprung_acceleration_m_per_s2", "tyre_deflection_m", "link_angle_rad"):
        np.testing.assert_array_equal(fed[name], own.signals[name])
