"""Physical plausibility (issue 25, class 3): parameters inside the physical ranges of a passenger
car (stated once, with their units, next to the schema in :mod:`savgs_drake.params`), checked at
load; the suspension's bump and rebound stops checked as a limit in every quarter-car and full-car
run; a spring, a payload or a tyre that cannot carry the car refused at the trim."""

import dataclasses as dc
import math
import typing

import pytest

from savgs_drake.params import (
    PHYSICAL_RANGES,
    Corner,
    ParameterError,
    Vehicle,
    load_corner,
    load_corner_from_string,
    load_vehicle,
    models_dir,
)


def _one_line_refusal(load, path, key, value, unit):
    with pytest.raises(ParameterError) as err:
        load(path)
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith(f"{path.name}: {key} = {value} {unit} is outside the allowed range"), msg
    return msg


@pytest.mark.parametrize("change, key, value, unit", [
    # The example: its free length came out at 5.2 km, and it trimmed.
    ("spring_stiffness_N_per_m: 1.0", "spring_stiffness_N_per_m", "1.0", "N/m"),
    ("sprung_mass_kg: 1.0", "sprung_mass_kg", "1.0", "kg"),
    ("unsprung_mass_kg: 0.1", "unsprung_mass_kg", "0.1", "kg"),
    ("wishbone_mass_kg: 45.0", "wishbone_mass_kg", "45.0", "kg"),
    ("tyre: {stiffness_N_per_m: 100.0}", "tyre.stiffness_N_per_m", "100.0", "N/m"),
    ("tyre: {damping_Ns_per_m: 90000.0}", "tyre.damping_Ns_per_m", "90000.0", "N s/m"),
    ("link: {length_m: 0.15}", "link.length_m", "0.15", "m"),
    ("link: {mass_kg: 50.0}", "link.mass_kg", "50.0", "kg"),
    ("link: {inertia_kg_m2: 80.0}", "link.inertia_kg_m2", "80.0", "kg m^2"),
    ("damper: {knee_speed_m_per_s: 6.0}", "damper.knee_speed_m_per_s", "6.0", "m/s"),
    ("damper: {linear_Ns_per_m: 1.0, road_equivalent_Ns_per_m: 1.5}", "damper.linear_Ns_per_m",
     "1.0", "N s/m"),
])
def test_an_implausible_corner_value_is_one_line_naming_file_key_value_unit_and_range(
        packaged_yaml, change, key, value, unit):
    msg = _one_line_refusal(load_corner, packaged_yaml("corner_rear", change), key, value, unit)
    lo_hi = msg.split("allowed range ")[1]
    assert lo_hi.startswith("[") and f"] {unit}" in lo_hi  # the range, with its unit


@pytest.mark.parametrize("change, key, value, unit", [
    ("sprung_mass_kg: 1.0", "sprung_mass_kg", "1.0", "kg"),
    ("wheelbase_m: 100.0", "wheelbase_m", "100.0", "m"),
    ("cm_height_m: 5.0", "cm_height_m", "5.0", "m"),
    ("front_weight_fraction: 0.95", "front_weight_fraction", "0.95", "1"),
    ("track_rear_m: 10.0", "track_rear_m", "10.0", "m"),
    ("Ixx_kg_m2: 1000000.0", "Ixx_kg_m2", "1000000.0", "kg m^2"),
    ("unsprung_mass_front_kg: 900.0", "unsprung_mass_front_kg", "900.0", "kg"),
])
def test_an_implausible_vehicle_value_is_refused_the_same_way(packaged_yaml, change, key, value, unit):
    _one_line_refusal(load_vehicle, packaged_yaml("vehicle_gt", change), key, value, unit)


def _number_fields(schema, prefix=""):
    hints = typing.get_type_hints(schema)
    for f in dc.fields(schema):
        t = hints[f.name]
        if dc.is_dataclass(t):
            yield from _number_fields(t, prefix + f.name + ".")
        elif t in (float, int):
            yield prefix + f.name


@pytest.mark.parametrize("schema, name", [(Corner, "corner"), (Vehicle, "vehicle")])
def test_every_number_of_a_corner_and_of_the_vehicle_has_a_range_with_a_unit(schema, name):
    ranges = PHYSICAL_RANGES[name]
    missing = [k for k in _number_fields(schema) if k not in ranges]
    assert not missing
    for key, r in ranges.items():
        assert r.low < r.high and r.unit and r.why, key


@pytest.mark.parametrize("stem", ["corner_front", "corner_rear", "vehicle_gt"])
def test_every_shipped_file_is_inside_its_ranges_with_room(stem):
    """Every packaged value lies inside its range (the chosen ranges are not tight on the files)."""
    obj = load_vehicle() if stem == "vehicle_gt" else load_corner(stem.split("_")[1])
    name = "vehicle" if stem == "vehicle_gt" else "corner"
    for key, r in PHYSICAL_RANGES[name].items():
        value = obj
        for part in key.split("."):
            value = value[int(part)] if part.isdigit() else getattr(value, part)
        assert r.low <= value <= r.high, (stem, key, value)
        if r.low > 0:
            assert r.low < value < r.high, (stem, key, value)


def test_nan_anywhere_is_refused():
    text = (models_dir() / "corner_rear.yaml").read_text()
    for old, new in (("spring_stiffness_N_per_m: 158000.0", "spring_stiffness_N_per_m: .nan"),
                     ("radius_m: 0.341", "radius_m: .nan"), ("H: [0.0, 0.341]", "H: [0.0, .nan]")):
        assert old in text
        with pytest.raises(ParameterError, match="nan"):
            load_corner_from_string(text.replace(old, new))


def test_a_wheel_centre_off_the_tyre_radius_is_refused(packaged_yaml):
    """Frame S has its origin on the ground under the undeflected tyre: H is one radius up. A radius
    of 5 cm under a wheel centre at 34.1 cm ended in a raw Newton failure of the trim."""
    with pytest.raises(ParameterError, match=r"corner_rear\.yaml: hardpoints_m\.H\[1\] = 0\.341 m "
                                             r"must be the tyre radius"):
        load_corner(packaged_yaml("corner_rear", "tyre: {radius_m: 0.25}"))


def test_a_spring_that_cannot_carry_its_corner_is_refused_at_the_trim(packaged_yaml):
    """Each value in its range, together impossible: a 12 N/mm spring under a 1000 kg corner would
    be compressed by more than its strut is long (free length metres)."""
    from savgs_drake.analysis.trim import trim

    corner = load_corner(packaged_yaml("corner_rear", "spring_stiffness_N_per_m: 12000.0\n"
                                                      "sprung_mass_kg: 1000.0"))
    with pytest.raises(ParameterError, match=r"rear corner: the spring .* static compression "
                                             r"[0-9.]+ m.* free length [0-9.]+ m"):
        trim(corner, 90.0)


def test_the_stops_are_stated_with_the_corner_and_inside_its_geometry():
    for name in ("front", "rear"):
        c = load_corner(name)
        height = c.sprung_cm_m[1] - c.hardpoints_m.H[1]  # the body's reference point over H
        assert 0 < c.bump_stop_m < height and 0 < c.rebound_stop_m < c.tyre.radius_m


# Runs (short: each well under the 20 s a test may take).

def _quarter(scheme, road, **kw):
    from savgs_drake.studies.designs import prepare_quarter_car
    from savgs_drake.studies.quarter_car import case_config, simulate_quarter_car

    cfg = case_config(scheme, road, **kw)
    return simulate_quarter_car(cfg, prepare_quarter_car(cfg)).metrics


def test_a_quarter_car_with_1000_kg_payload_breaks_its_bump_stop_with_the_body_below_the_hub():
    """Before: over the 5 cm bump its body went 52 mm below the wheel centre (the trim 89 mm into
    bump) with limits_violated false."""
    m = _quarter("passive", "bump", payload_kg=1000.0)
    assert m["limits_violated"]
    text = " ".join(m["violations"])
    assert "rear: suspension travel" in text and "bump stop" in text, m["violations"]
    assert "below the wheel centre" in text, m["violations"]
    assert m["suspension_travel_bump_m"] > load_corner("rear").bump_stop_m


def test_a_nominal_quarter_car_run_reports_its_travel_inside_the_stops():
    m = _quarter("passive", "bump", duration_s=2.0)
    rear = load_corner("rear")
    assert not m["limits_violated"] and m["violations"] == []
    assert 0 < m["suspension_travel_bump_m"] < rear.bump_stop_m
    assert 0 < m["suspension_travel_rebound_m"] < rear.rebound_stop_m


def test_a_full_car_with_1000_kg_payload_on_road_c_breaks_its_front_bump_stops():
    """The trim sits 73 mm into bump at the front: road C takes it past the stop."""
    from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig

    from savgs_drake.studies.designs import prepare_full_car
    from savgs_drake.studies.full_car import simulate_full_car

    cfg = FullCarConfig(scheme="passive", road=FullCarRoadConfig(kind="C", length_m=100.0),
                        payload_kg=1000.0)
    m = simulate_full_car(cfg, prepare_full_car(cfg)).metrics
    assert m["limits_violated"]
    assert any(v.startswith("front_left: suspension travel") and "bump stop" in v
               for v in m["violations"]), m["violations"]
    assert len(m["suspension_travel_bump_m"]) == 4


def test_a_nominal_full_car_run_has_no_violation_and_reports_travel_per_corner():
    from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig

    from savgs_drake.studies.designs import prepare_full_car
    from savgs_drake.studies.full_car import simulate_full_car

    cfg = FullCarConfig(scheme="passive", road=FullCarRoadConfig(kind="C", length_m=30.0))
    m = simulate_full_car(cfg, prepare_full_car(cfg)).metrics
    assert not m["limits_violated"], m["violations"]
    assert all(0 < x < 0.05 for x in m["suspension_travel_bump_m"] + m["suspension_travel_rebound_m"])
    assert not math.isnan(sum(m["suspension_travel_bump_m"]))
