"""What every report page is made of: style, escaping, numbers, tables, figures."""

from __future__ import annotations

import base64
import html
import math
import tempfile
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from tscobs.errors import MissingExtraError

__all__ = ["STYLE", "ci", "escape", "figure", "number", "page", "table"]

STYLE = """
body { font-family: sans-serif; max-width: 72em; margin: 2em auto; padding: 0 1em;
  color: #222; line-height: 1.4; }
table { border-collapse: collapse; margin: 0.5em 0 1.2em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: left; }
th { background: #eee; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.move td { background: #e6f4e6; font-weight: bold; }
p.note { color: #555; } p.warning { color: #a00; font-weight: bold; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.5em 0; }
"""


def escape(value: Any) -> str:
    """The text, HTML-escaped."""
    return html.escape(str(value), quote=True)


def number(value: Any) -> str:
    """A number for a table: thousands separated, small p-values in e-notation."""
    if value is None or not math.isfinite(float(value)):
        return "-"
    v = float(value)
    if v == 0:
        return "0"
    if abs(v) >= 1000:
        return f"{v:,.0f}"
    return f"{v:.2e}" if abs(v) < 1e-3 else f"{v:.4g}"


def ci(low: Any, high: Any) -> str:
    """An interval, as text."""
    return f"[{number(low)}, {number(high)}]"


def table(columns: str, rows: Iterable[Sequence[Any]], marks: Any = ()) -> str:
    """An HTML table of ``|``-separated columns; rows whose index is in marks stand out.

    Floats are formatted by :func:`number` and right-aligned; everything is escaped.
    """
    head = "".join(f"<th>{escape(h)}</th>" for h in columns.split("|"))
    body = []
    for i, row in enumerate(rows):
        cells = "".join(
            f'<td class="num">{escape(number(c))}</td>'
            if isinstance(c, float)
            else f"<td>{escape('-' if c is None else c)}</td>"
            for c in row
        )
        body.append(f"<tr{' class=move' if i in marks else ''}>{cells}</tr>")
    return f"<table><tr>{head}</tr>{''.join(body)}</table>"


def figure(draw: Callable[[Path], Any], alt: str) -> str:
    """The figure ``draw`` writes to a path, as an embedded PNG (a note without it)."""
    try:
        with tempfile.TemporaryDirectory(prefix="tscobs-report-") as folder:
            target = Path(folder) / "figure.png"
            draw(target)
            data = base64.b64encode(target.read_bytes()).decode("ascii")
    except MissingExtraError as error:
        return f'<p class="note">{escape(error)}</p>'
    return f'<img alt="{escape(alt)}" src="data:image/png;base64,{data}">'


def page(title: str, sections: Sequence[str]) -> str:
    """A whole self-contained page."""
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{escape(title)}</title><style>{STYLE}</style></head><body>"
        f"<h1>{escape(title)}</h1>{''.join(sections)}</body></html>\n"
    )
