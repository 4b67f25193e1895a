"""Block-diagram pictures (``savgs-drake diagram``): the .dot is Drake's own description of the
built scheme; .svg needs Graphviz's dot and says so when it is missing."""

import shutil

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
    # max-depth 1: the car is one block; its plant is drawn only one level down.
    assert "name=plant" not in dot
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
    md = ("# Title\n\nText with **bold**, `code` and 2 < 3.\n\n- one\n  - nested\n- two\n\n"
          "| a | b |\n|---|---|\n| 1 | x |\n\n![a figure](fig.png)\n")
    page = markdown_to_html(md, base=tmp_path)
    assert "<h1>Title</h1>" in page and "<b>bold</b>" in page and "2 &lt; 3" in page
    assert "<ul><li>one<ul><li>nested</li></ul></li><li>two</li></ul>" in page
    assert "<th>a</th>" in page and "<td>x</td>" in page
    assert 'src="data:image/png;base64,' in page and "<script" not in page
    with pytest.raises(ValueError, match="missing.png"):
        markdown_to_html("![x](missing.png)\n", base=tmp_path)
