"""RESULT.json of `spg do`: everything `spg execute` writes, plus the reading, assignment and checks."""

from __future__ import annotations

from typing import Any, Sequence

from spg.agent.checker import Check
from spg.agent.constraints import constraint_json
from spg.agent.executors import Execution
from spg.agent.slot_assignment import Grounding
from spg.demos.scene_file import scene_json


def understood_text(grounding: Grounding) -> str:
    """The reading in canonical English; when another reader than our grammar read it (an LLM), it
    ends with which one: "(read by the llm reader, model NAME)"."""
    reading = grounding.reading
    text = reading.understood(grounding.sizes)
    if reading.reader != "grammar":
        text += f" (read by the {reading.reader} reader" + (
            f", model {reading.reader_model})" if reading.reader_model else ")"
        )
    return text


def result_json(
    grounding: Grounding, execution: Execution, checks: Sequence[Check], seed: int, error: str
) -> dict[str, Any]:
    """The RESULT.json dict (design doc, "RESULT.json")."""
    goal = grounding.goal
    return {
        "call": goal.call,
        "seed": seed,
        "edge": goal.edge,
        "start_head": list(goal.start),
        "error": error,
        "all_supported": execution.all_supported,
        "initial_scene": scene_json(execution.initial),
        "final_scene": scene_json(execution.final),
        "actions": list(goal.actions),
        "placements": [
            {
                "object_id": p.object_id,
                "target": list(p.target),
                "final": list(p.final),
                "supported": p.supported,
                "reason": p.reason,
            }
            for p in execution.placements
        ],
        "instruction": grounding.reading.text,
        "understood": understood_text(grounding),
        "constraints": [constraint_json(c) for c in grounding.reading.constraints],
        "assignment": [
            {"slot": s.index, "object_id": s.object_id, "cell": list(s.cell), "target": list(s.target)}
            for s in goal.slots
        ],
        "checks": [
            {"constraint": c.constraint, "satisfied": c.satisfied, "detail": c.detail} for c in checks
        ],
        "moves": [
            {"object_id": m.object_id, "from": list(m.source), "to": list(m.destination)}
            for m in execution.moves
        ],
    }
