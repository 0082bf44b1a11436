"""Detection measured against the simulator: matching, precision, recall, 3-D position error."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from spg.core.types import Scene
from spg.perception.detect import Detection


@dataclass(frozen=True)
class Match:
    """One true block and the detection matched to it (None: missed); error in metres."""

    object_id: int
    detection: int | None
    error: float
    visible_pixels: int


@dataclass(frozen=True)
class FrameScore:
    """Matches of one keyframe and the detections matched to nothing (false positives)."""

    matches: tuple[Match, ...]
    false_positives: int


def match_detections(
    truth: Scene,
    detections: Sequence[Detection],
    edge: float,
    visible: dict[int, int],
    max_distance: float = 0.5,
) -> FrameScore:
    """Greedy nearest matching of detections to true blocks within `max_distance` edges."""
    pairs = sorted(
        (math.dist(o.pose.position, d.position), oi, di)
        for oi, o in enumerate(truth.objects)
        for di, d in enumerate(detections)
    )
    taken_o: dict[int, tuple[int, float]] = {}
    taken_d: set[int] = set()
    for dist, oi, di in pairs:
        if dist > max_distance * edge:
            break
        if oi in taken_o or di in taken_d:
            continue
        taken_o[oi] = (di, dist)
        taken_d.add(di)
    matches = tuple(
        Match(
            o.id,
            taken_o[oi][0] if oi in taken_o else None,
            taken_o[oi][1] if oi in taken_o else math.inf,
            visible.get(o.id, 0),
        )
        for oi, o in enumerate(truth.objects)
    )
    return FrameScore(matches, len(detections) - len(taken_d))
