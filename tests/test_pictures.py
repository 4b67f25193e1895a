"""Block-diagram pictures (``savgs-drake diagram``): the .dot is Drake's own description of the
built scheme; .svg needs Graphviz's dot and says so when it is missing."""

import shutil

import numpy as np
import pytest

from savgs_drake.cli import main


def test_the_dot_file_names_every_block_of_the_scheme(tmp_path, capsys):
    out = tmp_path / "pid.dot"
    assert main(["diagram", "--car", "full", "--scheme", "pid-savgs", "--out", str(out)]) == 0
    dot = out.read_text()
    assert dot.startswith("digraph")
    for block in ("name=full_car_pid-savgs", "name=attitude_pid", "name=link_drives",
                  "name=savgs_full_car"):
        assert block in dot
    # max-depth 1: the car is one block; its plant is drawn only one level down. The loggers are
    # left out unless asked for, with the edges into them.
    assert "name=plant" not in dot and "VectorLogSink" not in dot
    assert main(["diagram", "--car", "full", "--scheme", "pid-savgs", "--loggers", "--out",
                 str(out)]) == 0
    with_logs = out.read_text()
    # One logger (the diagram's LogBook) behind the multiplexer of everything logged.
    assert with_logs.count("VectorLogSink") == 1 and "name=logged_signals" in with_logs
    assert "name=logged_signals" not in dot and with_logs.count("->") > dot.count("->") + 10
    assert main(["diagram", "--car", "quarter", "--scheme", "passive", "--max-depth", "2",
                 "--out", str(out)]) == 0
    assert "name=plant" in out.read_text()


def test_svg_without_graphviz_is_refused_with_the_way_out(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    code = main(["diagram", "--car", "quarter", "--scheme", "passive", "--out", str(tmp_path / "d.svg")])
    err = capsys.readouterr().err
    assert code == 2 and "needs Graphviz's dot" in err and "d.dot" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(shutil.which("dot") is None,
                    reason="Graphviz's dot is not installed (apt-get install graphviz; .ci/run does)")
def test_svg_is_drawn_by_graphviz(tmp_path):
    out = tmp_path / "d.svg"
    assert main(["diagram", "--car", "quarter", "--scheme", "passive", "--out", str(out)]) == 0
    svg = out.read_text()
    assert "<svg" in svg and "quarter_car_passive" in svg


def test_the_report_page_is_the_markdown_with_its_figures_inline(tmp_path):
    import matplotlib.pyplot as plt

    from savgs_drake.reporting.html import markdown_to_html

    fig = plt.figure()
    fig.savefig(tmp_path / "fig.png")
    plt.close(fig)
    # Standard Markdown (Python-Markdown): a nested list is indented by four spaces.
    md = ("# Title\n\nText with **bold**, `code` and 2 < 3.\n\n- one\n    - nested\n- two\n\n"
          "| a | b |\n|---|---|\n| 1 | x |\n\n![a figure](fig.png)\n\n<script>alert(1)</script>\n")
    page = markdown_to_html(md, base=tmp_path)
    flat = page.replace("\n", "")
    assert "<h1>Title</h1>" in page and "<strong>bold</strong>" in page and "2 &lt; 3" in page
    assert "<ul><li>one<ul><li>nested</li></ul></li><li>two</li></ul>" in flat
    assert "<th>a</th>" in page and "<td>x</td>" in page
    assert 'src="data:image/png;base64,' in page and "<script" not in page  # raw HTML is text
    with pytest.raises(ValueError, match="missing.png"):
        markdown_to_html("![x](missing.png)\n", base=tmp_path)
    with pytest.raises(ValueError, match="http"):
        markdown_to_html("![x](https://example.com/x.png)\n", base=tmp_path)


def test_the_report_page_keeps_escaped_pipes_in_one_cell_and_inlines_images_in_text(tmp_path):
    import re

    from savgs_drake.reporting.html import markdown_to_html

    (tmp_path / "f.svg").write_text('<svg xmlns="http://www.w3.org/2000/svg"/>')
    md = ("| case | value |\n|---|---|\n| a \\| b | 1 |\n\n"
          "The bound lies beyond the claim. ![frontier](f.svg) Read on.\n")
    page = markdown_to_html(md, base=tmp_path)
    assert re.findall(r"<td>(.*?)</td>", page) == ["a | b", "1"]
    para = re.search(r"<p>The bound.*?</p>", page, re.S).group(0)
    assert re.search(r'<img alt="frontier" src="data:image/svg\+xml;base64,[A-Za-z0-9+/=]+"', para)
    assert "<a " not in page and "f.svg" not in page


def _commands(page: str) -> list:
    """The meshcat commands a static page replays (msgpack, base64 in ``fetch("data:...")``)."""
    import base64
    import re

    import msgpack

    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"\)', page)
    return [msgpack.unpackb(base64.b64decode(b), raw=False, strict_map_key=False) for b in blobs]


def _offline(page: str) -> bool:
    """Nothing the page loads comes from the network: no external script, style sheet or image.
    (The inlined meshcat bundle names a WebXR CDN it uses only in VR mode.)"""
    import re

    return re.search(r'<(script|link|img|iframe)\b[^>]*\b(src|href)="(https?:)?//', page) is None


def _tracks(page: str) -> dict:
    anim = next(c for c in _commands(page) if c["type"] == "set_animation")
    return {a["path"]: a["clip"]["tracks"] for a in anim["animations"]}


def test_the_full_car_animation_is_one_offline_page_with_every_frame(tmp_path, capsys):
    out = tmp_path / "car.html"
    assert main(["animate", "--car", "full", "--scheme", "passive", "--road", "C", "--length-m", "30",
                 "--duration", "0.5", "--out", str(out)]) == 0
    page = out.read_text()
    assert _offline(page)
    tracks = _tracks(page)
    assert {"/road", "/drake/visualizer/gt_body/body",
            "/drake/visualizer/rear_left/single_link"} <= set(tracks)
    frames = int(0.5 * 30) + 1
    assert all(len(t["keys"]) == frames for tr in tracks.values() for t in tr)
    # The body moves on road C, and the road slides back under the wheels at 100 km/h.
    body = next(t for t in tracks["/drake/visualizer/gt_body/body"] if t["name"] == ".position")
    heights = [k["value"][2] for k in body["keys"]]
    assert max(heights) - min(heights) > 1e-4
    road = next(t for t in tracks["/road"] if t["name"] == ".position")["keys"]
    assert road[-1]["value"][0] == pytest.approx(-0.5 * 100 / 3.6, rel=1e-3)


def test_the_vehicle_animation_drives_through_the_cones_and_steers(tmp_path, capsys):
    """The vehicle's lane change: the cones and the path on the ground, the scene moved so the
    car stays in view (by its own distance driven: it starts 20 m before the course at 50 km/h),
    and the front tyres, on their wheel bodies, steer (yaw) while the rear ones do not."""
    from pydrake.common.eigen_geometry import Quaternion
    from pydrake.math import RotationMatrix

    out = tmp_path / "vehicle.html"
    assert main(["animate", "--car", "vehicle", "--scheme", "passive", "--manoeuvre", "lane-change",
                 "--duration", "2.0", "--out", str(out)]) == 0
    page = out.read_text()
    assert _offline(page)
    objects = [c["path"] for c in _commands(page) if c["type"] == "set_object"]
    assert sum("/drake/ground/cone_" in p for p in objects) == 12
    assert any(p.endswith("/drake/ground/path") for p in objects)
    tracks = _tracks(page)
    scene = next(t for t in tracks["/drake"] if t["name"] == ".position")["keys"]
    assert scene[-1]["value"][0] == pytest.approx(20.0 - 2.0 * 50 / 3.6, abs=0.3)

    def axle_angle_deg(wheel):
        """The largest angle between the wheel's spin axis (its frame's y, unchanged by the spin)
        and the body's y over the frames (meshcat's quaternions are x, y, z, w)."""
        def y_axis(path):
            q = [k["value"] for k in next(t for t in tracks[path] if t["name"] == ".quaternion")["keys"]]
            return [RotationMatrix(Quaternion(w, x, y, z)).matrix()[:, 1].copy() for x, y, z, w in q]

        body = y_axis("/drake/visualizer/gt_vehicle_body/body")
        return max(np.degrees(np.arccos(min(1.0, abs(float(a @ b)))))
                   for a, b in zip(y_axis(f"/drake/visualizer/{wheel}/wheel"), body, strict=True))

    assert axle_angle_deg("front_left") > 1.0  # steered by more than a degree
    assert axle_angle_deg("rear_left") < 0.5  # the rear only cambers a little


def test_the_quarter_car_animation_moves_its_road_patch(tmp_path, capsys, caplog):
    out = tmp_path / "corner.html"
    assert main(["animate", "--car", "quarter", "--scheme", "passive", "--road", "bump",
                 "--duration", "1.5", "--out", str(out)]) == 0
    # Not live: no Meshcat port announced (drake's logger goes to stderr, or to pytest's caplog).
    assert "Meshcat listening" not in capsys.readouterr().err + caplog.text
    page = out.read_text()
    assert _offline(page)
    patch = next(t for t in _tracks(page)["/road/patch"] if t["name"] == ".position")["keys"]
    top = max(k["value"][2] for k in patch) + 0.01  # the patch is 2 cm thick, centred 1 cm down
    assert 0.045 < top <= 0.0501  # the 5 cm bump passes under the tyre


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(CHROMIUM is None, reason="no headless browser: apt-get install chromium "
                                             "(.ci/run installs it)")
def test_the_animation_renders_in_a_headless_browser_offline(tmp_path, capsys):
    """Chromium (software WebGL, every host name unresolvable) loads the page: the scene is drawn
    (not a blank canvas) and the console shows no script error."""
    import subprocess

    import matplotlib.image

    out = tmp_path / "car.html"
    assert main(["animate", "--car", "full", "--scheme", "passive", "--road", "A", "--length-m", "30",
                 "--duration", "0.5", "--out", str(out)]) == 0
    shot = tmp_path / "shot.png"
    proc = subprocess.run(
        [CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", "--host-resolver-rules=MAP * ~NOTFOUND",
         "--window-size=800,600", "--virtual-time-budget=8000", "--enable-logging=stderr", "--v=0",
         f"--user-data-dir={tmp_path / 'profile'}", f"--screenshot={shot}", out.as_uri()],
        capture_output=True, text=True, timeout=120, check=False)
    assert shot.is_file(), proc.stderr[-2000:]
    console = [line for line in proc.stderr.splitlines() if "CONSOLE" in line]
    assert not [line for line in console if "Uncaught" in line or "Error" in line], console
    pixels = matplotlib.image.imread(shot)[..., :3]
    assert pixels.std() > 0.02  # a drawn scene, not one flat colour


def test_the_library_never_selects_a_matplotlib_backend():
    """So a notebook's figures show inline: importing the studies and the figure helpers leaves
    matplotlib's backend unresolved (only the CLI selects Agg)."""
    import os
    import subprocess
    import sys

    code = ("import matplotlib; import savgs_drake.studies.chapter4, savgs_drake.studies.chapter5, "
            "savgs_drake.studies.chapter6, savgs_drake.studies.chapter7, savgs_drake.reporting.figures, "
            "savgs_drake.analysis.monitor, savgs_drake.studies.animation; "
            "print(matplotlib.rcParams._get_backend_or_none())")
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert out.stdout.strip() == "None"


def _full_schemes():
    from savgs_drake.diagrams import schemes

    return schemes.names("full")


@pytest.mark.parametrize("scheme", _full_schemes())
def test_every_full_car_scheme_animates_and_draws(scheme, full_car_designs, tmp_path):
    from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig, make_full_car_diagram

    from savgs_drake.reporting.diagram_picture import write_diagram_picture
    from savgs_drake.studies.animation import animate
    from savgs_drake.studies.designs import prepare_full_car

    config = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="A", length_m=30.0))
    prepared = prepare_full_car(config, design=full_car_designs[scheme])
    out = animate(config, tmp_path / "a.html", prepared, duration_s=0.2)
    page = (tmp_path / "a.html").read_text()
    assert out["frames"] == 7 and _offline(page)
    assert "/drake/visualizer/front_right/single_link" in _tracks(page)
    diagram, _ = make_full_car_diagram(config, prepared)
    dot = write_diagram_picture(diagram, tmp_path / "d.dot").read_text()
    assert f"name=full_car_{scheme}" in dot


def test_the_quarter_car_schemes_animate_and_the_live_view_serves(rear_qa_design, tmp_path):
    from savgs_drake.diagrams.quarter_car import QuarterCarConfig, RoadConfig

    from savgs_drake.studies.animation import animate
    from savgs_drake.studies.designs import prepare_quarter_car

    config = QuarterCarConfig(scheme="qa-savgs", road=RoadConfig(kind="bump", duration_s=1.0))
    prepared = prepare_quarter_car(config, design=rear_qa_design)
    out = animate(config, tmp_path / "q.html", prepared, duration_s=0.3, live=True)
    assert out["live_url"].startswith("http://") and out["frames"] == 10
    assert "/drake/visualizer/savgs_corner_rear/single_link" in _tracks((tmp_path / "q.html").read_text())
