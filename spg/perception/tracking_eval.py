"""Colour and shape read through a demonstration's keyframes, against reading the last one alone.

One keyframe cannot tell a lego brick with a block on it from a cube (the studs are hidden
inside the block above: benchmarks/bench_perception.py counts the differing pixels, 0). A
demonstration shows the brick before the block was put on it: tracking the blocks through the
keyframes (spg.perception.demos.track_objects, the words summed over every keyframe that saw the
block) is how a covered brick becomes known. Measured on the final keyframe of held-out
demonstrations of the curriculum's structures built among distractors: each true block matched
to the nearest detection of the final keyframe (within half an edge), its colour and shape read
from that keyframe alone and from its track.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from spg.demos.generate import write_demo_set
from spg.demos.schema import load_demonstration, load_keyframe_images
from spg.perception.demos import SeenFrame, perceive_frame, track_objects
from spg.perception.detect import DetectorConfig
from spg.perception.grounding_net import Grounder
from spg.perception.support import is_covered
from spg.world.config import WorldConfig


@dataclass(frozen=True)
class TrackingReport:
    """Accuracies on the final keyframes (fractions of the true blocks matched to a detection).

    blocks: true blocks over all final keyframes; matched: of them, matched to a detection;
    covered: matched blocks with another block resting on them. `*_frame`: read from the final
    keyframe alone (a detection that shows no pixel reads nothing: wrong); `*_tracked`: read
    from its track. `shape_*_covered`: the same over the covered blocks only.
    """

    demos: int
    blocks: int
    matched: int
    covered: int
    color_frame: float
    color_tracked: float
    shape_frame: float
    shape_tracked: float
    shape_frame_covered: float
    shape_tracked_covered: float


def write_episodes(
    out_dir: Path,
    concepts: Sequence[str],
    sizes: Sequence[int],
    seed: int,
    on_demo: Callable[[Path], None] | None = None,
) -> list[Path]:
    """Held-out demonstrations (scene keyframes + rendered images) of each concept at each size."""
    paths: list[Path] = []
    for k, concept in enumerate(concepts):
        paths += write_demo_set(
            concept, None, None, list(sizes), 1, seed + k, out_dir / concept, on_demo=on_demo
        )
    return paths


def tracking_accuracy(
    paths: Sequence[Path],
    grounder: Grounder,
    world: WorldConfig = WorldConfig(),
    detector: DetectorConfig = DetectorConfig(),
) -> TrackingReport:
    """Colour / shape accuracy on the final keyframe of each demonstration, without and with tracking.

    The demonstrations' images are what perception reads; their scene keyframes are the truth.
    """
    cfg = grounder.config
    hits = {k: 0 for k in ("cf", "ct", "sf", "st", "sfc", "stc")}
    blocks = matched = covered = 0
    for path in paths:
        demo = load_demonstration(path)
        frames: list[SeenFrame] = []
        for images in demo.images:
            rgb, depth = load_keyframe_images(path, images)
            frames.append(perceive_frame(rgb, depth, world.camera, demo.edge, grounder, detector))
        tracks, assigned = track_objects(frames, demo.edge)
        last, truth = frames[-1], demo.keyframes[-1]
        centres = [o.pose.position for o in truth.objects]
        for o in truth.objects:
            blocks += 1
            near = [(math.dist(d.position, o.pose.position), i) for i, d in enumerate(last.detections)]
            dist, di = min(near, default=(math.inf, -1))
            if dist > demo.edge / 2:
                continue
            matched += 1
            seen = last.detections[di].votes > 0
            track = tracks[assigned[-1][di]]
            frame_color = cfg.colors[int(np.argmax(last.color_probs[di]))] if seen else None
            frame_shape = cfg.shapes[int(np.argmax(last.shape_probs[di]))] if seen else None
            track_color = cfg.colors[int(np.argmax(track.color_log))]
            track_shape = cfg.shapes[int(np.argmax(track.shape_scores))]
            under = is_covered(o.pose.position, [c for c in centres if c != o.pose.position], demo.edge)
            covered += under
            hits["cf"] += frame_color == o.color
            hits["ct"] += track_color == o.color
            hits["sf"] += frame_shape == o.shape
            hits["st"] += track_shape == o.shape
            hits["sfc"] += under and frame_shape == o.shape
            hits["stc"] += under and track_shape == o.shape
    m, c = max(matched, 1), max(covered, 1)
    return TrackingReport(
        len(paths),
        blocks,
        matched,
        covered,
        hits["cf"] / m,
        hits["ct"] / m,
        hits["sf"] / m,
        hits["st"] / m,
        hits["sfc"] / c,
        hits["stc"] / c,
    )
