"""The report's stored closed-loop rows: printed from the stored files, nothing from a missing or broken one."""

from __future__ import annotations

import json
from pathlib import Path

from spg.perception.stored_measurements import eval_lines, loop_lines


def test_the_stored_eval_is_printed_per_dataset_and_marked_when_partial(tmp_path: Path) -> None:
    path = tmp_path / "eval.json"
    iou = {"I": {"simple": {"mean": 0.9999, "tasks": 54}, "complex": {"mean": 0.991, "tasks": 36}}}
    path.write_text(json.dumps({"iou": iou, "chunks": ["I_3", "I_4", "I_5"], "complete": False}))
    (line,) = eval_lines(path)
    assert "I 1.00 / 0.99 (90 tasks)" in line and "(part: I_3, I_4, I_5)" in line
    path.write_text(json.dumps({"iou": iou, "chunks": [], "complete": True}))
    assert "part:" not in eval_lines(path)[0]


def test_the_stored_runs_count_per_robot(tmp_path: Path) -> None:
    path = tmp_path / "loop.json"
    runs = [
        {"robot": "teleport", "name": "λ1", "ok": True},
        {"robot": "panda", "name": "λ1", "ok": True},
        {"robot": "panda", "name": "repair a tower", "ok": False},
    ]
    path.write_text(json.dumps({"runs": runs}))
    (line,) = loop_lines(path)
    assert "teleport 1/1 (λ1 ok)" in line and "panda 1/2 (λ1 ok, repair a tower FAILED)" in line


def test_nothing_is_printed_from_a_missing_or_broken_file(tmp_path: Path) -> None:
    assert eval_lines(tmp_path / "none.json") == [] and loop_lines(tmp_path / "none.json") == []
    broken = tmp_path / "broken.json"
    broken.write_text("{not json")
    assert eval_lines(broken) == [] and loop_lines(broken) == []
