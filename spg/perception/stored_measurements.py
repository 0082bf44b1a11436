"""The stored closed-loop measurements of `--perception`, for the report: the full-size
`spg eval --datasets I,III --perception` (benchmarks/bench_eval_perception.py) and the paper's
instructions and goal scenes by sight with each robot (benchmarks/bench_closed_loop.py --store).

Both take minutes to hours (the report's own closed-loop runs are teleport only, a few seconds
each); the report prints what is stored, marked as stored, and nothing when nothing is.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

RESULTS = Path(__file__).parent / "results"
EVAL = RESULTS / "eval_perception.json"
LOOP = RESULTS / "closed_loop.json"

ATTRIBUTE_ONLY = "attribute-only rows (the simulator choosing blocks and positions): III 1.00 / 0.98"


def _load(path: Path) -> dict[str, Any] | None:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def eval_lines(path: Path = EVAL) -> list[str]:
    """The stored full-size eval by sight: IoU simple / complex per dataset."""
    data = _load(path)
    if data is None or not data.get("iou"):
        return []
    cells = []
    for dataset, kinds in sorted(data["iou"].items()):
        s, c = kinds.get("simple", {}), kinds.get("complex", {})
        n = s.get("tasks", 0) + c.get("tasks", 0)
        cells.append(
            f"{dataset} {s.get('mean', float('nan')):.2f} / {c.get('mean', float('nan')):.2f} ({n} tasks)"
        )
    part = "" if data.get("complete") else f" (part: {', '.join(data.get('chunks', []))})"
    return [
        "Stored measurement, full-size `spg eval --datasets I,III --perception` (positions, choice and "
        f"placement from perception; benchmarks/bench_eval_perception.py){part}: IoU simple / complex "
        + "; ".join(cells)
        + f"; beside the {ATTRIBUTE_ONLY}."
    ]


def loop_lines(path: Path = LOOP) -> list[str]:
    """The stored closed-loop runs (each robot): ok or not, per instruction or scene."""
    data = _load(path)
    if data is None or not data.get("runs"):
        return []
    by_robot: dict[str, list[dict[str, Any]]] = {}
    for r in data["runs"]:
        by_robot.setdefault(str(r["robot"]), []).append(r)
    parts = [
        f"{robot} {sum(bool(r['ok']) for r in runs)}/{len(runs)} ("
        + ", ".join(f"{r['name']} {'ok' if r['ok'] else 'FAILED'}" for r in runs)
        + ")"
        for robot, runs in by_robot.items()
    ]
    return [
        "Stored measurement, the paper's three constrained instructions and its two goal-planning scenes "
        "by sight (benchmarks/bench_closed_loop.py): " + "; ".join(parts) + "."
    ]
