"""HTML building blocks for the self-contained report: CSS, data-URI images, highlighted programs."""

from __future__ import annotations

import base64
import html
import io
import json
import keyword
import mimetypes
import tokenize
from pathlib import Path
from typing import Any, Iterable, Sequence

from spg.lang.primitives import PRIMITIVES_BY_NAME as PRIMITIVES

BUILTINS = frozenset({"range"})

CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1200px;margin:2em auto;
 padding:0 1em;color:#1d232a;line-height:1.45}
h1{border-bottom:3px solid #2b6cb0;padding-bottom:.2em}h2{margin-top:2em;border-bottom:1px solid #ccd}
table{border-collapse:collapse;margin:.8em 0;font-size:.92em}
th,td{border:1px solid #c9ced6;padding:.25em .6em;text-align:right}th{background:#eef2f7}
td:first-child,th:first-child{text-align:left}caption{font-weight:600;text-align:left;padding:.3em 0}
tr.measured{background:#e6f4ea;font-weight:600}tr.reported td{color:#444}
p.note{font-size:.85em;color:#555;margin-top:-.4em}
pre.code{background:#f7f8fa;border:1px solid #dde;padding:.6em .8em;overflow-x:auto;font-size:.88em}
.kw{color:#a626a4;font-weight:600}.prim{color:#0b62c4;font-weight:600}.str{color:#50a14f}
.num{color:#b76b01}.com{color:#8a8f98;font-style:italic}.fn{color:#c18401;font-weight:600}
.concept{border:1px solid #dde;border-radius:6px;padding:.2em 1em 1em;margin:1em 0}
.prov{font-size:.85em;color:#333}.prov td{text-align:left}
.gallery{display:flex;flex-wrap:wrap;gap:1em}.gallery figure{margin:0;border:1px solid #dde;padding:.4em;
 background:#fff}.gallery img{max-width:360px;display:block}figcaption{font-size:.85em;text-align:center}
.ok{color:#1e7d32;font-weight:600}.bad{color:#c62828;font-weight:600}
details summary{cursor:pointer;font-weight:600}
""".strip()


def esc(x: object) -> str:
    """HTML-escaped text of anything."""
    return html.escape(str(x))


def data_uri(path: str | Path) -> str:
    """A file as a base64 data URI (images embedded, nothing referenced)."""
    p = Path(path)
    mime = mimetypes.guess_type(p.name)[0] or "application/octet-stream"
    return f"data:{mime};base64,{base64.b64encode(p.read_bytes()).decode('ascii')}"


def figure(path: str | Path, caption: str) -> str:
    """An embedded image with a caption."""
    return f'<figure><img alt="{esc(caption)}" src="{data_uri(path)}"><figcaption>{esc(caption)}</figcaption></figure>'


def gallery(items: Iterable[tuple[str, str | Path]]) -> str:
    """A wrapping row of embedded images."""
    return '<div class="gallery">' + "".join(figure(p, c) for c, p in items) + "</div>"


def highlight(source: str, concept_names: Iterable[str] = ()) -> str:
    """Syntax-coloured HTML of SPG program text (Python tokens; primitives and concepts marked)."""
    names = frozenset(concept_names)
    starts = [0]
    for line in source.splitlines(keepends=True):
        starts.append(starts[-1] + len(line))

    def offset(pos: tuple[int, int]) -> int:
        """Absolute character offset of a (row, col) token position."""
        return min(starts[min(pos[0] - 1, len(starts) - 1)] + pos[1], len(source))

    out: list[str] = []
    done = 0
    try:
        for tok in tokenize.generate_tokens(io.StringIO(source).readline):
            if tok.type == tokenize.ENDMARKER:
                break
            a, b = offset(tok.start), offset(tok.end)
            if a < done:
                continue
            out.append(esc(source[done:a]))
            cls = _token_class(tok, names)
            out.append(f'<span class="{cls}">{esc(source[a:b])}</span>' if cls else esc(source[a:b]))
            done = b
    except (tokenize.TokenError, IndentationError, SyntaxError):
        return esc(source)
    return "".join(out) + esc(source[done:])


def _token_class(tok: tokenize.TokenInfo, names: frozenset[str]) -> str:
    """CSS class of one token ('' for plain)."""
    if tok.type == tokenize.NAME:
        if keyword.iskeyword(tok.string):
            return "kw"
        if tok.string in PRIMITIVES or tok.string in BUILTINS:
            return "prim"
        if tok.string in names:
            return "fn"
    return {tokenize.STRING: "str", tokenize.NUMBER: "num", tokenize.COMMENT: "com"}.get(tok.type, "")


def table(headers: Sequence[str], rows: Iterable[Sequence[object]], caption: str = "", cls: str = "") -> str:
    """A plain HTML table (cells escaped; pass `Raw` to keep markup)."""
    head = "".join(f"<th>{esc(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{_cell(c)}</td>" for c in r) + "</tr>" for r in rows)
    cap = f"<caption>{esc(caption)}</caption>" if caption else ""
    return f'<table class="{cls}">{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


class Raw(str):
    """Markup that table() must not escape."""


def _cell(c: object) -> str:
    """One table cell: Raw kept, floats to 3 decimals, None as a dash."""
    if isinstance(c, Raw):
        return str(c)
    if c is None:
        return "—"
    if isinstance(c, float):
        return f"{c:.3f}"
    return esc(c)


def json_block(data: Any) -> str:
    """Pretty JSON in a <pre>."""
    return f'<pre class="code">{esc(json.dumps(data, indent=2, default=str))}</pre>'


def page(title: str, body: str) -> str:
    """A complete HTML document with inline CSS and no external references."""
    return (
        f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{esc(title)}</title>'
        f'<meta name="viewport" content="width=device-width, initial-scale=1"><style>{CSS}</style></head>'
        f"<body>{body}</body></html>\n"
    )
