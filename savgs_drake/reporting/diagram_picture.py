"""Block-diagram pictures of a scheme (``savgs-drake diagram``): Drake's ``GetGraphvizString``,
written as ``.dot``, or drawn to ``.svg`` by Graphviz's ``dot`` (not installed by default:
Debian's ``graphviz`` package)."""

import re
import shutil
import subprocess
from pathlib import Path

from savgs_drake.atomic import atomic_write_text
from savgs_drake.params import ParameterError

SUFFIXES = (".dot", ".svg")


def check_can_draw(path: Path):
    """ParameterError (before any work) when ``path`` is ``.svg`` and ``dot`` is missing."""
    if Path(path).suffix.lower() == ".svg" and shutil.which("dot") is None:
        raise ParameterError(f"--out = '{path}' needs Graphviz's dot, which is not installed "
                             "(apt-get install graphviz), or write the .dot file instead "
                             f"(--out {Path(path).with_suffix('.dot')})")


def without_loggers(dot: str) -> str:
    """``dot`` without its ``VectorLogSink`` nodes, the blocks that gather what they log (named
    ``logged_...``: :class:`savgs_drake.analysis.monitor.LogBook`) and the edges into them (the
    logs every scheme carries would otherwise crowd the picture)."""
    node = re.compile(r"^(s\d+) \[shape=none, border=0, label=<\n(?:(?!^>\];).*\n)*?"
                      r"(?:<B>VectorLogSink</B>(?:<BR/>)?|name=logged_\w+)\n(?:.*\n)*?>\];\n", re.M)
    sinks = set(node.findall(dot))
    dot = node.sub("", dot)
    return "".join(line for line in dot.splitlines(keepends=True)
                   if not any(re.search(rf"-> {s}(:|\s|$)", line) for s in sinks))


def write_diagram_picture(diagram, path: Path, *, max_depth: int | None = None,
                          loggers: bool = False) -> Path:
    """``diagram``'s Graphviz description (``max_depth`` levels of nested diagrams; all when
    None; the loggers only with ``loggers``) as ``path``: ``.dot`` as it is, ``.svg`` through
    ``dot -Tsvg``."""
    path = Path(path)
    check_can_draw(path)
    dot = diagram.GetGraphvizString() if max_depth is None else diagram.GetGraphvizString(
        max_depth=max_depth)
    if not loggers:
        dot = without_loggers(dot)
    if path.suffix.lower() == ".dot":
        atomic_write_text(path, dot)
        return path
    svg = subprocess.run(["dot", "-Tsvg"], input=dot, capture_output=True, text=True, check=False)
    if svg.returncode != 0:
        raise RuntimeError(f"dot -Tsvg failed: {svg.stderr.strip().splitlines()[-1:]}")
    atomic_write_text(path, svg.stdout)
    return path
