"""What the arm adds to RESULT.json per placement: its grasp, the placement error, the duration."""

from __future__ import annotations

import math
from typing import Sequence

from spg.core.types import PlacementRecord, Scene
from spg.robot.pick_place import CarryRecord, PandaPlacer
from spg.robot.registry import Robot


def placement_fields(
    records: Sequence[CarryRecord], placements: Sequence[PlacementRecord]
) -> list[dict[str, object]]:
    """Per placement (in order): `grasp` ({"ok": bool, ...}), `placement_error_mm`, `duration_s` (simulated s).

    Records are matched to placements in order by object id and target; a placement the arm
    never attempted (e.g. its target was occupied) gets `{"ok": False, "reason": "not attempted"}`.
    """
    pending = list(records)
    out: list[dict[str, object]] = []
    for p in placements:
        match = next(
            (r for r in pending if r.object_id == p.object_id and math.dist(r.target, p.target) < 1e-9), None
        )
        if match is not None:
            pending.remove(match)
        out.append(
            {
                "grasp": dict(match.grasp) if match is not None else {"ok": False, "reason": "not attempted"},
                "placement_error_mm": round(1000.0 * math.dist(p.final, p.target), 2),
                "duration_s": round(match.duration_s, 3) if match is not None else 0.0,
            }
        )
    return out


def failed_carries(
    records: Sequence[CarryRecord], placements: Sequence[PlacementRecord]
) -> list[CarryRecord]:
    """Records of carries that failed and so never became a placement (the run stopped there)."""
    done = {(p.object_id, tuple(p.target)) for p in placements}
    return [r for r in records if not r.grasp.get("ok") and (r.object_id, tuple(r.target)) not in done]


def add_robot_fields(
    data: dict[str, object],
    robot: Robot,
    placements: Sequence[PlacementRecord],
    final: Scene,
    error: str,
) -> None:
    """Add the arm's keys to a RESULT.json dict in place (nothing for teleporting).

    `robot` names the robot; every placement gets `grasp`, `placement_error_mm`, `duration_s`;
    a carry that failed (and so stopped the run, `error`) is appended as an unsupported placement
    (`final`: the scene at the end, for where the block lies).
    """
    if not isinstance(robot.placer, PandaPlacer):
        return
    data["robot"] = robot.name
    entries = data["placements"]
    assert isinstance(entries, list)
    for entry, fields in zip(entries, placement_fields(robot.placer.records, placements)):
        entry.update(fields)
    finals = {o.id: list(o.pose.position) for o in final.objects}
    for r in failed_carries(robot.placer.records, placements):
        entries.append(
            {
                "object_id": r.object_id,
                "target": list(r.target),
                "final": finals.get(r.object_id),
                "supported": False,
                "reason": error,
                "grasp": dict(r.grasp),
                "placement_error_mm": None,
                "duration_s": round(r.duration_s, 3),
            }
        )
