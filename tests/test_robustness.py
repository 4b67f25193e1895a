"""Robustness to payload and damper spread (issue 12): the controllers are designed on the nominal
car; the simulated car carries up to +20 % sprung mass and dampers 0.8..1.2 x. The closed loops,
linearised at the varied car's own trim, stay stable; a short road stays within the limits and
better than the passive car with the same variation."""

import numpy as np
import pytest
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig

from savgs_drake.params import ParameterError, load_corner, load_vehicle, varied_corner, varied_vehicle
from savgs_drake.studies.closed_loop import closed_loop
from savgs_drake.studies.designs import prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car
from savgs_drake.testing import assert_stable

FULL_PAYLOAD_KG = 0.2 * load_vehicle().sprung_mass_kg


def test_the_variation_moves_what_it_says_and_nothing_else():
    v, c = load_vehicle(), load_corner("rear")
    heavy = varied_vehicle(v, payload_kg=100.0)
    assert heavy.sprung_mass_kg == v.sprung_mass_kg + 100.0
    assert (heavy.Ixx_kg_m2, heavy.front_weight_fraction) == (v.Ixx_kg_m2, v.front_weight_fraction)
    soft = varied_corner(c, damper_scale=0.8)
    assert soft.damper.linear_Ns_per_m == pytest.approx(0.8 * c.damper.linear_Ns_per_m)
    assert soft.spring_stiffness_N_per_m == c.spring_stiffness_N_per_m
    with pytest.raises(ParameterError, match="damper_scale = 3.5 is outside"):
        varied_corner(c, damper_scale=3.5)
    with pytest.raises(ParameterError, match="payload_kg = -1.0 is outside"):
        varied_vehicle(v, payload_kg=-1.0)


def test_the_trim_follows_the_payload():
    road = FullCarRoadConfig(kind="flat")
    nominal = prepare_full_car(FullCarConfig(scheme="passive", road=road)).trim
    heavy = prepare_full_car(FullCarConfig(scheme="passive", road=road, payload_kg=FULL_PAYLOAD_KG)).trim
    extra = sum(heavy.tyre_force_N.values()) - sum(nominal.tyre_force_N.values())
    assert extra == pytest.approx(FULL_PAYLOAD_KG * 9.81, rel=1e-3)
    # The springs keep the nominal car's free lengths: the body sits lower, the struts shorter.
    assert heavy.outputs["heave_m"] < nominal.outputs["heave_m"] - 0.01
    for c in ("front_left", "rear_right"):
        key = f"{c}_suspension_deflection_m"
        assert abs(heavy.outputs[key] - nominal.outputs[key]) > 0.005


@pytest.fixture(scope="module")
def designs(fe_design, fe_pid_design):
    return {"fe-savgs": fe_design, "fe-pid-savgs": fe_pid_design}


QUARTER_PAYLOAD_KG = 0.2 * load_corner("rear").sprung_mass_kg


def test_the_quarter_car_trim_follows_its_payload():
    from savgs_drake.diagrams.quarter_car import QuarterCarConfig, RoadConfig

    from savgs_drake.studies.designs import prepare_quarter_car

    def trim(payload):
        cfg = QuarterCarConfig(scheme="passive", road=RoadConfig(kind="flat", duration_s=1.0),
                               payload_kg=payload)
        return prepare_quarter_car(cfg).trim

    nominal, heavy = trim(0.0), trim(QUARTER_PAYLOAD_KG)
    extra = heavy.outputs["tyre_force_N"] - nominal.outputs["tyre_force_N"]
    assert extra == pytest.approx(QUARTER_PAYLOAD_KG * 9.81, rel=1e-6)
    # The spring keeps its nominal free length: the corner sits lower, the strut shorter.
    assert heavy.outputs["suspension_deflection_m"] < nominal.outputs["suspension_deflection_m"] - 0.005
    assert heavy.outputs["strut_length_m"] < nominal.outputs["strut_length_m"]
    assert heavy.residual < 1e-9
    with pytest.raises(ValueError, match="the full car takes its payload on the body"):
        from savgs_drake.systems.full_car_plant import make_full_car_plant

        make_full_car_plant(rear=varied_corner(load_corner("rear"), payload_kg=10.0))


@pytest.mark.parametrize("payload_share, scale", [(0.0, 0.8), (0.0, 1.2), (1.0, 0.8), (1.0, 1.2)])
def test_qa_savgs_stays_stable_over_the_box(payload_share, scale, rear_qa_design):
    cl = closed_loop("quarter", "qa-savgs", design=rear_qa_design,
                     payload_kg=payload_share * QUARTER_PAYLOAD_KG, damper_scale=scale)
    assert_stable(cl)


def test_qa_savgs_with_payload_beats_the_same_passive_corner(rear_qa_design):
    from savgs_drake.studies.chapter4 import run_case

    runs = {s: run_case(s, "random", seed=2, duration_s=8.0, design=rear_qa_design,
                        payload_kg=QUARTER_PAYLOAD_KG, damper_scale=0.8).metrics
            for s in ("passive", "qa-savgs")}
    a, p = runs["qa-savgs"], runs["passive"]
    assert not a["limits_violated"]
    assert a["rci_m_per_s2"] < 0.9 * p["rci_m_per_s2"]


@pytest.mark.parametrize("scheme", ["fe-savgs", "fe-pid-savgs"])
@pytest.mark.parametrize("share, scale", [(1.0, 0.8), (0.0, 1.2)])
def test_full_car_schemes_stay_stable_at_the_box_corners(scheme, share, scale, designs):
    cl = closed_loop("full", scheme, design=designs[scheme], payload_kg=share * FULL_PAYLOAD_KG,
                     damper_scale=scale)
    assert_stable(cl)


def test_fe_savgs_with_payload_and_soft_dampers_beats_the_same_passive_car(designs):
    road = FullCarRoadConfig(kind="A", length_m=60.0, seed=1)
    variation = {"payload_kg": FULL_PAYLOAD_KG, "damper_scale": 0.8}
    runs = {}
    for scheme in ("passive", "fe-savgs"):
        cfg = FullCarConfig(scheme=scheme, road=road, **variation)
        runs[scheme] = simulate_full_car(cfg, prepare_full_car(cfg, design=designs.get(scheme))).metrics
    a, p = runs["fe-savgs"], runs["passive"]
    assert not a["limits_violated"], a["violations"]
    assert a["rms_heave_acceleration_m_per_s2"] < 0.8 * p["rms_heave_acceleration_m_per_s2"]
    assert np.all(np.asarray(a["link_angle_range_deg"]) >= 0.0)
