"""`reproduce robustness` in miniature: the mu analysis and the worst case over payload run end to
end through the runner, the varied passive car is the reference, and the report is written."""

import json

import pytest

from savgs_drake.reporting.worst_case import write_robustness
from savgs_drake.studies.parallel import Runner
from savgs_drake.studies.worst_case import study_robustness, worst_case_summary

QUIET = Runner(workers=1, log=lambda msg: None)


def test_the_worst_case_study_end_to_end(tmp_path, fe_design):
    result = study_robustness(seeds=(0,), length_m=30.0, runner=QUIET, schemes=("fe-savgs",),
                              payloads=(0.0, 300.0), dampers=(1.0,), mu_frequencies=8)
    rows = result.data["rows"]
    assert [(r["payload_kg"], r["damper_scale"]) for r in rows] == [(0.0, 1.0), (300.0, 1.0)]
    # Each row is scored against the passive car with its own payload: 300 kg more on the same
    # springs and dampers lowers the body's rms heave acceleration.
    assert rows[1]["passive_rms"]["heave_acceleration_m_per_s2"] < \
        rows[0]["passive_rms"]["heave_acceleration_m_per_s2"]
    worst = result.summary["fe-savgs"]["worst"]["heave"]
    assert worst["improvement_pct"] == min(r["improvement_pct"]["heave"] for r in rows)
    assert result.data["mu"]["wide"]["fe-savgs"]["json"]["payload_range_kg"] == [0.0, 300.0]
    assert {c.name.split(":")[0] for c in result.checks} == {"fe-savgs"}
    data = write_robustness(tmp_path, result)
    assert (tmp_path / "mu_wide_box.png").stat().st_size > 0
    # The report's table gives the measured worst case and where it sits.
    assert (f"{worst['improvement_pct']:+.1f} % ({worst['payload_kg']:g} kg, "
            f"x{worst['damper_scale']:g})") in (tmp_path / "report.md").read_text()
    assert json.loads((tmp_path / "metrics.json").read_text())["checks"] == data["checks"]


def test_the_summary_finds_each_axis_worst_point():
    rows = [{"scheme": "s", "payload_kg": p, "damper_scale": d, "limits_violated": False,
             "improvement_pct": {"heave": h, "pitch": q, "roll": r}}
            for p, d, h, q, r in ((0.0, 1.0, 40.0, 30.0, 20.0), (300.0, 0.8, 35.0, 31.0, 25.0),
                                  (300.0, 1.2, 38.0, 29.0, 10.0))]
    s = worst_case_summary(rows)["s"]
    assert s["nominal"] == {"heave": 40.0, "pitch": 30.0, "roll": 20.0}
    assert (s["worst"]["heave"]["payload_kg"], s["worst"]["heave"]["damper_scale"]) == (300.0, 0.8)
    assert s["worst"]["roll"]["improvement_pct"] == pytest.approx(10.0)
    assert s["worst"]["pitch"]["damper_scale"] == 1.2
