"""The paper's Tables 1-4, with our measured row beside the paper's SPG row and its baselines.

Each table is data (`PaperTable`), rendered as a rich table, markdown, HTML or JSON.
Rows from the paper are marked "reported"; ours "measured".
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass

from rich.table import Table as RichTable

from spg.eval import paper_numbers as paper
from spg.eval.results import EvalReport, GroupSummary, MeasuredBaseline

MEASURED = "SPG (ours, measured)"
NA = "NA"
DASH = "—"


@dataclass(frozen=True)
class Row:
    """One model's row: printed cells, the numbers behind them, and where they come from."""

    model: str
    cells: tuple[str, ...]
    values: tuple[float | None, ...]
    source: str  # "measured" | "reported"


@dataclass(frozen=True)
class PaperTable:
    """A table of the paper: key ('table1'..), title, column groups and headers, rows, a note."""

    key: str
    title: str
    groups: tuple[tuple[str, int], ...]
    columns: tuple[str, ...]
    rows: tuple[Row, ...]
    note: str = ""

    def to_json(self) -> dict[str, object]:
        """JSON-serialisable form."""
        return {
            "key": self.key,
            "title": self.title,
            "groups": [list(g) for g in self.groups],
            "columns": list(self.columns),
            "note": self.note,
            "rows": [
                {
                    "model": r.model,
                    "source": r.source,
                    "cells": list(r.cells),
                    "values": [None if v is None or math.isnan(v) else v for v in r.values],
                }
                for r in self.rows
            ],
        }


def _f(x: float | None, digits: int = 2) -> str:
    """A number, or a dash when not measured."""
    return DASH if x is None or math.isnan(x) else f"{x:.{digits}f}"


def _pm(mean: float | None, se: float | None) -> str:
    """mean ± se."""
    return DASH if mean is None or math.isnan(mean) else f"{mean:.2f} ± {_f(se)}"


def _reported(model: str, nums: tuple[float, ...], fmt: tuple[str, ...]) -> Row:
    """A paper row from its numbers; fmt 'pm' pairs two numbers as mean ± se."""
    cells: list[str] = []
    vals: list[float] = []
    i = 0
    for f in fmt:
        if f == "pm":
            cells.append(_pm(nums[i], nums[i + 1]))
            vals.extend(nums[i : i + 2])
            i += 2
        else:
            cells.append(_f(nums[i]))
            vals.append(nums[i])
            i += 1
    return Row(model, tuple(cells), tuple(vals), "reported")


def _acc(s: GroupSummary | None) -> float | None:
    """Program accuracy of a group, if measured."""
    return None if s is None else s.accuracy


def _iou(s: GroupSummary | None) -> tuple[float | None, float | None]:
    """IoU mean and s.e., if measured."""
    return (None, None) if s is None or s.iou.n == 0 else (s.iou.mean, s.iou.se)


def _mse(s: GroupSummary | None) -> tuple[float | None, float | None]:
    """MSE mean and s.e., if measured."""
    return (None, None) if s is None or s.mse_e3.n == 0 else (s.mse_e3.mean, s.mse_e3.se)


def _measured(cells: list[str], values: list[float | None]) -> Row:
    """Our row."""
    return Row(MEASURED, tuple(cells), tuple(values), "measured")


def _baselines(report: EvalReport | None) -> tuple[MeasuredBaseline, ...]:
    """The baselines measured in the same run (none without a report)."""
    return report.baselines if report is not None else ()


def _baseline_row(b: MeasuredBaseline, cells: list[str], values: list[float | None]) -> Row:
    """A measured baseline's row."""
    return Row(f"{b.model} (measured)", tuple(cells), tuple(values), "measured")


def _t1_values(src: EvalReport | MeasuredBaseline | None) -> list[float | None]:
    """Table 1's numbers of one source: accuracy simple, complex."""
    return [_acc(src.summary("I", k)) if src else None for k in ("simple", "complex")]


def table1(report: EvalReport | None) -> PaperTable:
    """Table 1: program accuracy (Dataset I), simple and complex."""
    s, c = (report.summary("I", "simple"), report.summary("I", "complex")) if report else (None, None)
    rows = [_measured([_f(_acc(s)), _f(_acc(c))], [_acc(s), _acc(c)])]
    for b in _baselines(report):
        v = _t1_values(b)
        rows.append(_baseline_row(b, [_f(x) for x in v], v))
    rows += [_reported(m, v, ("n", "n")) for m, v in paper.PROGRAM_ACCURACY.items()]
    rows += [Row(m, (NA, NA), (None, None), "reported") for m in paper.PROGRAM_ACCURACY_NOT_APPLICABLE]
    note = "Measured: a concept counts as correct when it builds the gold structure at every size 1..10."
    if any(b.accuracy_label != "program accuracy" for b in _baselines(report)):
        note += (
            " Measured baselines have no program: their cells hold structure accuracy (the predicted "
            "structure equals the gold one block for block at every size 1..10)."
        )
    return PaperTable(
        "table1", "Table 1: Program Accuracy (Dataset I)", (), ("Simple", "Complex"), tuple(rows), note
    )


def table2(report: EvalReport | None) -> PaperTable:
    """Table 2: in-distribution (Dataset I) IoU and MSE, mean ± s.e."""
    s, c = (report.summary("I", "simple"), report.summary("I", "complex")) if report else (None, None)
    nums = [*_iou(s), *_mse(s), *_iou(c), *_mse(c)]
    cells = [_pm(nums[0], nums[1]), _pm(nums[2], nums[3]), _pm(nums[4], nums[5]), _pm(nums[6], nums[7])]
    rows = [_measured(cells, nums)]
    for bl in _baselines(report):
        bs, bc = bl.summary("I", "simple"), bl.summary("I", "complex")
        bn = [*_iou(bs), *_mse(bs), *_iou(bc), *_mse(bc)]
        rows.append(_baseline_row(bl, [_pm(bn[i], bn[i + 1]) for i in range(0, 8, 2)], bn))
    rows += [_reported(m, a + b, ("pm",) * 4) for m, (a, b) in paper.IN_DISTRIBUTION.items()]
    return PaperTable(
        "table2",
        "Table 2: In-distribution Performance (Mean ± Std-error)",
        (("Simple", 2), ("Complex", 2)),
        ("IoU", "MSE (1e-3)", "IoU", "MSE (1e-3)"),
        tuple(rows),
    )


def _t3_values(src: EvalReport | MeasuredBaseline | None) -> list[float | None]:
    """Table 3's numbers of one source: IoU, R.D.%, MSE for simple then complex."""
    vals: list[float | None] = []
    for kind in ("simple", "complex"):
        s = src.summary("III", kind) if src else None
        rd = src.relative_decrease(kind) if src else None
        vals += [_iou(s)[0], rd, _mse(s)[0]]
    return vals


def _t4_values(src: EvalReport | MeasuredBaseline | None) -> list[float | None]:
    """Table 4's numbers of one source: accuracy, IoU, MSE for simple then complex."""
    vals: list[float | None] = []
    for kind in ("simple", "complex"):
        s = src.summary("II", kind) if src else None
        vals += [_acc(s), _iou(s)[0], _mse(s)[0]]
    return vals


def table3(report: EvalReport | None) -> PaperTable:
    """Table 3: OOD (Dataset III) IoU, R.D.% from Table 2, MSE."""
    rows = [_measured([_f(v) for v in _t3_values(report)], _t3_values(report))]
    for b in _baselines(report):
        rows.append(_baseline_row(b, [_f(v) for v in _t3_values(b)], _t3_values(b)))
    rows += [_reported(m, a + b, ("n",) * 6) for m, (a, b) in paper.OUT_OF_DISTRIBUTION.items()]
    return PaperTable(
        "table3",
        "Table 3: OOD Performance (Dataset III)",
        (("Simple", 3), ("Complex", 3)),
        ("IoU", "R.D%", "MSE", "IoU", "R.D%", "MSE"),
        tuple(rows),
        "R.D% is the relative decrease in IoU from Table 2. MSE is in 1e-3 units.",
    )


def table4(report: EvalReport | None) -> PaperTable:
    """Table 4: Dataset II (reversed names): accuracy, IoU, MSE."""
    rows = [_measured([_f(v) for v in _t4_values(report)], _t4_values(report))]
    for b in _baselines(report):
        rows.append(_baseline_row(b, [_f(v) for v in _t4_values(b)], _t4_values(b)))
    rows += [_reported(m, a + b, ("n",) * 6) for m, (a, b) in paper.REVERSED_NAMES.items()]
    return PaperTable(
        "table4",
        "Table 4: Perf. on Dataset II with Reversed Names",
        (("Simple", 3), ("Complex", 3)),
        ("Acc.", "IoU", "MSE", "Acc.", "IoU", "MSE"),
        tuple(rows),
        "Acc. is program accuracy, MSE in 1e-3 units.",
    )


def paper_tables(report: EvalReport | None) -> tuple[PaperTable, ...]:
    """Tables 1-4 with our measured row (dashes for datasets not evaluated)."""
    return (table1(report), table2(report), table3(report), table4(report))


def rich_table(t: PaperTable) -> RichTable:
    """A rich table for the terminal; our row in bold, reported rows dim-labelled."""
    out = RichTable(title=t.title, caption=t.note or None, title_justify="left")
    out.add_column("Model")
    spans = [g for g, n in t.groups for _ in range(n)] or [""] * len(t.columns)
    for g, c in zip(spans, t.columns):
        out.add_column(f"{g} {c}".strip(), justify="right")
    out.add_column("source")
    for r in t.rows:
        style = "bold" if r.source == "measured" else None
        out.add_row(r.model, *r.cells, r.source, style=style)
    return out


def markdown_table(t: PaperTable) -> str:
    """A GitHub-flavoured markdown table (group names prefixed to column headers)."""
    spans = [g for g, n in t.groups for _ in range(n)] or [""] * len(t.columns)
    head = ["Model", *[f"{g} {c}".strip() for g, c in zip(spans, t.columns)], "source"]
    lines = [f"**{t.title}**", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in t.rows:
        model = f"**{r.model}**" if r.source == "measured" else r.model
        lines.append("| " + " | ".join([model, *r.cells, r.source]) + " |")
    if t.note:
        lines += ["", f"_{t.note}_"]
    return "\n".join(lines) + "\n"


def html_table(t: PaperTable) -> str:
    """An HTML table (two header rows when the paper groups its columns)."""
    e = html.escape
    parts = [f'<table class="paper"><caption>{e(t.title)}</caption><thead>']
    if t.groups:
        parts.append(
            '<tr><th rowspan="2">Model</th>'
            + "".join(f'<th colspan="{n}">{e(g)}</th>' for g, n in t.groups)
            + '<th rowspan="2">source</th></tr><tr>'
            + "".join(f"<th>{e(c)}</th>" for c in t.columns)
            + "</tr>"
        )
    else:
        parts.append(
            "<tr><th>Model</th>" + "".join(f"<th>{e(c)}</th>" for c in t.columns) + "<th>source</th></tr>"
        )
    parts.append("</thead><tbody>")
    for r in t.rows:
        parts.append(
            f'<tr class="{r.source}"><td>{e(r.model)}</td>'
            + "".join(f"<td>{e(c)}</td>" for c in r.cells)
            + f"<td>{e(r.source)}</td></tr>"
        )
    parts.append("</tbody></table>")
    if t.note:
        parts.append(f'<p class="note">{e(t.note)}</p>')
    return "".join(parts)


def tables_json(report: EvalReport | None) -> list[dict[str, object]]:
    """Tables 1-4 as JSON data (for --json)."""
    return [t.to_json() for t in paper_tables(report)]
