"""Measured LLM rows for the paper's tables, read from the results file of benchmarks/bench_llm.py.

The benchmark runs the paper's scene-graph baseline protocol and SPG with the LLM proposer on a
real model (Gemma 3 270M on this machine, or any endpoint) and evaluates the libraries on
Datasets I and III; each of its `learning` entries becomes one `MeasuredBaseline` row, named
after the model and the protocol, beside the paper's reported GPT-4 rows. A missing or
malformed file is a BadInputError naming the file and the field.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

from spg.core.errors import BadInputError
from spg.eval.metrics import MeanSE
from spg.eval.results import EvalReport, GroupSummary, MeasuredBaseline

# The committed results of the last benchmark run (shown in the report beside the paper's rows).
DEFAULT_RESULTS = Path(__file__).resolve().parents[2] / "benchmarks" / "results" / "llm_local.json"
PROTOCOLS = {"llm-scene-graph": "scene-graph baseline", "llm": "SPG + LLM proposer"}


def _mean_se(d: object, where: str) -> MeanSE:
    if not isinstance(d, dict):
        raise BadInputError(f"{where}: expected {{mean, se, n}}")
    mean, se = d.get("mean"), d.get("se")
    return MeanSE(
        math.nan if mean is None else float(mean), math.nan if se is None else float(se), int(d.get("n", 0))
    )


def _summary(d: dict[str, object], where: str) -> GroupSummary:
    acc, size_acc = d.get("accuracy"), d.get("size_accuracy")
    return GroupSummary(
        str(d["dataset"]),
        str(d["kind"]),
        None if acc is None else float(str(acc)),
        None if size_acc is None else float(str(size_acc)),
        _mean_se(d.get("iou"), f"{where}.iou"),
        _mean_se(d.get("mse_e3"), f"{where}.mse_e3"),
        int(str(d.get("n_tasks", 0))),
        int(str(d.get("n_missing", 0))),
    )


def _subset(entry: dict[str, object]) -> str:
    """', row only' (or ', 9 of 15 concepts') when the run learned some of the 15 concepts; nothing
    when it learned them all."""
    names = entry.get("concept_names")
    if isinstance(names, list) and 0 < len(names) < 15:
        return f", {', '.join(map(str, names))} only" if len(names) <= 3 else f", {len(names)} of 15 concepts"
    return ""


def _prompts(entry: dict[str, object]) -> str:
    """', prompts 795-15,589 tokens' from the per-concept calls (nothing when the file has none)."""
    per = entry.get("per_concept")
    if not isinstance(per, list):
        return ""
    tokens = [
        t for c in per if isinstance(c, dict) for t in c.get("prompt_tokens") or () if isinstance(t, int)
    ]
    if not tokens:
        return ""
    return f", prompts {min(tokens):,}-{max(tokens):,} tokens"


def _date(data: dict[str, object]) -> str:
    """When the learning rows were measured (a file updated section by section keeps each run's)."""
    runs = data.get("runs")
    run = runs.get("learning") if isinstance(runs, dict) else None
    if isinstance(run, dict) and run.get("date"):
        return str(run["date"])
    return str(data.get("date", "?"))


def llm_rows(path: Path) -> tuple[MeasuredBaseline, ...]:
    """One measured row per protocol of the results file."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise BadInputError(f"{path}: cannot read the LLM results ({err.strerror})") from None
    except ValueError:
        raise BadInputError(f"{path}: not JSON") from None
    learning = data.get("learning") if isinstance(data, dict) else None
    if not isinstance(learning, dict):
        raise BadInputError(
            f"{path}: field learning missing (run benchmarks/bench_llm.py without --no-learning)"
        )
    model = str(data.get("model", "LLM"))
    rows = []
    for proposer, entry in learning.items():
        where = f"{path}: field learning.{proposer}"
        try:
            summaries = tuple(_summary(s, f"{where}.summaries.{i}") for i, s in enumerate(entry["summaries"]))
            timing = entry.get("time", {})
            per_call = f", {timing['mean_s']:.1f} s per LLM call" if timing.get("mean_s") is not None else ""
            per_concept = entry.get("seconds_per_concept")
            desc = (
                f"{PROTOCOLS.get(proposer, proposer)} with {model}: {entry['learned']}/{entry['concepts']} "
                f"concepts learned, {entry['refused']} of {entry['answers']} answers refused by validation"
                f"{per_call}"
                + (f", {per_concept:.0f} s per concept" if per_concept is not None else "")
                + _prompts(entry)
                + "; "
                f"Sketch by {entry['sketch']}, planning {entry['planning']}, {entry['execution']} execution "
                f"(benchmarks/bench_llm.py, {_date(data)})"
            )
            rows.append(
                MeasuredBaseline(
                    model=f"{model}, {PROTOCOLS.get(proposer, proposer)}" + _subset(entry),
                    description=desc,
                    summaries=summaries,
                    tasks=(),
                    accuracies=(),
                    accuracy_label="program accuracy",
                    training={},
                    seconds=float(entry.get("learn_seconds", 0.0)) + float(entry.get("eval_seconds", 0.0)),
                    execution=str(entry["execution"]),
                )
            )
        except (KeyError, TypeError, ValueError) as err:
            raise BadInputError(f"{where}: malformed ({err})") from None
    return tuple(rows)


PATHS = {"reader": "LLM reader of `spg do`", "sketch": "LLM Sketch"}
DECODING = {"constrained": "constrained decoding", "free": "free decoding"}


def _path_note(label: str, model: str, entry: object, where: str) -> str:
    """One line: valid-answer rate, accuracy, time per call of each decoding mode of one LLM path."""
    if not isinstance(entry, dict):
        raise BadInputError(f"{where}: expected {{constrained, free}}")
    parts = []
    for mode, row in entry.items():
        try:
            t = row.get("time", {})
            reasons = "; ".join(f"{k} ({v})" for k, v in list(row["refusals"].items())[:2])
            parts.append(
                f"{DECODING.get(mode, mode)}: valid {row['valid']}/{row['n']}, correct {row['correct']}/"
                f"{row['judged']}, {t.get('mean_s', 0):.1f} s/call"
                + (f"; refused: {reasons}" if reasons else "")
            )
        except (AttributeError, KeyError, TypeError) as err:
            raise BadInputError(f"{where}.{mode}: malformed ({err})") from None
    return f"{label} with {model} (measured, local): " + " | ".join(parts)


def llm_path_notes(path: Path) -> tuple[str, ...]:
    """The reader's and Sketch's measured lines of the results file (none when it measured neither)."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return ()  # llm_rows names the file's problem
    if not isinstance(data, dict):
        return ()
    model = str(data.get("model", "LLM"))
    return tuple(
        _path_note(label, model, data[key], f"{path}: field {key}")
        for key, label in PATHS.items()
        if key in data
    )


def with_llm_rows(report: EvalReport, path: Path | None = None, notes: bool = True) -> EvalReport:
    """The report with the LLM rows of `path` (default: the committed results, when present) added,
    and the reader's and Sketch's measured lines among its notes; `notes`: each row's description
    among the report's notes too."""
    if path is None:
        path = DEFAULT_RESULTS
        if not path.is_file():
            return report
    rows = llm_rows(path)
    extra = tuple(f"{b.model} (measured): {b.description}" for b in rows) if notes else ()
    return dataclasses.replace(
        report, baselines=(*report.baselines, *rows), notes=(*report.notes, *extra, *llm_path_notes(path))
    )
