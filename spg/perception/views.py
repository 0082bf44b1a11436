"""A second camera view: blocks one camera cannot see (behind a tower, under a taller block) the other
often can. Detection gives world-frame centres from depth in each view; the views' detections are
fused by position (two within half an edge are one block, described by the view that shows it
with more pixels). Rendering is cheap (a 320 x 240 TinyRenderer frame): the second view costs
one more render and one more detection per look.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, Sequence, TypeVar

import numpy as np

from spg.perception.detect import DetectorConfig, detect_blocks
from spg.perception.evaluate import match_detections
from spg.perception.scenes import SceneRecipe, random_scene
from spg.world.config import CameraConfig, WorldConfig
from spg.world.tabletop import TabletopEnv

OPPOSITE = CameraConfig(eye=(0.0, 1.5, 1.35), target=(0.0, -0.03, 0.0))
"""The second view: the default camera's mirror image across the table (it looks from behind)."""


def views(n: int, world: WorldConfig = WorldConfig()) -> tuple[CameraConfig, ...]:
    """The cameras of `n` views (1: the world's camera; 2: and the opposite one)."""
    if n not in (1, 2):
        raise ValueError(f"views: 1 or 2, got {n}")
    return (world.camera, OPPOSITE)[:n]


class Located(Protocol):
    """Anything with a world-frame `position` and a pixel count `votes` (a detection, a perceived block)."""

    @property
    def position(self) -> tuple[float, float, float]:
        """Centre (m)."""
        ...

    @property
    def votes(self) -> int:
        """Pixels that showed it."""
        ...


T = TypeVar("T", bound=Located)


def fuse(per_view: Sequence[Sequence[T]], edge: float) -> list[T]:
    """The blocks of several views as one list: each later view's block within half an edge of one
    already listed is that block (the one with more pixels describes it), else it is added."""
    out: list[T] = []
    for found in per_view:
        for b in found:
            near = [
                (math.dist(o.position, b.position), k)
                for k, o in enumerate(out)
                if math.dist(o.position, b.position) < edge / 2
            ]
            if not near:
                out.append(b)
                continue
            _d, k = min(near)
            if b.votes > out[k].votes:
                out[k] = b
    return out


@dataclass(frozen=True)
class ViewRecall:
    """Detection recall over every block (hidden ones included) with one and with two views."""

    frames: int
    blocks: int
    recall_one: float
    recall_two: float
    precision_one: float
    precision_two: float
    unseen_by_either: int


def recall_by_views(
    seeds: range,
    config: WorldConfig = WorldConfig(),
    recipe: SceneRecipe = SceneRecipe(),
    detector: DetectorConfig = DetectorConfig(),
) -> ViewRecall:
    """Detect random scenes with the world's camera, then with both views fused; recall over every block."""
    hit1 = hit2 = fp1 = fp2 = blocks = unseen = 0
    cams = views(2, config)
    with TabletopEnv(config) as env:
        for seed in seeds:
            rng = np.random.default_rng([seed, 11])
            truth = env.reset(seed, random_scene(rng, config, recipe))
            per_view, masks = [], []
            for cam in cams:
                _rgb, depth, mask = env.render(camera=cam)
                per_view.append(detect_blocks(depth, cam, config.edge, detector))
                masks.append(mask)
            none: dict[int, int] = {}
            one = match_detections(truth, per_view[0], config.edge, none)
            two = match_detections(truth, fuse(per_view, config.edge), config.edge, none)
            blocks += len(truth.objects)
            hit1 += sum(m.detection is not None for m in one.matches)
            hit2 += sum(m.detection is not None for m in two.matches)
            fp1, fp2 = fp1 + one.false_positives, fp2 + two.false_positives
            shown = set(np.unique(masks[0])) | set(np.unique(masks[1]))
            unseen += sum(o.id not in shown for o in truth.objects)
    n = len(seeds)
    return ViewRecall(
        n,
        blocks,
        hit1 / max(blocks, 1),
        hit2 / max(blocks, 1),
        hit1 / max(hit1 + fp1, 1),
        hit2 / max(hit2 + fp2, 1),
        unseen,
    )
