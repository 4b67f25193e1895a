"""Outputs: written whole or not at all, with the usual file mode; parameter files named as asked
(issue 12, items 3, 11, 12)."""

import os
import stat

import pytest

from savgs_drake.atomic import atomic_folder, atomic_write_text
from savgs_drake.params import ParameterError, load_actuator, load_attitude_pid, load_vehicle, models_dir


def _mode(path):
    return stat.S_IMODE(os.stat(path).st_mode)


def test_written_files_get_the_umask_mode_not_mkstemp_s(tmp_path):
    old = os.umask(0o022)
    try:
        atomic_write_text(tmp_path / "a.txt", "x\n")
        with atomic_folder(tmp_path / "set") as tmp:
            atomic_write_text(tmp / "report.md", "r\n")
    finally:
        os.umask(old)
    assert _mode(tmp_path / "a.txt") == 0o644
    assert _mode(tmp_path / "set" / "report.md") == 0o644 and _mode(tmp_path / "set") == 0o755
    assert sorted(os.listdir(tmp_path)) == ["a.txt", "set"]  # no temporary left


def test_an_interrupted_set_leaves_the_previous_one_whole(tmp_path):
    out = tmp_path / "chapter"
    out.mkdir()
    (out / "report.md").write_text("old report\n")
    (out / "fig.png").write_text("old figure\n")
    (out / "notes.txt").write_text("the user's\n")
    with pytest.raises(KeyboardInterrupt), atomic_folder(out) as tmp:
        atomic_write_text(tmp / "fig.png", "new figure\n")
        raise KeyboardInterrupt
    assert (out / "fig.png").read_text() == "old figure\n"
    assert sorted(os.listdir(tmp_path)) == ["chapter"]
    with atomic_folder(out) as tmp:
        atomic_write_text(tmp / "fig.png", "new figure\n")
        atomic_write_text(tmp / "report.md", "new report\n")
    assert (out / "fig.png").read_text() == "new figure\n"
    assert (out / "report.md").read_text() == "new report\n"
    assert (out / "notes.txt").read_text() == "the user's\n"  # not ours: left alone
    assert sorted(os.listdir(tmp_path)) == ["chapter"]


@pytest.mark.parametrize("loader, name", [(load_vehicle, "veh.txt"), (load_attitude_pid, "pid.json")])
def test_a_parameter_path_that_is_not_yaml_is_refused_not_replaced_by_the_default(loader, name,
                                                                                   tmp_path):
    (tmp_path / name).write_text("sprung_mass_kg: 1\n")
    with pytest.raises(ParameterError, match=r"is not a \.yaml or \.yml file"):
        loader(tmp_path / name)


def test_a_yaml_path_loads_that_file_whatever_the_suffix_case(tmp_path):
    text = (models_dir() / "actuator.yaml").read_text().replace("gear_ratio: 40.0", "gear_ratio: 41.0")
    assert "gear_ratio: 41" in text
    (tmp_path / "a.YAML").write_text(text)
    assert load_actuator(tmp_path / "a.YAML").gear_ratio == 41
    with pytest.raises(ParameterError, match="no such file"):
        load_actuator(tmp_path / "missing.yaml")


def _corner_text(**changes):
    text = (models_dir() / "corner_rear.yaml").read_text()
    for old, new in changes.items():
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


@pytest.mark.parametrize("old, new, message", [
    ("sprung_mass_kg: 313.0", "sprung_mass_kg: heavy", "sprung_mass_kg = 'heavy' is not a number"),
    ("sprung_mass_kg: 313.0", "sprung_mass_kg: [313.0", "at line"),
    ("sprung_mass_kg: 313.0", "sprung_mass_kg: 313.0\nsprung_mass_kg: 999.0", "given twice"),
])
def test_corner_file_errors_name_the_file_the_key_or_the_line(old, new, message, tmp_path):
    from savgs_drake.params import load_corner

    (tmp_path / "c.yaml").write_text(_corner_text(**{old: new}))
    with pytest.raises(ParameterError, match=message) as err:
        load_corner(tmp_path / "c.yaml")
    assert "c.yaml" in str(err.value)


def test_corner_geometry_that_cannot_be_built_is_refused(tmp_path):
    import dataclasses as dc

    from savgs_drake.params import load_corner

    rear = load_corner("rear")
    with pytest.raises(ParameterError, match=r"sprung_cm_m\[0\] = nan"):
        dc.replace(rear, sprung_cm_m=[float("nan"), 0.3]).validate()
    with pytest.raises(ParameterError, match=r"sprung_cm_m\[1\] = 1000000000.0"):
        dc.replace(rear, sprung_cm_m=[0.0, 1e9]).validate()
    hp = dc.replace(rear.hardpoints_m, E=list(rear.hardpoints_m.G))
    with pytest.raises(ParameterError, match="hardpoints_m.E and G are 0 m apart"):
        dc.replace(rear, hardpoints_m=hp).validate()


@pytest.mark.parametrize("field, value", [("gain", float("nan")), ("gain", 0.0),
                                          ("poles", [float("nan")]), ("zeros", [float("inf")])])
def test_a_weight_that_is_not_a_finite_number_is_refused_before_synthesis(field, value):
    import dataclasses as dc

    from savgs_drake.synthesis.hinf import load_weights

    w = load_weights()
    with pytest.raises(ParameterError, match=f"w_perf1.{field} = "):
        dc.replace(w, w_perf1=dc.replace(w.w_perf1, **{field: value})).validate()
