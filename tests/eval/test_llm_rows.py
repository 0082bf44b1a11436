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


def test_row_names_the_prompt_sizes_and_the_learning_run_date(tmp_path):
    path = _results(tmp_path)
    data = json.loads(path.read_text())
    data["learning"]["llm-scene-graph"]["per_concept"] = [
        {"concept": "row", "prompt_tokens": [795]},
        {"concept": "arch_bridge", "prompt_tokens": [15589, None]},
        {"concept": "x", "prompt_tokens": []},
    ]
    data["runs"] = {"learning": {"date": "2026-12-23 22:00 UTC"}, "reader": {"date": "earlier"}}
    path.write_text(json.dumps(data))
    (row,) = llm_rows(path)
    assert "prompts 795-15,589 tokens" in row.description
    assert row.description.endswith("(benchmarks/bench_llm.py, 2026-12-23 22:00 UTC)")
    del data["runs"], data["learning"]["llm-scene-graph"]["per_concept"]
    path.write_text(json.dumps(data))
    (row,) = llm_rows(path)
    assert "prompts" not in row.description and row.description.endswith("bench_llm.py, today)")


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


def _path_row(valid, correct, mean_s, refusals):
    return {"n": 100, "valid": valid, "judged": valid, "correct": correct, "refusals": refusals,
            "time": {"mean_s": mean_s}}  # fmt: skip


def test_reader_and_sketch_lines_name_the_model_rates_and_time(tmp_path):
    path = _results(tmp_path)
    data = json.loads(path.read_text())
    data["reader"] = {
        "constrained": _path_row(96, 7, 8.04, {"field constraints.0: unknown kind": 3, "no size": 1}),
        "free": _path_row(12, 1, 5.5, {"the answer is not JSON": 88}) | {"structure_correct": 4},
    }
    path.write_text(json.dumps(data))
    report = EvalReport(EvalConfig(physics=False), ("I", "III"), (), (), (), False, 0.0)
    notes = with_llm_rows(report, path, notes=False).notes
    (line,) = [n for n in notes if n.startswith("LLM reader")]
    assert "Gemma 3 270M (local) (measured, local)" in line
    assert "constrained decoding: valid 96/100, correct 7/96, 8.0 s/call" in line
    assert (
        "free decoding: valid 12/100, correct 1/12, 5.5 s/call; refused: the answer is not JSON (88)" in line
    )
    assert not any(n.startswith("LLM Sketch") for n in notes)  # not measured: no line
    data["sketch"] = {"constrained": {"n": 3}}
    path.write_text(json.dumps(data))
    with pytest.raises(BadInputError, match=r"field sketch\.constrained: malformed"):
        with_llm_rows(report, path)


def test_row_descriptions_carry_time_per_call_and_per_concept(tmp_path):
    path = _results(tmp_path)
    data = json.loads(path.read_text())
    data["learning"]["llm-scene-graph"] |= {"time": {"mean_s": 31.26}, "seconds_per_concept": 44.4}
    path.write_text(json.dumps(data))
    (row,) = llm_rows(path)
    assert "31.3 s per LLM call, 44 s per concept" in row.description


def test_a_run_on_some_concepts_says_which_or_how_many(tmp_path):
    path = _results(tmp_path)
    data = json.loads(path.read_text())
    entry = data["learning"]["llm-scene-graph"]
    data["learning"] = {"llm-scene-graph": entry | {"concept_names": ["row"]}, "llm": entry | {
        "concept_names": ["tower", "row", "column", "x"]}}  # fmt: skip
    path.write_text(json.dumps(data))
    few, many = llm_rows(path)
    assert few.model == "Gemma 3 270M (local), scene-graph baseline, row only"
    assert many.model == "Gemma 3 270M (local), SPG + LLM proposer, 4 of 15 concepts"
