"""Measured LLM rows (benchmarks/bench_llm.py's results) in the paper's tables, beside GPT-4's reported rows."""

from __future__ import annotations

import json

import pytest

from spg.core.errors import BadInputError
from spg.eval.llm_rows import llm_rows, with_llm_rows
from spg.eval.results import EvalConfig, EvalReport
from spg.eval.tables import paper_tables


def _summary(ds, kind, acc, iou):
    return {
        "dataset": ds, "kind": kind, "accuracy": acc, "size_accuracy": acc,
        "iou": {"mean": iou, "se": 0.01, "n": 10}, "mse_e3": {"mean": 2.0, "se": 0.1, "n": 10},
        "n_tasks": 10, "n_missing": 3,
    }  # fmt: skip


def _results(tmp_path):
    entry = {
        "learned": 2, "concepts": 15, "refused": 9, "answers": 15, "sketch": "grammar",
        "planning": "analytic move_head", "execution": "lattice", "learn_seconds": 100.0, "eval_seconds": 5.0,
        "summaries": [_summary("I", "simple", 0.25, 0.4), _summary("I", "complex", 0.0, 0.1),
                      _summary("III", "simple", 0.125, 0.3), _summary("III", "complex", 0.0, None)],
    }  # fmt: skip
    path = tmp_path / "llm_local.json"
    path.write_text(
        json.dumps({"model": "Gemma 3 270M (local)", "date": "today", "learning": {"llm-scene-graph": entry}})
    )
    return path


def test_rows_beside_gpt4(tmp_path):
    report = EvalReport(EvalConfig(physics=False), ("I", "III"), (), (), (), False, 0.0)
    report = with_llm_rows(report, _results(tmp_path))
    t1, t2, t3, _ = paper_tables(report)
    models = [r.model for r in t1.rows]
    i = models.index("Gemma 3 270M (local), scene-graph baseline (measured)")
    assert t1.rows[i].source == "measured" and t1.rows[i].values == (0.25, 0.0)
    assert "GPT-4" in models[i + 1 :]
    row3 = next(r for r in t3.rows if r.model.startswith("Gemma"))
    assert row3.values[0] == 0.3 and row3.cells[3] == "—"  # complex IoU not measured: a dash
    assert any("9 of 15 answers refused by validation" in n for n in report.notes)


def test_malformed_results_name_the_file_and_field(tmp_path):
    path = tmp_path / "r.json"
    path.write_text(json.dumps({"model": "m"}))
    with pytest.raises(BadInputError, match=r"r\.json: field learning missing"):
        llm_rows(path)
    path.write_text(json.dumps({"learning": {"llm": {"summaries": []}}}))
    with pytest.raises(BadInputError, match=r"field learning\.llm: malformed"):
        llm_rows(path)
    with pytest.raises(BadInputError, match="cannot read"):
        llm_rows(tmp_path / "missing.json")
