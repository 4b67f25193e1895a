"""Parameter files: load, cite, validate (seed Tables 3.5 and 3.6); every value comes from a file."""

import pytest
from pydrake.common.yaml import yaml_load

from savgs_drake.linear.uncertainty import load_uncertainty
from savgs_drake.params import (
    ParameterError,
    load_actuator,
    load_attitude_pid,
    load_corner,
    load_corner_from_string,
    load_fuzzy_blend,
    load_inner_loop,
    load_magic_formula_tyre,
    load_road_sensor,
    load_single_track,
    load_vehicle,
    load_vehicle_dynamics,
    models_dir,
)
from savgs_drake.synthesis.h2_design import load_h2_weights
from savgs_drake.synthesis.h2_full_car import load_h2_full_car_weights
from savgs_drake.synthesis.h2_preview import load_preview_params
from savgs_drake.synthesis.hinf import load_weights
from savgs_drake.synthesis.hinf_fe_savgs import load_fe_weights
from savgs_drake.synthesis.hinf_full_car import load_full_car_weights
from savgs_drake.synthesis.mpc_design import load_mpc_params

LOADERS = {  # every packaged model file and the loader that reads it
    "corner_front": load_corner,
    "corner_rear": load_corner,
    "vehicle_gt": load_vehicle,
    "actuator": load_actuator,
    "inner_loop_chapter4": load_inner_loop,
    "inner_loop_full_car": load_inner_loop,
    "hinf_quarter_car": load_weights,
    "hinf_quarter_car_thesis": load_weights,
    "hinf_full_car": load_full_car_weights,
    "hinf_full_car_road_holding": load_full_car_weights,
    "hinf_fe_savgs": load_fe_weights,
    "hinf_fe_savgs_thesis": load_fe_weights,
    "hinf_fe_pid_savgs": load_fe_weights,
    "attitude_pid": load_attitude_pid,
    "attitude_pid_thesis": load_attitude_pid,
    "single_track": load_single_track,
    "h2_quarter_car": load_h2_weights,
    "fuzzy_quarter_car": load_fuzzy_blend,
    "h2_full_car": load_h2_full_car_weights,
    "h2_preview_full_car": load_preview_params,
    "mpc_quarter_car": load_mpc_params,
    "road_sensor": load_road_sensor,
    "vehicle_dynamics": load_vehicle_dynamics,
    "tyre_mf_205_60r15": load_magic_formula_tyre,
    "uncertainty": load_uncertainty,
}


def _keys(node, prefix=""):
    """Every key of a parsed YAML mapping, nested ones dotted."""
    for key, value in node.items():
        yield prefix + key
        if isinstance(value, dict):
            yield from _keys(value, f"{prefix}{key}.")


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


def test_every_packaged_model_file_has_a_loader():
    assert {p.stem for p in models_dir().glob("*.yaml")} == set(LOADERS)


@pytest.mark.parametrize("stem", sorted(LOADERS))
def test_packaged_files_load(stem):
    params = LOADERS[stem](models_dir() / f"{stem}.yaml")
    assert params.validate() is params


@pytest.mark.parametrize("stem", sorted(LOADERS))
def test_no_key_of_a_packaged_file_is_optional(stem, packaged_yaml):
    """Dropping any key, top-level or nested, is an error naming that key and the file: nothing
    falls back to a value written in Python."""
    keys = list(_keys(yaml_load(filename=str(models_dir() / f"{stem}.yaml"))))
    assert keys
    for key in keys:
        path = packaged_yaml(stem, drop=[key], name=f"{stem}_without_{key}.yaml")
        with pytest.raises(ParameterError) as err:
            LOADERS[stem](path)
        msg = str(err.value)
        assert path.name in msg and key in msg and "missing" in msg, msg


def test_front_corner_missing_its_sprung_mass_is_an_error_not_the_rear_value(packaged_yaml):
    path = packaged_yaml("corner_front", drop=["sprung_mass_kg"], name="my_front.yaml")
    with pytest.raises(ParameterError) as err:
        load_corner(path)
    msg = str(err.value)
    assert msg.startswith("my_front.yaml: missing key sprung_mass_kg") and "\n" not in msg


def test_missing_nested_key_is_named_with_its_section(packaged_yaml):
    path = packaged_yaml("corner_rear", drop=["damper.knee_speed_m_per_s", "tyre.radius_m"])
    with pytest.raises(ParameterError, match=r"corner_rear\.yaml: missing keys "
                                             r"damper\.knee_speed_m_per_s, tyre\.radius_m"):
        load_corner(path)


def test_corner_text_loads_like_the_file_and_partial_text_fails():
    text = (models_dir() / "corner_rear.yaml").read_text()
    assert load_corner_from_string(text) == load_corner("rear")
    with pytest.raises(ParameterError, match="YAML text: missing keys sprung_mass_kg, "):
        load_corner_from_string("name: rear")


@pytest.mark.parametrize("text, key, value", [
    ("sprung_mass_kg: -3", "sprung_mass_kg", "-3.0"),
    ("spring_stiffness_N_per_m: 0", "spring_stiffness_N_per_m", "0.0"),
    ("link: {trim_angle_deg: 200}", "link.trim_angle_deg", "200.0"),
    ("link: {trim_angle_deg: -1}", "link.trim_angle_deg", "-1.0"),
    ("tyre: {stiffness_N_per_m: -5}", "tyre.stiffness_N_per_m", "-5.0"),
    ("hardpoints_m: {A: [0.1]}", "hardpoints_m.A", "[0.1]"),
])
def test_bad_values_name_file_key_value_and_range(packaged_yaml, text, key, value):
    with pytest.raises(ParameterError) as err:
        load_corner(packaged_yaml("corner_rear", text))
    msg = str(err.value)
    assert msg.startswith("corner_rear.yaml: ") and key in msg and value in msg
    if "hardpoints" not in key:
        assert "allowed range" in msg


def test_unknown_key_is_rejected(packaged_yaml):
    with pytest.raises(ParameterError, match=r"corner_rear\.yaml: .*bogus"):
        load_corner(packaged_yaml("corner_rear", "bogus: 1"))
    with pytest.raises(ParameterError, match=r"corner_rear\.yaml: .*thesis_linear_Ns_per_m"):
        # Table 3.5's c_s is reference data (savgs_drake.thesis), not a corner parameter.
        load_corner(packaged_yaml("corner_rear", "damper: {thesis_linear_Ns_per_m: 9937.0}"))


def test_unknown_corner_name():
    with pytest.raises(ParameterError, match="middle"):
        load_corner("middle")


def test_bad_actuator_file(packaged_yaml):
    with pytest.raises(ParameterError, match="actuator.yaml: resistance_ohm = -0.91"):
        load_actuator(packaged_yaml("actuator", "resistance_ohm: -0.91"))
    with pytest.raises(ParameterError, match="gear_ratio = 0.0"):
        load_actuator(packaged_yaml("actuator", "gear_ratio: 0"))
    with pytest.raises(ParameterError, match="current_continuous_A"):
        load_actuator(packaged_yaml("actuator", "current_continuous_A: 30"))


def test_model_choices_no_file_carries_can_still_be_set_by_a_file(packaged_yaml):
    assert load_actuator(packaged_yaml("actuator", "thermal_window_s: 30")).thermal_window_s == 30.0
    inner = load_inner_loop(packaged_yaml("inner_loop_full_car", "prediction_margin: 0.1"))
    assert inner.prediction_margin == 0.1
