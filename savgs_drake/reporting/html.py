"""A report's markdown as one self-contained HTML page (``report.html`` beside ``report.md``): the
figures inlined as ``data:`` URIs, no script and no network reference.

The markdown is converted by Python-Markdown (the ``markdown`` package) with its ``tables`` and
``fenced_code`` extensions: standard Markdown, so lists nest by four spaces and a ``|`` inside a
table cell is written ``\\|``. Two changes to the library's defaults keep the page self-contained:

- every ``<img>`` (on its own line or inside a paragraph) is read from the report's folder and
  inlined as a ``data:`` URI; an image that is not a ``.png``/``.svg``/``.jpg`` file there (a
  missing file, a URL) is refused with a ``ValueError``;
- raw HTML in the markdown is not passed through but shown as text, so no ``<script>``, ``<link>``
  or ``<iframe>`` can reach the page.
"""

import base64
import html
from pathlib import Path

import markdown
from markdown.extensions import Extension
from markdown.treeprocessors import Treeprocessor

MIME = {".png": "image/png", ".svg": "image/svg+xml", ".jpg": "image/jpeg", ".jpeg": "image/jpeg"}
STYLE = ("body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.4}"
         "table{border-collapse:collapse;margin:1em 0;font-size:90%}"
         "td,th{border:1px solid #bbb;padding:2px 6px;text-align:left}th{background:#eee}"
         "img{max-width:100%}code,pre{background:#f4f4f4}pre{padding:.5em;overflow-x:auto}")


def _data_uri(src: str, base: Path) -> str:
    path = base / src
    mime = MIME.get(path.suffix.lower())
    if "://" in src or src.startswith("//") or mime is None or not path.is_file():
        raise ValueError(f"report image {src!r} is not a .png/.svg/.jpg file in {base}")
    return f"data:{mime};base64," + base64.b64encode(path.read_bytes()).decode("ascii")


class _InlineImages(Treeprocessor):
    def __init__(self, md, base: Path):
        super().__init__(md)
        self.base = base

    def run(self, root):
        for img in root.iter("img"):
            img.set("src", _data_uri(img.get("src", ""), self.base))


class _SelfContained(Extension):
    def __init__(self, base: Path):
        super().__init__()
        self.base = base

    def extendMarkdown(self, md):
        # Raw HTML is escaped, not passed through (block and inline).
        md.preprocessors.deregister("html_block")
        md.inlinePatterns.deregister("html")
        # After the inline patterns (priority 20) have made the <img> elements.
        md.treeprocessors.register(_InlineImages(md, self.base), "inline_images", 15)


def markdown_to_html(text: str, *, base: Path, title: str = "report") -> str:
    """``text`` (a report's markdown) as one HTML page, its images read from ``base``."""
    body = markdown.markdown(text, extensions=["tables", "fenced_code", _SelfContained(Path(base))],
                             output_format="html")
    return (f"<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{html.escape(title)}"
            f"</title><style>{STYLE}</style></head><body>\n" + body + "\n</body></html>\n")


def report_dir(out_dir) -> Path:
    """A chapter's output folder, created (with its parents) if it is not there."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return out


def write_report(out_dir: Path, title: str, report_md: str, data: dict, checks) -> dict:
    """A chapter's report set in ``out_dir``: ``report.md``, ``report.html`` (through
    :func:`write_report_html`) and ``metrics.json`` (``data`` with the ``checks`` last); returns
    what metrics.json holds."""
    import json

    from savgs_drake.atomic import atomic_write_text

    out_dir = Path(out_dir)
    atomic_write_text(out_dir / "report.md", report_md)
    write_report_html(out_dir, title)
    data = {**data, "checks": [c.as_json() for c in checks]}
    atomic_write_text(out_dir / "metrics.json", json.dumps(data, indent=2, default=float) + "\n")
    return data


def write_report_html(out_dir: Path, title: str) -> Path:
    """``out_dir/report.html`` from ``out_dir/report.md`` and its figures."""
    from savgs_drake.atomic import atomic_write_text

    out_dir = Path(out_dir)
    path = out_dir / "report.html"
    atomic_write_text(path, markdown_to_html((out_dir / "report.md").read_text(), base=out_dir,
                                             title=title))
    return path
