"""The run report: one self-contained HTML file (inline CSS, images as data URIs, no JS needed)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Mapping, Sequence

from spg.eval.results import CONCEPT_KINDS, EvalReport
from spg.eval.tables import PaperTable, html_table, paper_tables, tables_json
from spg.library import Library
from spg.library.curriculum import ConceptRecord
from spg.pipeline.html_parts import Raw, esc, gallery, highlight, json_block, page, table


@dataclass(frozen=True)
class ExtraSection:
    """A further report section: text, embedded images (caption -> PNG) and JSON data."""

    title: str
    text: str = ""
    images: tuple[tuple[str, Path], ...] = ()
    data: object = None  # anything json.dumps takes; shown as a JSON block
    preformatted: bool = False
    tables: tuple[PaperTable, ...] = ()  # rendered like the main tables


@dataclass(frozen=True)
class _Parts:
    """What one report is made of."""

    eval_report: EvalReport | None
    libraries: tuple[tuple[str, Library], ...]
    curriculum: tuple[ConceptRecord, ...] = ()
    timings: tuple[tuple[str, float], ...] = ()
    pictures: tuple[tuple[str, Path], ...] = ()
    extra: tuple[ExtraSection, ...] = field(default_factory=tuple)


def _fmt(x: float | None) -> str:
    """A number for a cell, or a dash."""
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.3f}"


def _section(title: str, body: str, anchor: str = "") -> str:
    """An <h2> section."""
    a = f' id="{esc(anchor)}"' if anchor else ""
    return f"<section{a}><h2>{esc(title)}</h2>{body}</section>"


def _overview(r: EvalReport) -> str:
    """How the evaluation was run, and its notes."""
    mode = "PyBullet physics" if r.physics_used else "analytic lattice (no physics)"
    cfg = ", ".join(f"{k}={v}" for k, v in r.config.to_json().items())
    notes = "".join(f"<li>{esc(n)}</li>" for n in r.notes)
    return (
        f"<p>Datasets {esc(', '.join(r.datasets))}; {len(r.tasks)} tasks; execution: <b>{esc(mode)}</b>; "
        f"{r.seconds:.1f} s.</p><p class='note'>{esc(cfg)}</p>" + (f"<ul>{notes}</ul>" if notes else "")
    )


def _summaries(r: EvalReport) -> str:
    """Per dataset x kind: accuracy, IoU and MSE mean ± s.e., R.D.%."""
    rows = [
        [
            s.dataset,
            s.kind,
            _fmt(s.accuracy),
            _fmt(s.size_accuracy),
            str(s.iou),
            str(s.mse_e3),
            s.n_tasks,
            s.n_missing,
        ]
        for s in r.summaries
    ]
    rd = [[k, _fmt(r.relative_decrease(k))] for k in CONCEPT_KINDS]
    return table(
        [
            "dataset",
            "kind",
            "program acc.",
            "size-level acc.",
            "IoU mean ± s.e.",
            "MSE (1e-3) mean ± s.e.",
            "tasks",
            "missing",
        ],
        rows,
        "Measured, per dataset and kind",
    ) + table(["kind", "R.D.% (IoU, I → III)"], rd)


def _accuracies(r: EvalReport) -> str:
    """Per-concept program accuracy."""
    rows = []
    for a in r.accuracies:
        mark = Raw('<span class="ok">correct</span>' if a.correct else '<span class="bad">wrong</span>')
        rows.append(
            [
                a.dataset,
                a.paper_concept,
                a.name,
                a.kind,
                f"{a.accuracy:.2f}",
                mark,
                ", ".join(map(str, a.failed_sizes)) or "—",
                a.note,
            ]
        )
    return table(
        ["dataset", "paper concept", "name", "kind", "sizes matched", "verdict", "failed sizes", "note"], rows
    )


def _tasks(r: EvalReport) -> str:
    """Every task record, folded away (no JS: <details>)."""
    rows = [
        [
            t.dataset,
            t.name,
            t.sizes[0],
            t.instruction,
            t.call,
            _fmt(t.iou),
            _fmt(t.mse_e3),
            t.execution,
            (t.note + " " + t.learned_error + " " + t.gold_error).strip(),
        ]
        for t in r.tasks
    ]
    return (
        "<details><summary>All task records</summary>"
        + table(
            ["dataset", "name", "size", "instruction", "learned call", "IoU", "MSE", "execution", "note"],
            rows,
        )
        + "</details>"
    )


def _programs(label: str, lib: Library) -> str:
    """Every concept's program, syntax-coloured, with its provenance."""
    names = lib.names
    out = [f"<h3>{esc(label)}</h3>"] if label else []
    for e in lib.entries:
        p = e.provenance
        prov = [
            ("origin", p.origin),
            ("score", _fmt(p.score) if p.score is not None else "—"),
            ("search", p.search or "—"),
            ("plan", p.plan or "—"),
            ("demos", ", ".join(p.demos) or "—"),
            ("created", p.created or "—"),
            ("notes", p.notes or "—"),
        ]
        out.append(
            f'<div class="concept"><h4>{esc(e.name)}({esc(", ".join(e.concept.params))})</h4>'
            f'<pre class="code">{highlight(e.concept.source, names)}</pre>'
            + table(["provenance", ""], prov, cls="prov")
            + "</div>"
        )
    return "".join(out)


def _curriculum(records: Sequence[ConceptRecord]) -> str:
    """Curriculum steps, one row each."""
    rows = []
    for rec in records:
        ok = Raw('<span class="ok">learned</span>' if rec.ok else '<span class="bad">failed</span>')
        rows.append([rec.concept, rec.learned_as, ok, _fmt(rec.score), f"{rec.seconds:.1f}", rec.message])
    return table(["concept", "learned as", "result", "score", "seconds", "message"], rows)


def _extra(sec: ExtraSection) -> str:
    """One extra section."""
    body = ""
    if sec.text:
        body += f'<pre class="code">{esc(sec.text)}</pre>' if sec.preformatted else f"<p>{esc(sec.text)}</p>"
    if sec.tables:
        body += "".join(html_table(t) for t in sec.tables)
    if sec.images:
        body += gallery(sec.images)
    if sec.data is not None:
        body += json_block(sec.data)
    return _section(sec.title, body)


def render_html(parts: _Parts, title: str = "SPG run report") -> str:
    """The whole report as one HTML string."""
    when = datetime.now(UTC).replace(microsecond=0).isoformat()
    body = [
        f"<h1>{esc(title)}</h1><p class='note'>Generated {esc(when)}. Rows marked <i>reported</i> are the "
        "paper's numbers (ICML 2025); the highlighted row is measured by this run.</p>"
    ]
    r = parts.eval_report
    if r is not None:
        body.append(_section("Evaluation", _overview(r), "evaluation"))
        body.append(
            _section(
                "The paper's tables, side by side", "".join(html_table(t) for t in paper_tables(r)), "tables"
            )
        )
        body.append(_section("Measured summaries", _summaries(r)))
        if r.accuracies:
            body.append(_section("Program accuracy per concept", _accuracies(r)))
    if parts.pictures:
        body.append(_section("Structures built by the learned programs", gallery(parts.pictures), "pictures"))
    if parts.libraries:
        body.append(
            _section(
                "Learned programs", "".join(_programs(lbl, lib) for lbl, lib in parts.libraries), "programs"
            )
        )
    if parts.curriculum:
        body.append(_section("Curriculum", _curriculum(parts.curriculum)))
    if parts.timings:
        body.append(
            _section("Timings", table(["step", "seconds"], [[k, f"{v:.2f}"] for k, v in parts.timings]))
        )
    body.extend(_extra(s) for s in parts.extra)
    if r is not None:
        body.append(_section("Task records", _tasks(r)))
    return page(title, "".join(body))


def write_report(
    run_dir: str | Path,
    *,
    eval_report: EvalReport | None,
    library: Library | Mapping[str, Library],
    curriculum_records: Sequence[ConceptRecord] | None = None,
    timings: Mapping[str, float] | None = None,
    pictures: Mapping[str, Path] | None = None,
    extra_sections: Sequence[ExtraSection] | None = None,
    title: str = "SPG run report",
) -> Path:
    """Write run_dir/report.html (self-contained) and run_dir/report.json; return the HTML path."""
    out = Path(run_dir)
    out.mkdir(parents=True, exist_ok=True)
    libs = (
        (("", library),)
        if isinstance(library, Library)
        else tuple((f"Dataset {k}", v) for k, v in library.items())
    )
    parts = _Parts(
        eval_report,
        libs,
        tuple(curriculum_records or ()),
        tuple((timings or {}).items()),
        tuple((k, Path(v)) for k, v in (pictures or {}).items()),
        tuple(extra_sections or ()),
    )
    path = out / "report.html"
    tmp = path.with_suffix(".html.tmp")
    tmp.write_text(render_html(parts, title), encoding="utf-8")
    tmp.replace(path)
    if eval_report is not None:
        data = {
            "eval": eval_report.to_json(),
            "tables": tables_json(eval_report),
            "timings": dict(parts.timings),
        }
        (out / "report.json").write_text(json.dumps(data, indent=1, allow_nan=False), encoding="utf-8")
    return path
