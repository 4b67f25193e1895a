"""Chapter 7 on the vehicle, its judging and its report, on a made-up summary (the study's runs
are minutes long; each case it runs is tested on its own in tests/diagrams/test_vehicle.py): a
spin is a miss of its own and its a_y leaves the reductions, every table keeps its columns."""

import re

from savgs_drake.reporting.chapter7_vehicle import write_chapter7_vehicle
from savgs_drake.studies.chapter7_vehicle import SCHEMES, checks
from savgs_drake.studies.results import ChapterResult

UNESCAPED_PIPE = re.compile(r"(?<!\\)\|")


def _m(**kw):
    base = {"limits_violated": False, "power_mean_W": [100.0] * 4, "spun": False,
            "sideslip_peak_deg": -2.0, "link_angle_range_deg": [[80.0, 100.0]] * 4}
    return {**base, **kw}


def _summary():
    roll = {"passive": 2.0, "f-savgs": 2.0, "fe-savgs": 3.0, "pid-savgs": 0.1, "fe-pid-savgs": 0.15}
    steady = {s: {"2.0": _m(roll_angle_steady_deg=r / 2), "7.0": _m(roll_angle_steady_deg=r * 1.5)}
              for s, r in roll.items()}
    steady["passive"]["7.0"] = _m(roll_angle_steady_deg=3.0, spun=True, sideslip_peak_deg=-88.0)
    brake = {s: {"0.0": _m(pitch_angle_peak_braking_deg=1.4 * (0.3 if "pid" in s else 1.0),
                           pitch_angle_peak_deg=-0.6 * (0.3 if "pid" in s else 1.0))}
             for s in SCHEMES}
    lane = {s: {"0.0": _m(lane_excursion_m=-0.05 if s != "f-savgs" else 0.02,
                          gates_passed=s != "f-savgs")} for s in SCHEMES}
    row = {"seed": 0, **{s: {"rms": {"heave": 0.3, "pitch": 0.3, "roll": 0.9},
                             "power_mean_W": [100.0] * 4, "limits_violated": False,
                             "link_angle_range_deg": [[80.0, 100.0]] * 4,
                             **({} if s == "passive" else
                                {"improvement_pct": {"heave": 45.0, "pitch": 30.0, "roll": 10.0}})}
                         for s in SCHEMES}}
    return {"roads": {"A": [row], "C": [row]},
            "manoeuvres": {"steady-cornering": steady, "accel-brake": brake, "lane-change": lane},
            "full_car": {"steady-cornering": {s: {"2.0": d["2.0"]} for s, d in steady.items()}},
            "step_steer_sizes": {"2.0": {"road_wheel_rad": 0.0087, "runs": [[0.009, 2.1], [0.0087, 2.0]],
                                         "lateral_acceleration_steady_m_per_s2": 2.0},
                                 "7.0": {"road_wheel_rad": None, "error": "beyond its reach"}},
            "lane_change_limits": {"passive": {"passed_kmh": 52.0, "failed_kmh": 53.5,
                                               "runs": [[52.0, -0.04, False], [53.5, 0.07, False]]}}}


def test_a_spin_is_its_own_miss_and_leaves_the_reductions():
    res = checks(_summary(), length_m=1000.0)
    names = {c.name: c for c in res}
    spun = [c for c in res if "holds its manoeuvre" in c.name]
    assert len(spun) == 1 and not spun[0].met and "-88" in spun[0].measured
    # Only the a_y every scheme held is judged for the reductions: 2 m/s^2, not 7.
    assert any("steady cornering a_y 2.0" in n for n in names)
    assert not any("steady cornering a_y 7.0" in n for n in names)
    lanes = [c for c in res if c.name.startswith("vehicle lane change")]
    assert [c.met for c in lanes] == [s != "f-savgs" for s in SCHEMES]
    assert any("step steer a_y 7.0" in c.name and not c.met for c in res)
    assert names["vehicle: no actuator limit broken"].met


def test_the_report_keeps_its_columns(tmp_path):
    summary = _summary()
    write_chapter7_vehicle(tmp_path, ChapterResult("chapter7-vehicle", {}, summary,
                                                   checks(summary), {"seeds": (0,), "length_m": 1000.0,
                                                                     "schemes": SCHEMES}))
    text = (tmp_path / "report.md").read_text()
    assert "(spun)" in text and "52.0" in text
    block = []
    for line in text.splitlines() + [""]:
        if line.startswith("|"):
            block.append(len(UNESCAPED_PIPE.findall(line)))
        elif block:
            assert len(set(block)) == 1
            block = []
