"""Parameter files: load, cite, validate (seed Tables 3.5 and 3.6)."""

import pytest

from savgs_drake.params import (
    ParameterError,
    load_actuator,
    load_corner,
    load_corner_from_string,
    load_vehicle,
)


def test_shipped_files_load_with_thesis_values():
    rear, front = load_corner("rear"), load_corner("front")
    assert (rear.sprung_mass_kg, rear.unsprung_mass_kg) == (313.0, 53.0)  # chapter 4
    assert rear.spring_stiffness_N_per_m == 158_000.0 and front.spring_stiffness_N_per_m == 92_000.0
    assert rear.link.length_m == 0.011 and front.link.length_m == 0.015  # Table 3.6, mm
    assert rear.tyre.stiffness_N_per_m == 275_000.0 and rear.tyre.radius_m == 0.341
    v = load_vehicle()
    assert v.sprung_mass_kg == 1325.0 and v.front_weight_fraction == 0.57
    assert front.sprung_mass_kg == pytest.approx(v.corner_sprung_mass_front_kg, abs=0.05)
    a = load_actuator()
    assert a.gear_ratio == 40 and a.pole_pairs == 4 and a.inductance_H == pytest.approx(2.05e-3)


@pytest.mark.parametrize("text, key, value", [
    ("sprung_mass_kg: -3", "sprung_mass_kg", "-3.0"),
    ("spring_stiffness_N_per_m: 0", "spring_stiffness_N_per_m", "0.0"),
    ("link: {trim_angle_deg: 200}", "link.trim_angle_deg", "200.0"),
    ("link: {trim_angle_deg: -1}", "link.trim_angle_deg", "-1.0"),
    ("tyre: {stiffness_N_per_m: -5}", "tyre.stiffness_N_per_m", "-5.0"),
    ("hardpoints_m: {A: [0.1]}", "hardpoints_m.A", "[0.1]"),
])
def test_bad_values_name_key_value_and_range(text, key, value):
    with pytest.raises(ParameterError) as err:
        load_corner_from_string("name: rear\n" + text)
    msg = str(err.value)
    assert key in msg and value in msg
    if "hardpoints" not in key:
        assert "allowed range" in msg


def test_unknown_key_is_rejected():
    with pytest.raises(ParameterError, match="bogus"):
        load_corner_from_string("name: rear\nbogus: 1")


def test_unknown_corner_name():
    with pytest.raises(ParameterError, match="middle"):
        load_corner("middle")


def test_bad_actuator_file(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("resistance_ohm: -0.91\n")
    with pytest.raises(ParameterError, match="resistance_ohm = -0.91"):
        load_actuator(f)
    f.write_text("gear_ratio: 0\n")
    with pytest.raises(ParameterError, match="gear_ratio = 0.0"):
        load_actuator(f)
    f.write_text("current_continuous_A: 30\n")
    with pytest.raises(ParameterError, match="current_continuous_A"):
        load_actuator(f)
