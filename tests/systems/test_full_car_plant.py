"""Full-car plant: ports, trim (weight, 57/43 split, mirror symmetry), rest at the trim."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from savgs_drake.systems.full_car_plant import CORNERS, corner_layout, make_full_car_plant

from savgs_drake.analysis.trim import trim_full_car
from savgs_drake.params import GRAVITY_M_PER_S2, load_vehicle
from savgs_drake.testing import assert_trim_holds


@pytest.fixture(scope="module")
def trim90():
    return trim_full_car(90.0)


def test_ports():
    diagram, handles = make_full_car_plant(link_drive="torque")
    inputs = {diagram.get_input_port(i).get_name() for i in range(diagram.num_input_ports())}
    for c in CORNERS:
        assert {f"{c}_road_height_m", f"{c}_road_height_rate_m_per_s", f"{c}_link_torque_Nm"} <= inputs
        for out in ("sprung_acceleration_m_per_s2", "tyre_deflection_m", "suspension_deflection_m",
                    "link_angle_rad", "link_speed_rad_per_s", "tyre_force_N", "strut_force_N"):
            assert diagram.GetOutputPort(f"{c}_{out}").size() == 1
    assert {"pitch_torque_Nm", "roll_torque_Nm", "longitudinal_acceleration_m_per_s2",
            "lateral_acceleration_m_per_s2"} <= inputs
    for name in ("heave_m", "pitch_rad", "roll_rad", "heave_acceleration_m_per_s2",
                 "pitch_acceleration_rad_per_s2", "roll_acceleration_rad_per_s2"):
        assert diagram.GetOutputPort(name).size() == 1
    assert handles.plant.num_actuators() == 4 and handles.plant.num_constraints() == 4


def test_trim_tyres_carry_the_weight_split_57_43(trim90):
    v = load_vehicle()
    f = trim90.tyre_force_N
    assert sum(f.values()) == pytest.approx(trim90.supported_weight_N, rel=1e-9)
    unsprung = (trim90.supported_weight_N - v.sprung_mass_kg * GRAVITY_M_PER_S2) / 2  # per axle
    front_sprung = f["front_left"] + f["front_right"] - unsprung
    rear_sprung = f["rear_left"] + f["rear_right"] - unsprung
    assert front_sprung / (front_sprung + rear_sprung) == pytest.approx(0.57, abs=1e-3)
    assert trim90.residual < 1e-8
    assert_trim_holds(trim90, link_angle_deg=90.0)  # a fixed point of the plant, links at 90 deg


def test_symmetric_corners_mirror_each_other(trim90):
    f, t = trim90.tyre_force_N, trim90.link_torque_Nm
    for axle in ("front", "rear"):
        assert f[f"{axle}_left"] == pytest.approx(f[f"{axle}_right"], rel=1e-9)
        assert t[f"{axle}_left"] == pytest.approx(t[f"{axle}_right"], rel=1e-9)
    roll = trim90.state[trim90.handles.q_index["roll"]]
    assert abs(roll) < 1e-9
    layout = corner_layout(load_vehicle())
    assert layout["front_left"][1] == -layout["front_right"][1]


def test_rests_at_the_trim(trim90):
    x0 = trim90.state.copy()
    Simulator(trim90.diagram, trim90.context).AdvanceTo(0.5)
    plant = trim90.handles.plant
    x = plant.GetPositionsAndVelocities(plant.GetMyContextFromRoot(trim90.context))
    np.testing.assert_allclose(x, x0, atol=1e-8)


def test_pitch_torque_pitches_the_body_nose_down():
    tr = trim_full_car(90.0)
    tr.diagram.GetInputPort("pitch_torque_Nm").FixValue(tr.context, [2000.0])
    Simulator(tr.diagram, tr.context).AdvanceTo(2.0)
    pitch = tr.diagram.GetOutputPort("pitch_rad").Eval(tr.context)[0]
    assert pitch > 1e-3  # positive about +y: nose down
    f = {c: tr.diagram.GetOutputPort(f"{c}_tyre_force_N").Eval(tr.context)[0] for c in CORNERS}
    assert f["front_left"] > tr.tyre_force_N["front_left"]
    assert f["rear_left"] < tr.tyre_force_N["rear_left"]
