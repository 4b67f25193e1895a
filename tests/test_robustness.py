"""Robustness to payload and damper spread (issue 12): the controllers are designed on the nominal
car; the simulated car carries up to +20 % sprung mass and dampers 0.8..1.2 x. The closed loops,
linearised at the varied car's own trim, stay stable; a short road stays within the limits and
better than the passive car with the same variation."""

import numpy as np
import pytest
from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig

from savgs_drake.params import ParameterError, load_corner, load_vehicle, varied_corner, varied_vehicle
from savgs_drake.studies.closed_loop import closed_loop
from savgs_drake.studies.designs import fe_savgs_design, prepare_full_car
from savgs_drake.studies.full_car import simulate_full_car

FULL_PAYLOAD_KG = 0.2 * load_vehicle().sprung_mass_kg


def test_the_variation_moves_what_it_says_and_nothing_else():
    v, c = load_vehicle(), load_corner("rear")
    heavy = varied_vehicle(v, payload_kg=100.0)
    assert heavy.sprung_mass_kg == v.sprung_mass_kg + 100.0
    assert (heavy.Ixx_kg_m2, heavy.front_weight_fraction) == (v.Ixx_kg_m2, v.front_weight_fraction)
    soft = varied_corner(c, damper_scale=0.8)
    assert soft.damper.linear_Ns_per_m == pytest.approx(0.8 * c.damper.linear_Ns_per_m)
    assert soft.spring_stiffness_N_per_m == c.spring_stiffness_N_per_m
    with pytest.raises(ParameterError, match="damper_scale = 3.0 is outside"):
        varied_corner(c, damper_scale=3.0)
    with pytest.raises(ParameterError, match="payload_kg = -1.0 is outside"):
        varied_vehicle(v, payload_kg=-1.0)


def test_the_trim_follows_the_payload():
    road = FullCarRoadConfig(kind="flat")
    nominal, _ = prepare_full_car(FullCarConfig(scheme="passive", road=road))
    heavy, _ = prepare_full_car(FullCarConfig(scheme="passive", road=road, payload_kg=FULL_PAYLOAD_KG))
    extra = sum(heavy.tyre_force_N.values()) - sum(nominal.tyre_force_N.values())
    assert extra == pytest.approx(FULL_PAYLOAD_KG * 9.81, rel=1e-3)
    # The springs keep the nominal car's free lengths: the body sits lower, the struts shorter.
    assert heavy.outputs["heave_m"] < nominal.outputs["heave_m"] - 0.01
    for c in ("front_left", "rear_right"):
        key = f"{c}_suspension_deflection_m"
        assert abs(heavy.outputs[key] - nominal.outputs[key]) > 0.005


@pytest.fixture(scope="module")
def designs():
    from savgs_drake.studies.designs import fe_pid_savgs_design

    fe_pid = fe_pid_savgs_design()
    return {"fe-savgs": fe_savgs_design(), "fe-pid-savgs": fe_pid}


@pytest.mark.parametrize("scale", [0.8, 1.2])
def test_qa_savgs_stays_stable_with_damper_spread(scale, rear_qa_design):
    assert closed_loop("quarter", "qa-savgs", design=rear_qa_design, damper_scale=scale).stable


@pytest.mark.parametrize("scheme", ["fe-savgs", "fe-pid-savgs"])
@pytest.mark.parametrize("share, scale", [(1.0, 0.8), (0.0, 1.2)])
def test_full_car_schemes_stay_stable_at_the_box_corners(scheme, share, scale, designs):
    cl = closed_loop("full", scheme, design=designs[scheme], payload_kg=share * FULL_PAYLOAD_KG,
                     damper_scale=scale)
    assert cl.stable, cl.modes()


def test_fe_savgs_with_payload_and_soft_dampers_beats_the_same_passive_car(designs):
    road = FullCarRoadConfig(kind="A", length_m=60.0, seed=1)
    variation = {"payload_kg": FULL_PAYLOAD_KG, "damper_scale": 0.8}
    runs = {}
    for scheme in ("passive", "fe-savgs"):
        cfg = FullCarConfig(scheme=scheme, road=road, **variation)
        trim, design = prepare_full_car(cfg, design=designs.get(scheme))
        runs[scheme] = simulate_full_car(cfg, trim=trim, design=design).metrics
    a, p = runs["fe-savgs"], runs["passive"]
    assert not a["limits_violated"], a["violations"]
    assert a["rms_heave_acceleration_m_per_s2"] < 0.8 * p["rms_heave_acceleration_m_per_s2"]
    assert np.all(np.asarray(a["link_angle_range_deg"]) >= 0.0)
