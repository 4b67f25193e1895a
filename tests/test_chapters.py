"""The chapter studies on short records, through their reports: every target is met, or missed
with its reason (a record shorter than the target's, or a recorded miss of
``savgs_drake/studies/recorded_misses.yaml``); a miss without a reason fails the test.

The records are short (30 m roads, 1.5-2 s cases) to keep CI fast. A target judged on a
statistic of a record (an rms, a PSD, a mean power, a settling time) is not judged on a record
shorter than the one the target is stated on; its miss then carries that reason, computed from the
two lengths. Limits, link ranges, stability and the manoeuvres (full records here too) are judged
as on the full run.
"""

import json
import re

import numpy as np
import pytest

from savgs_drake.reporting.markdown import cell
from savgs_drake.studies.parallel import Runner
from savgs_drake.studies.results import Check, explain, recorded_misses, short_record

QUIET = Runner(log=lambda m: None)
UNESCAPED_PIPE = re.compile(r"(?<!\\)\|")


def _met_or_explained(result, folder):
    """Every check met, or missed with a reason that metrics.json keeps and report.md prints."""
    unexplained = [f"{c.name}: {c.measured}" for c in result.unexplained]
    assert not unexplained, "missed without a recorded reason:\n" + "\n".join(unexplained)
    saved = json.loads((folder / "metrics.json").read_text())["checks"]
    assert [(c["check"], c["pass"], c["reason"]) for c in saved] == [
        (c.name, c.met, c.reason) for c in result.checks]
    report = (folder / "report.md").read_text()
    for c in result.checks:
        if not c.met:
            assert cell(c.reason) in report or c.reason in report, c.name


def _tables_keep_their_columns(folder):
    """Every row of every table in report.md has its header's number of columns."""
    block = []
    for line in (folder / "report.md").read_text().splitlines() + [""]:
        if line.startswith("|"):
            block.append((len(UNESCAPED_PIPE.findall(line)), line))
        elif block:
            assert {n for n, _ in block} == {block[0][0]}, [t for n, t in block if n != block[0][0]]
            block = []


def test_recorded_misses_and_short_records():
    """The rule the chapters apply, on made-up checks: a met check has no reason, a miss on a
    short record says so, a miss that a chapter records takes its reason, any other miss has none."""
    for chapter in ("chapter4", "chapter5", "chapter6", "chapter7", "chapter7-vehicle"):
        assert recorded_misses(chapter), chapter
        assert all(p.pattern and len(why) > 40 for p, why in recorded_misses(chapter))
    assert short_record(1000.0, 1000.0, "m") is None
    assert short_record(30.0, 1000.0, "m").startswith("short record, not judged: 30 m here")
    checks = explain("chapter6", [
        Check("road C seed 4: FE-SAVGS better than F-SAVGS on heave rms", "FE 20%, F 26%", False),
        Check("road C seed 4: FE-SAVGS better than F-SAVGS on heave rms", "FE 30%, F 26%", True, "x"),
        Check("road A seed 0: FE-SAVGS heave rms improvement >= 46.0 %", "45%", False),
        Check("road A seed 0: FE-SAVGS heave rms improvement >= 46.0 %", "45%", False, "short record"),
        Check("no actuator limit broken", "A/fe-savgs", False)])
    assert "link's range" in checks[0].reason
    assert checks[1].reason is None
    assert checks[2].reason is None  # seed 0 meets it on the full record: not a recorded miss
    assert checks[3].reason == "short record"
    assert checks[4].reason is None


def test_chapter4_short(tmp_path, chapter4_setup):
    from savgs_drake.reporting.chapter4 import write_chapter4
    from savgs_drake.studies.chapter4 import study_chapter4

    short = {"sine": 2.0, "random": 2.0, "bump": 1.5, "force-sine": 1.5, "force-random": 2.0}
    result = study_chapter4(seeds=(0,), durations=short, runner=QUIET, setup=chapter4_setup)
    data = write_chapter4(tmp_path, result)
    names = {p.name for p in tmp_path.iterdir()}
    assert {"report.md", "report.html", "metrics.json", "fig4_6_singular_values.png",
            "fig4_7_controller_bode.png", "fig_plant_bode.png", "fig4_8_sine.png",
            "fig4_9_road_profile.png", "fig4_10_random.png", "fig4_11_random_psd.png",
            "fig4_12_bump.png", "fig4_13_force_sine.png", "fig_force_random.png",
            "fig4_15_force_random_psd.png", "fig4_16_envelope.png", "fig_frontier.png",
            "fig_mu.png"} == names
    _met_or_explained(result, tmp_path)
    _tables_keep_their_columns(tmp_path)
    report = (tmp_path / "report.md").read_text()
    # The frontier is shown once, on its own line (a paragraph of its own: an image, not a link).
    assert report.count("fig_frontier.png") == 1 and "\n\n![frontier](fig_frontier.png)\n\n" in report
    # The target whose text holds "|a|" keeps its row, in the markdown and on the page.
    page = (tmp_path / "report.html").read_text()
    assert "<td>bump settles faster than passive (|a| &lt; 5% of peak)</td>" in page
    # The bound is monotone in the link-rate budget, and the sweep is reported point by point.
    bound = [p["rci_improvement_pct"] for p in data["frontier"]["h2"]["no_rhi_floor"]]
    assert all(b >= a - 1e-6 for a, b in zip(bound, bound[1:], strict=False))
    assert len(data["frontier"]["sweep"]) == 5
    # H2- and FUZZY-SAVGS on the same roads: one row per seed each, in the report.
    beside = data["beside"]
    assert beside["h2-savgs"]["design"]["verified"] and beside["fuzzy-savgs"]["design"] is None
    assert all([r["seed"] for r in b["rows"]] == [0] for b in beside.values())
    assert "## H2-SAVGS: the bound's controller, run" in report and "## FUZZY-SAVGS" in report
    # MPC-SAVGS beside them, and beside H2-SAVGS on the taller bumps, one row per height.
    assert beside["mpc-savgs"]["design"]["verified"] and "## MPC-SAVGS" in report
    assert [r["bump_height_m"] for r in data["limits"]] == [0.05, 0.08, 0.10]
    assert any("cm bump: MPC-SAVGS beats H2-SAVGS" in c.name for c in result.checks)
    # QA-SAVGS's mu analysis on the corner's QECL: robustly stable, in the report and the metrics.
    assert data["mu"]["qa-savgs"]["robustly_stable"] and "## Structured singular value" in report


def test_chapter5_short(tmp_path, q1_designs, f_design):
    from savgs_drake.reporting.chapter5 import write_chapter5
    from savgs_drake.studies.chapter5 import PREVIEWS, chapter5_designs, study_chapter5
    from savgs_drake.studies.robustness import BOX

    result = study_chapter5(seeds=(0,), length_m=30.0, bump_duration_s=1.5, runner=QUIET,
                            designs=chapter5_designs())  # its own schemes' (the run's cache)
    data = write_chapter5(tmp_path, result)
    names = {p.name for p in tmp_path.iterdir()}
    assert {"report.md", "report.html", "metrics.json", "fig5_7_acc_psd_road_C.png",
            "fig5_8_acc_psd_road_A.png", "fig5_9_pitch_roll_psd_road_C.png",
            "fig5_10_pitch_roll_psd_road_A.png", "fig5_11_road_A_time.png", "fig5_12_13_bump_left.png",
            "fig5_14_envelope_road_C.png", "fig5_frontier.png"} == names
    _met_or_explained(result, tmp_path)
    _tables_keep_their_columns(tmp_path)
    # The robustness table: both SAVGS schemes at every payload / damper point, each scored on
    # the passive car with the same variation, with its closed-loop poles.
    rob = data["robustness"]
    assert [(r["scheme"], r["damper_scale"]) for r in rob] == [
        (s, d) for _, d in BOX for s in ("q1-savgs", "f-savgs")]
    for r in rob:
        # Both loops stable at every point of the box, with the calibrated damper and at rest
        # (tests/test_stability.py sweeps every scheme further).
        assert r["poles"]["stable"] and r["poles"]["max_abs_eigenvalue"] < 1.0, r["poles"]
        assert r["poles_at_rest"]["stable"], r["poles_at_rest"]
    page = (tmp_path / "report.html").read_text()  # one file: the figures inline, nothing fetched
    assert page.count("data:image/png;base64,") == 8 and 'src="http' not in page
    # The full-car frontier: one point per scheme, road and seed, from the same runs.
    pts = data["frontier"]["A"]["f-savgs"][0]
    row = data["summary"]["A"][0]
    assert pts["rci_pct"] == pytest.approx(np.mean(row["f-savgs_improvement_pct"]["rci"]))
    assert pts["power_W"] == pytest.approx(np.mean(row["f-savgs"]["power_mean_W"]))
    assert "<h2>Robustness: payload and damper spread</h2>" in page
    # Ours beside the thesis's schemes: the H2 designs on the frontier and in the report, the
    # preview's gain over the same design without preview on both roads and the bump.
    assert set(data["frontier"]["A"]) == {"q1-savgs", "f-savgs", "f-h2-savgs", *PREVIEWS}
    for scheme in PREVIEWS:
        gain = data["preview_gain"][scheme]
        assert [len(gain[r]) for r in ("A", "C", "bump-left")] == [1, 1, 1]
        a, p = row[f"{scheme}_improvement_pct"], row["f-h2-savgs_improvement_pct"]
        assert gain["A"][0]["rci"] == pytest.approx([x - y for x, y in zip(a["rci"], p["rci"], strict=True)])
        assert data["beside_designs"][scheme]["preview_delay_s"] == pytest.approx(2.6 / (100 / 3.6))
        assert any(f"{scheme.upper()} rear RCI" in c.name for c in result.checks)
    assert "## Ours beside: F-H2-SAVGS and the preview designs" in (tmp_path / "report.md").read_text()


def test_chapter6_short(tmp_path, f_design, fe_design):
    from savgs_drake.reporting.chapter6 import write_chapter6
    from savgs_drake.studies.chapter6 import study_chapter6

    result = study_chapter6(seeds=(0,), length_m=30.0, bump_duration_s=1.5, runner=QUIET,
                            robustness=False,  # chapter 5's test covers it
                            designs={"passive": None, "f-savgs": f_design, "fe-savgs": fe_design})
    data = write_chapter6(tmp_path, result)
    names = {p.name for p in tmp_path.iterdir()}
    assert {"report.md", "report.html", "metrics.json", "fig6_10_body_psd_road_A.png",
            "fig6_10_body_psd_road_C.png", "fig6_11_tyre_psd_road_A.png", "fig6_11_tyre_psd_road_C.png",
            "fig6_12_road_C_time.png", "fig6_13_bump_left.png", "fig6_14_envelope_road_C.png"} == names
    _met_or_explained(result, tmp_path)
    _tables_keep_their_columns(tmp_path)
    row = data["summary"]["A"][0]["fe-savgs"]
    assert row["improvement_pct"]["heave"] > 20.0  # FE-SAVGS's aim, clear even on 30 m of road A


def test_chapter7_short(tmp_path, fe_design, fe_pid_design):
    from savgs_drake.params import load_attitude_pid
    from savgs_drake.reporting.chapter7 import write_chapter7
    from savgs_drake.studies.chapter7 import study_chapter7

    result = study_chapter7(seeds=(0,), length_m=30.0, steady_ay=(3.0,), step_ay=(3.0,),
                            bump_duration_s=1.5, runner=QUIET,
                            longitudinal_schemes=("passive", "pid-savgs"), robustness=False,
                            designs={"passive": None, "pid-savgs": load_attitude_pid(),
                                     "fe-savgs": fe_design, "fe-pid-savgs": fe_pid_design})
    data = write_chapter7(tmp_path, result)
    names = {p.name for p in tmp_path.iterdir()}
    assert {"report.md", "report.html", "metrics.json", "fig7_2_body_psd_road_A.png",
            "fig7_2_body_psd_road_C.png", "fig7_3_road_C_time.png", "fig7_5_steady_cornering.png",
            "fig7_6_step_steer.png", "fig7_8_accel_brake.png", "fig7_9a_envelope_road_C.png",
            "fig7_9b_envelope_accel_brake.png"} == names
    _met_or_explained(result, tmp_path)
    _tables_keep_their_columns(tmp_path)
    # The manoeuvres run their full records here: their misses are judged, not short.
    moves = [c for c in result.checks if c.name.startswith(("steady cornering", "step steer", "accel-brake"))]
    assert moves and not [c for c in moves if c.reason and c.reason.startswith("short record")]
    sc = data["summary"]["manoeuvres"]["steady-cornering"]
    assert sc["passive"]["3.0"]["roll_angle_steady_deg"] > 0.5  # a left turn rolls left side up
    # PID-SAVGS neutralises the moderate steady corner, within the limits (the links 0-160 deg).
    pid = sc["pid-savgs"]["3.0"]
    assert abs(pid["roll_angle_steady_deg"]) < 0.1 * sc["passive"]["3.0"]["roll_angle_steady_deg"]
    assert not pid["limits_violated"]
    assert all(0.0 <= lo and hi <= 160.0 for lo, hi in pid["link_angle_range_deg"])
    # Load transfer: the passive car pitches nose up accelerating and nose down braking (Drake axes,
    # pitch positive nose down); PID-SAVGS takes off at least a third of the braking pitch.
    ab = data["summary"]["manoeuvres"]["accel-brake"]
    assert ab["passive"]["0.0"]["pitch_angle_peak_deg"] < -0.2
    assert ab["passive"]["0.0"]["pitch_angle_peak_braking_deg"] > 0.5
    assert 0.0 < ab["pid-savgs"]["0.0"]["pitch_angle_peak_braking_deg"] < (
        2 / 3 * ab["passive"]["0.0"]["pitch_angle_peak_braking_deg"])
