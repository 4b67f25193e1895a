"""A report's markdown as one self-contained HTML page (``report.html`` beside ``report.md``): the
figures inlined as ``data:`` URIs, no script and no network reference.

Only the markdown our reports write is understood: ``#`` headings, paragraphs, ``-`` lists
(nested by two spaces), pipe tables, fenced code, images on their own line, and inline
``**bold**``, ``*italics*``, ``code`` and ``[links](...)``.
"""

import base64
import html
import re
from pathlib import Path

MIME = {".png": "image/png", ".svg": "image/svg+xml", ".jpg": "image/jpeg", ".jpeg": "image/jpeg"}
STYLE = ("body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.4}"
         "table{border-collapse:collapse;margin:1em 0;font-size:90%}"
         "td,th{border:1px solid #bbb;padding:2px 6px;text-align:left}th{background:#eee}"
         "img{max-width:100%}code,pre{background:#f4f4f4}pre{padding:.5em;overflow-x:auto}")


def _inline(text: str) -> str:
    out = html.escape(text, quote=False)
    out = re.sub(r"`([^`]+)`", r"<code>\1</code>", out)
    out = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", out)
    out = re.sub(r"(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])", r"<i>\1</i>", out)
    return re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", r'<a href="\2">\1</a>', out)


def _image(alt: str, src: str, base: Path) -> str:
    path = base / src
    mime = MIME.get(path.suffix.lower())
    if mime is None or not path.is_file():
        raise ValueError(f"report image {src!r} is not a .png/.svg/.jpg file in {base}")
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<p><img alt="{html.escape(alt)}" src="data:{mime};base64,{data}"></p>'


def _table(rows: list) -> str:
    cells = [[c.strip() for c in r.strip().strip("|").split("|")] for r in rows]
    head, body = cells[0], [r for r in cells[2:]]
    out = ["<table><tr>" + "".join(f"<th>{_inline(c)}</th>" for c in head) + "</tr>"]
    out += ["<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>" for r in body]
    return "\n".join(out) + "</table>"


def _list(items: list) -> str:
    """``items``: (indent, text) pairs, nested by indentation."""
    out, depth = [], []
    for indent, text in items:
        while depth and indent < depth[-1]:
            out.append("</li></ul>")
            depth.pop()
        if depth and indent == depth[-1]:
            out.append("</li>")
        else:
            out.append("<ul>")
            depth.append(indent)
        out.append(f"<li>{_inline(text)}")
    out += ["</li></ul>"] * len(depth)
    return "".join(out)


def markdown_to_html(text: str, *, base: Path, title: str = "report") -> str:
    """``text`` (a report's markdown) as one HTML page, its images read from ``base``."""
    lines, out, i = text.splitlines(), [], 0
    image = re.compile(r"^!\[([^\]]*)\]\(([^)]+)\)$")
    while i < len(lines):
        line = lines[i]
        if not line.strip():
            i += 1
        elif line.startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            out.append("<pre>" + html.escape("\n".join(lines[i + 1:j])) + "</pre>")
            i = j + 1
        elif m := re.match(r"^(#{1,6}) (.*)$", line):
            n = len(m.group(1))
            out.append(f"<h{n}>{_inline(m.group(2))}</h{n}>")
            i += 1
        elif m := image.match(line.strip()):
            out.append(_image(m.group(1), m.group(2), Path(base)))
            i += 1
        elif line.lstrip().startswith("|"):
            j = i
            while j < len(lines) and lines[j].lstrip().startswith("|"):
                j += 1
            out.append(_table(lines[i:j]))
            i = j
        elif re.match(r"^\s*- ", line):
            items = []
            while i < len(lines) and lines[i].strip() and not lines[i].lstrip().startswith("|"):
                m = re.match(r"^(\s*)- (.*)$", lines[i])
                if m:
                    items.append([len(m.group(1)), m.group(2)])
                elif items:  # a continuation line of the item above
                    items[-1][1] += " " + lines[i].strip()
                i += 1
            out.append(_list(items))
        else:
            j = i
            while (j < len(lines) and lines[j].strip() and not re.match(r"^(#|\||```|\s*- )", lines[j])
                   and not image.match(lines[j].strip())):
                j += 1
            out.append("<p>" + _inline(" ".join(x.strip() for x in lines[i:j])) + "</p>")
            i = j
    return (f"<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{html.escape(title)}"
            f"</title><style>{STYLE}</style></head><body>\n" + "\n".join(out) + "\n</body></html>\n")


def write_report_html(out_dir: Path, title: str) -> Path:
    """``out_dir/report.html`` from ``out_dir/report.md`` and its figures."""
    from savgs_drake.reporting.atomic import atomic_write_text

    out_dir = Path(out_dir)
    path = out_dir / "report.html"
    atomic_write_text(path, markdown_to_html((out_dir / "report.md").read_text(), base=out_dir,
                                             title=title))
    return path
